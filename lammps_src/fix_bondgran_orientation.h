/* bondgran: fix BONDGRAN/ORIENTATION, the spheres' orientations for the bonds that resist
   rotation: it turns each sphere's orientation (the store bgquat, bondgran_store.h) by its
   angular velocity every step and gives the ghosts theirs. bond_style bondgran/parallel creates
   it (ID bondgran_orientation). See doc/bond_bondgran_parallel.md. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(BONDGRAN/ORIENTATION,FixBondgranOrientation);
// clang-format on
#else

#ifndef LMP_FIX_BONDGRAN_ORIENTATION_H
#define LMP_FIX_BONDGRAN_ORIENTATION_H

#include "fix.h"

namespace LAMMPS_NS {

class FixBondgranOrientation : public Fix {
 public:
  static constexpr const char *ID = "bondgran_orientation";

  FixBondgranOrientation(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void post_integrate() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;

 protected:
  int quat_index;    // atom->darray index of the orientations
};

}    // namespace LAMMPS_NS

#endif
#endif
