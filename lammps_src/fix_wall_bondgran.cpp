/* bondgran: moving planar platens. See doc/fix_wall_bondgran.md.

   fix ID group wall/bondgran k_w face args [face args ...]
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
   the same law as a contact with a sphere of infinite radius. */

#include "fix_wall_bondgran.h"

#include "bondgran_law.h"
#include "bondgran_util.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "input.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixWallBondgran::FixWallBondgran(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), nwall(0), nservo(0), in_setup(0), energy_local(0.0), nbehind_local(0),
    have_prev(0), energy_all(0.0), work_all(0.0), nbehind_all(0.0), peak_mean(0.0)
{
  if (narg < 6)
    error->all(FLERR, "fix wall/bondgran needs: k_w face args [face args ...], e.g. "
                      "'fix ID group wall/bondgran 1000 zlo 0.0 0 0.001' or 'zlo 0.0 ramp 1e-4 "
                      "2.0'");
  kw = utils::numeric(FLERR, arg[3], false, lmp);
  if (!(kw > 0.0) || !std::isfinite(kw))
    error->all(FLERR, "fix wall/bondgran: stiffness k_w = {} must be finite and > 0", kw);

  const char *faces[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
  int iarg = 4;
  while (iarg < narg) {
    int face = 0;
    while (face < 6 && strcmp(arg[iarg], faces[face]) != 0) face++;
    if (face == 6)
      error->all(FLERR, "fix wall/bondgran: expected a face (xlo xhi ylo yhi zlo zhi), got {}",
                 arg[iarg]);
    for (int w = 0; w < nwall; w++)
      if (dim[w] == face / 2 && side[w] == (face % 2 ? -1 : 1))
        error->all(FLERR, "fix wall/bondgran: face {} given twice", arg[iarg]);
    if (domain->periodicity[face / 2])
      error->all(FLERR, "fix wall/bondgran: face {} needs a non-periodic boundary in that "
                        "direction", arg[iarg]);

    const int w = nwall++;
    dim[w] = face / 2;
    side[w] = face % 2 ? -1 : 1;
    iarg = parse_motion(w, narg, arg, iarg);
    pos_prev[w] = pos[w];
    force_local[w] = force_prev[w] = force_all[w] = 0.0;
  }
  check_servos();

  scalar_flag = 1;
  extscalar = 1;
  energy_global_flag = 1;
  vector_flag = 1;
  size_vector = 2 * nwall + 3;
  global_freq = 1;
  extvector = -1;
  extlist = new int[size_vector];
  for (int n = 0; n < size_vector; n++) extlist[n] = (n >= nwall && n < 2 * nwall) ? 0 : 1;
  restart_global = 1;
  time_depend = 1;    // elapsed() counts steps from each wall's origin: no reset_timestep
}

/* one face's motion from arg[iarg] on (the face name; the constructor and fix_modify share
   it); the wall's time origin is now. Returns the index after its arguments. */

int FixWallBondgran::parse_motion(int w, int narg, char **arg, int iarg)
{
  if (iarg + 1 >= narg)
    error->all(FLERR, "fix wall/bondgran: face {} needs 'c0 v0 a', 'c0 ramp V T', "
                      "'c0 servo S R V' or v_name", arg[iarg]);
  varname[w].clear();
  varindex[w] = -1;
  c0[w] = v0[w] = a0[w] = 0.0;
  ramp[w] = -1.0;
  servo[w] = 0;
  target[w] = relax[w] = vmax[w] = stiffness_all[w] = 0.0;
  origin[w] = update->ntimestep;
  if (strncmp(arg[iarg + 1], "v_", 2) == 0) {
    varname[w] = arg[iarg + 1] + 2;
    iarg += 2;
  } else if (iarg + 2 < narg && strcmp(arg[iarg + 2], "ramp") == 0) {
    if (iarg + 4 >= narg)
      error->all(FLERR, "fix wall/bondgran: face {} needs 'c0 ramp V T'", arg[iarg]);
    c0[w] = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    v0[w] = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
    ramp[w] = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
    if (!std::isfinite(c0[w]) || !std::isfinite(v0[w]) || !std::isfinite(ramp[w]) ||
        ramp[w] < 0.0)
      error->all(FLERR, "fix wall/bondgran: face {} has c0 ramp V T = {} ramp {} {}; c0 and V "
                        "must be finite, the ramp time T finite and >= 0", arg[iarg], c0[w],
                 v0[w], ramp[w]);
    iarg += 5;
  } else if (iarg + 2 < narg && strcmp(arg[iarg + 2], "servo") == 0) {
    if (iarg + 5 >= narg)
      error->all(FLERR, "fix wall/bondgran: face {} needs 'c0 servo S R V'", arg[iarg]);
    servo[w] = 1;
    c0[w] = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    target[w] = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
    relax[w] = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
    vmax[w] = utils::numeric(FLERR, arg[iarg + 5], false, lmp);
    if (!std::isfinite(c0[w]) || !std::isfinite(target[w]) || target[w] < 0.0 ||
        !(relax[w] > 0.0 && relax[w] <= 1.0) || !(vmax[w] > 0.0) || !std::isfinite(vmax[w]))
      error->all(FLERR, "fix wall/bondgran: face {} has c0 servo S R V = {} servo {} {} {}; c0 "
                        "must be finite, the stress S >= 0, the relaxation R in (0, 1] and the "
                        "speed limit V finite and > 0", arg[iarg], c0[w], target[w], relax[w],
                 vmax[w]);
    iarg += 6;
  } else {
    if (iarg + 3 >= narg)
      error->all(FLERR, "fix wall/bondgran: face {} needs three numbers c0 v0 a (or v_name)",
                 arg[iarg]);
    c0[w] = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    v0[w] = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
    a0[w] = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
    if (!std::isfinite(c0[w]) || !std::isfinite(v0[w]) || !std::isfinite(a0[w]))
      error->all(FLERR, "fix wall/bondgran: face {} has c0 v0 a = {} {} {}; all three must be "
                        "finite", arg[iarg], c0[w], v0[w], a0[w]);
    iarg += 4;
  }
  nservo = 0;
  for (int u = 0; u < nwall; u++) nservo += servo[u];
  pos[w] = servo_pos[w] = servo_next[w] = c0[w];
  return iarg;
}

/* a servo wall's area is spanned by the walls of the other two directions */

void FixWallBondgran::check_servos()
{
  for (int w = 0; w < nwall; w++) {
    if (!servo[w]) continue;
    for (int d = 0; d < 3; d++) {
      if (d == dim[w]) continue;
      int found = 0;
      for (int u = 0; u < nwall; u++) found += (dim[u] == d);
      if (found != 2)
        error->all(FLERR, "fix wall/bondgran: servo face {}{} needs both walls normal to {} in "
                          "the same fix (its stress is its force over the area they span)",
                   "xyz"[dim[w]], side[w] > 0 ? "lo" : "hi", "xyz"[d]);
    }
  }
}

/* fix_modify ID face args [face args ...]: a new motion for walls of the fix from this step
   on, e.g. a servo wall that becomes a platen ('zlo c0 ramp V T', c0 where it is now) when a
   triaxial test's consolidation ends; the peak mean force starts again */

int FixWallBondgran::modify_param(int narg, char **arg)
{
  const char *faces[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
  auto face_of = [&](const char *name) {
    int face = 0;
    while (face < 6 && strcmp(name, faces[face]) != 0) face++;
    return face;
  };
  int iarg = 0;
  while (iarg < narg && face_of(arg[iarg]) < 6) {
    const int face = face_of(arg[iarg]);
    int w = 0;
    while (w < nwall && !(dim[w] == face / 2 && side[w] == (face % 2 ? -1 : 1))) w++;
    if (w == nwall)
      error->all(FLERR, "fix_modify {}: {} is not a face of this fix wall/bondgran", id,
                 arg[iarg]);
    iarg = parse_motion(w, narg, arg, iarg);
    if (!varname[w].empty()) init();
  }
  if (iarg == 0) return 0;
  check_servos();
  peak_mean = 0.0;
  return iarg;
}

FixWallBondgran::~FixWallBondgran()
{
  delete[] extlist;
}

int FixWallBondgran::setmask()
{
  return POST_FORCE;
}

void FixWallBondgran::init()
{
  for (int w = 0; w < nwall; w++) {
    if (varname[w].empty()) continue;
    varindex[w] = input->variable->find(varname[w].c_str());
    if (varindex[w] < 0)
      error->all(FLERR, "fix wall/bondgran: variable {} does not exist", varname[w]);
    if (!input->variable->equalstyle(varindex[w]))
      error->all(FLERR, "fix wall/bondgran: variable {} is not equal-style", varname[w]);
  }
  BondgranUtil::check_spheres(lmp, groupbit, "fix wall/bondgran");
}

void FixWallBondgran::setup(int vflag)
{
  have_prev = 0;
  in_setup = 1;    // the servo walls stay where they are: a new run continues the same path
  post_force(vflag);
  in_setup = 0;
}

/* time since wall w's motion was given, as fix move counts it (restart files of this LAMMPS
   version keep the step, not the elapsed time) */

double FixWallBondgran::elapsed(int w) const
{
  return (update->ntimestep - origin[w]) * update->dt;
}

/* inward travel of a ramped wall after time t: the integral of V*(3u^2 - 2u^3), u = t/T, then
   V*T/2 + V*(t - T) */

double FixWallBondgran::ramped(int w, double t) const
{
  const double T = ramp[w], V = v0[w];
  if (t >= T) return V * (t - 0.5 * T);
  const double u = t / T;
  return V * T * u * u * u * (1.0 - 0.5 * u);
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
      if (dim[u] == d) (side[u] > 0 ? lo : hi) = pos[u];
    a *= hi - lo;
  }
  return a;
}

/* where each servo wall goes next: toward the position where its springs alone would carry the
   target force, a fraction relax of the way, at most vmax*dt; inward at vmax while nothing
   touches it */

void FixWallBondgran::servo_step()
{
  for (int w = 0; w < nwall; w++) {
    if (!servo[w]) continue;
    const double limit = vmax[w] * update->dt;
    const double miss = target[w] * area(w) - force_all[w];
    double step = stiffness_all[w] > 0.0 ? relax[w] * miss / stiffness_all[w] : limit;
    step = MAX(-limit, MIN(limit, step));
    servo_next[w] = servo_pos[w] + side[w] * step;
  }
}

double FixWallBondgran::position(int w, double t)
{
  if (servo[w]) return servo_pos[w];
  if (varindex[w] < 0 && ramp[w] >= 0.0) return c0[w] + side[w] * ramped(w, t);
  if (varindex[w] < 0) return c0[w] + side[w] * (v0[w] * t + 0.5 * a0[w] * t * t);
  modify->clearstep_compute();
  const double c = input->variable->compute_equal(varindex[w]);
  modify->addstep_compute(update->ntimestep + 1);
  return c;
}

void FixWallBondgran::post_force(int /*vflag*/)
{
  if (!in_setup)
    for (int w = 0; w < nwall; w++) servo_pos[w] = servo_next[w];
  for (int w = 0; w < nwall; w++) {
    const double t = elapsed(w);
    pos[w] = position(w, t);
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
      const double d = side[w] * (x[i][dim[w]] - pos[w]);
      if (d < 0.0) nbehind_local++;
      const double overlap = radius[i] - d;
      if (overlap <= 0.0) continue;
      // a wall is a sphere of infinite radius: A = pi*r_i^2
      const double ka = BondgranLaw::stiffness(kw, radius[i], radius[i]);
      const double F = BondgranLaw::force(ka, overlap);
      f[i][dim[w]] += side[w] * F;
      force_local[w] += F;
      if (nservo) stiffness_local[w] += ka;
      energy_local += BondgranLaw::energy(ka, overlap);
    }
  }

  // global totals every step: the work integrates the global forces, so that it is the same
  // for any number of ranks and a resumed run continues it exactly
  double mine[2 * MAXWALL + 2], all[2 * MAXWALL + 2];
  for (int w = 0; w < nwall; w++) mine[w] = force_local[w];
  mine[nwall] = energy_local;
  mine[nwall + 1] = nbehind_local;
  for (int w = 0; w < nwall; w++) mine[nwall + 2 + w] = stiffness_local[w];
  MPI_Allreduce(mine, all, nservo ? 2 * nwall + 2 : nwall + 2, MPI_DOUBLE, MPI_SUM, world);
  energy_all = all[nwall];
  nbehind_all = all[nwall + 1];

  // work done on the spheres, trapezoidal in time; the peak of the mean force over the walls
  // with a prescribed motion (all of them when every wall is a servo)
  double mean = 0.0;
  const int nmean = nservo < nwall ? nwall - nservo : nwall;
  for (int w = 0; w < nwall; w++) {
    force_all[w] = all[w];
    if (nservo) stiffness_all[w] = all[nwall + 2 + w];
    if (!servo[w] || nservo == nwall) mean += force_all[w] / nmean;
    if (have_prev)
      work_all += 0.5 * (force_all[w] + force_prev[w]) * side[w] * (pos[w] - pos_prev[w]);
    force_prev[w] = force_all[w];
    pos_prev[w] = pos[w];
  }
  peak_mean = MAX(peak_mean, mean);
  have_prev = 1;
  if (nservo) servo_step();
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
  return peak_mean;
}

