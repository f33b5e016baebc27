/* bondgran: pair bondgran/contact, compiled once here. Every overlapping pair without a bond
   gets F = k_c*A*overlap (bondgran_law.h); the style's machinery is pair_bondgran_central.h.
   See doc/pair_bondgran_contact.md. */

#include "pair_bondgran_contact.h"

namespace LAMMPS_NS {
template class PairBondgranCentral<BondgranLaw::LinearContact>;
}
