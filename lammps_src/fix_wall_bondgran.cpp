/* bondgran: moving planar platens. See doc/fix_wall_bondgran.md.

   fix ID group wall/bondgran k_w [friction mu k_t] face args [face args ...]
     face = xlo | xhi | ylo | yhi | zlo | zhi
     args = c0 v0 a   coordinate at the fix's time origin, inward velocity and inward
                      acceleration: c(t) = c0 + s*(v0*t + a*t^2/2), s = +1 for lo, -1 for hi
          | c0 ramp V T   inward at the constant speed V (a strain-rate test), reached from
                      rest over the time T with a smooth ramp: the speed V*(3u^2 - 2u^3),
                      u = t/T (no jump in speed or acceleration at either end)
          | c0 servo S R V   a servo wall from c0 holding the stress S (force / area) on the
                      area the walls of the other two directions span: after each step it moves
                      inward by R*(S*area - F)/K, F its force and K the sum of its touching
                      spheres' springs, at most V*dt either way (R in (0, 1]; R = 1 would put
                      the wall where its own springs alone give the target)
          | v_name    equal-style variable giving the coordinate

   A sphere of radius r whose centre is at distance d on the inner side of a wall (d < 0 once the
   centre has passed the plane) overlaps it by r - d and is pushed inward by k_w*pi*r^2*(r - d):
   the same law as a contact with a sphere of infinite radius. With friction (the second model's
   platens, bondgran_law_parallel.h) a tangential spring k_t*pi*r^2 at the contact point, limited
   by mu times the normal force, resists the sphere's sliding and rolling on the wall and gives
   it a torque; its displacement is kept per sphere and wall, moves with the sphere across
   ranks and is carried by restart files. */

#include "fix_wall_bondgran.h"

#include "bondgran_law.h"
#include "bondgran_law_parallel.h"
#include "bondgran_util.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *FACES[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};

static int face_of(const char *name)
{
  int face = 0;
  while (face < 6 && strcmp(name, FACES[face]) != 0) face++;
  return face;
}

FixWallBondgran::FixWallBondgran(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), nwall(0), nservo(0), in_setup(0), friction(false), mu(0.0), kt(0.0),
    xi(nullptr), energy_local(0.0), nbehind_local(0), have_prev(0), energy_all(0.0),
    work_all(0.0), nbehind_all(0.0), peak_mean(0.0), slip_local(0.0), slip_all(0.0)
{
  if (narg < 6)
    error->all(FLERR, "fix wall/bondgran needs: k_w face args [face args ...], e.g. "
                      "'fix ID group wall/bondgran 1000 zlo 0.0 0 0.001' or 'zlo 0.0 ramp 1e-4 "
                      "2.0'");
  kw = utils::numeric(FLERR, arg[3], false, lmp);
  if (!(kw > 0.0) || !std::isfinite(kw))
    error->all(FLERR, "fix wall/bondgran: stiffness k_w = {} must be finite and > 0", kw);

  int iarg = 4;
  if (iarg < narg && strcmp(arg[iarg], "friction") == 0) {
    if (iarg + 2 >= narg)
      error->all(FLERR, "fix wall/bondgran: friction needs mu k_t (the friction coefficient and "
                        "the tangential stiffness per area)");
    mu = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    kt = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
    if (!(mu >= 0.0) || !std::isfinite(mu) || !(kt >= 0.0) || !std::isfinite(kt))
      error->all(FLERR, "fix wall/bondgran: friction mu = {}, k_t = {} must be finite and >= 0",
                 mu, kt);
    friction = true;
    iarg += 3;
  }
  while (iarg < narg) {
    const int face = face_of(arg[iarg]);
    if (face == 6)
      error->all(FLERR, "fix wall/bondgran: expected a face (xlo xhi ylo yhi zlo zhi), got {}",
                 arg[iarg]);
    if (wall_of(arg[iarg]) < nwall)
      error->all(FLERR, "fix wall/bondgran: face {} given twice", arg[iarg]);
    if (domain->periodicity[face / 2])
      error->all(FLERR, "fix wall/bondgran: face {} needs a non-periodic boundary in that "
                        "direction", arg[iarg]);

    const int w = nwall++;
    dim[w] = face / 2;
    iarg = motion[w].parse(lmp, narg, arg, iarg, face % 2 ? -1 : 1, update->ntimestep);
    pos[w] = pos_prev[w] = motion[w].c0;
    force_local[w] = force_prev[w] = force_all[w] = stiffness_all[w] = 0.0;
  }
  check_servos();

  if (friction) {
    if (!atom->omega_flag || !atom->torque_flag)
      error->all(FLERR, "fix wall/bondgran: friction needs spheres that turn: atom_style sphere "
                        "or hybrid sphere bond, integrated by fix nve/sphere");
    restart_peratom = 1;
    grow_arrays(atom->nmax);
    atom->add_callback(Atom::GROW);
    atom->add_callback(Atom::RESTART);
    for (int i = 0; i < atom->nlocal; i++)
      for (int k = 0; k < 3 * nwall; k++) xi[i][k] = 0.0;
  }

  scalar_flag = 1;
  extscalar = 1;
  energy_global_flag = 1;
  vector_flag = 1;
  size_vector = 2 * nwall + 3 + friction;
  global_freq = 1;
  extvector = -1;
  extlist = new int[size_vector];
  for (int n = 0; n < size_vector; n++) extlist[n] = (n >= nwall && n < 2 * nwall) ? 0 : 1;
  maxexchange = friction ? 3 * nwall : 0;
  restart_global = 1;
  time_depend = 1;    // elapsed() counts steps from each wall's origin: no reset_timestep
}