/* the touching spheres, for compute bondgran/dt: a spring to an immovable body each */

void FixWallBondgran::add_springs(BondgranRows &rows)
{
  for_each_touching([&](int i, int, double ka, double) { rows.add_fixed(i, ka); });
}

/* the forces on the touching spheres, for compute bondgran/balance */

void FixWallBondgran::add_forces(BondgranForces &forces)
{
  for_each_touching([&](int i, int w, double ka, double overlap) {
    double f[3] = {0.0, 0.0, 0.0};
    f[dim[w]] = side[w] * BondgranLaw::force(ka, overlap);
    forces.add_fixed(i, f);
  });
}

/* the wall count, the work, the peak, and each wall's time origin and servo position (a servo
   wall's position is its state) */

void FixWallBondgran::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  double list[3 + 2 * MAXWALL] = {(double) nwall, work_all, peak_mean};
  for (int w = 0; w < nwall; w++) {
    list[3 + w] = (double) origin[w];
    list[3 + nwall + w] = servo_pos[w];
  }
  const int n = 3 + 2 * nwall;
  const int size = n * sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), n, fp);
}

void FixWallBondgran::restart(char *buf)
{
  const auto *list = (const double *) buf;
  if ((int) list[0] != nwall)
    error->all(FLERR, "fix wall/bondgran {}: the restart file's fix has {} faces, this one {}; "
                      "re-specify the fix with the faces and motions it was written with",
               id, (int) list[0], nwall);
  work_all = list[1];
  peak_mean = list[2];
  for (int w = 0; w < nwall; w++) {
    origin[w] = (bigint) list[3 + w];
    if (servo[w]) servo_pos[w] = servo_next[w] = list[3 + nwall + w];
  }
}
