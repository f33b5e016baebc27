/* bondgran: repulsion-only contact F = k_c*pi*r_min^2*overlap. See doc/pair_bondgran_contact.md. */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(bondgran/contact,PairBondgranContact);
// clang-format on
#else

#ifndef LMP_PAIR_BONDGRAN_CONTACT_H
#define LMP_PAIR_BONDGRAN_CONTACT_H

#include "bondgran_cells.h"
#include "bondgran_diagnostics.h"
#include "pair.h"

#include <vector>

namespace LAMMPS_NS {

class PairBondgranContact : public Pair, public BondgranDiagnostics {
 public:
  PairBondgranContact(class LAMMPS *);
  ~PairBondgranContact() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  // no `override`: Pair's to LAMMPS 2025, gone in 2026 (bondgran_compat.h)
  double atom2cut(int);
  double radii2cut(double, double);
  double memory_usage() override;

  void add_springs(BondgranRows &) override;
  void add_forces(BondgranForces &) override;
  // k_c * A of local atoms i and j (bond_style bondgran: the contact of a pair whose bond broke
  // since the last list build)
  double spring_constant(int i, int j) const;

 protected:
  double **kc;          // contact stiffness per type pair (force / length^3)
  double *maxrad;       // largest radius of each atom type, sets the neighbour cut-off

  // A list of pairs sorted by i, 5 bytes a pair: pair m is (i_m, partner[m]), i_m = i_(m-1) +
  // advance[m], except where a run starts: run_start[k] is its first pair, run_atom[k] that
  // pair's i. A new run starts where i steps by more than 255.
  struct ContactList {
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

  // The contact list: every pair (i, j) of local atoms within r_i + r_j + skin that has no
  // bond, each pair once on this rank, found by a size-aware cell search whenever LAMMPS
  // builds its neighbour lists.
  BondgranCells::PairSearch search;
  ContactList contacts;
  // The contacts the force loop visits: those within r_i + r_j + margin when they were last
  // picked from the contact list, picked again once an atom (owned or ghost) has moved
  // 0.45 x margin since (near_stale). A pair left out cannot touch before then, so the forces are
  // the contact list's, summed in the same order.
  ContactList near;
  std::vector<double> x_near;    // the positions near was picked at, 3 per atom
  double margin;
  int near_valid;
  int built;                    // contacts belong to the current ghosts and positions
  int exclude_bonded;           // special 1-2 partners (bonds) get no contact force

  void allocate();
  void build_contacts();
  void pick_near();
  template <int TALLY, int NEWTON_PAIR> void eval();    // TALLY: BondgranUtil::Tally
  bool near_stale() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
