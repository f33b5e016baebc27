/* bondgran: moving planar platens, repulsion only, F = k_w*pi*r^2*overlap.
   See doc/fix_wall_bondgran.md. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/bondgran,FixWallBondgran);
// clang-format on
#else

#ifndef LMP_FIX_WALL_BONDGRAN_H
#define LMP_FIX_WALL_BONDGRAN_H

#include "atom.h"
#include "bondgran_diagnostics.h"
#include "bondgran_law.h"
#include "fix.h"

#include <string>

namespace LAMMPS_NS {

class FixWallBondgran : public Fix, public BondgranDiagnostics {
 public:
  FixWallBondgran(class LAMMPS *, int, char **);
  ~FixWallBondgran() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int modify_param(int, char **) override;

  void add_springs(BondgranRows &) override;
  void add_forces(BondgranForces &) override;

 protected:
  static constexpr int MAXWALL = 6;
  int nwall;
  int dim[MAXWALL];           // 0, 1, 2 for x, y, z
  int side[MAXWALL];          // +1: spheres on the high side of a lo wall; -1 for a hi wall
  std::string varname[MAXWALL];
  int varindex[MAXWALL];      // equal-style variable for the position, or -1
  // motion: c0 + side*(v0 t + a0 t^2 / 2), or with a ramp (ramp[w] >= 0) c0 + side*ramped(t):
  // inward speed v0 reached smoothly from rest over the time ramp[w]
  double c0[MAXWALL], v0[MAXWALL], a0[MAXWALL], ramp[MAXWALL];
  // a servo wall (servo[w]) holds the stress target[w] on the area the other walls span: after
  // each step it moves inward by relax[w]*(target force - force)/(its springs' stiffness), at
  // most vmax[w]*dt; servo_pos is where it is this step, servo_next where it goes next
  int servo[MAXWALL], nservo;
  double target[MAXWALL], relax[MAXWALL], vmax[MAXWALL];
  double servo_pos[MAXWALL], servo_next[MAXWALL];
  double stiffness_all[MAXWALL];  // sum of the touching spheres' springs k_w*pi*r^2
  int in_setup;                   // setup's force call: the servo walls do not move
  double kw;                  // wall stiffness (force / length^3)
  bigint origin[MAXWALL];     // step at which each wall's motion starts (fix or fix_modify)

  double pos[MAXWALL], pos_prev[MAXWALL];
  double force_local[MAXWALL];    // force on the spheres, this rank
  double stiffness_local[MAXWALL];
  double energy_local;
  int nbehind_local;          // sphere centres behind a wall plane, this rank
  int have_prev;              // pos_prev/force_prev belong to the previous step
  double force_all[MAXWALL], force_prev[MAXWALL], energy_all, work_all, nbehind_all;
  double peak_mean;           // largest mean wall force since the fix was defined

  double elapsed(int w) const;
  int parse_motion(int w, int narg, char **arg, int iarg);
  void check_servos();
  double area(int w) const;
  void servo_step();
  double position(int w, double t);
  double ramped(int w, double t) const;
  // visit(i, w, ka, overlap) for each owned sphere of the group that touches wall w now
  template <typename Visit> void for_each_touching(Visit visit)
  {
    double **x = atom->x;
    const double *radius = atom->radius;
    for (int w = 0; w < nwall; w++) {
      const double c = position(w, elapsed(w));
      for (int i = 0; i < atom->nlocal; i++) {
        if (!(atom->mask[i] & groupbit)) continue;
        const double overlap = radius[i] - side[w] * (x[i][dim[w]] - c);
        if (overlap > 0.0) visit(i, w, BondgranLaw::stiffness(kw, radius[i], radius[i]), overlap);
      }
    }
  }
};

}    // namespace LAMMPS_NS

#endif
#endif
