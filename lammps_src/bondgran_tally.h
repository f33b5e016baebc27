/* bondgran: what a force loop tallies, and the energy-only tally the loops do themselves.

   A style's compute() is asked for nothing, for the global energy alone (an energy ledger every
   step: compute pe asks for no more), or for all of LAMMPS's ev_tally (per-atom energies, the
   virial). A call of ev_tally per pair is a function call LAMMPS's library cannot inline, so with
   the global energy alone the loops sum it themselves, in the order and halves ev_tally would. */

#ifndef LMP_BONDGRAN_TALLY_H
#define LMP_BONDGRAN_TALLY_H

#include <type_traits>

namespace LAMMPS_NS {
namespace BondgranTally {

  enum Tally { NONE, ENERGY, ALL };

  inline Tally mode(int evflag, int eflag_global, int eflag_atom, int vflag_either)
  {
    if (!evflag) return NONE;
    return eflag_global && !eflag_atom && !vflag_either ? ENERGY : ALL;
  }

  // A force loop compiled once for each tally and newton setting: calls
  // visit(integral_constant<int, TALLY>, integral_constant<int, NEWTON>) for the run's, so that
  // a style writes eval<decltype(tally)::value, decltype(newton)::value>() once
  template <class Visit> inline void dispatch(Tally tally, int newton, Visit &&visit)
  {
    using Off = std::integral_constant<int, 0>;
    using On = std::integral_constant<int, 1>;
    using None = std::integral_constant<int, NONE>;
    using Energy = std::integral_constant<int, ENERGY>;
    using All = std::integral_constant<int, ALL>;
    switch (2 * tally + (newton ? 1 : 0)) {
      case 0: visit(None(), Off()); break;
      case 1: visit(None(), On()); break;
      case 2: visit(Energy(), Off()); break;
      case 3: visit(Energy(), On()); break;
      case 4: visit(All(), Off()); break;
      default: visit(All(), On()); break;
    }
  }

  // ENERGY: the energy e of pair (i, j) added to sum as ev_tally adds it to the global energy:
  // whole with newton on, else half for each of the two atoms this rank owns
  template <int NEWTON> inline void energy(double &sum, double e, int i, int j, int nlocal)
  {
    if (NEWTON)
      sum += e;
    else {
      const double half = 0.5 * e;
      if (i < nlocal) sum += half;
      if (j < nlocal) sum += half;
    }
  }

}    // namespace BondgranTally
}    // namespace LAMMPS_NS

#endif
