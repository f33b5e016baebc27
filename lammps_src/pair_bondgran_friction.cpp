/* bondgran: pair_style bondgran/friction, the second model's contact. The law is
   bondgran_law_parallel.h (contact); see doc/pair_bondgran_friction.md.

   pair_style bondgran/friction
   pair_coeff I J k_c k_t mu [rolling mu_r]   (normal and tangential stiffness per area, friction
                                              coefficient; rolling resistance coefficient)

   Every overlapping pair without an intact bond gets F_n = k_c A overlap (A = pi r_min^2, as the
   simplest model's contact) and a tangential spring k_t A limited by mu F_n, which gives both
   spheres a torque; with rolling mu_r > 0 a rolling spring k_t A R*^2 (R* = r_i r_j / (r_i +
   r_j)) of the spheres' relative rolling rotation, its moment limited by mu_r R* F_n
   (BondgranParallelLaw::rolling). The contact list (bondgran_contacts.h) holds every pair within r_i + r_j +
   skin, bonded ones too: a pair's special 1-2 list tells whether it is bonded as the force loop
   meets it, so a pair whose bond broke is a contact from the next evaluation on (the bond style
   gives it the normal force in the evaluation that breaks it). Each pair is held by the rank of
   its atom of the smaller ID (newton on; with newton off by both ranks, which compute the same
   numbers, the pair taken from that atom to the other), which keeps its tangential spring with
   that atom between list builds (fix BONDGRAN/HISTORY): the springs follow the atoms across
   ranks, list builds and restart files. A run's set-up recomputes the forces of its first step
   without moving the springs. */

#include "pair_bondgran_friction.h"

#include "bondgran_law.h"
#include "bondgran_law_parallel.h"
#include "bondgran_ownership.h"
#include "bondgran_store.h"
#include "bondgran_tally.h"
#include "bondgran_util.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using BondgranParallelLaw::ContactLoads;

PairBondgranFriction::PairBondgranFriction(LAMMPS *lmp) :
    Pair(lmp), kc(nullptr), kt(nullptr), mu(nullptr), mur(nullptr), maxrad(nullptr),
    history(nullptr),
    bonds_then(-1)
{
  single_enable = 1;
  restartinfo = 1;
  writedata = 1;
  finitecutflag = 1;
  contacts.track_origins();
}

PairBondgranFriction::~PairBondgranFriction()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(kc);
    memory->destroy(kt);
    memory->destroy(mu);
    memory->destroy(mur);
    delete[] maxrad;
  }
}

void PairBondgranFriction::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(kc, n + 1, n + 1, "pair:kc");
  memory->create(kt, n + 1, n + 1, "pair:kt");
  memory->create(mu, n + 1, n + 1, "pair:mu");
  memory->create(mur, n + 1, n + 1, "pair:mur");
  maxrad = new double[n + 1];
}

/* The contact list of the current atoms, and each contact's spring and rest overlap from the
   atoms' store: held by its atom of the smaller ID if this rank owns it, else by the other. */

void PairBondgranFriction::build()
{
  contacts.build(lmp, false, BondgranContacts::SMALLER_ID);
  xi.assign(3 * (size_t) contacts.size(), 0.0);
  roll.assign(3 * (size_t) contacts.size(), 0.0);
  rest.assign(contacts.size(), 0.0);
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  int m = 0;
  contacts.for_each([&](int i, int j) {
    const int a = tag[i] < tag[j] ? i : j, b = a == i ? j : i;
    double value[FixBondgranHistory::VALUES];
    if (a < nlocal)
      history->find(a, tag[b], value);
    else
      history->find(b, tag[a], value);
    for (int k = 0; k < 3; k++) {
      xi[3 * m + k] = value[k];
      roll[3 * m + k] = value[4 + k];
    }
    rest[m++] = value[3];
  });
  history->live = true;
  find_bonded(false);
}

/* FixBondgranHistory::Holder: every contact with a spring or a rest overlap into the store, on
   each owned atom of its pair (the bonds that broke since the last look first) */

void PairBondgranFriction::save_history()
{
  if (!contacts.built()) return;
  if (atom->nbonds != bonds_then) find_bonded(true);
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  int m = 0;
  contacts.for_each([&](int i, int j) {
    const double *spring = &xi[3 * m], *turn = &roll[3 * m];
    const double value[FixBondgranHistory::VALUES] = {spring[0], spring[1], spring[2], rest[m],
                                                      turn[0],   turn[1],   turn[2]};
    m++;
    bool empty = true;
    for (double v : value) empty = empty && v == 0.0;
    if (empty) return;
    if (i < nlocal) history->store(i, tag[j], value);
    if (j < nlocal) history->store(j, tag[i], value);
  });
}

