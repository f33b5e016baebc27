/* bondgran: dense random pack of prescribed spheres in a cube, a box or a cylinder (plain C++11,
   no LAMMPS headers).

   Input: the radii (kept as given, any size law), the cube side L, a seed and an overlap
   tolerance. Output: centres with every sphere inside [0, L]^3 (walls are hard: each centre
   within [r, L - r] on every axis) and no two spheres overlapping by more than the tolerance.

   Method, a collective rearrangement (no dynamics, no radius growth):
   1. Centres uniformly at random in the cube (std::mt19937_64 bits turned into doubles by hand,
      since the standard distributions differ between libraries).
   2. Overlap removal by Gauss-Seidel projection sweeps: each overlapping pair is pushed apart
      along its centre line, the shares inversely proportional to the sphere volumes, and each
      moved sphere is put back inside the walls at once. The first 50 sweeps are plain
      projections, the next ones over-relaxed by 1.7 until the mean overlap is 1 % of the mean
      radius, the rest by 1.95 (SOR), which converges more than ten times faster than plain
      projection; the gentle start keeps the structure compact and rich in contacts (1.95 from
      the start leaves twice as many loose spheres and needs d0 = 200 instead of 100-150 um for
      6.2 bonds per sphere). This is the displacement step of the collective-rearrangement
      packers (W.S. Jodrey and E.M. Tory, Phys. Rev. A 32 (1985) 2347; the force-biased
      algorithm, A. Bargiel and J. Moscinski, Comput. Phys. Commun. 64 (1991) 183), applied at
      the final radii from the start: with radii 1-5 mm and n(d) ~ d^-3.65 the target solid
      fraction 0.65 lies below the jamming density these packers reach (the interior of a pack
      of 3334 reaches about 0.69; walls lower it), so no shrinking outer diameter is needed, and the
      radii stay the prescribed ones throughout. Pairs come from a Verlet list built with the
      size-aware search of bondgran_cells.h; the spheres are renumbered along cells at each
      build so that a sweep walks memory in order. An exact pair search decides convergence.
   3. Rattlers: a frictionless pack below jamming leaves many small spheres loose in their
      cages. Each sphere with fewer than three contacts (walls included) is moved to the nearest
      position, within half the mean radius, where it touches three neighbours or walls and
      keeps its contacts, if that position overlaps nothing: the placement of a sphere in
      contact with its neighbours of GenGeo's InsertGenerator3D (DEMGenGeo, the geometry
      generator of ESyS-Particle), applied to a sphere whose radius is fixed.
   InsertGenerator3D itself draws radii from a range, fits each new sphere into a gap between
   neighbours found on a grid and stops after a number of failed insertions; it reaches
   porosity 0.35 by choosing the radii, so it cannot pack a prescribed list.

   Deterministic: the result depends only on the input, bit for bit, on any machine and for any
   number of MPI ranks (serial code, fixed visiting orders, only +, -, *, / and sqrt on doubles,
   no threads; the progress fraction uses log but feeds nothing back). A compiler that fuses a*b+c into one instruction (-ffp-contract=fast with FMA
   hardware, e.g. -march=native or aarch64 with GNU dialects) gives other, equally valid bits. */

#ifndef LMP_BONDGRAN_PACKING_H
#define LMP_BONDGRAN_PACKING_H

#include <cstdint>
#include <functional>

namespace LAMMPS_NS {
namespace BondgranPacking {

  struct Stats {
    double max_overlap;    // largest overlap of two spheres in the result (0 if none)
    long long sweeps;      // projection sweeps over the pair list
    int list_builds;       // pair searches
    int rattlers;          // loose spheres moved into contact with three neighbours or walls
  };

  // the region: the box [0, extent[0]] x [0, extent[1]] x [0, extent[2]], or (axis 0, 1 or 2)
  // the cylinder inscribed in it along that axis, its diameter the box's two other extents
  struct Region {
    double extent[3];
    int axis;    // -1: the box itself
  };

  // Packs n spheres of the given radii (> 0, 2 r <= side) into [0, side]^3 and writes centre i
  // to x[3i..3i+2]. tolerance (> 0): largest overlap accepted. progress, if given, is called
  // every so often with the fraction done, non-decreasing, ending with 1. Throws
  // std::invalid_argument for a bad input and std::runtime_error if the overlaps cannot be
  // removed (a solid fraction above what these spheres can reach).
  Stats pack(int n, const double *radius, double side, std::uint64_t seed, double tolerance,
             double *x, const std::function<void(double)> &progress = nullptr);
  // the same in a region: the box, or the cylinder in it (a sphere's centre then at least its
  // radius from the curved wall and from both end faces)
  Stats pack(int n, const double *radius, const Region &region, std::uint64_t seed,
             double tolerance, double *x, const std::function<void(double)> &progress = nullptr);

}    // namespace BondgranPacking
}    // namespace LAMMPS_NS

#endif
