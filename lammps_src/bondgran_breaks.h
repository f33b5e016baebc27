/* bondgran: the handshake between bond_style bondgran, which finds breaks, and its companion fix
   BONDGRAN/BREAKS, which applies them. Everything the two say to each other is here.

   1. During a force evaluation the bond style tests each entry n of neighbor->bondlist against
      its limits. On a break it calls record_break(n, kind, stretch, ka) once, and from then on
      until the bondlist is built again the entry reads as "broken since the list was built"
      (broke_since_build): the bond style gives the pair the contact law instead (in that same
      evaluation too), and no further break is recorded for it.
   2. Once the evaluation is over (pre_reverse), the fix applies every rank's breaks: the bond
      leaves its atoms' bond lists and special 1-2 lists (the contact style finds the pair at its
      next list build), the counts and the log get it.
   3. A run resumed from a restart file written at a step that broke bonds puts those bonds back
      for its set-up evaluation, which breaks them again; replaying(t1, t2) says the bond style is
      re-deriving such a break (counted and logged before the restart file: it must not stop the
      run as a bond that starts beyond its limits). */

#ifndef LMP_BONDGRAN_BREAKS_H
#define LMP_BONDGRAN_BREAKS_H

#include "lmptype.h"

namespace LAMMPS_NS {

namespace BondgranBreaks {

  // a bondlist entry (i1, i2, type) whose bond broke since the list was built has its type
  // negated; type 0 is LAMMPS's own "no bond"
  inline bool broke_since_build(int type) { return type < 0; }
  inline void mark_broken(int *entry) { entry[2] = -entry[2]; }

}    // namespace BondgranBreaks

class BondgranBreakRecorder {
 public:
  // bondlist entry n broke in this evaluation (BondgranLaw::BreakKind kind) with l - l0 =
  // stretch and the bond's potential energy `energy`; marks the entry broken
  virtual void record_break(int n, int kind, double stretch, double energy) = 0;
  // the bond t1-t2 broke at the step a restart file was written and is being re-derived
  virtual bool replaying(tagint t1, tagint t2) const = 0;

 protected:
  // not deleted through (the fix is deleted as the Fix it is): see bondgran_compat.h
  ~BondgranBreakRecorder() = default;
};

}    // namespace LAMMPS_NS

#endif
