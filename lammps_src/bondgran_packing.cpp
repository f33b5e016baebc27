/* bondgran: dense random pack of prescribed spheres in a cube or a cylinder. See
   bondgran_packing.h. */

#include "bondgran_packing.h"

#include "bondgran_cells.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::BondgranPacking;

namespace {

// over-relaxation of the projection: none for the first sweeps and little while the random
// start untangles, which keeps the structure compact and rich in contacts (1.95 from the start
// leaves more than twice as many loose spheres), then close to the limit of 2, which converges
// about ten times faster than 1
const int PLAIN_SWEEPS = 50;
const double OMEGA_START = 1.7, OMEGA = 1.95;
// the start ends when the mean overlap per sphere is below this fraction of the mean radius
const double START_OVERLAP = 0.01;
// a list serves at least this many sweeps: rebuilding after every sweep of the start would
// cost more than the few overlaps it misses for a few sweeps
const int LIST_SWEEPS = 5;
// the overlap removal has failed if the largest overlap has not halved in this many sweeps
const int STALL_SWEEPS = 5000;
// nearest non-touching neighbours (or walls) tried as supports of a loose sphere
const int SUPPORTS = 10;

// uniform double in [0, 1) from the top 53 bits: the same numbers from every standard library
double uniform(std::mt19937_64 &rng)
{
  return (double) (rng() >> 11) * (1.0 / 9007199254740992.0);
}

// a sphere a loose sphere may touch: another sphere (centre c, contact distance D) or a wall
// (the centre's coordinate `axis` equal to w)
struct Support {
  bool wall;
  double c[3], D;
  int axis;
  double w;
  double gap;
};

class Packer {
 public:
  Packer(int n, const double *radius, const Region &region, double tolerance);
  void place(std::uint64_t seed);
  void relax(const std::function<void(double)> &progress);
  int settle();
  double max_overlap();
  void write(double *out) const;

  long long sweeps;
  int builds;

 private:
  int n;
  Region reg;
  double side, tol, skin, mean_radius;    // side: the longest edge of the region's box
  int u, v;                            // a cylinder's two radial axes (its axis is reg.axis)
  std::vector<double> x, r, xb;
  std::vector<int> id;                 // index given to pack() of each sphere
  // a pair of the list: contact distance, and the larger sphere's share of a push (the
  // smaller sphere's share of the volume)
  struct Pair {
    int i, j;
    double cut, share;
  };
  std::vector<Pair> pairs;
  BondgranCells::PairSearch search;

