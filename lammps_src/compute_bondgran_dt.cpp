/* bondgran: compute ID all bondgran/dt

   Global scalar: 2 / omega_max, the critical time step of velocity Verlet for the springs that
   act now (intact bonds, overlapping contacts, touching walls), with omega_max^2 bounded by
   Gershgorin's theorem (see bondgran_diagnostics.h). Infinite when no spring acts. Every force style
   that implements BondgranDiagnostics contributes; others are ignored. See
   doc/compute_bondgran_dt.md. */

#include "compute_bondgran_dt.h"

#include "bondgran_compat.h"
#include "bondgran_diagnostics.h"

#include "atom.h"
#include "bond.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "group.h"
#include "force.h"
#include "modify.h"
#include "pair.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

ComputeBondgranDt::ComputeBondgranDt(LAMMPS *lmp, int narg, char **arg) : Compute(lmp, narg, arg)
{
  if (narg != 3) error->all(FLERR, "compute bondgran/dt takes no arguments");
  if (strcmp(group->names[igroup], "all") != 0)
    error->all(FLERR, "compute bondgran/dt must be defined for group all");
  scalar_flag = 1;
  extscalar = 0;
  comm_reverse = 2;
}

void ComputeBondgranDt::init()
{
  styles.clear();
  if (auto *s = dynamic_cast<BondgranDiagnostics *>(force->bond)) styles.push_back(s);
  if (auto *s = dynamic_cast<BondgranDiagnostics *>(force->pair)) styles.push_back(s);
  for (int i = 0; i < modify->nfix; i++)
    if (auto *s = dynamic_cast<BondgranDiagnostics *>(modify->fix[i])) styles.push_back(s);
}

/* Collective. Needs current neighbour and bond lists, i.e. call it during or after a run's
   set-up. */

double ComputeBondgranDt::compute_scalar()
{
  invoked_scalar = update->ntimestep;
  rows.assign(atom->nlocal + atom->nghost, 0.0);
  rot.assign(atom->nlocal + atom->nghost, 0.0);
  BondgranRows accumulate(lmp, rows, rot);
  for (BondgranDiagnostics *s : styles) s->add_springs(accumulate);
  if (force->newton) BondgranCompat::reverse_comm(comm, this);

  double mine = 0.0, worst;
  for (int i = 0; i < atom->nlocal; i++) mine = MAX(mine, MAX(rows[i], rot[i]));
  MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
  scalar = worst > 0.0 ? 2.0 / sqrt(worst) : INFINITY;
  return scalar;
}

int ComputeBondgranDt::pack_reverse_comm(int n, int first, double *buf)
{
  for (int i = 0; i < n; i++) {
    buf[2 * i] = rows[first + i];
    buf[2 * i + 1] = rot[first + i];
  }
  return 2 * n;
}

void ComputeBondgranDt::unpack_reverse_comm(int n, int *list, double *buf)
{
  for (int i = 0; i < n; i++) {
    rows[list[i]] += buf[2 * i];
    rot[list[i]] += buf[2 * i + 1];
  }
}
