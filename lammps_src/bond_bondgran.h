/* bondgran: breakable bond F = k*pi*r_min^2*(l - l0) between two spheres, the simplest model's
   bond law (bondgran_law.h) on the shared machinery of bond_bondgran_base.h.
   See doc/bond_bondgran.md. */

#ifdef BOND_CLASS
// clang-format off
BondStyle(bondgran,BondBondgran);
// clang-format on
#else

#ifndef LMP_BOND_BONDGRAN_H
#define LMP_BOND_BONDGRAN_H

#include "bond_bondgran_base.h"

#include <vector>

namespace LAMMPS_NS {

class BondBondgran : public BondBondgranBase {
 public:
  BondBondgran(class LAMMPS *);
  ~BondBondgran() override;
  void compute(int, int) override;
  void coeff(int, char **) override;
  void init_style() override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_data(FILE *) override;
  double single(int, double, int, int, double &) override;
  double memory_usage() override;

  void add_springs(BondgranRows &) override;
  void add_forces(BondgranForces &) override;

 protected:
  double *k;              // stiffness per bond type (force / length^3)
  double *tension;        // break limit on l - l0 (length, or strain of l0 if strain_flag)
  double *compression;    // break limit on l0 - l
  int *strain_flag;       // 1 if the limits of this type are strains
  int any_strain;         // some bond type has strain limits (set in init_style)

  // per bondlist entry, refreshed whenever the bondlist is rebuilt: rest length and k*A
  // (16 bytes a bond: at 10^5 spheres and more the force loop is bound by memory traffic)
  struct Spring {
    double r0, ka;
  };
  std::vector<Spring> springs;

  double reach(int type, double r0) const override;
  std::string starts_broken(int n, double r0) const override;

  void allocate();
  void refresh_springs(double **ref);
  // TALLY: what it tallies (bondgran_tally.h)
  template <int TALLY, int NEWTON_BOND, int STRAIN> void eval();
};

}    // namespace LAMMPS_NS

#endif
#endif
