/* bondgran: what every bondgran bond style shares, whatever its law: the companions it creates
   (the break bookkeeper, the time-step check, the reference positions), rest lengths from the
   reference positions, the check of every bond before a run's first force evaluation with the
   ghost reach it needs, and the contact a broken pair gets until the contact style takes it in.
   A bond style derives from this and adds its law: its coefficients, its force loop and its
   break test (bond_bondgran.cpp: the simplest model's). See doc/design.md. */

#ifndef LMP_BOND_BONDGRAN_BASE_H
#define LMP_BOND_BONDGRAN_BASE_H

#include "bond.h"
#include "bondgran_diagnostics.h"

#include <string>

namespace LAMMPS_NS {

class BondBondgranBase : public Bond, public BondgranDiagnostics {
 public:
  // who: the style's name as the script gives it, for messages ("bond_style bondgran")
  BondBondgranBase(class LAMMPS *, const char *who);
  ~BondBondgranBase() override;
  void settings(int, char **) override;
  void init_style() override;
  double equilibrium_distance(int) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;

  // rest length of a bond between local atoms i and j (compute bondgran/bond/local)
  double rest_length(int i, int j) const;

 protected:
  const char *who;
  int ref_index;          // atom->darray index of the reference positions
  int validate_pending;   // validate every bond at the first force evaluation of a run
  int first_run;          // no run of this bond style yet
  double longest_reach;   // longest length a bond reaches before it breaks (< 0: not known)
  class BondgranBreakRecorder *breaks;    // applies and records the breaks this style finds
  class BondgranContactLaw *contact;      // the law of a broken pair's contact, or null

  // settings (bond_style NAME [log FILE | log/append FILE] [dt/safety S|none]), given to
  // the companion fixes this style creates: BONDGRAN/BREAKS and BONDGRAN/TIMESTEP
  std::string logname;
  bool log_append;
  double dt_safety;
  bool own_companions;    // this instance created them (and deletes them)
  bool shear_breaks;      // the law breaks bonds in shear too (the break log says so)

  // the law's part: the longest length a bond of `type` with rest length r0 reaches before it
  // breaks, and, for the check before the first run, why the bond n (rest length r0) starts
  // beyond its limits (empty: it does not)
  virtual double reach(int type, double r0) const = 0;
  virtual std::string starts_broken(int n, double r0) const = 0;

  double rest_length(double **ref, int i, int j) const;
  void validate(double **ref);
  // the contact force (over distance, as fbond) and energy of the two spheres of a bond that
  // broke in this evaluation (breaking) or since the bondlist was built, as long as the contact
  // style does not take them in (BondgranContactLaw::sees_broken_pairs). Zero unless they
  // overlap.
  double contact_of_broken(int i1, int i2, double rsq, double &fpair, bool breaking = false);

 private:
  void create_companions();
  double longest_reach_now();
};

}    // namespace LAMMPS_NS

#endif
