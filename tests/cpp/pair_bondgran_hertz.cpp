/* A second contact law added the way doc/adding_a_law.md describes, without touching the first:
   a Hertzian repulsion F = k_h*sqrt(R*)*overlap^(3/2) (R* = r_i r_j / (r_i + r_j)) in the central
   contact style's template (pair_bondgran_central.h), as pair style bondgran/contact/hertz. It
   is built into libbondgran_testlaws.so, which tests/test_styles_law_interface.py loads beside
   libbondgran.so: the bond style and the break fix then give a broken pair this law, through
   the contact-law interface, as they give pair bondgran/contact's its own. */

#include "pair_bondgran_central.h"

#include "lammps.h"

#include <cmath>

using namespace LAMMPS_NS;

namespace {

struct HertzContact {
  static constexpr const char *STYLE = "bondgran/contact/hertz";
  static double stiffness(double k, double ri, double rj) { return k * sqrt(ri * rj / (ri + rj)); }
  static double force(double ka, double overlap) { return ka * overlap * sqrt(overlap); }
  static double energy(double ka, double overlap)
  {
    return 0.4 * ka * overlap * overlap * sqrt(overlap);
  }
  static double tangent(double ka, double overlap) { return 1.5 * ka * sqrt(overlap); }
};

class PairBondgranHertz : public PairBondgranCentral<HertzContact> {
 public:
  PairBondgranHertz(LAMMPS *lmp) : PairBondgranCentral(lmp) {}
};

Pair *create_hertz(LAMMPS *lmp)
{
  return new PairBondgranHertz(lmp);
}

}    // namespace

extern "C" void bondgran_register_test_laws(void *ptr)
{
  auto *lmp = (LAMMPS *) ptr;
  (*lmp->force->pair_map)[HertzContact::STYLE] = &create_hertz;
}