  void renumber();
  void build_list();
  double sweep(double omega, double &sum);
  bool list_stale() const;
  // the highest centre coordinate of sphere i along d
  double hi(int i, int d) const { return reg.extent[d] - r[i]; }
  // the point q moved to the nearest place where sphere i lies inside the region
  void clamp(int i, double *q) const
  {
    for (int d = 0; d < 3; d++) q[d] = std::min(std::max(q[d], r[i]), hi(i, d));
    if (reg.axis < 0) return;
    const double du = q[u] - 0.5 * reg.extent[u], dv = q[v] - 0.5 * reg.extent[v];
    const double rho = std::sqrt(du * du + dv * dv), room = 0.5 * reg.extent[u] - r[i];
    if (rho > room) {
      q[u] = 0.5 * reg.extent[u] + du * (room / rho);
      q[v] = 0.5 * reg.extent[v] + dv * (room / rho);
    }
  }
  // whether sphere i at q lies inside the region, give or take slack
  bool fits(int i, const double *q, double slack) const
  {
    for (int d = 0; d < 3; d++)
      if (q[d] < r[i] - slack || q[d] > hi(i, d) + slack) return false;
    if (reg.axis < 0) return true;
    const double du = q[u] - 0.5 * reg.extent[u], dv = q[v] - 0.5 * reg.extent[v];
    const double room = 0.5 * reg.extent[u] - r[i] + slack;
    return du * du + dv * dv <= room * room;
  }
  void inside(int i) { clamp(i, &x[3 * i]); }
  int touch_three(const Support *s, double q[2][3]) const;
};

Packer::Packer(int n_, const double *radius, const Region &region, double tolerance) :
    sweeps(0), builds(0), n(n_), reg(region), tol(tolerance), skin(0.0), mean_radius(0.0),
    u((region.axis + 1) % 3), v((region.axis + 2) % 3), x(3 * n_), r(radius, radius + n_),
    id(n_)
{
  side = std::max(reg.extent[0], std::max(reg.extent[1], reg.extent[2]));
  for (int i = 0; i < n; i++) {
    id[i] = i;
    mean_radius += r[i] / n;
  }
  // a list margin of a fifth of a typical sphere: rebuilt every few sweeps while the spheres
  // move far, rarely once the overlaps are small
  skin = 0.2 * mean_radius;
}

// centres uniformly at random with every sphere inside the region (in a cylinder: points of
// its box drawn until one fits; a box takes the first)
void Packer::place(std::uint64_t seed)
{
  std::mt19937_64 rng(seed);
  for (int i = 0; i < n; i++) do {
      for (int d = 0; d < 3; d++) x[3 * i + d] = r[i] + uniform(rng) * (hi(i, d) - r[i]);
    } while (reg.axis >= 0 && !fits(i, &x[3 * i], 0.0));
}

// spheres in the order of cells of about a diameter, so that list entries and sweeps touch
// memory in order (counting sort: stable, the same order everywhere)
void Packer::renumber()
{
  // at most about two cells per sphere (integer cube root: the order must not depend on libm)
  int nc = 1;
  while ((long long) (nc + 1) * (nc + 1) * (nc + 1) <= 2LL * n &&
         nc + 1 <= side / (2.0 * mean_radius))
    nc++;
  const double inv = nc / side;
  std::vector<int> cell(n), start(nc * nc * nc + 1, 0);
  for (int i = 0; i < n; i++) {
    int c[3];
    for (int d = 0; d < 3; d++) c[d] = std::min(nc - 1, (int) (x[3 * i + d] * inv));
    cell[i] = (c[2] * nc + c[1]) * nc + c[0];
    start[cell[i] + 1]++;
  }
  for (int c = 0; c < nc * nc * nc; c++) start[c + 1] += start[c];
  std::vector<double> x2(3 * n), r2(n);
  std::vector<int> id2(n);
  for (int i = 0; i < n; i++) {
    const int k = start[cell[i]]++;
    for (int d = 0; d < 3; d++) x2[3 * k + d] = x[3 * i + d];
    r2[k] = r[i];
    id2[k] = id[i];
  }
  x.swap(x2);
  r.swap(r2);
  id.swap(id2);
}

// pairs closer than r_i + r_j + skin
void Packer::build_list()
{
  renumber();
  std::vector<int> key(n);
  for (int i = 0; i < n; i++) key[i] = i;
  search.build(n, n, x.data(), r.data(), key.data(), skin);
  std::vector<double> volume(n);
  for (int i = 0; i < n; i++) volume[i] = r[i] * r[i] * r[i];
  pairs.clear();
  search.for_each_pair([&](int i, int j, double, long long) {
    const Pair p = {i, j, r[i] + r[j], volume[j] / (volume[i] + volume[j])};
    pairs.push_back(p);
  });
  xb = x;
  builds++;
}

// a pair not in the list may overlap once two spheres have each moved skin / 2
bool Packer::list_stale() const
{
  const double limit = 0.25 * skin * skin;
  for (int k = 0; k < 3 * n; k += 3) {
    const double dx = x[k] - xb[k], dy = x[k + 1] - xb[k + 1], dz = x[k + 2] - xb[k + 2];
    if (dx * dx + dy * dy + dz * dz > limit) return true;
  }
  return false;
}

// one Gauss-Seidel sweep of projections over-relaxed by omega; returns the largest overlap met
// and adds the overlaps met to sum
double Packer::sweep(double omega, double &sum)
{
  double largest = 0.0;
  for (const Pair &p : pairs) {
    const int i = p.i, j = p.j;
    double *a = &x[3 * i], *b = &x[3 * j];
    const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    const double rsq = dx * dx + dy * dy + dz * dz;
    if (rsq >= p.cut * p.cut) continue;
    const double dist = std::sqrt(rsq), overlap = p.cut - dist;
    largest = std::max(largest, overlap);
    sum += overlap;
    if (dist > 0.0) {
      const double f = omega * overlap / dist, fi = f * p.share, fj = f - fi;
      a[0] += fi * dx;
      a[1] += fi * dy;
      a[2] += fi * dz;
      b[0] -= fj * dx;
      b[1] -= fj * dy;
      b[2] -= fj * dz;
    } else {    // coincident centres: apart along x
      a[0] += omega * overlap * p.share;
      b[0] -= omega * overlap * (1.0 - p.share);
    }
    // the walls are projected at once too, so that a push never leaves a sphere outside
    inside(i);
    inside(j);
  }
  sweeps++;
  return largest;
}

// sweeps until no overlap exceeds the tolerance, checked exactly at the end
void Packer::relax(const std::function<void(double)> &progress)
{
  // later pushes of a sweep can deepen overlaps met earlier in it, so the sweeps aim at a
  // quarter of the tolerance, and an exact search decides
  const double target = 0.25 * tol;
  build_list();
  double first = -1.0, best = -1.0, reported = 0.0, omega = OMEGA_START;
  long long last_halving = sweeps, built = sweeps;
  for (;;) {
    if (sweeps - built >= LIST_SWEEPS && list_stale()) {
      build_list();
      built = sweeps;
    }
    double sum = 0.0;
    const double largest = sweep(sweeps < PLAIN_SWEEPS ? 1.0 : omega, sum);
    if (sum < START_OVERLAP * mean_radius * n) omega = OMEGA;
    if (first < 0.0) first = best = std::max(largest, 2.0 * target);
    if (largest <= target) {
      if (max_overlap() <= tol) break;
      build_list();
      built = sweeps;
    }
    if (largest < 0.5 * best) {
      best = largest;
      last_halving = sweeps;
    }
    if (sweeps - last_halving > STALL_SWEEPS) {
      char message[200];
      snprintf(message, sizeof(message), "BondgranPacking::pack: the largest overlap, %.3g, "
               "no longer decreases after %lld sweeps; the solid fraction is too high for "
               "these spheres", largest, sweeps);
      throw std::runtime_error(message);
    }
    // the largest overlap falls about geometrically: the fraction done is its logarithm's
    if (progress && largest > 0.0) {
      const double done = 0.9 * std::log(first / largest) / std::log(first / target);
      if (done > reported + 0.01) {
        reported = std::min(done, 0.9);
        progress(reported);
      }
    }
  }
}

// the positions touching all three supports s; returns how many there are (0, 1 or 2)
int Packer::touch_three(const Support *s, double q[2][3]) const
{
  const Support *wall[3], *ball[3];
  int nwall = 0, nball = 0;
  for (int t = 0; t < 3; t++) (s[t].wall ? wall[nwall++] : ball[nball++]) = &s[t];
  for (int a = 0; a < nwall; a++)
    for (int b = a + 1; b < nwall; b++)
      if (wall[a]->axis == wall[b]->axis) return 0;

  if (nwall == 3) {    // a corner
    for (int t = 0; t < 3; t++) q[0][wall[t]->axis] = wall[t]->w;
    return 1;
  }
  if (nwall == 2) {    // a line crossing a sphere
    const int a0 = wall[0]->axis, a1 = wall[1]->axis, t = 3 - a0 - a1;
    const double e0 = wall[0]->w - ball[0]->c[a0], e1 = wall[1]->w - ball[0]->c[a1];
    const double hsq = ball[0]->D * ball[0]->D - e0 * e0 - e1 * e1;
    if (hsq < 0.0) return 0;
    const double h = std::sqrt(hsq);
    for (int k = 0; k < 2; k++) {
      q[k][a0] = wall[0]->w;
      q[k][a1] = wall[1]->w;
      q[k][t] = ball[0]->c[t] + (k ? -h : h);
    }
    return 2;
  }
  if (nwall == 1) {    // two circles in the plane of the wall
    const int a = wall[0]->axis, u = (a + 1) % 3, v = (a + 2) % 3;
    double rsq[2];
    for (int k = 0; k < 2; k++) {
      const double e = wall[0]->w - ball[k]->c[a];
      rsq[k] = ball[k]->D * ball[k]->D - e * e;
      if (rsq[k] < 0.0) return 0;
    }
    const double du = ball[1]->c[u] - ball[0]->c[u], dv = ball[1]->c[v] - ball[0]->c[v];
    const double dsq = du * du + dv * dv;
    if (dsq == 0.0) return 0;
    const double d = std::sqrt(dsq), along = (rsq[0] - rsq[1] + dsq) / (2.0 * d);
    const double hsq = rsq[0] - along * along;
    if (hsq < 0.0) return 0;
    const double h = std::sqrt(hsq), eu = du / d, ev = dv / d;
    for (int k = 0; k < 2; k++) {
      const double side_h = k ? -h : h;
      q[k][a] = wall[0]->w;
      q[k][u] = ball[0]->c[u] + along * eu - side_h * ev;
      q[k][v] = ball[0]->c[v] + along * ev + side_h * eu;
    }
    return 2;
  }
  // three spheres: trilateration in the frame of their centres (C at ci, cj in it)
  const double *A = ball[0]->c, *B = ball[1]->c, *C = ball[2]->c;
  double ex[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]};
  const double d = std::sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]);
  if (d == 0.0) return 0;
  for (int t = 0; t < 3; t++) ex[t] /= d;
  const double ac[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
  const double ci = ex[0] * ac[0] + ex[1] * ac[1] + ex[2] * ac[2];
  double ey[3] = {ac[0] - ci * ex[0], ac[1] - ci * ex[1], ac[2] - ci * ex[2]};
  const double cj = std::sqrt(ey[0] * ey[0] + ey[1] * ey[1] + ey[2] * ey[2]);
  if (cj == 0.0) return 0;
  for (int t = 0; t < 3; t++) ey[t] /= cj;
  const double ez[3] = {ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2],
                        ex[0] * ey[1] - ex[1] * ey[0]};
  const double Da = ball[0]->D, Db = ball[1]->D, Dc = ball[2]->D;
  const double px = (Da * Da - Db * Db + d * d) / (2.0 * d);
  const double py = (Da * Da - Dc * Dc + ci * ci + cj * cj) / (2.0 * cj) - ci * px / cj;
  const double pzsq = Da * Da - px * px - py * py;
  if (pzsq < 0.0) return 0;
  const double pz = std::sqrt(pzsq);
  for (int k = 0; k < 2; k++)
    for (int t = 0; t < 3; t++) q[k][t] = A[t] + px * ex[t] + py * ey[t] + (k ? -pz : pz) * ez[t];
  return 2;
}

