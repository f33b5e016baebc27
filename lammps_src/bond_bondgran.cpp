/* bondgran: breakable bond between two spheres, the simplest model's law (bondgran_law.h):
   F = k*pi*r_min^2*(l - l0) on the centre line, broken for good at l - l0 >= +tension or
   <= -compression (lengths, or strains of l0). The shared machinery (companions, rest lengths,
   the check before a run, broken pairs' contacts) is bond_bondgran_base.cpp.
   See doc/bond_bondgran.md.

   bond_style bondgran [log FILE | log/append FILE] [dt/safety S|none]
   bond_coeff N k tension compression   or   bond_coeff N k strain et ec */

#include "bond_bondgran.h"

#include "bondgran_breaks.h"
#include "bondgran_contact_law.h"
#include "bondgran_law.h"
#include "bondgran_ownership.h"
#include "bondgran_tally.h"
#include "bondgran_util.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

// a break limit of `value` (a length, or with strain a strain of the rest length r0)
static inline double limit(double value, bool strain, double r0)
{
  return strain ? value * r0 : value;
}

BondBondgran::BondBondgran(LAMMPS *lmp) :
    BondBondgranBase(lmp, "bond_style bondgran"), k(nullptr), tension(nullptr),
    compression(nullptr), strain_flag(nullptr), any_strain(0)
{
}

BondBondgran::~BondBondgran()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(k);
    memory->destroy(tension);
    memory->destroy(compression);
    memory->destroy(strain_flag);
  }
}

/* The bondlist changes only when the neighbour lists are rebuilt (neighbor->ago == 0), so the
   per-bond constants are computed then, not every step. */

void BondBondgran::refresh_springs(double **ref)
{
  const int nbondlist = neighbor->nbondlist;
  springs.resize(nbondlist);
  if (nbondlist == 0) return;    // the arrays may not exist yet
  // rows of the contiguous array: the loop runs over every bond
  const int(*bonds)[3] = (const int(*)[3]) neighbor->bondlist[0];
  const double *radius = atom->radius;
  Spring *spring = springs.data();
  for (int n = 0; n < nbondlist; n++) {
    const int i1 = bonds[n][0], i2 = bonds[n][1], btype = bonds[n][2];
    if (btype <= 0) continue;
    spring[n].r0 = rest_length(ref, i1, i2);
    spring[n].ka = BondgranLaw::stiffness(k[btype], radius[i1], radius[i2]);
  }
}

/* the intact bonds, and the contacts of the bonds broken since the bondlist was built, for
   compute bondgran/dt */

void BondBondgran::add_springs(BondgranRows &rows)
{
  int **bondlist = neighbor->bondlist;
  double **x = atom->x;
  double *radius = atom->radius;
  const int nlocal = atom->nlocal;
  for (int n = 0; n < neighbor->nbondlist; n++) {
    const int btype = bondlist[n][2];
    if (btype == 0) continue;
    const int i = bondlist[n][0], j = bondlist[n][1];
    double ka = 0.0;
    if (!BondgranBreaks::broke_since_build(btype)) {
      ka = BondgranLaw::stiffness(k[btype], radius[i], radius[j]);
    } else if (contact && !contact->sees_broken_pairs()) {
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      ka = contact->contact_stiffness(i, j, dx * dx + dy * dy + dz * dz);
    }
    if (ka > 0.0) rows.add_pair(i, j, ka, force->newton_bond || j < nlocal);
  }
}

/* the forces of the intact bonds, and of the contacts of the bonds broken since the bondlist was
   built, for compute bondgran/balance (each counted once: bondgran_ownership.h) */

void BondBondgran::add_forces(BondgranForces &forces)
{
  int **bondlist = neighbor->bondlist;
  double **x = atom->x;
  double **ref = atom->darray[ref_index];
  tagint *tag = atom->tag;
  const int nlocal = atom->nlocal, newton_bond = force->newton_bond;
  for (int n = 0; n < neighbor->nbondlist; n++) {
    const int btype = bondlist[n][2];
    if (btype == 0) continue;
    const int i = bondlist[n][0], j = bondlist[n][1];
    const double del[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
    const double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
    double fbond = 0.0;
    if (BondgranBreaks::broke_since_build(btype)) {
      contact_of_broken(i, j, rsq, fbond);
    } else {
      const double l = sqrt(rsq);
      const double ka = BondgranLaw::stiffness(k[btype], atom->radius[i], atom->radius[j]);
      if (l > 0.0) fbond = -BondgranLaw::force(ka, l - rest_length(ref, i, j)) / l;
    }
    const double f[3] = {del[0] * fbond, del[1] * fbond, del[2] * fbond};
    forces.add_pair(i, j, f, true, newton_bond || j < nlocal,
                    BondgranOwnership::counts(newton_bond, i, j, nlocal, tag));
  }
}

/* ---------------------------------------------------------------------- */

void BondBondgran::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  double **ref = atom->darray[ref_index];
  if (validate_pending) {
    validate(ref);
    validate_pending = 0;
  }
  if (neighbor->ago == 0 || (int) springs.size() != neighbor->nbondlist) refresh_springs(ref);

  using namespace BondgranTally;
  dispatch(mode(evflag, eflag_global, eflag_atom, vflag_either), force->newton_bond,
           [this](auto tally, auto newton) {
             constexpr int T = decltype(tally)::value, N = decltype(newton)::value;
             if (any_strain)
               eval<T, N, 1>();
             else
               eval<T, N, 0>();
           });
}

