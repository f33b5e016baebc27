/* bondgran: repulsion-only contact F = k_c*pi*r_min^2*overlap. See doc/pair_bondgran_contact.md. */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(bondgran/contact,PairBondgranContact);
// clang-format on
#else

#ifndef LMP_PAIR_BONDGRAN_CONTACT_H
#define LMP_PAIR_BONDGRAN_CONTACT_H

#include "pair.h"

#include <vector>

namespace LAMMPS_NS {

class PairBondgranContact : public Pair {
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
  double atom2cut(int) override;
  double radii2cut(double, double) override;

  // k_c * A of local atoms i and j, for fix bondgran/bonds' critical time step estimate
  double spring_constant(int i, int j) const;

  // called by fix bondgran/bonds: after every list build, mark the entries of bonded pairs
  // (from the special 1-2 lists, which hold the intact bonds) and move them to the end of their
  // row; unmark (and move back) a pair whose bond broke
  void mark_bonded();
  void unmark(tagint t1, tagint t2);
  static constexpr int BONDED = 1 << SBBITS;

 protected:
  double **kc;          // contact stiffness per type pair (force / length^3)
  double *maxrad;       // largest radius of each atom type, sets the neighbour cut-off
  int partitioned;      // the rows of the current list are split: unbonded entries first
  std::vector<int> nactive;    // per owned atom: number of unbonded entries in its row

  void allocate();
};

}    // namespace LAMMPS_NS

#endif
#endif
