/* bondgran: size-aware pair search for polydisperse spheres (C++11 with GCC's vector
   extensions; no LAMMPS headers).

   Finds every unordered pair of points with |x_i - x_j| < r_i + r_j + margin exactly once and
   reports it from the larger sphere: i reports j iff (r_i, key_i, z_i, y_i, x_i) >
   (r_j, key_j, z_j, y_j, x_j) lexicographically (the coordinates only order two periodic images
   of one sphere, which share their key; two points equal in all five are one sphere and no
   pair). Only points 0..nsearch-1 report; the others (e.g. LAMMPS ghost atoms) are candidates,
   so a pair whose larger sphere is a candidate is left to the process that owns it.

   Method: a hierarchical grid (V. Ogarko and S. Luding, "A fast multilevel algorithm for contact
   detection of arbitrarily polydisperse objects", Comput. Phys. Commun. 183 (2012) 931-936; the
   choice of levels is discussed in D. Krijgsman, V. Ogarko and S. Luding, Comput. Part. Mech. 1
   (2014) 357-372). The spheres are split into size levels whose radii differ by at most a factor
   level_ratio, and each level has its own grid. Since a pair is reported from its larger sphere,
   sphere i searches the levels of smaller spheres out to r_i + R_l + margin (R_l the largest
   radius of level l): a small sphere never scans the neighbourhood a large one needs, unlike
   one grid sized by 2 r_max + skin for all. Within its own level (R its largest radius) each
   sphere scans only the points after it in binned order, out to r_i + R + margin, so each pair
   of the level is tested once; those pairs are then sorted by their larger sphere. A level's
   cells are long across the search direction and short along x, so that the box around a
   sphere is a few rows of cells, each one contiguous run of points, and the distance tests run
   in fixed-size blocks without a branch per candidate.

   Deterministic: for a given input the pairs are visited in the same order on any machine. */

