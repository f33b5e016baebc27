/* bondgran: the differences between the LAMMPS versions the styles build against (Debian 12's
   29 Sep 2021, Debian 13's 4 Feb 2025 and later), in one place. Each is found from the API
   itself, not from a version string: the overload that compiles is the one chosen.

   - the reverse communication of a compute: Comm::reverse_comm_compute(Compute *) (2021),
     Comm::reverse_comm(Compute *, int size) (2022 on)

   Elsewhere the styles use only what both versions have: dump custom's idregion (its region
   index iregion became a Region pointer), and BondgranDiagnostics' non-virtual destructor
   (Pointers' destructor became noexcept(false)). */

#ifndef LMP_BONDGRAN_COMPAT_H
#define LMP_BONDGRAN_COMPAT_H

#include "comm.h"
#include "compute.h"

namespace LAMMPS_NS {
namespace BondgranCompat {

  template <typename C>
  auto reverse_comm_compute(C *comm, Compute *compute, int)
      -> decltype(comm->reverse_comm(compute, 0), void())
  {
    comm->reverse_comm(compute, 0);
  }
  template <typename C> void reverse_comm_compute(C *comm, Compute *compute, long)
  {
    comm->reverse_comm_compute(compute);
  }

  // the ghost atoms' contributions of `compute` summed into their owners
  inline void reverse_comm(Comm *comm, Compute *compute)
  {
    reverse_comm_compute(comm, compute, 0);
  }

}    // namespace BondgranCompat
}    // namespace LAMMPS_NS

#endif
