/* bondgran: the parallel bond of the second model (bondgran_law_parallel.h): normal and shear
   force, bending and twisting moment over a cement disc between two rotating spheres, broken by
   the stresses at its periphery; on the shared machinery of bond_bondgran_base.h.
   See doc/bond_bondgran_parallel.md. */

#ifdef BOND_CLASS
// clang-format off
BondStyle(bondgran/parallel,BondBondgranParallel);
// clang-format on
#else

#ifndef LMP_BOND_BONDGRAN_PARALLEL_H
#define LMP_BOND_BONDGRAN_PARALLEL_H

#include "bond_bondgran_base.h"
#include "bondgran_law_parallel.h"

#include <vector>

namespace LAMMPS_NS {

class BondBondgranParallel : public BondBondgranBase {
 public:
  BondBondgranParallel(class LAMMPS *);
  ~BondBondgranParallel() override;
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

  // the loads of bondlist entry n now, on a = the atom of the smaller ID (sets a and b)
  inline void loads(int n, int &a, int &b, BondgranParallelLaw::Loads &out) const;

 protected:
  // per bond type: stiffnesses per area, the bond-radius multiplier, and the break law
  double *kn, *ks, *lambda;
  double *tension, *cohesion, *tan_friction, *compression, *moment;
  double *scatter;    // coefficient of variation of the strengths (0: none)
  int *seed;
  int quat_index;     // atom->darray index of the orientations

  // per bondlist entry, refreshed whenever the bondlist is rebuilt: its rest state (the
  // direction and length of the separation from its smaller-ID atom to the other, the levers)
  // and the strengths' factors (1 without scatter)
  struct Reference {
    BondgranParallelLaw::Rest rest;
    double tension_factor, cohesion_factor;
  };
  std::vector<Reference> refs;
  std::vector<double> rotations;    // each local atom's rotation matrix this step, 9 values

  double reach(int type, double r0) const override;
  std::string starts_broken(int n, double r0) const override;

  void allocate();
  void refresh_refs(double **ref);
  void refresh_rotations();
  BondgranParallelLaw::Strength strength(int type, const Reference &r) const;
  template <int TALLY, int NEWTON_BOND> void eval();
};

}    // namespace LAMMPS_NS

#endif
#endif