/* which contacts of the list have an intact bond (the owned atom's special 1-2 list names the
   other), found again whenever the number of bonds changed. With `broke`, a contact whose bond
   is gone since the last look takes the overlap its pair had in the bonds' reference
   configuration as its rest overlap, into the store at once (single() reads it there). */

void PairBondgranFriction::find_bonded(bool broke)
{
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  double **ref = broke ? reference_positions() : nullptr;
  bonded.resize(contacts.size());
  int m = 0;
  contacts.for_each([&](int i, int j) {
    const int o = i < nlocal ? i : j, other = o == i ? j : i;
    const bool now = BondgranUtil::find_tag(atom->special[o], atom->nspecial[o][0], tag[other]) >= 0;
    if (ref && bonded[m] && !now) {
      rest[m] = BondgranParallelLaw::rest_overlap(ref[i], ref[j], atom->radius[i], atom->radius[j]);
      const double value[FixBondgranHistory::VALUES] = {0.0, 0.0, 0.0, rest[m], 0.0, 0.0, 0.0};
      if (i < nlocal) history->store(i, tag[j], value);
      if (j < nlocal) history->store(j, tag[i], value);
    }
    bonded[m++] = now;
  });
  bonds_then = atom->nbonds;
}

/* the reference positions (bondgran_store.h), or null where no bonds were made */

double **PairBondgranFriction::reference_positions() const
{
  if (!BondgranStore::REFERENCE.exists(lmp)) return nullptr;
  return atom->darray[BondgranStore::REFERENCE.index(lmp, "pair_style bondgran/friction")];
}

bool PairBondgranFriction::touching(int i, int j, int m, int &a, int &b) const
{
  if (bonded[m]) return false;
  double **x = atom->x;
  const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
  const double reach = atom->radius[i] + atom->radius[j] - rest[m];
  if (dx * dx + dy * dy + dz * dz >= reach * reach) return false;
  const tagint *tag = atom->tag;
  a = tag[i] < tag[j] ? i : j;
  b = a == i ? j : i;
  return true;
}

void PairBondgranFriction::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (!contacts.built() || neighbor->ago == 0) build();
  if (atom->nbonds != bonds_then) find_bonded(true);
  contacts.refresh_near(lmp);
  using namespace BondgranTally;
  dispatch(mode(evflag, eflag_global, eflag_atom, vflag_either), force->newton_pair,
           [this](auto tally, auto newton) {
             eval<decltype(tally)::value, decltype(newton)::value>();
           });
  if (vflag_fdotr) virial_fdotr_compute();
}

template <int TALLY, int NEWTON_PAIR> void PairBondgranFriction::eval()
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  double **f = atom->f, **torque = atom->torque;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  const bool increment = !update->setupflag;
  const double dt = update->dt;
  double energy_sum = 0.0, slip = 0.0;

  contacts.for_each_near_with_origin([&](int i, int j, int m) {
    double *spring = &xi[3 * m], *turn = &roll[3 * m];
    int a, b;
    if (!touching(i, j, m, a, b)) {
      // a contact that opens forgets its springs
      spring[0] = spring[1] = spring[2] = turn[0] = turn[1] = turn[2] = 0.0;
      return;
    }
    const double area = BondgranLaw::area(radius[a], radius[b]);
    const int ta = type[a], tb = type[b];
    ContactLoads load;
    BondgranParallelLaw::contact(x[a], x[b], v[a], v[b], omega[a], omega[b], radius[a],
                                 radius[b], rest[m], kc[ta][tb] * area, kt[ta][tb] * area,
                                 mu[ta][tb], dt, increment, spring, load);
    if (mur[ta][tb] > 0.0) {
      const double reff = radius[a] * radius[b] / (radius[a] + radius[b]);
      double ma[3], mb[3], energy;
      load.slip += BondgranParallelLaw::rolling(load.n, omega[a], omega[b],
                                                kt[ta][tb] * area * reff * reff,
                                                mur[ta][tb] * reff * load.fn, dt, increment,
                                                turn, ma, mb, energy);
      load.energy += energy;
      for (int k = 0; k < 3; k++) {
        load.ta[k] += ma[k];
        load.tb[k] += mb[k];
      }
    }
    // each slip once over the ranks (both ranks of a pair compute it with newton off)
    if (BondgranOwnership::counts(NEWTON_PAIR, a, b, nlocal, tag)) slip += load.slip;
    if (NEWTON_PAIR || a < nlocal)
      for (int d = 0; d < 3; d++) {
        f[a][d] -= load.fb[d];
        torque[a][d] += load.ta[d];
      }
    if (NEWTON_PAIR || b < nlocal)
      for (int d = 0; d < 3; d++) {
        f[b][d] += load.fb[d];
        torque[b][d] += load.tb[d];
      }
    if (TALLY == BondgranTally::ENERGY)
      BondgranTally::energy<NEWTON_PAIR>(energy_sum, load.energy, a, b, nlocal);
    if (TALLY == BondgranTally::ALL)
      ev_tally_xyz(a, b, nlocal, NEWTON_PAIR, load.energy, 0.0, -load.fb[0], -load.fb[1],
                   -load.fb[2], x[a][0] - x[b][0], x[a][1] - x[b][1], x[a][2] - x[b][2]);
  });
  if (TALLY == BondgranTally::ENERGY) eng_vdwl += energy_sum;
  history->add_slip(slip);
}