// moves each sphere with fewer than three contacts to the nearest position within half a mean
// radius that keeps its contacts, touches three neighbours or walls and overlaps nothing;
// returns the number of spheres moved
int Packer::settle()
{
  // neighbours within a mean radius: two spheres that move at most half of it each cannot
  // come to overlap unless they are in each other's list
  const double margin = mean_radius, reach = 0.5 * margin;
  const double contact = tol, slack = 1e-3 * tol;
  std::vector<int> key(n), start(n + 1, 0), a, b;
  for (int i = 0; i < n; i++) key[i] = i;
  search.build(n, n, x.data(), r.data(), key.data(), margin);
  search.for_each_pair([&](int i, int j, double, long long) {
    a.push_back(i);
    b.push_back(j);
    start[i + 1]++;
    start[j + 1]++;
  });
  builds++;
  for (int i = 0; i < n; i++) start[i + 1] += start[i];
  std::vector<int> neigh(start[n]), fill(start.begin(), start.end() - 1);
  for (size_t k = 0; k < a.size(); k++) {
    neigh[fill[a[k]]++] = b[k];
    neigh[fill[b[k]]++] = a[k];
  }

  std::vector<Support> touching, loose;
  int moved = 0;
  for (int i = 0; i < n; i++) {
    const double *xi = &x[3 * i];
    touching.clear();
    loose.clear();
    for (int p = start[i]; p < start[i + 1]; p++) {
      const int k = neigh[p];
      Support s;
      s.wall = false;
      for (int d = 0; d < 3; d++) s.c[d] = x[3 * k + d];
      s.D = r[i] + r[k];
      const double dx = xi[0] - s.c[0], dy = xi[1] - s.c[1], dz = xi[2] - s.c[2];
      s.gap = std::sqrt(dx * dx + dy * dy + dz * dz) - s.D;
      (s.gap <= contact ? touching : loose).push_back(s);
    }
    // the flat walls (a cylinder's curved wall counts as a contact but is no support: the
    // placement knows planes and spheres; a sphere touching it keeps its place if loose)
    for (int d = 0; d < 3; d++) {
      if (reg.axis >= 0 && d != reg.axis) continue;
      for (int high = 0; high < 2; high++) {
        Support s;
        s.wall = true;
        s.axis = d;
        s.w = high ? hi(i, d) : r[i];
        s.gap = std::fabs(xi[d] - s.w);
        if (s.gap <= contact) touching.push_back(s);
        else if (s.gap < 2.0 * reach) loose.push_back(s);
      }
    }
    bool curved = false;
    if (reg.axis >= 0) {
      const double du = xi[u] - 0.5 * reg.extent[u], dv = xi[v] - 0.5 * reg.extent[v];
      curved = 0.5 * reg.extent[u] - r[i] - std::sqrt(du * du + dv * dv) <= contact;
    }
    const int ntouch = (int) touching.size();
    if (ntouch + curved >= 3 || curved) continue;

    // the nearest loose supports; ties by the order above, so the choice is the same everywhere
    std::stable_sort(loose.begin(), loose.end(),
                     [](const Support &s, const Support &t) { return s.gap < t.gap; });
    if ((int) loose.size() > SUPPORTS) loose.resize(SUPPORTS);
    std::vector<Support> all(touching);
    all.insert(all.end(), loose.begin(), loose.end());
    const int nall = (int) all.size();

    double best[3], bestsq = reach * reach;
    bool found = false;
    auto consider = [&](int s0, int s1, int s2) {
      const Support trio[3] = {all[s0], all[s1], all[s2]};
      double q[2][3];
      const int nq = touch_three(trio, q);
      for (int k = 0; k < nq; k++) {
        const double dx = q[k][0] - xi[0], dy = q[k][1] - xi[1], dz = q[k][2] - xi[2];
        const double dsq = dx * dx + dy * dy + dz * dz;
        if (dsq >= bestsq) continue;
        bool free = fits(i, q[k], slack);
        for (int p = start[i]; p < start[i + 1] && free; p++) {
          const int m = neigh[p];
          const double ex = q[k][0] - x[3 * m], ey = q[k][1] - x[3 * m + 1],
                       ez = q[k][2] - x[3 * m + 2], D = r[i] + r[m] - slack;
          free = ex * ex + ey * ey + ez * ez >= D * D;
        }
        if (!free) continue;
        bestsq = dsq;
        for (int d = 0; d < 3; d++) best[d] = q[k][d];
        found = true;
      }
    };
    // every trio that contains the present contacts
    if (ntouch == 2)
      for (int c = 2; c < nall; c++) consider(0, 1, c);
    else if (ntouch == 1)
      for (int s1 = 1; s1 < nall; s1++)
        for (int s2 = s1 + 1; s2 < nall; s2++) consider(0, s1, s2);
    else
      for (int s0 = 0; s0 < nall; s0++)
        for (int s1 = s0 + 1; s1 < nall; s1++)
          for (int s2 = s1 + 1; s2 < nall; s2++) consider(s0, s1, s2);
    if (!found) continue;
    clamp(i, best);
    for (int d = 0; d < 3; d++) x[3 * i + d] = best[d];
    moved++;
  }
  return moved;
}

