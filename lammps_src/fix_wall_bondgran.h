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
#include "bondgran_wall_motion.h"
#include "fix.h"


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
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  void add_springs(BondgranRows &) override;
  void add_forces(BondgranForces &) override;

 protected:
  static constexpr int MAXWALL = 6;
  int nwall;
  int dim[MAXWALL];                       // 0, 1, 2 for x, y, z
  BondgranWallMotion motion[MAXWALL];     // each wall's law of motion (and its side)
  int nservo;
  double stiffness_all[MAXWALL];  // sum of the touching spheres' springs k_w*pi*r^2
  int in_setup;                   // setup's force call: the servo walls do not move
  double kw;                  // wall stiffness (force / length^3)
  bool friction;              // frictional platens (the second model): mu and k_t
  double mu, kt;              // friction coefficient, tangential stiffness (force / length^3)
  double **xi;                // friction: each owned sphere's tangential springs, 3 per wall

  double pos[MAXWALL], pos_prev[MAXWALL];
  double force_local[MAXWALL];    // force on the spheres, this rank
  double stiffness_local[MAXWALL];
  double energy_local;
  int nbehind_local;          // sphere centres behind a wall plane, this rank
  int have_prev;              // pos_prev/force_prev belong to the previous step
  double force_all[MAXWALL], force_prev[MAXWALL], energy_all, work_all, nbehind_all;
  double peak_mean;           // largest mean wall force since the fix was defined
  double slip_local, slip_all;    // friction: energy the slips dissipated (this step, total)

  double elapsed(int w) const;
  void add_friction(int i, int w, double ka, double overlap);
  int wall_of(const char *face) const;
  void check_servos();
  double area(int w) const;
  bool is_servo(int w) const { return motion[w].kind == BondgranWallMotion::SERVO; }
  // visit(i, w, ka, overlap) for each owned sphere of the group that touches wall w now
  template <typename Visit> void for_each_touching(Visit visit)
  {
    double **x = atom->x;
    const double *radius = atom->radius;
    for (int w = 0; w < nwall; w++) {
      const double c = motion[w].position(lmp, elapsed(w));
      const int side = motion[w].side;
      for (int i = 0; i < atom->nlocal; i++) {
        if (!(atom->mask[i] & groupbit)) continue;
        const double overlap = radius[i] - side * (x[i][dim[w]] - c);
        if (overlap > 0.0) visit(i, w, BondgranLaw::stiffness(kw, radius[i], radius[i]), overlap);
      }
    }
  }
};

}    // namespace LAMMPS_NS

#endif
#endif
