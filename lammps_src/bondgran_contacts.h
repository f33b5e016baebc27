/* bondgran: the contact list of a contact style, and the short list its force loop walks.

   The contact list holds every pair (i, j) of local atoms within r_i + r_j + skin that has no
   bond, each pair once on this rank, found by the size-aware cell search of bondgran_cells.h
   whenever LAMMPS builds its neighbour lists (the skin and the rebuild decisions are LAMMPS's).
   Size-based neighbour lists of LAMMPS ignore special bonds in this version, and its size-binned
   build was 55 % of the step with lists rebuilt every 10 steps. With newton_pair on a pair is
   found once over all ranks, from its larger sphere, by the rank that owns it; with it off every
   rank also keeps the pairs of its own atoms with larger ghosts. Pairs whose atoms' special 1-2
   lists name each other (the intact bonds) are left out as they are found.

   The force loop walks the near list: the contacts within r_i + r_j + margin (margin = a quarter
   of the skin) when they were last picked from the contact list, picked again once an atom (owned
   or ghost) has moved 0.45 x margin since. A pair left out cannot touch before then, so the
   forces are the contact list's, summed in the same order. In the crush (2 mm skin, 10^5
   spheres) the contact list holds 5 pairs a sphere and the near list 1.2; picked every ~4 steps,
   the two loops cost 22 % of the step against 32 % for the force loop over the whole list. */

#ifndef LMP_BONDGRAN_CONTACTS_H
#define LMP_BONDGRAN_CONTACTS_H

#include "bondgran_cells.h"

#include <vector>

namespace LAMMPS_NS {

class LAMMPS;

class BondgranContacts {
 public:
  // A list of pairs sorted by i, 5 bytes a pair: pair m is (i_m, partner[m]), i_m = i_(m-1) +
  // advance[m], except where a run starts: run_start[k] is its first pair, run_atom[k] that
  // pair's i. A new run starts where i steps by more than 255.
  struct List {
    std::vector<int> partner;
    std::vector<unsigned char> advance;
    std::vector<int> run_start, run_atom;
    int last = -1;    // i of the pair added last

    void clear();
    void add(int i, int j);    // i at least the i of the pair before
    void shrink();             // gives the memory back when the list shrank by over a quarter
    double memory_usage() const;
    // visit(i, j) for each pair, in list order
    template <typename Visit> void for_each(Visit visit) const
    {
      const int *j_of = partner.data();
      const unsigned char *step = advance.data();
      const int nrun = (int) run_start.size(), n = (int) partner.size();
      for (int k = 0; k < nrun; k++) {
        int i = run_atom[k];
        const int end = k + 1 < nrun ? run_start[k + 1] : n;
        for (int m = run_start[k]; m < end; m++) {
          i += step[m];
          visit(i, j_of[m]);
        }
      }
    }
  };

  // Who holds a pair: with newton_pair on, the rank of its larger sphere (the search's rule:
  // LARGER) or of its atom of the smaller ID (SMALLER_ID: the one that keeps the pair's
  // history with that atom); with it off, both ranks of a pair between them.
  enum Holder { LARGER, SMALLER_ID };
  // the contact list of the current local atoms (bonded pairs left out if exclude_bonded)
  void build(LAMMPS *lmp, bool exclude_bonded, Holder holder = LARGER);
  // keep, for each pair of the near list, its index in the contact list (origin)
  void track_origins() { with_origins = true; }
  // the near list, picked again if an atom moved too far since it was picked
  void refresh_near(LAMMPS *lmp);
  // the lists no longer belong to the atoms (a new run, new ghosts): build before use
  void invalidate() { is_built = false; }
  bool built() const { return is_built; }

  // visit(i, j) for each pair of the contact list / of the near list, in list order
  template <typename Visit> void for_each(Visit visit) const { contacts.for_each(visit); }
  template <typename Visit> void for_each_near(Visit visit) const { near.for_each(visit); }
  // visit(i, j, m) for each pair of the near list, m its index in the contact list
  template <typename Visit> void for_each_near_with_origin(Visit visit) const
  {
    const int *from = origin.data();
    int k = 0;
    near.for_each([&](int i, int j) { visit(i, j, from[k++]); });
  }
  int size() const { return (int) contacts.partner.size(); }

  double memory_usage() const;

 private:
  BondgranCells::PairSearch search;
  List contacts, near;
  std::vector<double> x_near;    // the positions near was picked at, 3 per atom
  std::vector<int> origin;       // with_origins: each near pair's index in the contact list
  bool with_origins = false;
  double margin = 0.0;
  bool near_valid = false;
  bool is_built = false;

  void pick_near(LAMMPS *lmp);
  bool near_stale(LAMMPS *lmp) const;
};

}    // namespace LAMMPS_NS

#endif