/* the force loop, specialised for energy/virial tallying, newton_bond and strain-type limits;
   positions and forces are read as contiguous rows (BondgranUtil::Vec3) */

template <int TALLY, int NEWTON_BOND, int STRAIN> void BondBondgran::eval()
{
  using BondgranUtil::Vec3;
  const auto *const x = (const Vec3 *) atom->x[0];
  auto *const f = (Vec3 *) atom->f[0];
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  const int nlocal = atom->nlocal;
  const Spring *const spring = springs.data();
  const double *const tension_limits = tension;
  const double *const compression_limits = compression;
  const int *const strain_types = strain_flag;
  double ebond_sum = 0.0;    // TALLY ENERGY: energy, which ev_init set to 0

  for (int n = 0; n < nbondlist; n++) {
    const int btype = bondlist[n][2];
    if (btype == 0) continue;
    const int i1 = bondlist[n][0], i2 = bondlist[n][1];
    const double delx = x[i1].x - x[i2].x;
    const double dely = x[i1].y - x[i2].y;
    const double delz = x[i1].z - x[i2].z;
    const double rsq = delx * delx + dely * dely + delz * delz;
    double fbond, ebond = 0.0;
    if (BondgranBreaks::broke_since_build(btype)) {    // a contact until the next build
      ebond = contact_of_broken(i1, i2, rsq, fbond);
      if (fbond == 0.0) continue;
    } else {
      const double l = sqrt(rsq);
      const double r0 = spring[n].r0;
      const double stretch = l - r0;
      const bool strain = STRAIN && strain_types[btype];
      const double ka = spring[n].ka;
      const int kind = BondgranLaw::break_kind(stretch, limit(tension_limits[btype], strain, r0),
                                               limit(compression_limits[btype], strain, r0));
      if (kind == BondgranLaw::INTACT) {
        if (l == 0.0)
          error->one(FLERR, "bond_style bondgran: bonded atoms {} {} have coincident centres "
                            "at step {}", atom->tag[i1], atom->tag[i2], update->ntimestep);
        fbond = -BondgranLaw::force(ka, stretch) / l;
        if (TALLY != BondgranTally::NONE && eflag_either) ebond = BondgranLaw::energy(ka, stretch);
      } else {
        breaks->record_break(n, kind, stretch, BondgranLaw::energy(ka, stretch));
        ebond = contact_of_broken(i1, i2, rsq, fbond, true);
        if (fbond == 0.0) continue;
      }
    }

    if (NEWTON_BOND || i1 < nlocal) {
      f[i1].x += delx * fbond;
      f[i1].y += dely * fbond;
      f[i1].z += delz * fbond;
    }
    if (NEWTON_BOND || i2 < nlocal) {
      f[i2].x -= delx * fbond;
      f[i2].y -= dely * fbond;
      f[i2].z -= delz * fbond;
    }
    if (TALLY == BondgranTally::ALL)
      ev_tally(i1, i2, nlocal, NEWTON_BOND, ebond, fbond, delx, dely, delz);
    if (TALLY == BondgranTally::ENERGY)
      BondgranTally::energy<NEWTON_BOND>(ebond_sum, ebond, i1, i2, nlocal);
  }
  if (TALLY == BondgranTally::ENERGY) energy += ebond_sum;
}

/* the check before the first run: bond n (rest length r0) already beyond its limits? */

std::string BondBondgran::starts_broken(int n, double r0) const
{
  const int i1 = neighbor->bondlist[n][0], i2 = neighbor->bondlist[n][1];
  const int btype = neighbor->bondlist[n][2];
  double **x = atom->x;
  const double dx = x[i1][0] - x[i2][0], dy = x[i1][1] - x[i2][1], dz = x[i1][2] - x[i2][2];
  const double stretch = sqrt(dx * dx + dy * dy + dz * dz) - r0;
  const double tension_limit = limit(tension[btype], strain_flag[btype], r0);
  const double compression_limit = limit(compression[btype], strain_flag[btype], r0);
  if (!BondgranLaw::break_kind(stretch, tension_limit, compression_limit)) return std::string();
  return fmt::format("bond_style bondgran: bond {}-{} starts with l - l0 = {} at step {}, beyond "
                     "its break limits (+{} / -{}); the reference positions do not belong to "
                     "this configuration or the limits are too small", atom->tag[i1],
                     atom->tag[i2], stretch, update->ntimestep, tension_limit, compression_limit);
}

