/* bondgran: repulsion-only contact between spheres. See doc/pair_bondgran_contact.md.

   Every overlapping pair without a bond gets F = k_c*A*overlap. The style keeps its own contact
   list, rebuilt whenever LAMMPS reneighbours (the skin and the rebuild decisions are LAMMPS's):
   a size-aware cell search (bondgran_cells.h) offers each sphere only what a sphere of its size
   can touch, where LAMMPS's size-binned list in this version offers every sphere the stencil of
   the largest one, and pairs with a bond (special 1-2 partners, excluded by special_bonds
   lj/coul 0 1 1) are left out as they are found. A pair whose bond breaks before the next
   build is bond_style bondgran's to treat as a contact until then. */

#include "pair_bondgran_contact.h"

#include "bondgran_law.h"
#include "bondgran_util.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <vector>

using namespace LAMMPS_NS;

// the margin of the force loop's list, as a fraction of the neighbour skin (pick_near)
static constexpr double NEAR_SKIN = 0.25;

/* contact force over distance (fpair) and energy of a pair with radius sum radsum at rsq < radsum^2 */
static inline double contact_law(double ka, double radsum, double r, double &fpair)
{
  const double overlap = radsum - r;
  fpair = BondgranLaw::force(ka, overlap) / r;
  return BondgranLaw::energy(ka, overlap);
}

PairBondgranContact::PairBondgranContact(LAMMPS *lmp) :
    Pair(lmp), kc(nullptr), maxrad(nullptr), margin(0.0), near_valid(0), built(0),
    exclude_bonded(0)
{
  single_enable = 1;
  restartinfo = 1;
  writedata = 1;
  finitecutflag = 1;    // size-aware 'neighbor multi' collections use atom2cut/radii2cut
}

PairBondgranContact::~PairBondgranContact()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(kc);
    delete[] maxrad;
  }
}

void PairBondgranContact::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(kc, n + 1, n + 1, "pair:kc");
  maxrad = new double[n + 1];
}

/* ---------------------------------------------------------------------- */

void PairBondgranContact::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (!built || neighbor->ago == 0) build_contacts();
  if (!near_valid || near_stale()) pick_near();

  using namespace BondgranUtil;
  const int tally = tally_mode(evflag, eflag_global, eflag_atom, vflag_either);
  switch (2 * tally + force->newton_pair) {
    case 0: eval<TALLY_NONE, 0>(); break;
    case 1: eval<TALLY_NONE, 1>(); break;
    case 2: eval<TALLY_ENERGY, 0>(); break;
    case 3: eval<TALLY_ENERGY, 1>(); break;
    case 4: eval<TALLY_ALL, 0>(); break;
    default: eval<TALLY_ALL, 1>(); break;
  }
  if (vflag_fdotr) virial_fdotr_compute();
}

template <int TALLY, int NEWTON_PAIR> void PairBondgranContact::eval()
{
  using namespace BondgranUtil;
  double **x = atom->x;
  double **f = atom->f;
  double *radius = atom->radius;
  int *type = atom->type;
  const int nlocal = atom->nlocal;

  double energy_sum = 0.0;    // TALLY_ENERGY: eng_vdwl, which ev_init set to 0
  near.for_each([&](int i, int j) {
    const double delx = x[i][0] - x[j][0];
    const double dely = x[i][1] - x[j][1];
    const double delz = x[i][2] - x[j][2];
    const double rsq = delx * delx + dely * dely + delz * delz;
    const double radsum = radius[i] + radius[j];
    if (rsq >= radsum * radsum) return;    // no overlap, no force: never attractive

    const double r = sqrt(rsq);
    if (r == 0.0)
      error->one(FLERR,
                 "pair bondgran/contact: atoms {} {} have coincident centres at step {}",
                 MIN(atom->tag[i], atom->tag[j]), MAX(atom->tag[i], atom->tag[j]),
                 update->ntimestep);
    const double ka = BondgranLaw::stiffness(kc[type[i]][type[j]], radius[i], radius[j]);
    double fpair;
    const double e = contact_law(ka, radsum, r, fpair);

    if (NEWTON_PAIR || i < nlocal) {
      f[i][0] += delx * fpair;
      f[i][1] += dely * fpair;
      f[i][2] += delz * fpair;
    }
    if (NEWTON_PAIR || j < nlocal) {
      f[j][0] -= delx * fpair;
      f[j][1] -= dely * fpair;
      f[j][2] -= delz * fpair;
    }
    if (TALLY == TALLY_ALL) ev_tally(i, j, nlocal, NEWTON_PAIR, e, 0.0, fpair, delx, dely, delz);
    if (TALLY == TALLY_ENERGY) tally_energy<NEWTON_PAIR>(energy_sum, e, i, j, nlocal);
  });
  if (TALLY == TALLY_ENERGY) eng_vdwl += energy_sum;
}

/* The contact list of the current local atoms. With newton_pair on a pair is found once over
   all ranks, from its larger sphere, by the rank that owns it; with it off every rank also
   keeps the pairs of its own atoms with larger ghosts. */