/* the index of the wall of a face (nwall if the fix has none there) */

int FixWallBondgran::wall_of(const char *name) const
{
  const int face = face_of(name);
  int w = 0;
  while (w < nwall && !(dim[w] == face / 2 && motion[w].side == (face % 2 ? -1 : 1))) w++;
  return w;
}

/* a servo wall's area is spanned by the walls of the other two directions */

void FixWallBondgran::check_servos()
{
  nservo = 0;
  for (int w = 0; w < nwall; w++) nservo += is_servo(w);
  for (int w = 0; w < nwall; w++) {
    if (!is_servo(w)) continue;
    for (int d = 0; d < 3; d++) {
      if (d == dim[w]) continue;
      int found = 0;
      for (int u = 0; u < nwall; u++) found += (dim[u] == d);
      if (found != 2)
        error->all(FLERR, "fix wall/bondgran: servo face {}{} needs both walls normal to {} in "
                          "the same fix (its stress is its force over the area they span)",
                   "xyz"[dim[w]], motion[w].side > 0 ? "lo" : "hi", "xyz"[d]);
    }
  }
}

/* fix_modify ID face args [face args ...]: a new motion for walls of the fix from this step
   on, e.g. a servo wall that becomes a platen ('zlo c0 ramp V T', c0 where it is now) when a
   triaxial test's consolidation ends; the peak mean force starts again */

int FixWallBondgran::modify_param(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg && face_of(arg[iarg]) < 6) {
    const int w = wall_of(arg[iarg]);
    if (w == nwall)
      error->all(FLERR, "fix_modify {}: {} is not a face of this fix wall/bondgran", id,
                 arg[iarg]);
    iarg = motion[w].parse(lmp, narg, arg, iarg, motion[w].side, update->ntimestep);
    pos[w] = motion[w].c0;
    stiffness_all[w] = 0.0;
    motion[w].find_variable(lmp);
  }
  if (iarg == 0) return 0;
  check_servos();
  peak_mean = 0.0;
  return iarg;
}

FixWallBondgran::~FixWallBondgran()
{
  delete[] extlist;
  if (friction) {
    atom->delete_callback(id, Atom::GROW);
    atom->delete_callback(id, Atom::RESTART);
    memory->destroy(xi);
  }
}

int FixWallBondgran::setmask()
{
  return POST_FORCE;
}

void FixWallBondgran::init()
{
  for (int w = 0; w < nwall; w++) motion[w].find_variable(lmp);
  BondgranUtil::check_spheres(lmp, groupbit, "fix wall/bondgran");
}

void FixWallBondgran::setup(int vflag)
{
  have_prev = 0;
  in_setup = 1;    // the servo walls stay where they are: a new run continues the same path
  post_force(vflag);
  in_setup = 0;
}

/* time since wall w's motion was given (bondgran_wall_motion.h) */

double FixWallBondgran::elapsed(int w) const
{
  return (update->ntimestep - motion[w].origin) * update->dt;
}

/* the area a servo wall's stress acts on: the gaps between the walls of the other two
   directions */

double FixWallBondgran::area(int w) const
{
  double a = 1.0;
  for (int d = 0; d < 3; d++) {
    if (d == dim[w]) continue;
    double lo = 0.0, hi = 0.0;
    for (int u = 0; u < nwall; u++)
      if (dim[u] == d) (motion[u].side > 0 ? lo : hi) = pos[u];
    a *= hi - lo;
  }
  return a;
}

