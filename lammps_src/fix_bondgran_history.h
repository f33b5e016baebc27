/* bondgran: fix BONDGRAN/HISTORY, the per-atom store of the frictional contacts' tangential
   springs: for each owned atom, the partners it holds a spring with and the spring's
   displacement. pair_style bondgran/friction creates it (ID bondgran_history), saves its
   contacts' springs into it before atoms change ranks and before a restart file is written, and
   takes them back when it builds its contact list again; the store moves with its atoms and is
   carried by restart files. Its scalar is the energy the contacts' slips have dissipated, for the
   energy ledger (restart files carry it). See doc/pair_bondgran_friction.md. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(BONDGRAN/HISTORY,FixBondgranHistory);
// clang-format on
#else

#ifndef LMP_FIX_BONDGRAN_HISTORY_H
#define LMP_FIX_BONDGRAN_HISTORY_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixBondgranHistory : public Fix {
 public:
  static constexpr const char *ID = "bondgran_history";
  // a contact's tangential spring (3), its rest overlap, its rolling spring (3)
  static constexpr int VALUES = 7;

  // the style that holds the springs between list builds
  class Holder {
   public:
    // every spring with a displacement into the store (FixBondgranHistory::store)
    virtual void save_history() = 0;

   protected:
    ~Holder() = default;
  };

  FixBondgranHistory(class LAMMPS *, int, char **);
  ~FixBondgranHistory() override;
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void pre_exchange() override;
  void end_of_step() override;
  void post_run() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;
  double compute_scalar() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  // energy the holder's slips dissipated on this rank since the last sum
  void add_slip(double energy) { slip_local += energy; }

  void set_holder(Holder *h) { holder = h; }
  // the holder's save: every spring atom i (owned) holds with partner, one call each
  void store(int i, tagint partner, const double *value);
  // the displacement atom i holds with partner (zero if none): true if it holds one
  bool find(int i, tagint partner, double *value) const;
  // the holder's springs belong to the atoms as they are (it sets this when it builds its list)
  bool live = false;

 protected:
  struct Spring {
    tagint partner;
    double value[VALUES];
  };
  std::vector<std::vector<Spring>> springs;    // per local atom
  Holder *holder;
  int most;    // the most springs of an atom since the last exchange size was set
  double slip, slip_local;    // energy the slips dissipated: summed over the ranks, and here

  void save(bool moving);
  void clear();
  void update_maxexchange();
};

}    // namespace LAMMPS_NS

#endif
#endif
