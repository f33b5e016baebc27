/* bondgran: breakable bond F = k*pi*r_min^2*(l - l0) between two spheres.
   See doc/bond_bondgran.md. */

#ifdef BOND_CLASS
// clang-format off
BondStyle(bondgran,BondBondgran);
// clang-format on
#else

#ifndef LMP_BOND_BONDGRAN_H
#define LMP_BOND_BONDGRAN_H

#include "bond.h"
#include "bondgran_diagnostics.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class BondBondgran : public Bond, public BondgranDiagnostics {
 public:
  BondBondgran(class LAMMPS *);
  ~BondBondgran() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double equilibrium_distance(int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  double single(int, double, int, int, double &) override;
  double memory_usage() override;

  void add_springs(BondgranRows &) override;
  void add_forces(BondgranForces &) override;
  // rest length of a bond between local atoms i and j (compute bondgran/bond/local)
  double rest_length(int i, int j) const;

 protected:
  double *k;              // stiffness per bond type (force / length^3)
  double *tension;        // break limit on l - l0 (length, or strain of l0 if strain_flag)
  double *compression;    // break limit on l0 - l
  int *strain_flag;       // 1 if the limits of this type are strains

  int ref_index;          // atom->darray index of the reference positions
  int validate_pending;   // validate every bond at the first force evaluation of a run
  int first_run;          // no run of this bond style yet
  int any_strain;         // some bond type has strain limits (set in init_style)
  double longest_reach;   // longest length a bond reaches before it breaks (< 0: not known)
  class BondgranBreakRecorder *breaks;    // applies and records the breaks this style finds
  class PairBondgranContact *contact;     // the law of a broken pair's contact, or null

  // settings (bond_style bondgran [log FILE | log/append FILE] [dt/safety S|none]), given to
  // the companion fixes this style creates: BONDGRAN/BREAKS and BONDGRAN/TIMESTEP
  std::string logname;
  bool log_append;
  double dt_safety;
  bool own_companions;    // this instance created them (and deletes them)

  // per bondlist entry, refreshed whenever the bondlist is rebuilt: rest length and k*A
  // (16 bytes a bond: at 10^5 spheres and more the force loop is bound by memory traffic)
  struct Spring {
    double r0, ka;
  };
  std::vector<Spring> springs;

  void allocate();
  void create_companions();
  void refresh_springs(double **ref);
  // TALLY: what it tallies (BondgranUtil::Tally)
  template <int TALLY, int NEWTON_BOND, int STRAIN> void eval();
  double rest_length(double **ref, int i, int j) const;
  void validate(double **ref);
  double contact_of_broken(int i1, int i2, double rsq, double &fpair);
};

}    // namespace LAMMPS_NS

#endif
#endif
