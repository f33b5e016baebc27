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

  // The contact list: every pair (i, j) of local atoms within r_i + r_j + skin that has no
  // bond, each pair once on this rank, found by a size-aware cell search whenever LAMMPS
  // builds its neighbour lists.
  BondgranCells::PairSearch search;
  // Sorted by i, 5 bytes a contact: contact m is (i_m, partner[m]), i_m = i_(m-1) + advance[m],
  // except where a run starts: run_start[k] is its first contact, run_atom[k] that contact's
  // i. A new run starts where i steps by more than 255.
  std::vector<int> partner;
  std::vector<unsigned char> advance;
  std::vector<int> run_start, run_atom;
  int built;                    // contacts belong to the current ghosts and positions
  int exclude_bonded;           // special 1-2 partners (bonds) get no contact force

  void allocate();
  void build_contacts();
  void add_contact(int i, int j, int last);
  // visit(i, j) for each contact, in list order
  template <typename Visit> void for_each_contact(Visit visit) const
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

}    // namespace LAMMPS_NS

#endif
#endif
