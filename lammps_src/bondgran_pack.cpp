/* bondgran: bondgran/pack group-ID side L | cylinder D T seed S [tolerance T] [origin x0 y0 z0]

   Moves the group's spheres, whatever their positions, into a dense random pack inside the cube
   [origin, origin + L]^3, or the cylinder of diameter D and thickness T whose axis is along y,
   in the box [origin, origin + (D, T, D)] (a disc standing on its rim between platens normal to
   z) (BondgranPacking::pack, see bondgran_packing.h: random start, overlap
   removal by projection, loose spheres moved into contact), keeping their radii. The pack is
   made on rank 0 from the radii in atom-ID order and the seed alone, so it is the same for any
   number of ranks; the atoms then move to the ranks that own their new positions. See
   doc/bondgran_pack.md. */

#include "bondgran_pack.h"

#include "bondgran_packing.h"
#include "bondgran_util.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "irregular.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <numeric>
#include <vector>

using namespace LAMMPS_NS;

void BondgranPack::command(int narg, char **arg)
{
  if (domain->box_exist == 0) error->all(FLERR, "bondgran/pack before the box is defined");
  const char *usage = "bondgran/pack needs: group-ID side L | cylinder D T seed S [tolerance T] "
                      "[origin x0 y0 z0]";
  if (narg < 5) error->all(FLERR, usage);
  const bool cylinder = strcmp(arg[1], "cylinder") == 0;
  const int at_seed = cylinder ? 4 : 3;
  if ((!cylinder && strcmp(arg[1], "side") != 0) || narg < at_seed + 2 ||
      strcmp(arg[at_seed], "seed") != 0)
    error->all(FLERR, usage);
  const int igroup = group->find(arg[0]);
  if (igroup < 0) error->all(FLERR, "bondgran/pack: group {} does not exist", arg[0]);
  const int groupbit = group->bitmask[igroup];
  BondgranPacking::Region region;
  const double side = utils::numeric(FLERR, arg[2], false, lmp);
  if (cylinder) {
    const double thickness = utils::numeric(FLERR, arg[3], false, lmp);
    if (!(thickness > 0.0) || !std::isfinite(thickness))
      error->all(FLERR, "bondgran/pack: the cylinder's thickness {} must be finite and > 0",
                 thickness);
    region.extent[0] = region.extent[2] = side;
    region.extent[1] = thickness;
    region.axis = 1;
  } else {
    region.extent[0] = region.extent[1] = region.extent[2] = side;
    region.axis = -1;
  }
  const bigint seed = utils::bnumeric(FLERR, arg[at_seed + 1], false, lmp);
  double tolerance = 1e-9 * side, origin[3] = {0.0, 0.0, 0.0};
  for (int iarg = at_seed + 2; iarg < narg;) {
    if (strcmp(arg[iarg], "tolerance") == 0 && iarg + 1 < narg) {
      tolerance = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (strcmp(arg[iarg], "origin") == 0 && iarg + 3 < narg) {
      for (int d = 0; d < 3; d++) origin[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
      iarg += 4;
    } else {
      error->all(FLERR, "bondgran/pack: unknown or incomplete keyword {} (expected tolerance T "
                        "or origin x0 y0 z0)", arg[iarg]);
    }
  }
  if (!(side > 0.0) || !std::isfinite(side) || !(tolerance > 0.0) || !std::isfinite(tolerance) ||
      seed < 0)
    error->all(FLERR, "bondgran/pack: {} {} and tolerance {} must be finite and > 0, seed {} "
                      ">= 0", cylinder ? "diameter" : "side", side, tolerance, seed);
  const char *shape = cylinder ? "cylinder's box" : "cube";
  for (int d = 0; d < 3; d++)
    if (origin[d] < domain->boxlo[d] || origin[d] + region.extent[d] > domain->boxhi[d])
      error->all(FLERR, "bondgran/pack: the {} from {} to {} along {} is not inside the box "
                        "({} to {})", shape, origin[d], origin[d] + region.extent[d], "xyz"[d],
                 domain->boxlo[d], domain->boxhi[d]);
  BondgranUtil::check_spheres(lmp, groupbit, "bondgran/pack");

  // the group's (tag, radius) on rank 0, in atom-ID order
  std::vector<double> mine;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) {
      mine.push_back((double) atom->tag[i]);
      mine.push_back(atom->radius[i]);
    }
  const std::vector<double> all = BondgranUtil::gather(lmp, mine, false);
  int ntotal = (int) all.size();
  MPI_Bcast(&ntotal, 1, MPI_INT, 0, world);
  const int n = ntotal / 2;

  std::vector<tagint> tags(n);
  std::vector<double> x(3 * n);
  std::string problem;
  if (comm->me == 0) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return all[2 * a] < all[2 * b]; });
    std::vector<double> radius(n);
    for (int k = 0; k < n; k++) {
      tags[k] = (tagint) all[2 * order[k]];
      radius[k] = all[2 * order[k] + 1];
    }
    int reported = 0;
    try {
      const BondgranPacking::Stats stats = BondgranPacking::pack(
          n, radius.data(), region, (std::uint64_t) seed, tolerance, x.data(), [&](double done) {
            if (done >= 0.1 * (reported + 1)) {
              reported = (int) (10.0 * done);
              utils::logmesg(lmp, "bondgran/pack: {:.0f} %\n", 100.0 * done);
            }
          });
      const std::string where = cylinder
          ? fmt::format("a cylinder of diameter {} and thickness {} (axis y)", side,
                        region.extent[1])
          : fmt::format("a cube of side {}", side);
      utils::logmesg(lmp, "bondgran/pack: {} spheres in {}: largest overlap {:.3g} (tolerance "
                          "{:.3g}), {} sweeps, {} list builds, {} loose spheres put into "
                          "contact\n", n, where, stats.max_overlap, tolerance, stats.sweeps,
                     stats.list_builds, stats.rattlers);
    } catch (std::exception &e) {
      problem = fmt::format("bondgran/pack: {}", e.what());
    }
  }
  BondgranUtil::error_all_if(lmp, !problem.empty(), problem, FLERR);
  MPI_Bcast(tags.data(), n, MPI_LMP_TAGINT, 0, world);
  MPI_Bcast(x.data(), 3 * n, MPI_DOUBLE, 0, world);

  // each rank moves its own atoms, then they go to the ranks of their new positions
  double **xatom = atom->x;
  imageint *image = atom->image;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const int k = (int) (std::lower_bound(tags.begin(), tags.end(), atom->tag[i]) - tags.begin());
    for (int d = 0; d < 3; d++) xatom[i][d] = origin[d] + x[3 * k + d];
    image[i] = ((imageint) IMGMAX << IMG2BITS) | ((imageint) IMGMAX << IMGBITS) | IMGMAX;
  }
  for (int i = 0; i < atom->nlocal; i++) domain->remap(xatom[i], image[i]);
  domain->reset_box();
  Irregular irregular(lmp);
  irregular.migrate_atoms(1);
}
