/* bondgran: the one force law of the model, shared by bond, contact and wall.

   F = k * A * delta,   A = pi * r_min^2   (r_min = smaller radius; a wall counts as r = infinity)

   bond:     delta = l - l0                (F > 0 pulls the two centres together)
   contact:  delta = r_i + r_j - l > 0     (F > 0 pushes them apart; no force without overlap)
   wall:     delta = r_i - distance(centre, plane) > 0

   A bond breaks for good once l - l0 reaches +tension or -compression (its limits).

   k has units of force per length cubed (N/m^3 in SI), so k*A is a spring constant (N/m).
   Keeping the law here means the three styles cannot drift apart. */

#ifndef LMP_BONDGRAN_LAW_H
#define LMP_BONDGRAN_LAW_H

#include "math_const.h"

namespace LAMMPS_NS {
namespace BondgranLaw {

  // cross-section of the bond or contact between spheres of radii ri and rj
  inline double area(double ri, double rj)
  {
    const double r = ri < rj ? ri : rj;
    return MathConst::MY_PI * r * r;
  }

  // spring constant k*A of that cross-section
  inline double stiffness(double k, double ri, double rj) { return k * area(ri, rj); }

  // force magnitude for a spring of constant ka deformed by delta
  inline double force(double ka, double delta) { return ka * delta; }

  // elastic energy stored in that spring
  inline double energy(double ka, double delta) { return 0.5 * ka * delta * delta; }

  // the contact law in the form the central contact style takes (pair_bondgran_central.h)
  struct LinearContact {
    static constexpr const char *STYLE = "bondgran/contact";
    static double stiffness(double k, double ri, double rj) { return BondgranLaw::stiffness(k, ri, rj); }
    static double force(double ka, double overlap) { return BondgranLaw::force(ka, overlap); }
    static double energy(double ka, double overlap) { return BondgranLaw::energy(ka, overlap); }
    static double tangent(double ka, double /*overlap*/) { return ka; }
  };

  enum BreakKind { INTACT = 0, TENSION = 1, COMPRESSION = 2 };

  // the break rule: does a bond stretched by l - l0 = stretch break, and how
  inline int break_kind(double stretch, double tension, double compression)
  {
    if (stretch >= tension) return TENSION;
    if (-stretch >= compression) return COMPRESSION;
    return INTACT;
  }

}    // namespace BondgranLaw
}    // namespace LAMMPS_NS

#endif
