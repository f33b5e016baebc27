/* bondgran: bookkeeping of bond_style bondgran: break counts and log, bond total, reference
   positions in data files, critical time step check. See doc/fix_bondgran_bonds.md. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(bondgran/bonds,FixBondgranBonds);
// clang-format on
#else

#ifndef LMP_FIX_BONDGRAN_BONDS_H
#define LMP_FIX_BONDGRAN_BONDS_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixBondgranBonds : public Fix {
 public:
  FixBondgranBonds(class LAMMPS *, int, char **);
  ~FixBondgranBonds() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void end_of_step() override;
  double compute_vector(int) override;

  void write_restart(FILE *) override;
  void restart(char *) override;

  void write_data_section_size(int, int &, int &) override;
  void write_data_section_pack(int, double **) override;
  void write_data_section_keyword(int, FILE *) override;
  void write_data_section(int, FILE *, int, double **, int) override;

  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  // called by bond_style bondgran and bondgran/create
  int reference_index() const { return ref_index; }
  void record_break(tagint, tagint, int kind, const double *where, double stretch, double energy);

 protected:
  struct Break {
    double step, tag1, tag2, kind, x, y, z, stretch, energy;
  };
  static constexpr int BREAK_VALUES = sizeof(Break) / sizeof(double);

  char *ref_fix_id;
  int ref_index;
  double nbroken[2];        // cumulative breaks in tension, compression
  double energy_broken;     // cumulative potential energy released by breaks
  double dt_safety;         // stop if dt > dt_safety * critical dt; <= 0 disables the check
  double dt_critical;       // last estimate, at setup
  std::vector<Break> pending;
  FILE *logfp;             // break log, rank 0 only
  std::vector<double> omega2;    // per-atom Gershgorin row sums, for the dt estimate
  class PairBondgranContact *contact;    // its neighbour list marks bonded pairs, or null

  class FixPropertyAtom *find_reference_fix();
  void flush_breaks();
  void forget_bonds(const std::vector<Break> &breaks);
  void estimate_dt();
};

}    // namespace LAMMPS_NS

#endif
#endif