void FixWallBondgran::post_force(int /*vflag*/)
{
  if (!in_setup)
    for (int w = 0; w < nwall; w++) motion[w].servo_pos = motion[w].servo_next;
  for (int w = 0; w < nwall; w++) {
    const double t = elapsed(w);
    pos[w] = motion[w].position(lmp, t);
    if (!std::isfinite(pos[w]))
      error->all(FLERR, "fix wall/bondgran: wall {} is at {} at step {} (time {}); its motion "
                        "must keep it finite", w + 1, pos[w], update->ntimestep, t);
    force_local[w] = 0.0;
    stiffness_local[w] = 0.0;
  }
  energy_local = 0.0;
  nbehind_local = 0;

  double **x = atom->x;
  double **f = atom->f;
  double *radius = atom->radius;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int w = 0; w < nwall; w++) {
      const int side = motion[w].side;
      const double d = side * (x[i][dim[w]] - pos[w]);
      if (d < 0.0) nbehind_local++;
      const double overlap = radius[i] - d;
      if (overlap <= 0.0) {
        if (friction) xi[i][3 * w] = xi[i][3 * w + 1] = xi[i][3 * w + 2] = 0.0;
        continue;
      }
      // a wall is a sphere of infinite radius: A = pi*r_i^2
      const double ka = BondgranLaw::stiffness(kw, radius[i], radius[i]);
      if (friction) {
        add_friction(i, w, ka, overlap);
      } else {
        const double F = BondgranLaw::force(ka, overlap);
        f[i][dim[w]] += side * F;
        force_local[w] += F;
        energy_local += BondgranLaw::energy(ka, overlap);
      }
      if (nservo) stiffness_local[w] += ka;
    }
  }

  // global totals every step: the work integrates the global forces, so that it is the same
  // for any number of ranks and a resumed run continues it exactly
  double mine[2 * MAXWALL + 3], all[2 * MAXWALL + 3];
  for (int w = 0; w < nwall; w++) mine[w] = force_local[w];
  mine[nwall] = energy_local;
  mine[nwall + 1] = nbehind_local;
  for (int w = 0; w < nwall; w++) mine[nwall + 2 + w] = stiffness_local[w];
  int nsum = nservo ? 2 * nwall + 2 : nwall + 2;
  if (friction) {
    mine[2 * nwall + 2] = slip_local;    // after the stiffnesses, which it then sums too
    slip_local = 0.0;
    nsum = 2 * nwall + 3;
  }
  MPI_Allreduce(mine, all, nsum, MPI_DOUBLE, MPI_SUM, world);
  energy_all = all[nwall];
  nbehind_all = all[nwall + 1];
  if (friction) slip_all += all[2 * nwall + 2];

  // work done on the spheres, trapezoidal in time; the peak of the mean force over the walls
  // with a prescribed motion (all of them when every wall is a servo)
  double mean = 0.0;
  const int nmean = nservo < nwall ? nwall - nservo : nwall;
  for (int w = 0; w < nwall; w++) {
    force_all[w] = all[w];
    if (nservo) stiffness_all[w] = all[nwall + 2 + w];
    if (!is_servo(w) || nservo == nwall) mean += force_all[w] / nmean;
    if (have_prev)
      work_all += 0.5 * (force_all[w] + force_prev[w]) * motion[w].side * (pos[w] - pos_prev[w]);
    force_prev[w] = force_all[w];
    pos_prev[w] = pos[w];
  }
  peak_mean = MAX(peak_mean, mean);
  have_prev = 1;
  // where each servo wall goes next
  for (int w = 0; w < nwall; w++)
    if (is_servo(w))
      motion[w].servo_step(motion[w].target * area(w) - force_all[w], stiffness_all[w],
                           update->dt);
}

/* The frictional platen on touching sphere i (spring constant ka of its normal spring): the
   normal and tangential forces, the torque, the energy and the slip (bondgran_law_parallel.h) */

void FixWallBondgran::add_friction(int i, int w, double ka, double overlap)
{
  double e[3] = {0.0, 0.0, 0.0}, f[3], t[3], energy, slip;
  e[dim[w]] = motion[w].side;
  const double Kt = BondgranLaw::stiffness(kt, atom->radius[i], atom->radius[i]);
  BondgranParallelLaw::platen(atom->v[i], atom->omega[i], atom->radius[i], e, overlap, ka, Kt, mu,
                              update->dt, !update->setupflag && !in_setup, &xi[i][3 * w], f, t,
                              energy, slip);
  for (int k = 0; k < 3; k++) {
    atom->f[i][k] += f[k];
    atom->torque[i][k] += t[k];
  }
  force_local[w] += ka * overlap;
  energy_local += energy;
  slip_local += slip;
}

void FixWallBondgran::grow_arrays(int nmax)
{
  memory->grow(xi, nmax, 3 * nwall, "wall/bondgran:xi");
}

void FixWallBondgran::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int k = 0; k < 3 * nwall; k++) xi[j][k] = xi[i][k];
}

void FixWallBondgran::set_arrays(int i)
{
  for (int k = 0; k < 3 * nwall; k++) xi[i][k] = 0.0;
}

