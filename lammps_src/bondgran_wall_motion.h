/* bondgran: how a planar wall of fix wall/bondgran moves, one of four laws (one face's `args`):

     c0 v0 a          c(t) = c0 + s*(v0*t + a*t^2/2), inward velocity and acceleration
     c0 ramp V T      inward at the constant speed V (a strain-rate test), reached from rest over
                      the time T with a smooth ramp: the speed V*(3u^2 - 2u^3), u = t/T (no jump
                      in speed or acceleration at either end)
     c0 servo S R V   a servo wall from c0 holding the stress S (force / area) on the area the
                      walls of the other two directions span: after each step it moves inward by
                      R*(S*area - F)/K, F its force and K the sum of its touching spheres'
                      springs, at most V*dt either way (R in (0, 1])
     v_name           equal-style variable giving the coordinate

   s = +1 for a lo face, -1 for a hi face; t is the time since the motion was given (the fix's
   definition, or a fix_modify), counted in steps as fix move counts it: restart files of this
   LAMMPS version keep the step, not the elapsed time. */

#ifndef LMP_BONDGRAN_WALL_MOTION_H
#define LMP_BONDGRAN_WALL_MOTION_H

#include "lmptype.h"

#include <string>

namespace LAMMPS_NS {

class LAMMPS;

struct BondgranWallMotion {
  enum Kind { ACCELERATE, RAMP, SERVO, VARIABLE };
  Kind kind = ACCELERATE;
  int side = 1;                  // +1: spheres on the high side of a lo wall; -1 for a hi wall
  double c0 = 0.0, v0 = 0.0, a0 = 0.0, ramp = 0.0;
  double target = 0.0, relax = 0.0, vmax = 0.0;    // SERVO: stress, relaxation, speed limit
  double servo_pos = 0.0, servo_next = 0.0;         // SERVO: where it is this step, and next
  std::string varname;           // VARIABLE: its name
  int varindex = -1;             // VARIABLE: its index, found at init
  bigint origin = 0;             // the step at which the motion starts

  // the motion of face `face` from arg[iarg] on (arg[iarg] is the face's name), starting at
  // step `now`; returns the index after its arguments
  int parse(LAMMPS *lmp, int narg, char **arg, int iarg, int side, bigint now);
  // VARIABLE: find the variable (at init)
  void find_variable(LAMMPS *lmp);
  // the coordinate at time t since the origin
  double position(LAMMPS *lmp, double t) const;
  // SERVO: the next position, given the force miss (target*area - force) and the touching
  // springs' stiffness; a wall that touches nothing moves inward at vmax
  void servo_step(double miss, double stiffness, double dt);

 private:
  double ramped(double t) const;
};

}    // namespace LAMMPS_NS

#endif