void PairBondgranContact::build_contacts()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  int **nspecial = atom->nspecial;
  tagint **special = atom->special;
  const int nsearch = newton_pair ? nlocal : nall;
  search.build(nall, nsearch, atom->x[0], atom->radius, atom->tag, neighbor->skin);
  // The searchers are visited in atom order, so the pairs come sorted by their first atom, as
  // the force loop walks them: kept as they come, with no sort (which needed them twice), the
  // first atom as a 1-byte step (5 bytes a contact, against 8 for (i, j), which took the run
  // of 10^6 spheres over 1 kB a sphere). One flat loop over the pairs: a loop per atom over its
  // few partners took 2.7x as long (10^5 spheres, bench.in, lists never rebuilt).
  contacts.clear();
  near_valid = 0;
  auto add = [&](int i, int j, double, long long) {
    if (i < nlocal || j < nlocal) contacts.add(i, j);    // not two ghosts (newton off)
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
  built = 1;
}

/* The contacts within r_i + r_j + margin now, margin = NEAR_SKIN x the skin. In the crush (2 mm
   skin, 10^5 spheres) the contact list holds 5 pairs a sphere and the picked list 1.2; picked
   every ~4 steps, the two loops cost 22 % of the step against 32 % for the force loop over
   the whole list. */

