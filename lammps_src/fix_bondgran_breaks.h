/* bondgran: fix BONDGRAN/BREAKS, the owner of "a bond broke". bond_style bondgran creates it (ID
   bondgran, its vector f_bondgran[1..4]) and reports each break to it (bondgran_breaks.h); it
   applies the breaks on every rank, counts and logs them, and keeps what a restart needs to
   re-derive them. See doc/bond_bondgran.md. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(BONDGRAN/BREAKS,FixBondgranBreaks);
// clang-format on
#else

#ifndef LMP_FIX_BONDGRAN_BREAKS_H
#define LMP_FIX_BONDGRAN_BREAKS_H

#include "bondgran_breaks.h"
#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixBondgranBreaks : public Fix, public BondgranBreakRecorder {
 public:
  static constexpr const char *ID = "bondgran";

  FixBondgranBreaks(class LAMMPS *, int, char **);
  ~FixBondgranBreaks() override;
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void setup_pre_reverse(int, int) override;
  void pre_reverse(int, int) override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  void record_break(int n, int kind, double stretch, double energy) override;
  bool replaying(tagint t1, tagint t2) const override;

 protected:
  struct Break {
    double step, tag1, tag2, kind, x, y, z, stretch, energy;
  };
  static constexpr int BREAK_VALUES = sizeof(Break) / sizeof(double);
  // a bond slot emptied by a break: atom `owner` held `partner` of `type` at `slot`
  struct Slot {
    double owner, partner, type, slot;
  };
  static constexpr int SLOT_VALUES = sizeof(Slot) / sizeof(double);

  double nbroken[3];        // cumulative breaks in tension, compression, shear
  double energy_broken;     // cumulative potential energy released by breaks
  bool shear;               // the bond style breaks bonds in shear too
  std::vector<Break> pending;
  FILE *logfp;             // break log, rank 0 only
  std::string logname;
  class BondgranContactLaw *contact;    // the contact energy a break leaves, or null

  // The breaks of the last step with breaks, kept so that a restart file written at that step
  // can re-create the state before them and a resumed run re-derives them exactly as the
  // uninterrupted run did (same lists, same summation order). See write_restart.
  bigint applied_step;
  std::vector<tagint> applied_pairs;    // t1 t2 of each break, in the order applied
  std::vector<Slot> emptied;            // slots of owned atoms emptied by them
  bigint replay_step;                   // read from a restart file: the breaks to re-derive
  std::vector<tagint> replay_pairs;
  std::vector<Slot> replay_slots;
  bool replay_active;

  void check_log();
  void flush_breaks();
  void apply_breaks(const std::vector<tagint> &pairs);
};

}    // namespace LAMMPS_NS

#endif
#endif
