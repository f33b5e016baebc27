/* bondgran: fix BONDGRAN/TIMESTEP, the time-step check of bond_style bondgran (its keyword
   dt/safety). The bond style creates it (ID bondgran_dt; its scalar f_bondgran_dt is the last
   critical time step estimate). See doc/bond_bondgran.md. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(BONDGRAN/TIMESTEP,FixBondgranTimestep);
// clang-format on
#else

#ifndef LMP_FIX_BONDGRAN_TIMESTEP_H
#define LMP_FIX_BONDGRAN_TIMESTEP_H

#include "fix.h"

namespace LAMMPS_NS {

class FixBondgranTimestep : public Fix {
 public:
  static constexpr const char *ID = "bondgran_dt";

  FixBondgranTimestep(class LAMMPS *, int, char **);
  ~FixBondgranTimestep() override;
  int setmask() override { return 0; }
  void setup(int) override;
  double compute_scalar() override;
  void set_safety(double safety) { dt_safety = safety; }

 protected:
  double dt_safety;      // stop if dt > dt_safety * critical dt; <= 0 disables the check
  double dt_critical;    // last estimate, at setup
};

}    // namespace LAMMPS_NS

#endif
#endif
