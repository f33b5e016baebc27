/* bondgran: compute ID group bondgran/balance

   The unbalanced-force ratio of YADE (utils.unbalancedForce), the criterion DEM codes use to call
   a state quasi-static: the mean over the group's spheres of the magnitude of the net force on
   each, over the mean magnitude of the interaction forces (intact bonds, overlapping contacts,
   touching walls). 0 in static equilibrium; of order 1 when the spheres are far from it. The
   net force is summed from the interactions themselves, so it holds the forces of the model
   alone: not a damping fix's share of atom->f, and not the state of atom->f at the moment the
   compute is invoked. Costs one pass over the interactions, when invoked.

   Global vector: 1 the ratio, 2 the mean |net force| of the group's spheres, 3 the mean
   |interaction force|, 4 the number of interactions. See doc/compute_bondgran_balance.md. */

#include "compute_bondgran_balance.h"

#include "bondgran_compat.h"
#include "bondgran_diagnostics.h"

#include "atom.h"
#include "bond.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "pair.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;

ComputeBondgranBalance::ComputeBondgranBalance(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg)
{
  if (narg != 3) error->all(FLERR, "compute bondgran/balance takes no arguments");
  vector_flag = 1;
  size_vector = 4;
  extvector = 0;
  comm_reverse = 3;
  vector = new double[size_vector];
}

ComputeBondgranBalance::~ComputeBondgranBalance()
{
  delete[] vector;
}

void ComputeBondgranBalance::init()
{
  styles.clear();
  if (auto *s = dynamic_cast<BondgranDiagnostics *>(force->bond)) styles.push_back(s);
  if (auto *s = dynamic_cast<BondgranDiagnostics *>(force->pair)) styles.push_back(s);
  for (int i = 0; i < modify->nfix; i++)
    if (auto *s = dynamic_cast<BondgranDiagnostics *>(modify->fix[i])) styles.push_back(s);
  if (styles.empty() && comm->me == 0)
    error->warning(FLERR, "compute bondgran/balance: no bondgran force style to sum forces of");
}

/* Collective. Needs current neighbour and bond lists: call it during or after a run's set-up. */

void ComputeBondgranBalance::compute_vector()
{
  invoked_vector = update->ntimestep;
  net.assign(3 * (atom->nlocal + atom->nghost), 0.0);
  BondgranForces forces(net);
  for (BondgranDiagnostics *s : styles) s->add_forces(forces);
  if (force->newton) BondgranCompat::reverse_comm(comm, this);

  double mine[4] = {0.0, 0.0, forces.magnitude_sum, forces.interactions}, all[4];
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double *f = &net[3 * i];
    mine[0] += sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    mine[1] += 1.0;
  }
  MPI_Allreduce(mine, all, 4, MPI_DOUBLE, MPI_SUM, world);
  const double mean_net = all[1] > 0.0 ? all[0] / all[1] : 0.0;
  const double mean_interaction = all[3] > 0.0 ? all[2] / all[3] : 0.0;
  vector[0] = mean_interaction > 0.0 ? mean_net / mean_interaction : 0.0;
  vector[1] = mean_net;
  vector[2] = mean_interaction;
  vector[3] = all[3];
}

int ComputeBondgranBalance::pack_reverse_comm(int n, int first, double *buf)
{
  for (int i = 0; i < 3 * n; i++) buf[i] = net[3 * first + i];
  return 3 * n;
}

void ComputeBondgranBalance::unpack_reverse_comm(int n, int *list, double *buf)
{
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) net[3 * list[i] + d] += buf[3 * i + d];
}
