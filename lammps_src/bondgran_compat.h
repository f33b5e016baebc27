/* bondgran: the differences between the LAMMPS versions the styles build against (Debian 12's
   29 Sep 2021, Debian 13's 4 Feb 2025 and later), in one place. Each is found from the API
   itself, not from a version string: the overload that compiles is the one chosen.

   - the reverse communication of a compute: Comm::reverse_comm_compute(Compute *) (2021),
     Comm::reverse_comm(Compute *, int size) (2022 on); the forward communication of a fix:
     Comm::forward_comm_fix(Fix *) (2021), Comm::forward_comm(Fix *, int size) (2022 on)
   - the minimum image: Domain::minimum_image(double *) (to 2025), minimum_image(FLERR, double *)
     (2026)
   - a dump's file: FILE *fp (to 2025), a SafeFilePtr that closes the file itself when it is
     assigned (2026)

   Elsewhere the styles use only what every version has: dump custom's idregion (its region
   index iregion became a Region pointer), the interfaces' non-virtual destructors (Pointers'
   destructor became noexcept(false)), and the contact style's atom2cut()/radii2cut() without
   `override` (they override Pair's to 2025, and stand alone in 2026, whose size-aware lists
   take the radii themselves). */

#ifndef LMP_BONDGRAN_COMPAT_H
#define LMP_BONDGRAN_COMPAT_H

#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "fix.h"

#include <cstdio>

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

  template <typename C>
  auto forward_comm_fix(C *comm, Fix *fix, int) -> decltype(comm->forward_comm(fix, 0), void())
  {
    comm->forward_comm(fix, 0);
  }
  template <typename C> void forward_comm_fix(C *comm, Fix *fix, long)
  {
    comm->forward_comm_fix(fix);
  }
  // the owned atoms' values of `fix` given to their ghosts
  inline void forward_comm(Comm *comm, Fix *fix)
  {
    forward_comm_fix(comm, fix, 0);
  }

  template <typename D>
  auto minimum_image_of(D *domain, double *delta, int)
      -> decltype(domain->minimum_image(FLERR, delta), void())
  {
    domain->minimum_image(FLERR, delta);
  }
  template <typename D> void minimum_image_of(D *domain, double *delta, long)
  {
    domain->minimum_image(delta);
  }

  // delta replaced by its minimum image in a periodic box
  inline void minimum_image(Domain *domain, double *delta)
  {
    minimum_image_of(domain, delta, 0);
  }

  // a dump's file of this frame closed: by hand for a FILE *, by assignment for a SafeFilePtr
  inline void close_dump_file(FILE *&fp, bool compressed)
  {
    if (fp) compressed ? pclose(fp) : fclose(fp);
    fp = nullptr;
  }
  template <typename SafeFile> void close_dump_file(SafeFile &fp, bool)
  {
    fp = nullptr;
  }

}    // namespace BondgranCompat
}    // namespace LAMMPS_NS

#endif