void PairBondgranContact::pick_near()
{
  double **x = atom->x;
  double *radius = atom->radius;
  margin = NEAR_SKIN * neighbor->skin;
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
  std::size_t n = 0;
  int last = -1;
  contacts.for_each([&](int i, int j) {
    if (n == room) {
      room += room / 2;
      near.partner.resize(room);
      near.advance.resize(room);
      j_of = near.partner.data();
      step_of = near.advance.data();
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
    n += keep;
    last = keep ? i : last;
  });
  near.partner.resize(n);
  near.advance.resize(n);
  near.last = last;
  const int nall = atom->nlocal + atom->nghost;
  x_near.assign(x[0], x[0] + 3 * (std::size_t) nall);
  near_valid = 1;
}

/* Has an atom moved far enough since pick_near to close a gap of margin with another? Two atoms
   that each moved less than margin/2 are still apart; 0.45 keeps round-off on the safe side. */

bool PairBondgranContact::near_stale() const
{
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

void PairBondgranContact::ContactList::clear()
{
  partner.clear();    // keeps its capacity: the count changes little from build to build
  advance.clear();
  run_start.clear();
  run_atom.clear();
  last = -1;
}

void PairBondgranContact::ContactList::add(int i, int j)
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

void PairBondgranContact::ContactList::shrink()
{
  if (partner.capacity() > partner.size() + partner.size() / 4 + 1024) {
    partner.shrink_to_fit();
    advance.shrink_to_fit();
  }
}

double PairBondgranContact::ContactList::memory_usage() const
{
  return (double) (partner.capacity() + run_start.capacity() + run_atom.capacity()) * sizeof(int) +
      (double) advance.capacity();
}

/* pair_style bondgran/contact takes no settings */

void PairBondgranContact::settings(int narg, char **arg)
{
  if (narg != 0)
    error->all(FLERR, "pair_style bondgran/contact takes no arguments (got '{}'); set the "
                      "stiffness with pair_coeff I J k_c", arg[0]);
}

/* pair_coeff I J k_c */

void PairBondgranContact::coeff(int narg, char **arg)
{
  if (narg != 3)
    error->all(FLERR, "pair_coeff for bondgran/contact needs: I J k_c (got {} arguments)", narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double k_one = utils::numeric(FLERR, arg[2], false, lmp);
  if (!(k_one > 0.0) || !std::isfinite(k_one))
    error->all(FLERR, "pair_coeff bondgran/contact: stiffness k_c = {} must be finite and > 0",
               k_one);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      kc[i][j] = k_one;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "pair_coeff bondgran/contact: no type pairs in {} {}",
                             arg[0], arg[1]);
}

void PairBondgranContact::init_style()
{
  BondgranUtil::check_spheres(lmp, 1, "pair_style bondgran/contact");

  // no LAMMPS neighbour list: the style finds its contacts itself (build_contacts)
  built = 0;
  exclude_bonded = atom->molecular == Atom::MOLECULAR && force->special_lj[1] == 0.0;
  if (atom->molecular == Atom::MOLECULAR && force->special_lj[1] != force->special_coul[1])
    error->all(FLERR, "pair bondgran/contact: special_bonds lj and coul weights of bonded pairs "
                      "differ ({} and {}); use 'special_bonds lj/coul 0 1 1'",
               force->special_lj[1], force->special_coul[1]);
  if (atom->molecular == Atom::MOLECULAR && force->special_lj[1] != 0.0 &&
      force->special_lj[1] != 1.0)
    error->all(FLERR, "pair bondgran/contact: a bonded pair is either a contact or not: "
                      "special_bonds lj/coul 0 (bonds exclude contacts) or 1, not {}",
               force->special_lj[1]);
  // a list that is not rebuilt when needed misses contacts
  if ((neighbor->every > 1 || neighbor->delay > 0 || !neighbor->dist_check) && comm->me == 0)
    error->warning(FLERR, "pair bondgran/contact: neigh_modify every {} delay {} check {} can "
                          "miss contacts; use 'neigh_modify every 1 delay 0 check yes'",
                   neighbor->every, neighbor->delay, neighbor->dist_check ? "yes" : "no");

  // the cut-off of type pair I,J is the largest possible radius sum
  const int n = atom->ntypes;
  std::vector<double> mine(n + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    mine[atom->type[i]] = MAX(mine[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(mine.data() + 1, maxrad + 1, n, MPI_DOUBLE, MPI_MAX, world);
}

/* unset I,J stiffness: geometric mean of the I,I and J,J values */

double PairBondgranContact::init_one(int i, int j)
{
  if (setflag[i][j] == 0) kc[i][j] = sqrt(kc[i][i] * kc[j][j]);
  kc[j][i] = kc[i][j];
  return maxrad[i] + maxrad[j];
}

/* the overlapping contacts, for compute bondgran/dt */

void PairBondgranContact::add_springs(BondgranRows &rows)
{
  if (!built) build_contacts();
  double **x = atom->x;
  double *radius = atom->radius;
  const int nlocal = atom->nlocal;
  contacts.for_each([&](int i, int j) {
    const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
    const double radsum = radius[i] + radius[j];
    if (dx * dx + dy * dy + dz * dz >= radsum * radsum) return;
    if (force->newton_pair || i < nlocal)
      rows.add_pair(i, j, spring_constant(i, j), force->newton_pair || j < nlocal);
    else
      rows.add_pair(j, i, spring_constant(i, j), false);
  });
}

/* the forces of the overlapping contacts, for compute bondgran/balance; with newton_pair off a
   pair of an owned atom and a ghost is on both ranks' lists, and the rank that owns its smaller
   atom ID counts it */

void PairBondgranContact::add_forces(BondgranForces &forces)
{
  if (!built) build_contacts();
  double **x = atom->x;
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  const int nlocal = atom->nlocal, newton_pair = force->newton_pair;
  contacts.for_each([&](int i, int j) {
    const double del[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
    const double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
    const double radsum = radius[i] + radius[j];
    if (rsq >= radsum * radsum || rsq == 0.0) return;
    double fpair;
    contact_law(spring_constant(i, j), radsum, sqrt(rsq), fpair);
    const double f[3] = {del[0] * fpair, del[1] * fpair, del[2] * fpair};
    const bool owned_i = i < nlocal, owned_j = j < nlocal;
    const bool smaller_owned = tag[i] < tag[j] ? owned_i : owned_j;
    forces.add_pair(i, j, f, newton_pair || owned_i, newton_pair || owned_j,
                    newton_pair || (owned_i && owned_j) || smaller_owned);
  });
}

double PairBondgranContact::spring_constant(int i, int j) const
{
  return BondgranLaw::stiffness(kc[atom->type[i]][atom->type[j]], atom->radius[i],
                                atom->radius[j]);
}

/* ---------------------------------------------------------------------- */

void PairBondgranContact::write_restart(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) fwrite(&kc[i][j], sizeof(double), 1, fp);
    }
}

void PairBondgranContact::read_restart(FILE *fp)
{
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0) utils::sfread(FLERR, &kc[i][j], sizeof(double), 1, fp, nullptr, error);
        MPI_Bcast(&kc[i][j], 1, MPI_DOUBLE, 0, world);
      }
    }
}

void PairBondgranContact::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) fprintf(fp, "%d %.17g\n", i, kc[i][i]);
}

void PairBondgranContact::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) fprintf(fp, "%d %d %.17g\n", i, j, kc[i][j]);
}

double PairBondgranContact::single(int i, int j, int itype, int jtype, double rsq,
                                   double /*factor_coul*/, double /*factor_lj*/, double &fforce)
{
  fforce = 0.0;
  const double radsum = atom->radius[i] + atom->radius[j];
  if (rsq >= radsum * radsum) return 0.0;
  const double r = sqrt(rsq);
  if (r == 0.0) return 0.0;
  const double ka = BondgranLaw::stiffness(kc[itype][jtype], atom->radius[i], atom->radius[j]);
  return contact_law(ka, radsum, r, fforce);
}

/* the contact list and the search's arrays, in LAMMPS's memory report */

double PairBondgranContact::memory_usage()
{
  return Pair::memory_usage() + search.memory_usage() + contacts.memory_usage() +
      near.memory_usage() + (double) x_near.capacity() * sizeof(double);
}

/* interaction range of one sphere with an equal one, and of two spheres: for neighbor multi */

double PairBondgranContact::atom2cut(int i)
{
  return 2.0 * atom->radius[i];
}

double PairBondgranContact::radii2cut(double r1, double r2)
{
  return r1 + r2;
}
