/* bondgran: Cundall's local non-viscous damping. See doc/fix_bondgran_damping.md. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(bondgran/damping,FixBondgranDamping);
// clang-format on
#else

#ifndef LMP_FIX_BONDGRAN_DAMPING_H
#define LMP_FIX_BONDGRAN_DAMPING_H

#include "fix.h"

namespace LAMMPS_NS {

class FixBondgranDamping : public Fix {
 public:
  FixBondgranDamping(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  double alpha;             // damping coefficient, 0 <= alpha < 1
  double removed;           // energy the damping has taken out since the fix was defined
  double removed_local;     // this rank's part, not yet summed

  bool rotation;            // damp the torques too (the spheres turn)

  void damp(bool count);
  double damp_rotation();
};

}    // namespace LAMMPS_NS

#endif
#endif
