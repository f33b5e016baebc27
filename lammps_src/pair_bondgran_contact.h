/* bondgran: repulsion-only contact F = k_c*pi*r_min^2*overlap, the simplest model's contact law
   (bondgran_law.h) in the central contact style (pair_bondgran_central.h).
   See doc/pair_bondgran_contact.md. */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(bondgran/contact,PairBondgranContact);
// clang-format on
#else

#ifndef LMP_PAIR_BONDGRAN_CONTACT_H
#define LMP_PAIR_BONDGRAN_CONTACT_H

#include "bondgran_law.h"
#include "pair_bondgran_central.h"

namespace LAMMPS_NS {

extern template class PairBondgranCentral<BondgranLaw::LinearContact>;

class PairBondgranContact : public PairBondgranCentral<BondgranLaw::LinearContact> {
 public:
  PairBondgranContact(class LAMMPS *lmp) : PairBondgranCentral(lmp) {}
};

}    // namespace LAMMPS_NS

#endif
#endif