/* the longest length a bond reaches before it breaks: its rest length plus its tension limit */

double BondBondgran::reach(int type, double r0) const
{
  return r0 + limit(tension[type], strain_flag[type], r0);
}

/* ---------------------------------------------------------------------- */

void BondBondgran::allocate()
{
  allocated = 1;
  const int n = atom->nbondtypes;
  memory->create(k, n + 1, "bond:k");
  memory->create(tension, n + 1, "bond:tension");
  memory->create(compression, n + 1, "bond:compression");
  memory->create(strain_flag, n + 1, "bond:strain_flag");
  memory->create(setflag, n + 1, "bond:setflag");
  for (int i = 1; i <= n; i++) setflag[i] = 0;
}

/* bond_coeff N k dt dc   or   bond_coeff N k strain et ec */

void BondBondgran::coeff(int narg, char **arg)
{
  const int strain = (narg == 5 && strcmp(arg[2], "strain") == 0);
  if ((narg != 4 && !strain) || (narg == 4 && strcmp(arg[2], "strain") == 0))
    error->all(FLERR, "bond_coeff for bondgran needs: type k tension compression, or: type k "
                      "strain tension-strain compression-strain (got {} arguments)", narg);
  if (!allocated) allocate();

  int ilo, ihi;
  utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, ilo, ihi, error);
  const double k_one = utils::numeric(FLERR, arg[1], false, lmp);
  const double t_one = utils::numeric(FLERR, arg[2 + strain], false, lmp);
  const double c_one = utils::numeric(FLERR, arg[3 + strain], false, lmp);
  if (!(k_one > 0.0) || !std::isfinite(k_one))
    error->all(FLERR, "bond_coeff bondgran: stiffness k = {} must be finite and > 0", k_one);
  if (!(t_one > 0.0) || !(c_one > 0.0))
    error->all(FLERR, "bond_coeff bondgran: break limits must be > 0 (got tension {}, "
                      "compression {}); a limit of 0 would break every bond at once", t_one, c_one);

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    k[i] = k_one;
    tension[i] = t_one;
    compression[i] = c_one;
    strain_flag[i] = strain;
    setflag[i] = 1;
    count++;
  }
  if (count == 0) error->all(FLERR, "bond_coeff bondgran: no bond types in range {}", arg[0]);
}

void BondBondgran::init_style()
{
  BondBondgranBase::init_style();
  any_strain = 0;
  for (int t = 1; t <= atom->nbondtypes; t++) any_strain |= strain_flag[t];
}

/* the per-bond constants, in LAMMPS's memory report */

double BondBondgran::memory_usage()
{
  return Bond::memory_usage() + (double) springs.capacity() * sizeof(Spring);
}

void BondBondgran::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  const int n = atom->nbondtypes;
  fwrite(&k[1], sizeof(double), n, fp);
  fwrite(&tension[1], sizeof(double), n, fp);
  fwrite(&compression[1], sizeof(double), n, fp);
  fwrite(&strain_flag[1], sizeof(int), n, fp);
}

void BondBondgran::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int n = atom->nbondtypes;
  if (comm->me == 0) {
    utils::sfread(FLERR, &k[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &tension[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &compression[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &strain_flag[1], sizeof(int), n, fp, nullptr, error);
  }
  MPI_Bcast(&k[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&tension[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&compression[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&strain_flag[1], n, MPI_INT, 0, world);
  for (int i = 1; i <= n; i++) setflag[i] = 1;
}

void BondBondgran::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->nbondtypes; i++)
    fprintf(fp, "%d %.17g %s%.17g %.17g\n", i, k[i], strain_flag[i] ? "strain " : "", tension[i],
            compression[i]);
}

/* energy and force (as -dU/dr / r) of the bond alone, for compute bond/local and tests */

double BondBondgran::single(int btype, double rsq, int i, int j, double &fforce)
{
  fforce = 0.0;
  if (btype <= 0) return 0.0;
  const double l = sqrt(rsq);
  const double stretch = l - rest_length(i, j);
  const double ka = BondgranLaw::stiffness(k[btype], atom->radius[i], atom->radius[j]);
  if (l > 0.0) fforce = -BondgranLaw::force(ka, stretch) / l;
  return BondgranLaw::energy(ka, stretch);
}
