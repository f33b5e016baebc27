/* bondgran: the reference positions, which define the rest lengths of the bondgran bond styles:
   each atom's position when its bonds were made, in the per-atom store bgref
   (bondgran_store.h). A bond's rest length is the distance of its atoms' reference positions. */

#ifndef LMP_BONDGRAN_REFERENCE_H
#define LMP_BONDGRAN_REFERENCE_H

#include "bondgran_store.h"

namespace LAMMPS_NS {
namespace BondgranReference {

  constexpr const char *FIX_ID = "bgref";                     // ID of the property/atom fix
  constexpr const char *SECTION = "Bond Reference Positions";  // its data-file section

  inline Fix *require(LAMMPS *lmp, const char *who)
  {
    return BondgranStore::REFERENCE.require(lmp, who);
  }
  inline Fix *find_fix(LAMMPS *lmp, const char *who)
  {
    return BondgranStore::REFERENCE.find_fix(lmp, who);
  }
  inline int index(LAMMPS *lmp, const char *who)
  {
    return BondgranStore::REFERENCE.index(lmp, who);
  }

}    // namespace BondgranReference
}    // namespace LAMMPS_NS

#endif