// the largest overlap of two spheres, from an exact pair search
double Packer::max_overlap()
{
  std::vector<int> key(n);
  for (int i = 0; i < n; i++) key[i] = i;
  search.build(n, n, x.data(), r.data(), key.data(), 0.0);
  double largest = 0.0;
  search.for_each_pair([&](int i, int j, double rsq, long long) {
    largest = std::max(largest, r[i] + r[j] - std::sqrt(rsq));
  });
  builds++;
  return largest;
}

void Packer::write(double *out) const
{
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) out[3 * id[i] + d] = x[3 * i + d];
}

}    // namespace

Stats BondgranPacking::pack(int n, const double *radius, double side, std::uint64_t seed,
                            double tolerance, double *x,
                            const std::function<void(double)> &progress)
{
  Region cube;
  for (int d = 0; d < 3; d++) cube.extent[d] = side;
  cube.axis = -1;
  return pack(n, radius, cube, seed, tolerance, x, progress);
}

Stats BondgranPacking::pack(int n, const double *radius, const Region &region,
                            std::uint64_t seed, double tolerance, double *x,
                            const std::function<void(double)> &progress)
{
  const double *L = region.extent;
  bool finite = true;
  for (int d = 0; d < 3; d++) finite = finite && L[d] > 0.0 && std::isfinite(L[d]);
  if (n < 0 || n > (1 << 28) || !finite || !(tolerance > 0.0) || !std::isfinite(tolerance) ||
      region.axis < -1 || region.axis > 2)
    throw std::invalid_argument("BondgranPacking::pack: needs 0 <= n <= 2^28, finite extents > 0, "
                                "a finite tolerance > 0 and a cylinder axis of -1 (none), 0, 1 "
                                "or 2");
  const int u = (region.axis + 1) % 3, v = (region.axis + 2) % 3;
  if (region.axis >= 0 && L[u] != L[v])
    throw std::invalid_argument("BondgranPacking::pack: a cylinder's box must be as wide as it "
                                "is deep (its diameter) across its axis");
  double smallest = std::min(L[0], std::min(L[1], L[2])), volume = 0.0;
  for (int i = 0; i < n; i++) {
    if (!(radius[i] > 0.0) || !(2.0 * radius[i] <= smallest)) {
      char message[200];
      snprintf(message, sizeof(message), "BondgranPacking::pack: radius %d = %.6g is not in "
               "(0, %.6g], half the region's smallest extent", i, radius[i], 0.5 * smallest);
      throw std::invalid_argument(message);
    }
    volume += 4.18879020478639098 * radius[i] * radius[i] * radius[i];    // 4 pi / 3 r^3
  }
  const double room = region.axis < 0 ? L[0] * L[1] * L[2]
                                      : 0.785398163397448310 * L[u] * L[v] * L[region.axis];
  if (volume >= room)
    throw std::invalid_argument("BondgranPacking::pack: the spheres hold more than the region");

  Stats stats;
  Packer packer(n, radius, region, tolerance);
  packer.place(seed);
  stats.rattlers = 0;
  if (n > 1) {
    packer.relax(progress);
    stats.rattlers = packer.settle();
  }
  stats.max_overlap = n > 1 ? packer.max_overlap() : 0.0;
  stats.sweeps = packer.sweeps;
  stats.list_builds = packer.builds;
  packer.write(x);
  if (progress) progress(1.0);
  return stats;
}
