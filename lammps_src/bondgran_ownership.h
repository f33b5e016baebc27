/* bondgran: which rank counts an interaction, once over all ranks.

   With newton on (newton_bond for bonds, newton_pair for contacts) each interaction is held by
   one rank, which counts it. With it off an interaction between an owned atom and a ghost is
   held by both atoms' ranks, and the rank that owns the atom of the smaller ID counts it. The
   bond and contact styles' diagnostics and the break log follow this rule. */

#ifndef LMP_BONDGRAN_OWNERSHIP_H
#define LMP_BONDGRAN_OWNERSHIP_H

#include "lmptype.h"

namespace LAMMPS_NS {
namespace BondgranOwnership {

  // does this rank count the interaction of local atoms i and j (nlocal owned atoms)?
  inline bool counts(int newton, int i, int j, int nlocal, const tagint *tag)
  {
    return newton || (tag[i] < tag[j] ? i : j) < nlocal;
  }

}    // namespace BondgranOwnership
}    // namespace LAMMPS_NS

#endif
