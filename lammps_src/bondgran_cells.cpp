/* bondgran: size-aware pair search for polydisperse spheres. See bondgran_cells.h. */

#include "bondgran_cells.h"

#include <cmath>
#include <stdexcept>

using namespace LAMMPS_NS::BondgranCells;

// a level's grid has at most this many cells per point (plus a few): far-apart points get
// larger cells instead of a grid that does not fit in memory
static const double MAX_CELLS_PER_POINT = 16.0;
// more levels would cost more in per-level overhead than they save
static const int MAX_LEVELS = 8;

const int PairSearch::BLOCK_HITS[1 << BLOCK][BLOCK + 1] = {
    {0, 0, 0, 0, 0}, {0, 0, 0, 0, 1}, {1, 0, 0, 0, 1}, {0, 1, 0, 0, 2},
    {2, 0, 0, 0, 1}, {0, 2, 0, 0, 2}, {1, 2, 0, 0, 2}, {0, 1, 2, 0, 3},
    {3, 0, 0, 0, 1}, {0, 3, 0, 0, 2}, {1, 3, 0, 0, 2}, {0, 1, 3, 0, 3},
    {2, 3, 0, 0, 2}, {0, 2, 3, 0, 3}, {1, 2, 3, 0, 3}, {0, 1, 2, 3, 4}
};

PairSearch::PairSearch(double level_ratio_, double row_fraction_, double x_fraction_) :
    level_ratio(level_ratio_), row_fraction(row_fraction_), x_fraction(x_fraction_), margin(0.0),
    slack(0.0), nsearch(0)
{
  if (!(level_ratio > 1.0) || !(row_fraction > 0.0) || !(x_fraction > 0.0))
    throw std::invalid_argument("PairSearch: needs level_ratio > 1, row_fraction > 0 and "
                                "x_fraction > 0");
}

void PairSearch::bin(int npoints, int nsearch_, const double *xin, const double *rin,
                     double margin_)
{
  if (npoints < 0 || nsearch_ < 0 || nsearch_ > npoints || !(margin_ >= 0.0) ||
      !std::isfinite(margin_))
    throw std::invalid_argument("PairSearch::build: needs 0 <= nsearch <= npoints and a finite "
                                "margin >= 0");
  nsearch = nsearch_;
  margin = margin_;
  slack = 0.0;
  level.clear();
  x.assign(npoints + BLOCK - 1, 0.0);
  y.assign(npoints + BLOCK - 1, 0.0);
  z.assign(npoints + BLOCK - 1, 0.0);
  r.assign(npoints + BLOCK - 1, 0.0);
  index.resize(npoints);
  slot.resize(npoints);
  key.resize(npoints);
  cell_start.assign(1, 0);
  if (npoints == 0) return;

  double rmin = rin[0], rmax = rin[0], extent = 0.0;
  for (int i = 0; i < npoints; i++) {
    if (!(rin[i] >= 0.0) || !std::isfinite(rin[i]) || !std::isfinite(xin[3 * i]) ||
        !std::isfinite(xin[3 * i + 1]) || !std::isfinite(xin[3 * i + 2]))
      throw std::invalid_argument("PairSearch::build: every radius must be finite and >= 0 and "
                                  "every coordinate finite");
    rmin = std::min(rmin, rin[i]);
    rmax = std::max(rmax, rin[i]);
    for (int d = 0; d < 3; d++) extent = std::max(extent, std::fabs(xin[3 * i + d]));
  }
  // a search box bound x_i +- reach is off by at most half an ulp of the largest coordinate
  slack = 4e-16 * extent;

  // upper radius bound of each level, from the smallest radius up by level_ratio (most spheres
  // are small); multiplication only, so the levels, and the visiting order, are the same on
  // every machine. Points of radius 0 need no level of their own.
  std::vector<double> upper;
  for (double u = std::max(rmin, rmax / 1024.0) * level_ratio;
       u < rmax && (int) upper.size() < MAX_LEVELS - 1; u *= level_ratio)
    upper.push_back(u);
  upper.push_back(rmax);
  const int nlevel = (int) upper.size();

  // level, largest radius and bounding box of each level, in one pass
  std::vector<int> level_of(npoints), count(nlevel, 0);
  std::vector<double> lo(3 * nlevel, 0.0), hi(3 * nlevel, 0.0);
  level.assign(nlevel, Level());
  for (int i = 0; i < npoints; i++) {
    int l = 0;
    while (rin[i] > upper[l]) l++;
    level_of[i] = l;
    for (int d = 0; d < 3; d++) {
      const double v = xin[3 * i + d];
      lo[3 * l + d] = count[l] ? std::min(lo[3 * l + d], v) : v;
      hi[3 * l + d] = count[l] ? std::max(hi[3 * l + d], v) : v;
    }
    level[l].rmax = count[l] ? std::max(level[l].rmax, rin[i]) : rin[i];
    count[l]++;
  }

  int first_point = 0, ncell = 0;
  for (int l = 0; l < nlevel; l++) {
    Level &g = level[l];
    g.first_point = first_point;
    g.end_point = first_point + count[l];
    first_point = g.end_point;
    g.first_cell = ncell;
    double size = 2.0 * g.rmax + margin;
    if (!(size > 0.0)) size = 1.0;    // zero radii with zero margin: any cell size works
    const double cap = MAX_CELLS_PER_POINT * count[l] + 64.0;
    for (;;) {
      const double h[3] = {x_fraction * size, row_fraction * size, row_fraction * size};
      double cells = 1.0, n[3];
      for (int d = 0; d < 3; d++) {
        g.inv_h[d] = 1.0 / h[d];
        n[d] = std::floor((hi[3 * l + d] - lo[3 * l + d]) * g.inv_h[d]) + 1.0;
        cells *= n[d];
      }
      if (cells <= cap) {
        for (int d = 0; d < 3; d++) {
          g.lo[d] = lo[3 * l + d];
          g.n[d] = (int) n[d];
          g.last[d] = n[d] - 1.0;
        }
        break;
      }
      size *= 1.25;
    }
    ncell += g.n[0] * g.n[1] * g.n[2];
  }

  // counting sort by cell; stable, so a cell lists its points in input order
  std::vector<int> cell(npoints);
  cell_start.assign(ncell + 1, 0);
  for (int i = 0; i < npoints; i++) {
    const Level &g = level[level_of[i]];
    cell[i] = g.first_cell +
        (cell_of(g, 2, xin[3 * i + 2]) * g.n[1] + cell_of(g, 1, xin[3 * i + 1])) * g.n[0] +
        cell_of(g, 0, xin[3 * i]);
    cell_start[cell[i] + 1]++;
  }
  for (int c = 0; c < ncell; c++) cell_start[c + 1] += cell_start[c];
  std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
  for (int i = 0; i < npoints; i++) {
    const int s = fill[cell[i]]++;
    x[s] = xin[3 * i];
    y[s] = xin[3 * i + 1];
    z[s] = xin[3 * i + 2];
    r[s] = rin[i];
    index[s] = i;
    slot[i] = s;
  }
}