#ifndef LMP_BONDGRAN_CELLS_H
#define LMP_BONDGRAN_CELLS_H

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace LAMMPS_NS {
namespace BondgranCells {

  // Makes room in v for n elements, with 1/8 to spare: the lists of a search grow to tens of MB
  // at 10^6 spheres, where doubling would hold up to twice what they need.
  template <typename T> void reserve_gently(std::vector<T> &v, size_t n)
  {
    if (n > v.capacity()) v.reserve(n + n / 8 + 1024);
  }

  class PairSearch {
   public:
    // level_ratio: largest over smallest radius allowed within one size level (> 1);
    // row_fraction, x_fraction: cell edge across (y, z) and along (x) the rows of cells, over
    // the level's largest diameter + margin. The defaults are the fastest measured on packs
    // with radii 1-5 mm and n(d) ~ d^-3.65; any values give the same pairs.
    explicit PairSearch(double level_ratio = 1.5, double row_fraction = 1.4,
                        double x_fraction = 0.25);

    // Bins npoints points: centre of point i at x[3i..3i+2], radius r[i] >= 0 (all finite),
    // key[i] (an integer type) equal only for images of one sphere; points 0..nsearch-1 are the
    // searchers. Everything needed is copied, so the arrays may change after the call. Throws
    // std::invalid_argument on a bad argument.
    template <typename Key>
    void build(int npoints, int nsearch, const double *x, const double *r, const Key *key,
               double margin)
    {
      bin(npoints, nsearch, x, r, margin);
      for (int s = 0; s < npoints; s++) this->key[s] = key[index[s]];
    }

    // Calls visit(i, j, rsq, key_j) once for every pair within r_i + r_j + margin, tested as
    // rsq < (r_i + r_j + margin)^2, whose larger sphere i is a searcher (i, j: indices given to
    // build; rsq = dx*dx + dy*dy + dz*dz with dx = x_i - x_j; key_j: j's key, at hand here
    // where reading it by j would cost a cache miss). The pairs of one searcher are visited one
    // after the other, searcher by searcher in binned order. Returns the number of candidates
    // tested (points in the rows of cells searched).
    template <typename Visit> long long for_each_pair(Visit visit) const;

    // for_each_pair with the searchers in the order of their indices: the pairs come sorted by
    // the reporting index, each searcher's in the same order as for_each_pair gives them
    template <typename Visit> long long for_each_pair_by_index(Visit visit) const;

    // the same, less pairs to leave out (e.g. bonded spheres): points 0..nlisted-1 have lists
    // (an empty one too), partners(i, count) sets count and returns a pointer to the count keys
    // (integers) of point i's partners. A pair is left out if the list of its reporting point
    // holds the other's key or, when the reporting point has no list, the other's list holds
    // its key. partners is called once for each searcher with a list, as the searchers come in
    // index order (a stream; a copy into binned order was a scatter), and once for each
    // candidate of a searcher without one: it must be cheap and give the same list each time.
    template <typename Visit, typename Partners>
    long long for_each_pair_by_index(Visit visit, int nlisted, Partners partners) const;

    int levels() const { return (int) level.size(); }

    // bytes held by the search's arrays (their capacity)
    double memory_usage() const;

   private:
    // one size level: a grid over the bounding box of its points
    struct Level {
      double lo[3], inv_h[3], last[3];    // last: highest cell coordinate
      double rmax;                        // largest radius
      int n[3];
      int first_cell, first_point, end_point;
    };

    static const int BLOCK = 4;    // candidates tested together, two at a time
    // two doubles in one register (GCC's vector extensions, any target: the compiler did not
    // vectorise the scalar tests), their comparison, and the BLOCK offsets of a block's hits
    typedef double Double2 __attribute__((vector_size(2 * sizeof(double))));
    typedef long long Mask2 __attribute__((vector_size(2 * sizeof(long long))));
    typedef int Offsets __attribute__((vector_size(BLOCK * sizeof(int))));
    // for each mask of BLOCK bits: the offsets of its set bits, in order, then their count
    static const int BLOCK_HITS[1 << BLOCK][BLOCK + 1];
    static_assert(BLOCK == 4, "BLOCK_HITS in bondgran_cells.cpp is written out for BLOCK 4");
    static const int HITS = 64;    // hits collected before they are visited

    double level_ratio, row_fraction, x_fraction, margin;
    double slack;    // more than the round-off of a search box bound at these coordinates
    int nsearch;
    std::vector<Level> level;
    // binned points, level by level, cell by cell; padded by BLOCK - 1 for the last block
    std::vector<double> x, y, z, r;
    std::vector<int> index;              // index given to build of each binned point
    std::vector<int> slot;               // binned position of each index given to build
    std::vector<long long> key;          // key of each binned point
    std::vector<int> cell_start;         // first binned point of each cell, all levels

    // the pairs within each level, by reporting point: the partners of binned point a are
    // own_partner[own_first[a] .. own_first[a + 1] - 1]
    mutable std::vector<int> own_found, own_first, own_partner;

    void bin(int npoints, int nsearch, const double *x, const double *r, double margin);
    long long own_pairs(const Level &g) const;
    long long all_own_pairs() const;
    template <typename Visit, typename LeftOut>
    long long visit_searcher(int a, int big, Visit &visit, LeftOut left_out) const;
    template <bool half, typename Hits>
    long long scan(int a, const Level &g, double reach, Hits hits) const;

    // true iff binned point a comes after binned point b in the reporting order; free of
    // branches, since within a size level the outcome is a coin toss
    bool larger(int a, int b) const
    {
      return (r[a] > r[b]) |
          ((r[a] == r[b]) &
           ((key[a] > key[b]) |
            ((key[a] == key[b]) &
             ((z[a] > z[b]) |
              ((z[a] == z[b]) & ((y[a] > y[b]) | ((y[a] == y[b]) & (x[a] > x[b]))))))));
    }

    // cell coordinate of position v along d in level g, clamped to the grid (free of branches;
    // truncation is floor for the clamped value, and cheaper than std::floor before SSE4.1)
    static int cell_of(const Level &g, int d, double v)
    {
      const double c = (v - g.lo[d]) * g.inv_h[d];
      return (int) std::min(std::max(c, 0.0), g.last[d]);
    }
  };

  // the pairs of binned point a of level big: its own level's, then those with each smaller
  // level, less those of candidates b with left_out(b)
  template <typename Visit, typename LeftOut>
  long long PairSearch::visit_searcher(int a, int big, Visit &visit, LeftOut left_out) const
  {
    long long tested = 0;
    const double px = x[a], py = y[a], pz = z[a];
    auto emit = [&](int b) {
      const double dx = px - x[b], dy = py - y[b], dz = pz - z[b];
      visit(index[a], index[b], dx * dx + dy * dy + dz * dz, key[b]);
    };
    // the left out dropped without a branch each (most pairs within reach are bonded), then the
    // rest visited; a's own-level pairs are a's alone, so they are kept in place
    int kept = own_first[a];
    for (int m = own_first[a]; m < own_first[a + 1]; m++) {
      const int b = own_partner[m];
      own_partner[kept] = b;
      kept += !left_out(b);
    }
    for (int m = own_first[a]; m < kept; m++) emit(own_partner[m]);
    for (int l = big - 1; l >= 0; l--) {
      const Level &small = level[l];
      if (small.end_point == small.first_point) continue;
      // a sphere of level l that touches is at most R_l big
      const double reach = (r[a] + small.rmax + margin) * (1.0 + 1e-12) + slack;
      tested += scan<false>(a, small, reach, [&](int *hit, int nhit) {
        int nkeep = 0;
        for (int k = 0; k < nhit; k++) {
          hit[nkeep] = hit[k];
          nkeep += !left_out(hit[k]);
        }
        for (int k = 0; k < nkeep; k++) emit(hit[k]);
      });
    }
    return tested;
  }

  template <typename Visit> long long PairSearch::for_each_pair(Visit visit) const
  {
    long long tested = all_own_pairs();
    for (int big = 0; big < (int) level.size(); big++)
      for (int a = level[big].first_point; a < level[big].end_point; a++)
        if (index[a] < nsearch) tested += visit_searcher(a, big, visit, [](int) { return false; });
    return tested;
  }

  template <typename Visit> long long PairSearch::for_each_pair_by_index(Visit visit) const
  {
    return for_each_pair_by_index(visit, 0, [](int, int &count) {
      count = 0;
      return (const int *) nullptr;
    });
  }

  template <typename Visit, typename Partners>
  long long PairSearch::for_each_pair_by_index(Visit visit, int nlisted, Partners partners) const
  {
    long long tested = all_own_pairs();
    const long long *keys_of = key.data();
    const int *index_of = index.data();
    for (int i = 0; i < nsearch; i++) {
      const int a = slot[i];
      int big = 0;
      while (a >= level[big].end_point) big++;
      const bool has_list = i < nlisted;
      int count = 0;
      decltype(partners(i, count)) keys = nullptr;
      if (has_list) keys = partners(i, count);
      typedef typename std::remove_cv<typename std::remove_pointer<decltype(keys)>::type>::type
          PartnerKey;
      const long long key_a = keys_of[a];
      // captured by value: the test runs for every pair within reach
      tested += visit_searcher(a, big, visit, [=, &partners](int b) {
        int found = 0;
        if (has_list) {
          // in the lists' own type (LAMMPS's tagint, 32 bits in the default smallbig build),
          // a loop the compiler vectorises; the large spheres' lists (up to 40 partners in the
          // reference pack) take most of the tests. A key that type cannot hold is on no list.
          const PartnerKey key_b = (PartnerKey) keys_of[b];
          if ((long long) key_b == keys_of[b])
            for (int m = 0; m < count; m++) found |= keys[m] == key_b;
        } else if (index_of[b] < nlisted) {    // a has no list: b's, if b has one
          int theirs = 0;
          const auto *their_keys = partners(index_of[b], theirs);
          for (int m = 0; m < theirs; m++) found |= their_keys[m] == key_a;
        }
        return found;
      });
    }
    return tested;
  }

  // Calls hits(hit, nhit) with the points of level g within r_a + r_b + margin of binned point
  // a, in binned order, in batches; half: only the points after a in binned order. The search
  // box reaches reach (more than r_a + the largest r_b + margin, widened by more than the
  // round-off of its bounds, so no pair at the cut-off is missed). Returns the number of
  // candidates tested.
  template <bool half, typename Hits>
  long long PairSearch::scan(int a, const Level &g, double reach, Hits hits) const
  {
    const double *xs = x.data(), *ys = y.data(), *zs = z.data(), *rs = r.data();
    const double px = xs[a], py = ys[a], pz = zs[a], pr = rs[a];
    const int x0 = cell_of(g, 0, px - reach), x1 = cell_of(g, 0, px + reach) + 1;
    const int y0 = cell_of(g, 1, py - reach), y1 = cell_of(g, 1, py + reach);
    const int z0 = cell_of(g, 2, pz - reach), z1 = cell_of(g, 2, pz + reach);
    // a's own row: the rows before it hold only points before a
    const int za = half ? cell_of(g, 2, pz) : z0, ya = half ? cell_of(g, 1, py) : y0;
    long long tested = 0;
    int hit[HITS], nhit = 0;
    for (int cz = za; cz <= z1; cz++)
      for (int cy = cz == za ? ya : y0; cy <= y1; cy++) {
        // a row of cells along x is one contiguous run of points
        const int *row = &cell_start[g.first_cell + (cz * g.n[1] + cy) * g.n[0]];
        const int begin = half && cz == za && cy == ya ? a + 1 : row[x0], end = row[x1];
        tested += std::max(end - begin, 0);
        // most candidates are out of reach: the hits are collected without a branch each;
        // the mask drops what the last block reads past the row
        for (int b = begin; b < end; b += BLOCK) {
          int within = 0;    // bit k: candidate b + k is within reach
          for (int k = 0; k < BLOCK; k += 2) {
            Double2 xb, yb, zb, rb;
            std::memcpy(&xb, xs + b + k, sizeof(Double2));
            std::memcpy(&yb, ys + b + k, sizeof(Double2));
            std::memcpy(&zb, zs + b + k, sizeof(Double2));
            std::memcpy(&rb, rs + b + k, sizeof(Double2));
            const Double2 dx = px - xb, dy = py - yb, dz = pz - zb, cut = pr + rb + margin;
            const Mask2 in = dx * dx + dy * dy + dz * dz < cut * cut;
            within |= (int) (in[0] & (1 << k)) | (int) (in[1] & (2 << k));
          }
          within &= end - b >= BLOCK ? (1 << BLOCK) - 1 : (1 << (end - b)) - 1;
          Offsets offsets;    // the hits of the block, packed, in one store
          std::memcpy(&offsets, BLOCK_HITS[within], sizeof(Offsets));
          offsets += b;
          std::memcpy(hit + nhit, &offsets, sizeof(Offsets));
          nhit += BLOCK_HITS[within][BLOCK];
          if (nhit > HITS - BLOCK) {
            hits(hit, nhit);
            nhit = 0;
          }
        }
      }
    hits(hit, nhit);
    return tested;
  }

}    // namespace BondgranCells
}    // namespace LAMMPS_NS

#endif
