/* bondgran: the motion laws of fix wall/bondgran's walls. See bondgran_wall_motion.h. */

#include "bondgran_wall_motion.h"

#include "error.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

int BondgranWallMotion::parse(LAMMPS *lmp, int narg, char **arg, int iarg, int face_side,
                              bigint now)
{
  Error *error = lmp->error;
  if (iarg + 1 >= narg)
    error->all(FLERR, "fix wall/bondgran: face {} needs 'c0 v0 a', 'c0 ramp V T', "
                      "'c0 servo S R V' or v_name", arg[iarg]);
  *this = BondgranWallMotion();
  side = face_side;
  origin = now;
  if (strncmp(arg[iarg + 1], "v_", 2) == 0) {
    kind = VARIABLE;
    varname = arg[iarg + 1] + 2;
    iarg += 2;
  } else if (iarg + 2 < narg && strcmp(arg[iarg + 2], "ramp") == 0) {
    if (iarg + 4 >= narg)
      error->all(FLERR, "fix wall/bondgran: face {} needs 'c0 ramp V T'", arg[iarg]);
    kind = RAMP;
    c0 = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    v0 = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
    ramp = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
    if (!std::isfinite(c0) || !std::isfinite(v0) || !std::isfinite(ramp) || ramp < 0.0)
      error->all(FLERR, "fix wall/bondgran: face {} has c0 ramp V T = {} ramp {} {}; c0 and V "
                        "must be finite, the ramp time T finite and >= 0", arg[iarg], c0, v0,
                 ramp);
    iarg += 5;
  } else if (iarg + 2 < narg && strcmp(arg[iarg + 2], "servo") == 0) {
    if (iarg + 5 >= narg)
      error->all(FLERR, "fix wall/bondgran: face {} needs 'c0 servo S R V'", arg[iarg]);
    kind = SERVO;
    c0 = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    target = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
    relax = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
    vmax = utils::numeric(FLERR, arg[iarg + 5], false, lmp);
    if (!std::isfinite(c0) || !std::isfinite(target) || target < 0.0 ||
        !(relax > 0.0 && relax <= 1.0) || !(vmax > 0.0) || !std::isfinite(vmax))
      error->all(FLERR, "fix wall/bondgran: face {} has c0 servo S R V = {} servo {} {} {}; c0 "
                        "must be finite, the stress S >= 0, the relaxation R in (0, 1] and the "
                        "speed limit V finite and > 0", arg[iarg], c0, target, relax, vmax);
    iarg += 6;
  } else {
    if (iarg + 3 >= narg)
      error->all(FLERR, "fix wall/bondgran: face {} needs three numbers c0 v0 a (or v_name)",
                 arg[iarg]);
    c0 = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    v0 = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
    a0 = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
    if (!std::isfinite(c0) || !std::isfinite(v0) || !std::isfinite(a0))
      error->all(FLERR, "fix wall/bondgran: face {} has c0 v0 a = {} {} {}; all three must be "
                        "finite", arg[iarg], c0, v0, a0);
    iarg += 4;
  }
  servo_pos = servo_next = c0;
  return iarg;
}

void BondgranWallMotion::find_variable(LAMMPS *lmp)
{
  if (kind != VARIABLE) return;
  varindex = lmp->input->variable->find(varname.c_str());
  if (varindex < 0)
    lmp->error->all(FLERR, "fix wall/bondgran: variable {} does not exist", varname);
  if (!lmp->input->variable->equalstyle(varindex))
    lmp->error->all(FLERR, "fix wall/bondgran: variable {} is not equal-style", varname);
}

/* inward travel of a ramped wall after time t: the integral of V*(3u^2 - 2u^3), u = t/T, then
   V*T/2 + V*(t - T) */

double BondgranWallMotion::ramped(double t) const
{
  const double T = ramp, V = v0;
  if (t >= T) return V * (t - 0.5 * T);
  const double u = t / T;
  return V * T * u * u * u * (1.0 - 0.5 * u);
}

double BondgranWallMotion::position(LAMMPS *lmp, double t) const
{
  switch (kind) {
    case SERVO: return servo_pos;
    case RAMP: return c0 + side * ramped(t);
    case ACCELERATE: return c0 + side * (v0 * t + 0.5 * a0 * t * t);
    default: break;
  }
  Modify *modify = lmp->modify;
  modify->clearstep_compute();
  const double c = lmp->input->variable->compute_equal(varindex);
  modify->addstep_compute(lmp->update->ntimestep + 1);
  return c;
}

/* toward the position where the wall's springs alone would carry the target force, a fraction
   relax of the way, at most vmax*dt; inward at vmax while nothing touches it */

void BondgranWallMotion::servo_step(double miss, double stiffness, double dt)
{
  const double limit = vmax * dt;
  double step = stiffness > 0.0 ? relax * miss / stiffness : limit;
  step = step > limit ? limit : (step < -limit ? -limit : step);
  servo_next = servo_pos + side * step;
}
