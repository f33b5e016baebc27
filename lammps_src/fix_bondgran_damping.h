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
  ~FixBondgranDamping() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

 protected:
  double alpha;             // damping coefficient, 0 <= alpha < 1
  double removed;           // energy the damping has taken out since the fix was defined
  double removed_local;     // this rank's part, not yet summed

  bool rotation;            // damp the torques too (the spheres turn)
  // the signs of each sphere's half-step velocity and angular velocity components where a
  // restart file is written (coded: signs_code), so that a run resumed from it damps its first
  // forces as the uninterrupted run did; NONE: none recorded
  double *signs;
  bigint signs_step;        // the step they were recorded at (-1: none)
  bool resumed;             // read from a restart file: the set-up uses them

  void damp(bool count, bool stored);
  double damp_rotation(bool stored);
  void record_signs();
};

}    // namespace LAMMPS_NS

#endif
#endif