/* pair_style bondgran/friction takes no settings */

void PairBondgranFriction::settings(int narg, char **arg)
{
  if (narg != 0)
    error->all(FLERR, "pair_style bondgran/friction takes no arguments (got '{}'); set the "
                      "contact with pair_coeff I J k_c k_t mu [rolling mu_r]", arg[0]);
}

/* pair_coeff I J k_c k_t mu [rolling mu_r] */

void PairBondgranFriction::coeff(int narg, char **arg)
{
  if (narg != 5 && !(narg == 7 && strcmp(arg[5], "rolling") == 0))
    error->all(FLERR, "pair_coeff for bondgran/friction needs: I J k_c k_t mu [rolling mu_r] "
                      "(normal and tangential stiffness per area, friction coefficient, rolling "
                      "resistance coefficient; got {} arguments)", narg);
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double kc_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double kt_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double mu_one = utils::numeric(FLERR, arg[4], false, lmp);
  const double mur_one = narg == 7 ? utils::numeric(FLERR, arg[6], false, lmp) : 0.0;
  if (!(kc_one > 0.0) || !std::isfinite(kc_one) || !(kt_one >= 0.0) || !std::isfinite(kt_one))
    error->all(FLERR, "pair_coeff bondgran/friction: stiffnesses k_c = {} (> 0) and k_t = {} "
                      "(>= 0) must be finite", kc_one, kt_one);
  if (!(mu_one >= 0.0) || !std::isfinite(mu_one))
    error->all(FLERR, "pair_coeff bondgran/friction: friction coefficient mu = {} must be "
                      "finite and >= 0", mu_one);
  if (!(mur_one >= 0.0) || !std::isfinite(mur_one))
    error->all(FLERR, "pair_coeff bondgran/friction: rolling resistance coefficient mu_r = {} "
                      "must be finite and >= 0", mur_one);
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      kc[i][j] = kc_one;
      kt[i][j] = kt_one;
      mu[i][j] = mu_one;
      mur[i][j] = mur_one;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0)
    error->all(FLERR, "pair_coeff bondgran/friction: no type pairs in {} {}", arg[0], arg[1]);
}

