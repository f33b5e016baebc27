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
   PFC's and YADE's local damping damp moments.

   Restart files: a run's set-up evaluates the forces of its first step again, from the
   full-step velocities v(t) where the step itself damped them with v(t - dt/2)'s signs. At a
   step that writes a restart file the fix records those signs per sphere (one number codes the
   six), the file carries them, and a run resumed from it damps its set-up forces with them: it
   continues the uninterrupted run bit for bit. */

#include "fix_bondgran_damping.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "modify.h"
#include "output.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
constexpr double NONE = -1.0;    // no signs recorded for this sphere

double sign_of(double x)
{
  return (x > 0.0) - (x < 0.0);
}

// the signs of six components, each -1, 0 or 1, as one number: sum of (s_d + 1) 3^d
double signs_code(const double *s)
{
  int code = 0;
  for (int d = 5; d >= 0; d--) code = 3 * code + (int) s[d] + 1;
  return code;
}

double sign_in(double code, int d)
{
  int c = (int) code;
  for (int k = 0; k < d; k++) c /= 3;
  return c % 3 - 1;
}
}    // namespace

FixBondgranDamping::FixBondgranDamping(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), removed(0.0), removed_local(0.0), signs(nullptr), signs_step(-1),
    resumed(false)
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
  restart_peratom = 1;
  maxexchange = 1;
  dynamic_group_allow = 1;
  grow_arrays(atom->nmax);
  for (int i = 0; i < atom->nlocal; i++) signs[i] = NONE;
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
}

FixBondgranDamping::~FixBondgranDamping()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(signs);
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
  damp(false, resumed);
  resumed = false;
}

void FixBondgranDamping::post_force(int /*vflag*/)
{
  if (output->next_restart == update->ntimestep) record_signs();
  damp(true, false);
}

void FixBondgranDamping::record_signs()
{
  double **v = atom->v, **w = atom->omega;
  for (int i = 0; i < atom->nlocal; i++) {
    double s[6] = {sign_of(v[i][0]), sign_of(v[i][1]), sign_of(v[i][2]), 0.0, 0.0, 0.0};
    if (rotation)
      for (int d = 0; d < 3; d++) s[3 + d] = sign_of(w[i][d]);
    signs[i] = signs_code(s);
  }
  signs_step = update->ntimestep;
}

/* stored: the signs a restart file carried (where it has them), else the current velocities' */

void FixBondgranDamping::damp(bool count, bool stored)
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
      const double sign = stored && signs[i] != NONE ? sign_in(signs[i], d) : sign_of(v[i][d]);
      damp[d] = -alpha * std::fabs(f[i][d]) * sign;
      f[i][d] += damp[d];
    }
    const double kick = 0.5 * dt / rmass[i];
    for (int d = 0; d < 3; d++) work += damp[d] * (v[i][d] + kick * f[i][d]) * dt;
  }
  if (rotation) work += damp_rotation(stored);
  if (count) removed_local -= work;
}

/* the same for each sphere's torque and angular velocity (solid spheres: fix nve/sphere's
   I = 0.4 m r^2); its work as damp() counts the forces' */

double FixBondgranDamping::damp_rotation(bool stored)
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
      const double sign =
          stored && signs[i] != NONE ? sign_in(signs[i], 3 + d) : sign_of(w[i][d]);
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
  resumed = true;
}

void FixBondgranDamping::grow_arrays(int nmax)
{
  memory->grow(signs, nmax, "bondgran/damping:signs");
}

void FixBondgranDamping::copy_arrays(int i, int j, int /*delflag*/)
{
  signs[j] = signs[i];
}

void FixBondgranDamping::set_arrays(int i)
{
  signs[i] = NONE;
}

int FixBondgranDamping::pack_exchange(int i, double *buf)
{
  buf[0] = signs[i];
  return 1;
}

int FixBondgranDamping::unpack_exchange(int nlocal, double *buf)
{
  signs[nlocal] = buf[0];
  return 1;
}

/* a file written at a step of a run carries that step's signs; one written by write_restart
   after a run, none (a new run damps its set-up from the velocities, as before) */

int FixBondgranDamping::pack_restart(int i, double *buf)
{
  buf[0] = 2;
  buf[1] = signs_step == update->ntimestep && update->whichflag ? signs[i] : NONE;
  return 2;
}

void FixBondgranDamping::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  signs[nlocal] = extra[nlocal][m + 1];
}

int FixBondgranDamping::size_restart(int /*nlocal*/)
{
  return 2;
}

int FixBondgranDamping::maxsize_restart()
{
  return 2;
}

double FixBondgranDamping::memory_usage()
{
  return (double) atom->nmax * sizeof(double);
}