/* The pairs within level g, each found once: every point of the level (searcher or not: the
   larger sphere of a pair may come later in binned order) scans the points after it, half
   the search of scanning all and keeping the smaller ones. Each pair is kept for its larger
   sphere if that is a searcher (pairs to leave out are dropped as they are visited), and
   sorted by it, stably: its partners from the scans of the points before it, in their order,
   then those of its own scan, in binned order, so each sphere's partners come in binned
   order, as a full scan of its own would give them.
   They are appended to own_partner, and own_first of the level's points set; the levels are
   done in binned order, so own_first is one index over all binned points. */

long long PairSearch::own_pairs(const Level &g) const
{
  long long tested = 0;
  own_found.clear();
  for (int a = g.first_point; a < g.end_point; a++) {
    // a pair of the level is at most r_a + R_g apart (+ margin)
    const double reach = (r[a] + g.rmax + margin) * (1.0 + 1e-12) + slack;
    tested += scan<true>(a, g, reach, [&](int *hit, int nhit) {
      // kept without a branch each (which of two spheres of a level is larger is a coin toss)
      int pair[2 * HITS], nkeep = 0;
      for (int k = 0; k < nhit; k++) {
        const int b = hit[k];
        const bool a_larger = larger(a, b);
        const int big = a_larger ? a : b, other = a_larger ? b : a;
        // two points equal in all five are one sphere, no pair
        pair[2 * nkeep] = big;
        pair[2 * nkeep + 1] = other;
        nkeep += (a_larger | larger(b, a)) & (index[big] < nsearch);
      }
      reserve_gently(own_found, own_found.size() + 2 * nkeep);
      own_found.insert(own_found.end(), pair, pair + 2 * nkeep);
    });
  }
  const int npairs = (int) own_found.size() / 2, before = (int) own_partner.size();
  for (int m = 0; m < npairs; m++) own_first[own_found[2 * m] + 1]++;
  own_first[g.first_point] = before;
  for (int a = g.first_point; a < g.end_point; a++) own_first[a + 1] += own_first[a];
  reserve_gently(own_partner, before + npairs);
  own_partner.resize(before + npairs);
  std::vector<int> fill(own_first.begin() + g.first_point, own_first.begin() + g.end_point);
  for (int m = 0; m < npairs; m++)
    own_partner[fill[own_found[2 * m] - g.first_point]++] = own_found[2 * m + 1];
  return tested;
}

long long PairSearch::all_own_pairs() const
{
  own_first.assign(index.size() + 1, 0);
  own_partner.clear();
  long long tested = 0;
  for (const Level &g : level) tested += own_pairs(g);
  return tested;
}

template <typename T> static double bytes(const std::vector<T> &v)
{
  return (double) v.capacity() * sizeof(T);
}

double PairSearch::memory_usage() const
{
  return bytes(level) + bytes(x) + bytes(y) + bytes(z) + bytes(r) + bytes(index) + bytes(slot) +
      bytes(key) + bytes(cell_start) +
      bytes(own_found) + bytes(own_first) + bytes(own_partner);
}