void PairBondgranFriction::init_style()
{
  BondgranUtil::check_spheres(lmp, 1, "pair_style bondgran/friction");
  if (!atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "pair_style bondgran/friction needs spheres that turn: atom_style sphere "
                      "or hybrid sphere bond, integrated by fix nve/sphere");
  if (!comm->ghost_velocity)
    error->all(FLERR, "pair_style bondgran/friction needs the ghosts' velocities: comm_modify "
                      "vel yes");
  if (atom->molecular == Atom::MOLECULAR && force->special_lj[1] != 0.0)
    error->all(FLERR, "pair bondgran/friction: a bonded pair is no contact: special_bonds "
                      "lj/coul 0 1 1 (the bondgran styles set it where the weights are "
                      "LAMMPS's defaults), not {}", force->special_lj[1]);
  if ((neighbor->every > 1 || neighbor->delay > 0 || !neighbor->dist_check) && comm->me == 0)
    error->warning(FLERR, "pair bondgran/friction: neigh_modify every {} delay {} check {} can "
                          "miss contacts; use 'neigh_modify every 1 delay 0 check yes'",
                   neighbor->every, neighbor->delay, neighbor->dist_check ? "yes" : "no");
  // the springs' store, made once (after read_restart it takes its values back)
  int ifix = modify->find_fix(FixBondgranHistory::ID);
  if (ifix < 0) {
    modify->add_fix(fmt::format("{} all BONDGRAN/HISTORY", FixBondgranHistory::ID));
    ifix = modify->find_fix(FixBondgranHistory::ID);
  }
  history = dynamic_cast<FixBondgranHistory *>(modify->fix[ifix]);
  if (!history)
    error->all(FLERR, "pair bondgran/friction: fix {} is not its BONDGRAN/HISTORY fix; give "
                      "your own fix another ID", FixBondgranHistory::ID);
  history->set_holder(this);
  contacts.invalidate();
  const int n = atom->ntypes;
  std::vector<double> mine(n + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    mine[atom->type[i]] = MAX(mine[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(mine.data() + 1, maxrad + 1, n, MPI_DOUBLE, MPI_MAX, world);
}

/* unset I,J coefficients: geometric means of the stiffnesses, of mu too */

double PairBondgranFriction::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    kc[i][j] = sqrt(kc[i][i] * kc[j][j]);
    kt[i][j] = sqrt(kt[i][i] * kt[j][j]);
    mu[i][j] = sqrt(mu[i][i] * mu[j][j]);
    mur[i][j] = sqrt(mur[i][i] * mur[j][j]);
  }
  kc[j][i] = kc[i][j];
  kt[j][i] = kt[i][j];
  mu[j][i] = mu[i][j];
  mur[j][i] = mur[i][j];
  return maxrad[i] + maxrad[j];
}

void PairBondgranFriction::write_restart(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      // 2: with the rolling coefficient after mu (a file without it, 1, reads as mu_r = 0)
      const int flag = setflag[i][j] && mur[i][j] > 0.0 ? 2 : setflag[i][j];
      fwrite(&flag, sizeof(int), 1, fp);
      if (!flag) continue;
      fwrite(&kc[i][j], sizeof(double), 1, fp);
      fwrite(&kt[i][j], sizeof(double), 1, fp);
      fwrite(&mu[i][j], sizeof(double), 1, fp);
      if (flag == 2) fwrite(&mur[i][j], sizeof(double), 1, fp);
    }
}

void PairBondgranFriction::read_restart(FILE *fp)
{
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      mur[i][j] = 0.0;
      if (!setflag[i][j]) continue;
      const bool rolling = setflag[i][j] == 2;
      setflag[i][j] = 1;
      for (double **c : {kc, kt, mu, mur}) {
        if (c == mur && !rolling) break;
        if (me == 0) utils::sfread(FLERR, &c[i][j], sizeof(double), 1, fp, nullptr, error);
        MPI_Bcast(&c[i][j], 1, MPI_DOUBLE, 0, world);
      }
    }
}

void PairBondgranFriction::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    fprintf(fp, mur[i][i] > 0.0 ? "%d %.17g %.17g %.17g rolling %.17g\n" : "%d %.17g %.17g %.17g\n",
            i, kc[i][i], kt[i][i], mu[i][i], mur[i][i]);
}

void PairBondgranFriction::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      fprintf(fp, mur[i][j] > 0.0 ? "%d %d %.17g %.17g %.17g rolling %.17g\n"
                                  : "%d %d %.17g %.17g %.17g\n",
              i, j, kc[i][j], kt[i][j], mu[i][j], mur[i][j]);
}

/* the normal force (over distance) and the normal spring's energy of i and j at rsq, with the
   rest overlap the store holds for the pair: the contact's central part, for compute
   pair/local */

double PairBondgranFriction::single(int i, int j, int itype, int jtype, double rsq,
                                    double /*factor_coul*/, double /*factor_lj*/, double &fforce)
{
  double value[FixBondgranHistory::VALUES];
  if (i < atom->nlocal)
    history->find(i, atom->tag[j], value);
  else
    history->find(j, atom->tag[i], value);
  return normal_contact(i, j, itype, jtype, rsq, value[3], fforce);
}

double PairBondgranFriction::normal_contact(int i, int j, int itype, int jtype, double rsq,
                                            double rest_ij, double &fforce) const
{
  fforce = 0.0;
  const double reach = atom->radius[i] + atom->radius[j] - rest_ij;
  if (rsq >= reach * reach || rsq == 0.0) return 0.0;
  const double r = sqrt(rsq), squeeze = reach - r;
  const double K = kc[itype][jtype] * BondgranLaw::area(atom->radius[i], atom->radius[j]);
  fforce = K * squeeze / r;
  return 0.5 * K * squeeze * squeeze;
}