int FixWallBondgran::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < 3 * nwall; k++) buf[k] = xi[i][k];
  return 3 * nwall;
}

int FixWallBondgran::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < 3 * nwall; k++) xi[nlocal][k] = buf[k];
  return 3 * nwall;
}

int FixWallBondgran::pack_restart(int i, double *buf)
{
  buf[0] = 1 + 3 * nwall;
  for (int k = 0; k < 3 * nwall; k++) buf[1 + k] = xi[i][k];
  return 1 + 3 * nwall;
}

void FixWallBondgran::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  for (int k = 0; k < 3 * nwall; k++) xi[nlocal][k] = extra[nlocal][m + 1 + k];
}

int FixWallBondgran::size_restart(int /*nlocal*/)
{
  return 1 + 3 * nwall;
}

int FixWallBondgran::maxsize_restart()
{
  return 1 + 3 * nwall;
}

/* elastic energy of the wall overlaps (added to pe with fix_modify energy yes) */

double FixWallBondgran::compute_scalar()
{
  return energy_all;
}

/* 1..n force of each wall on the spheres (>= 0, along the inward normal), n+1..2n wall
   positions, 2n+1 work done by the walls since the fix was defined, 2n+2 sphere centres behind
   a wall plane, 2n+3 the largest mean force of the walls since the fix was defined (the peak
   of a compression test, for a stop once the load has fallen to a fraction of it; over the
   walls that are not servos, when some are) */

double FixWallBondgran::compute_vector(int n)
{
  if (n < nwall) return force_all[n];
  if (n < 2 * nwall) return pos[n - nwall];
  if (n == 2 * nwall) return work_all;
  if (n == 2 * nwall + 1) return nbehind_all;
  if (n == 2 * nwall + 2) return peak_mean;
  return slip_all;
}

/* the touching spheres, for compute bondgran/dt: a spring to an immovable body each */

void FixWallBondgran::add_springs(BondgranRows &rows)
{
  for_each_touching([&](int i, int, double ka, double overlap) {
    if (!friction) {
      rows.add_fixed(i, ka);
      return;
    }
    const double r = atom->radius[i], Kt = BondgranLaw::stiffness(kt, r, r);
    const double lever = r - 0.5 * overlap;
    rows.add_fixed(i, MAX(ka, Kt), Kt * lever, Kt * lever * lever);
  });
}

/* the forces on the touching spheres, for compute bondgran/balance */

void FixWallBondgran::add_forces(BondgranForces &forces)
{
  for_each_touching([&](int i, int w, double ka, double overlap) {
    double f[3] = {0.0, 0.0, 0.0};
    if (friction) {    // the tangential spring as it is
      const double r = atom->radius[i];
      double e[3] = {0.0, 0.0, 0.0}, t[3], spring[3], energy, slip;
      e[dim[w]] = motion[w].side;
      for (int k = 0; k < 3; k++) spring[k] = xi[i][3 * w + k];
      BondgranParallelLaw::platen(atom->v[i], atom->omega[i], r, e, overlap, ka,
                                  BondgranLaw::stiffness(kt, r, r), mu, 0.0, false, spring, f, t,
                                  energy, slip);
    } else {
      f[dim[w]] = motion[w].side * BondgranLaw::force(ka, overlap);
    }
    forces.add_fixed(i, f);
  });
}

/* the wall count, the work, the peak, and each wall's time origin and servo position (a servo
   wall's position is its state) */

void FixWallBondgran::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  // a frictional fix writes its face count negative and its slip energy last
  double list[4 + 2 * MAXWALL] = {(double) (friction ? -nwall : nwall), work_all, peak_mean};
  for (int w = 0; w < nwall; w++) {
    list[3 + w] = (double) motion[w].origin;
    list[3 + nwall + w] = motion[w].servo_pos;
  }
  int n = 3 + 2 * nwall;
  if (friction) list[n++] = slip_all;
  const int size = n * sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), n, fp);
}

void FixWallBondgran::restart(char *buf)
{
  const auto *list = (const double *) buf;
  if ((int) list[0] != (friction ? -nwall : nwall))
    error->all(FLERR, "fix wall/bondgran {}: the restart file's fix has {} faces{}, this one {}{}; "
                      "re-specify the fix with the faces, motions and friction it was written "
                      "with", id, abs((int) list[0]), list[0] < 0 ? " with friction" : "", nwall,
               friction ? " with friction" : "");
  work_all = list[1];
  peak_mean = list[2];
  for (int w = 0; w < nwall; w++) {
    motion[w].origin = (bigint) list[3 + w];
    if (is_servo(w)) motion[w].servo_pos = motion[w].servo_next = list[3 + nwall + w];
  }
  if (friction) slip_all = list[3 + 2 * nwall];
}
