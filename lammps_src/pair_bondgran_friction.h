/* bondgran: the second model's frictional contact between rotating spheres
   (bondgran_law_parallel.h: a linear normal spring and a tangential spring limited by Coulomb
   friction, and optionally a rolling spring limited by mu_r R* F_n, their displacements kept
   per contact). See doc/pair_bondgran_friction.md. */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(bondgran/friction,PairBondgranFriction);
// clang-format on
#else

#ifndef LMP_PAIR_BONDGRAN_FRICTION_H
#define LMP_PAIR_BONDGRAN_FRICTION_H

#include "bondgran_contact_law.h"
#include "bondgran_contacts.h"
#include "bondgran_diagnostics.h"
#include "fix_bondgran_history.h"
#include "pair.h"

#include <vector>

namespace LAMMPS_NS {

class PairBondgranFriction : public Pair,
                             public BondgranDiagnostics,
                             public BondgranContactLaw,
                             public FixBondgranHistory::Holder {
 public:
  PairBondgranFriction(class LAMMPS *);
  ~PairBondgranFriction() override;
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
  double memory_usage() override;

  void add_springs(BondgranRows &) override;
  void add_forces(BondgranForces &) override;

  double central_contact(int i, int j, double rsq, double &fpair) override;
  double contact_stiffness(int i, int j, double rsq) override;
  bool sees_broken_pairs() const override { return true; }

  void save_history() override;

 protected:
  double **kc, **kt, **mu;    // per type pair: normal and tangential stiffness per area, mu
  double **mur;               // per type pair: the rolling resistance coefficient mu_r
  double *maxrad;             // largest radius of each atom type, sets the neighbour cut-off
  BondgranContacts contacts;  // every pair within r_i + r_j + skin, bonded ones too
  std::vector<double> xi;     // the tangential spring of each contact of the list, 3 values
  std::vector<double> roll;   // the rolling spring's rotation of each contact, 3 values
  std::vector<double> rest;   // each contact's rest overlap: its pair's when the bonds were made,
                              // if a bond joined it (0 otherwise)
  FixBondgranHistory *history;
  std::vector<unsigned char> bonded;    // each contact of the list has an intact bond
  bigint bonds_then;          // the number of bonds when bonded was found

  void allocate();
  void build();
  void find_bonded(bool broke);
  double **reference_positions() const;
  double normal_contact(int i, int j, int itype, int jtype, double rsq, double rest_ij,
                        double &fforce) const;
  // the contact of list entry m (i, j) now, a = its atom of the smaller ID; false if the two do
  // not overlap or are bonded
  bool touching(int i, int j, int m, int &a, int &b) const;
  template <int TALLY, int NEWTON_PAIR> void eval();
};

}    // namespace LAMMPS_NS

#endif
#endif