/* the contact-law interface: the contact a bond breaking now leaves (its rest overlap from the
   bonds' reference configuration), and the contact's stiffness */

double PairBondgranFriction::central_contact(int i, int j, double rsq, double &fpair)
{
  double **ref = reference_positions();
  const double rest_ij =
      ref ? BondgranParallelLaw::rest_overlap(ref[i], ref[j], atom->radius[i], atom->radius[j])
          : 0.0;
  return normal_contact(i, j, atom->type[i], atom->type[j], rsq, rest_ij, fpair);
}

// (taken whenever the spheres overlap, rest overlap or not: the time-step estimate errs stiff)
double PairBondgranFriction::contact_stiffness(int i, int j, double rsq)
{
  const double radsum = atom->radius[i] + atom->radius[j];
  if (rsq >= radsum * radsum) return 0.0;
  return kc[atom->type[i]][atom->type[j]] * BondgranLaw::area(atom->radius[i], atom->radius[j]);
}

/* the touching contacts, for compute bondgran/dt: the normal and tangential springs and the
   tangential spring's levers (BondgranRows::Blocks) */

void PairBondgranFriction::add_springs(BondgranRows &rows)
{
  if (!contacts.built()) build();
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal, newton_pair = force->newton_pair;
  if (atom->nbonds != bonds_then) find_bonded(true);
  int m = 0;
  contacts.for_each([&](int i, int j) {
    int a, b;
    if (!touching(i, j, m++, a, b)) return;
    const double dx = x[a][0] - x[b][0], dy = x[a][1] - x[b][1], dz = x[a][2] - x[b][2];
    const double overlap = radius[a] + radius[b] - sqrt(dx * dx + dy * dy + dz * dz);
    const double area = BondgranLaw::area(radius[a], radius[b]);
    const double Kc = kc[type[a]][type[b]] * area, Kt = kt[type[a]][type[b]] * area;
    const double La = radius[a] - 0.5 * overlap, Lb = radius[b] - 0.5 * overlap;
    // the rolling spring turns both spheres against each other
    const double reff = radius[a] * radius[b] / (radius[a] + radius[b]);
    const double Kr = mur[type[a]][type[b]] > 0.0 ? Kt * reff * reff : 0.0;
    const BondgranRows::Blocks blocks = {MAX(Kc, Kt), Kt * La, Kt * Lb, Kt * La * La + Kr,
                                         Kt * Lb * Lb + Kr, Kt * La * Lb + Kr};
    if (newton_pair || a < nlocal)
      rows.add_pair(a, b, blocks, newton_pair || b < nlocal);
    else {
      const BondgranRows::Blocks swapped = {blocks.xx, blocks.xr_j, blocks.xr_i, blocks.rr_j,
                                            blocks.rr_i, blocks.rr_ij};
      rows.add_pair(b, a, swapped, false);
    }
  });
}

/* the forces of the touching contacts with their springs as they are, for compute
   bondgran/balance (each counted once: bondgran_ownership.h) */

void PairBondgranFriction::add_forces(BondgranForces &forces)
{
  if (!contacts.built()) build();
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal, newton_pair = force->newton_pair;
  if (atom->nbonds != bonds_then) find_bonded(true);
  int m = 0;
  contacts.for_each([&](int i, int j) {
    double spring[3] = {xi[3 * m], xi[3 * m + 1], xi[3 * m + 2]};
    int a, b;
    if (!touching(i, j, m++, a, b)) return;
    const double area = BondgranLaw::area(radius[a], radius[b]);
    ContactLoads load;
    BondgranParallelLaw::contact(x[a], x[b], v[a], v[b], omega[a], omega[b], radius[a],
                                 radius[b], rest[m - 1], kc[type[a]][type[b]] * area,
                                 kt[type[a]][type[b]] * area, mu[type[a]][type[b]], 0.0, false,
                                 spring, load);
    const double fa[3] = {-load.fb[0], -load.fb[1], -load.fb[2]};
    forces.add_pair(a, b, fa, newton_pair || a < nlocal, newton_pair || b < nlocal,
                    BondgranOwnership::counts(newton_pair, a, b, nlocal, atom->tag));
  });
}

double PairBondgranFriction::memory_usage()
{
  return Pair::memory_usage() + contacts.memory_usage() +
         (double) (xi.capacity() + roll.capacity() + rest.capacity()) * sizeof(double) + (double) bonded.capacity();
}
