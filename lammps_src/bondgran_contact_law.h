/* bondgran: the contact law of a pair style, as the bond styles and the break bookkeeper see it.

   A bond that breaks leaves its two spheres a contact. In the evaluation in which it breaks the
   bond style applies the contact law to the pair itself (the pair style has run already), so
   that a compression break never leaves a step without force, and after it until the pair
   style takes the pair in (sees_broken_pairs); the break fix counts the contact energy the
   break leaves. Both ask the pair style through this interface, so neither depends on
   which contact style the script names: any pair style that implements it serves. */

#ifndef LMP_BONDGRAN_CONTACT_LAW_H
#define LMP_BONDGRAN_CONTACT_LAW_H

#include "force.h"
#include "lammps.h"
#include "pair.h"

namespace LAMMPS_NS {

class BondgranContactLaw {
 public:
  // the normal (central) contact force of local atoms i and j at squared distance rsq, as
  // F / r along x_i - x_j (fpair, > 0 pushes them apart), and its energy; both 0 unless the
  // spheres overlap
  virtual double central_contact(int i, int j, double rsq, double &fpair) = 0;
  // dF/d(overlap) of that force at squared distance rsq (the time-step estimate's spring)
  virtual double contact_stiffness(int i, int j, double rsq) = 0;
  // whether the contact style takes a pair whose bond broke into its force loop from the next
  // evaluation on (it tells bonded pairs by their special lists as it goes), or only from its
  // next list build (it leaves them out as it builds; the bond style applies the law till then)
  virtual bool sees_broken_pairs() const { return false; }

  // the contact law of the pair style of lmp, or null if it has none
  static BondgranContactLaw *of(LAMMPS *lmp)
  {
    return dynamic_cast<BondgranContactLaw *>(lmp->force->pair);
  }

 protected:
  // not deleted through (the pair is deleted as the Pair it is): see bondgran_compat.h
  ~BondgranContactLaw() = default;
};

}    // namespace LAMMPS_NS

#endif
