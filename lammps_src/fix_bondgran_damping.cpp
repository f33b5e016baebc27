/* bondgran: fix ID group bondgran/damping alpha

   Local non-viscous damping, as Cundall introduced it for the distinct element method (Cundall
   1987, "Distinct element models of rock and soil structure", in Analytical and Computational
   Methods in Engineering Rock Mechanics; the form of PFC's local damping, default alpha = 0.7,
   and of YADE's NewtonIntegrator `damping`): per sphere and per component, after every other
   force is in,

       F_damp = -alpha |F| sign(v)

   with F the sphere's total force and v its velocity at the half step (velocity Verlet's
   v(t + dt/2), the velocity the central-difference codes use). It removes kinetic energy in
   proportion to the force, with no viscosity scale and no drag on a sphere in uniform motion.
   It is how the model reaches a quasi-static state at all: undamped, it dissipates nothing,
   and slower loading does not approach the damped result (doc/ucs.md, the rate ladder); the
   damped one depends neither on alpha nor on the rate once converged.

   Global scalar: the energy the damping has removed since the fix was defined (>= 0), for the
   energy ledger (kinetic + potential + released by breaks - platen work + this = const). The
   work of F_damp over its step is counted as velocity Verlet's kinetic energy sees it:
   F_damp . (v(t + dt/2) + v(t + 3dt/2)) / 2 dt, with v(t + 3dt/2) = v(t + dt/2) + dt F/m.
   Where the spheres turn (a fix nve/sphere integrates their angular velocities: the second
   model), each torque component is damped the same way, T_damp = -alpha |T| sign(omega), as
   PFC's and YADE's local damping damp moments. */

#include "fix_bondgran_damping.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "modify.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixBondgranDamping::FixBondgranDamping(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), removed(0.0), removed_local(0.0)
{
  if (narg != 4)
    error->all(FLERR, "fix bondgran/damping needs: alpha (e.g. 'fix damp all bondgran/damping "
                      "0.7'), got {} arguments", narg - 3);
  alpha = utils::numeric(FLERR, arg[3], false, lmp);
  if (!(alpha >= 0.0 && alpha < 1.0))
    error->all(FLERR, "fix bondgran/damping: alpha = {} must be in [0, 1): at 1 and above the "
                      "damping would reverse the force", arg[3]);
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 1;
  restart_global = 1;
  dynamic_group_allow = 1;
}

int FixBondgranDamping::setmask()
{
  return POST_FORCE;
}

/* it damps the total force, so every other fix that adds forces must have added them */

void FixBondgranDamping::init()
{
  const int me = modify->find_fix(id);
  for (int i = me + 1; i < modify->nfix; i++)
    if (modify->fmask[i] & POST_FORCE)
      error->all(FLERR, "fix bondgran/damping damps the total force, so it must come after every "
                        "fix that adds forces: define fix {} ({}) before it",
                 modify->fix[i]->id, modify->fix[i]->style);
  if (!atom->rmass_flag)
    error->all(FLERR, "fix bondgran/damping requires per-atom masses (atom_style sphere or "
                      "hybrid sphere bond)");
  // the rotations too where the spheres turn: where some fix integrates the angular velocities
  rotation = false;
  if (atom->omega_flag && atom->torque_flag)
    for (int i = 0; i < modify->nfix; i++)
      rotation |= strncmp(modify->fix[i]->style, "nve/sphere", 10) == 0;
}

/* a run's set-up evaluates the forces of its first step again: they are damped again, but their
   work was counted by the step that ended the run before (a run split in two dissipates a
   half step's damping differently from the whole run, as with any force that depends on the
   velocity) */

void FixBondgranDamping::setup(int /*vflag*/)
{
  damp(false);
}

void FixBondgranDamping::post_force(int /*vflag*/)
{
  damp(true);
}

void FixBondgranDamping::damp(bool count)
{
  double **f = atom->f, **v = atom->v;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  double work = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double damp[3];
    for (int d = 0; d < 3; d++) {
      const double sign = (v[i][d] > 0.0) - (v[i][d] < 0.0);
      damp[d] = -alpha * std::fabs(f[i][d]) * sign;
      f[i][d] += damp[d];
    }
    const double kick = 0.5 * dt / rmass[i];
    for (int d = 0; d < 3; d++) work += damp[d] * (v[i][d] + kick * f[i][d]) * dt;
  }
  if (rotation) work += damp_rotation();
  if (count) removed_local -= work;
}

/* the same for each sphere's torque and angular velocity (solid spheres: fix nve/sphere's
   I = 0.4 m r^2); its work as damp() counts the forces' */

double FixBondgranDamping::damp_rotation()
{
  double **t = atom->torque, **w = atom->omega;
  const double *rmass = atom->rmass, *radius = atom->radius;
  const int *mask = atom->mask;
  const double dt = update->dt;
  double work = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double damp[3];
    for (int d = 0; d < 3; d++) {
      const double sign = (w[i][d] > 0.0) - (w[i][d] < 0.0);
      damp[d] = -alpha * std::fabs(t[i][d]) * sign;
      t[i][d] += damp[d];
    }
    const double kick = 0.5 * dt / (0.4 * rmass[i] * radius[i] * radius[i]);
    for (int d = 0; d < 3; d++) work += damp[d] * (w[i][d] + kick * t[i][d]) * dt;
  }
  return work;
}

/* collective: the energy removed so far (summed over the ranks when asked) */

double FixBondgranDamping::compute_scalar()
{
  double all;
  MPI_Allreduce(&removed_local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  removed += all;
  removed_local = 0.0;
  return removed;
}

void FixBondgranDamping::write_restart(FILE *fp)
{
  const double total = compute_scalar();    // collective, on every rank
  if (comm->me != 0) return;
  const int size = sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(&total, sizeof(double), 1, fp);
}

void FixBondgranDamping::restart(char *buf)
{
  removed = *(const double *) buf;
  removed_local = 0.0;
}
