/* bondgran: the contact list and the near list of a contact style. See bondgran_contacts.h. */

#include "bondgran_contacts.h"

#include "atom.h"
#include "force.h"
#include "lammps.h"
#include "neighbor.h"

#include <algorithm>

using namespace LAMMPS_NS;

// the margin of the near list, as a fraction of the neighbour skin (pick_near)
static constexpr double NEAR_SKIN = 0.25;

/* With newton_pair on a pair is found once over all ranks, from its larger sphere, by the rank
   that owns it (LARGER), or found by every rank that has one of its atoms and kept by the rank
   that owns its atom of the smaller ID (SMALLER_ID); with it off every rank keeps the pairs of
   its own atoms with ghosts. */

void BondgranContacts::build(LAMMPS *lmp, bool exclude_bonded, Holder holder)
{
  Atom *atom = lmp->atom;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  int **nspecial = atom->nspecial;
  tagint **special = atom->special;
  const tagint *tag = atom->tag;
  const bool newton = lmp->force->newton_pair;
  const int nsearch = newton && holder == LARGER ? nlocal : nall;
  search.build(nall, nsearch, atom->x[0], atom->radius, atom->tag, lmp->neighbor->skin);
  // The searchers are visited in atom order, so the pairs come sorted by their first atom, as
  // the force loop walks them: kept as they come, with no sort (which needed them twice), the
  // first atom as a 1-byte step (5 bytes a contact, against 8 for (i, j), which took the run
  // of 10^6 spheres over 1 kB a sphere). One flat loop over the pairs: a loop per atom over its
  // few partners took 2.7x as long (10^5 spheres, bench.in, lists never rebuilt).
  contacts.clear();
  near_valid = false;
  const bool by_id = newton && holder == SMALLER_ID;
  auto add = [&](int i, int j, double, long long) {
    if (by_id ? (tag[i] < tag[j] ? i : j) < nlocal : i < nlocal || j < nlocal)
      contacts.add(i, j);    // not two ghosts
  };
  // the owned atoms' special 1-2 lists (their intact bonds) leave the bonded pairs out
  if (exclude_bonded)
    search.for_each_pair_by_index(add, nlocal, [&](int i, int &count) {
      count = nspecial[i][0];
      return (const tagint *) special[i];
    });
  else
    search.for_each_pair_by_index(add);
  contacts.shrink();
  is_built = true;
}

void BondgranContacts::refresh_near(LAMMPS *lmp)
{
  if (!near_valid || near_stale(lmp)) pick_near(lmp);
}

/* The contacts within r_i + r_j + margin now, margin = NEAR_SKIN x the skin. */

void BondgranContacts::pick_near(LAMMPS *lmp)
{
  Atom *atom = lmp->atom;
  double **x = atom->x;
  double *radius = atom->radius;
  margin = NEAR_SKIN * lmp->neighbor->skin;
  // every contact is written at the next place, which moves on only for a kept one: no
  // branch on the test, which goes either way at random. The room for them grows by half when
  // the kept fill it (rarely: it keeps the capacity of the largest pick), instead of taking
  // the whole contact list's (5 bytes a contact; 10 a sphere in a crushed sample of 10^6)
  near.clear();
  std::size_t room = std::max<std::size_t>(near.partner.capacity(), 1024);
  near.partner.resize(room);
  near.advance.resize(room);
  int *j_of = near.partner.data();
  unsigned char *step_of = near.advance.data();
  std::size_t n = 0, m = 0;
  int last = -1;
  if (with_origins) origin.resize(room);
  contacts.for_each([&](int i, int j) {
    if (n == room) {
      room += room / 2;
      near.partner.resize(room);
      near.advance.resize(room);
      j_of = near.partner.data();
      step_of = near.advance.data();
      if (with_origins) origin.resize(room);
    }
    const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
    const double reach = radius[i] + radius[j] + margin;
    const bool keep = dx * dx + dy * dy + dz * dz < reach * reach;
    int step = i - last;
    if ((last < 0 || step > 255) && keep) {
      near.run_start.push_back((int) n);
      near.run_atom.push_back(i);
      step = 0;
    }
    j_of[n] = j;
    step_of[n] = (unsigned char) step;
    if (with_origins) origin[n] = (int) m;
    m++;
    n += keep;
    last = keep ? i : last;
  });
  near.partner.resize(n);
  near.advance.resize(n);
  if (with_origins) origin.resize(n);
  near.last = last;
  const int nall = atom->nlocal + atom->nghost;
  x_near.assign(x[0], x[0] + 3 * (std::size_t) nall);
  near_valid = true;
}

/* Has an atom moved far enough since pick_near to close a gap of margin with another? Two atoms
   that each moved less than margin/2 are still apart; 0.45 keeps round-off on the safe side. */

bool BondgranContacts::near_stale(LAMMPS *lmp) const
{
  Atom *atom = lmp->atom;
  const std::size_t n3 = 3 * (std::size_t) (atom->nlocal + atom->nghost);
  if (x_near.size() != n3) return true;
  const double limit = (0.45 * margin) * (0.45 * margin);
  const double *now = atom->x[0], *then = x_near.data();
  for (std::size_t k = 0; k < n3; k += 3) {
    const double dx = now[k] - then[k], dy = now[k + 1] - then[k + 1], dz = now[k + 2] - then[k + 2];
    if (dx * dx + dy * dy + dz * dz > limit) return true;
  }
  return false;
}

double BondgranContacts::memory_usage() const
{
  return search.memory_usage() + contacts.memory_usage() + near.memory_usage() +
      (double) x_near.capacity() * sizeof(double) + (double) origin.capacity() * sizeof(int);
}

void BondgranContacts::List::clear()
{
  partner.clear();    // keeps its capacity: the count changes little from build to build
  advance.clear();
  run_start.clear();
  run_atom.clear();
  last = -1;
}

void BondgranContacts::List::add(int i, int j)
{
  BondgranCells::reserve_gently(partner, partner.size() + 1);
  BondgranCells::reserve_gently(advance, advance.size() + 1);
  int step = 0;
  if (last < 0 || i - last > 255) {
    run_start.push_back((int) partner.size());
    run_atom.push_back(i);
  } else
    step = i - last;
  partner.push_back(j);
  advance.push_back((unsigned char) step);
  last = i;
}

void BondgranContacts::List::shrink()
{
  if (partner.capacity() > partner.size() + partner.size() / 4 + 1024) {
    partner.shrink_to_fit();
    advance.shrink_to_fit();
  }
}

double BondgranContacts::List::memory_usage() const
{
  return (double) (partner.capacity() + run_start.capacity() + run_atom.capacity()) * sizeof(int) +
      (double) advance.capacity();
}
