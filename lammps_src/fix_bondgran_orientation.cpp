/* bondgran: fix BONDGRAN/ORIENTATION. See fix_bondgran_orientation.h.

   fix bondgran_orientation all BONDGRAN/ORIENTATION    (made by bond_style bondgran/parallel)

   After the integrator's first half step (post_integrate: fix nve/sphere has given each sphere
   its angular velocity at the half step, omega(t + dt/2), as it gave its position at t + dt),
   each owned sphere's orientation q turns by the rotation vector omega dt:
   q(t + dt) = [cos(|omega| dt / 2), sin(|omega| dt / 2) omega / |omega|] q(t), normalised, as
   velocity Verlet moves the centre; then the ghosts get theirs (the bonds between an owned
   atom and a ghost need both). A sphere without an orientation yet (0 0 0 0: created after its
   store) starts unrotated. */

#include "fix_bondgran_orientation.h"

#include "bondgran_compat.h"
#include "bondgran_store.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixBondgranOrientation::FixBondgranOrientation(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), quat_index(-1)
{
  if (narg != 3 || strcmp(id, ID) != 0)
    error->all(FLERR, "fix {} is created by bond_style bondgran/parallel itself (as fix {}), not "
                      "by input scripts", style, ID);
  comm_forward = 4;
}

int FixBondgranOrientation::setmask()
{
  return POST_INTEGRATE;
}

void FixBondgranOrientation::init()
{
  if (!atom->omega_flag)
    error->all(FLERR, "bond_style bondgran/parallel needs the spheres' angular velocities: "
                      "atom_style sphere or hybrid sphere bond, integrated by fix nve/sphere");
  quat_index = BondgranStore::ORIENTATION.index(lmp, "fix BONDGRAN/ORIENTATION");
  // spheres without an orientation start unrotated; the set-up gives the ghosts theirs
  double **q = atom->darray[quat_index];
  for (int i = 0; i < atom->nlocal; i++)
    if (q[i][0] == 0.0 && q[i][1] == 0.0 && q[i][2] == 0.0 && q[i][3] == 0.0) q[i][0] = 1.0;
}

void FixBondgranOrientation::post_integrate()
{
  double **q = atom->darray[quat_index];
  double **omega = atom->omega;
  const int *mask = atom->mask;
  const double dt = update->dt;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double *w = omega[i];
    const double rate = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (rate == 0.0) continue;
    const double half = 0.5 * rate * dt;
    const double c = cos(half), s = sin(half) / rate;
    const double a[3] = {s * w[0], s * w[1], s * w[2]};
    double *p = q[i];
    // [c, a] * p
    const double nw = c * p[0] - a[0] * p[1] - a[1] * p[2] - a[2] * p[3];
    const double nx = c * p[1] + p[0] * a[0] + a[1] * p[3] - a[2] * p[2];
    const double ny = c * p[2] + p[0] * a[1] + a[2] * p[1] - a[0] * p[3];
    const double nz = c * p[3] + p[0] * a[2] + a[0] * p[2] - a[1] * p[1];
    const double norm = 1.0 / sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
    p[0] = nw * norm;
    p[1] = nx * norm;
    p[2] = ny * norm;
    p[3] = nz * norm;
  }
  BondgranCompat::forward_comm(comm, this);
}

int FixBondgranOrientation::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/,
                                              int * /*pbc*/)
{
  double **q = atom->darray[quat_index];
  int m = 0;
  for (int k = 0; k < n; k++)
    for (int c = 0; c < 4; c++) buf[m++] = q[list[k]][c];
  return m;
}

void FixBondgranOrientation::unpack_forward_comm(int n, int first, double *buf)
{
  double **q = atom->darray[quat_index];
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int c = 0; c < 4; c++) q[i][c] = buf[m++];
}
