/* bondgran: breakable bond between two spheres. See doc/bond_bondgran.md.

   bond_style bondgran [log FILE | log/append FILE] [dt/safety S|none]

   Rest lengths: l0 of a bond is the distance of its two atoms' reference positions, which are
   per-atom values (bondgran_reference.h) set when the bonds are created. All bonds are created
   at once from one configuration, so this equals "the initial centre distance" and, unlike
   per-slot storage, does not depend on bond list order or the newton_bond setting.

   Breaking: this style only tests each bond against its limits (BondgranLaw::break_kind) and
   reports a break to its companion fix BONDGRAN/BREAKS (the handshake: bondgran_breaks.h), which
   applies it everywhere (bond and special lists, the contact style's neighbour list, counts and
   log). The pair of a broken bond is a contact from the evaluation in which it breaks: in that
   evaluation this style applies the contact law to it (pair bondgran/contact has already run and
   skipped the pair), from the next one on pair bondgran/contact does. So a compression break
   never leaves a step without force.

   Companions: like LAMMPS's BPM bond styles, this style creates what it needs, so that a script
   names only the styles: fix BONDGRAN/BREAKS (ID bondgran) with the break log, fix
   BONDGRAN/TIMESTEP (ID bondgran_dt) with the dt/safety check, and the reference-position store
   where no data file made it (after read_restart). */

#include "bond_bondgran.h"

#include "bondgran_compat.h"
#include "bondgran_law.h"
#include "bondgran_reference.h"
#include "bondgran_util.h"
#include "fix_bondgran_breaks.h"
#include "fix_bondgran_timestep.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_bondgran_contact.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

static constexpr double DEFAULT_DT_SAFETY = 0.5;

// a break limit of `value` (a length, or with strain a strain of the rest length r0)
static inline double limit(double value, bool strain, double r0)
{
  return strain ? value * r0 : value;
}

BondBondgran::BondBondgran(LAMMPS *lmp) :
    Bond(lmp), k(nullptr), tension(nullptr), compression(nullptr), strain_flag(nullptr),
    ref_index(-1), validate_pending(1), first_run(1), any_strain(0), longest_reach(-1.0),
    breaks(nullptr), contact(nullptr), log_append(false), dt_safety(DEFAULT_DT_SAFETY),
    own_companions(false)
{
  writedata = 1;
}

BondBondgran::~BondBondgran()
{
  if (own_companions) {
    modify->delete_fix(FixBondgranTimestep::ID);
    modify->delete_fix(FixBondgranBreaks::ID);
  }
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(k);
    memory->destroy(tension);
    memory->destroy(compression);
    memory->destroy(strain_flag);
  }
}

/* the distance of the reference positions of atoms i and j (periodic: whether any dimension is) */

static inline double reference_distance(const BondgranUtil::Vec3 *ref, Domain *domain,
                                        bool periodic, int i, int j)
{
  double d[3] = {ref[i].x - ref[j].x, ref[i].y - ref[j].y, ref[i].z - ref[j].z};
  if (periodic) BondgranCompat::minimum_image(domain, d);
  return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

static bool any_periodic(Domain *domain)
{
  return domain->xperiodic || domain->yperiodic || domain->zperiodic;
}

double BondBondgran::rest_length(double **ref, int i, int j) const
{
  return reference_distance((const BondgranUtil::Vec3 *) ref[0], domain, any_periodic(domain), i,
                            j);
}

double BondBondgran::rest_length(int i, int j) const
{
  return rest_length(atom->darray[ref_index], i, j);
}

/* The bondlist changes only when the neighbour lists are rebuilt (neighbor->ago == 0), so the
   per-bond constants are computed then, not every step. */

void BondBondgran::refresh_springs(double **ref)
{
  const int nbondlist = neighbor->nbondlist;
  springs.resize(nbondlist);
  if (nbondlist == 0) return;    // the arrays may not exist yet
  // rows of the contiguous arrays, and the periodicity once: the loop runs over every bond
  const int(*bonds)[3] = (const int(*)[3]) neighbor->bondlist[0];
  const double *radius = atom->radius;
  const auto *reference = (const BondgranUtil::Vec3 *) ref[0];
  const bool periodic = any_periodic(domain);
  Spring *spring = springs.data();
  for (int n = 0; n < nbondlist; n++) {
    const int i1 = bonds[n][0], i2 = bonds[n][1], btype = bonds[n][2];
    if (btype <= 0) continue;
    spring[n].r0 = reference_distance(reference, domain, periodic, i1, i2);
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
    } else if (contact) {
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double radsum = radius[i] + radius[j];
      if (dx * dx + dy * dy + dz * dz < radsum * radsum) ka = contact->spring_constant(i, j);
    }
    if (ka > 0.0) rows.add_pair(i, j, ka, force->newton_bond || j < nlocal);
  }
}

/* the forces of the intact bonds, and of the contacts of the bonds broken since the bondlist was
   built, for compute bondgran/balance; with newton_bond off a bond between two ranks is in both
   ranks' bondlists, and the rank of its smaller atom ID counts it */

void BondBondgran::add_forces(BondgranForces &forces)
{
  int **bondlist = neighbor->bondlist;
  double **x = atom->x;
  double **ref = atom->darray[BondgranReference::index(lmp, "bond_style bondgran")];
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
    const bool owned_j = j < nlocal;
    forces.add_pair(i, j, f, true, newton_bond || owned_j,
                    newton_bond || owned_j || tag[i] < tag[j]);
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

  using namespace BondgranUtil;
  const int tally = tally_mode(evflag, eflag_global, eflag_atom, vflag_either);
  const int variant = 4 * tally + 2 * force->newton_bond + any_strain;
  switch (variant) {
    case 0: eval<TALLY_NONE, 0, 0>(); break;
    case 1: eval<TALLY_NONE, 0, 1>(); break;
    case 2: eval<TALLY_NONE, 1, 0>(); break;
    case 3: eval<TALLY_NONE, 1, 1>(); break;
    case 4: eval<TALLY_ENERGY, 0, 0>(); break;
    case 5: eval<TALLY_ENERGY, 0, 1>(); break;
    case 6: eval<TALLY_ENERGY, 1, 0>(); break;
    case 7: eval<TALLY_ENERGY, 1, 1>(); break;
    case 8: eval<TALLY_ALL, 0, 0>(); break;
    case 9: eval<TALLY_ALL, 0, 1>(); break;
    case 10: eval<TALLY_ALL, 1, 0>(); break;
    default: eval<TALLY_ALL, 1, 1>(); break;
  }
}

/* the force loop, specialised for energy/virial tallying, newton_bond and strain-type limits;
   positions and forces are read as contiguous rows (BondgranUtil::Vec3) */

template <int TALLY, int NEWTON_BOND, int STRAIN> void BondBondgran::eval()
{
  using namespace BondgranUtil;
  const auto *const x = (const Vec3 *) atom->x[0];
  auto *const f = (Vec3 *) atom->f[0];
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  const int nlocal = atom->nlocal;
  const Spring *const spring = springs.data();
  const double *const tension_limits = tension;
  const double *const compression_limits = compression;
  const int *const strain_types = strain_flag;
  double ebond_sum = 0.0;    // TALLY_ENERGY: energy, which ev_init set to 0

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
        if (TALLY != TALLY_NONE && eflag_either) ebond = BondgranLaw::energy(ka, stretch);
      } else {
        breaks->record_break(n, kind, stretch, ka);
        ebond = contact_of_broken(i1, i2, rsq, fbond);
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
    if (TALLY == TALLY_ALL) ev_tally(i1, i2, nlocal, NEWTON_BOND, ebond, fbond, delx, dely, delz);
    if (TALLY == TALLY_ENERGY) tally_energy<NEWTON_BOND>(ebond_sum, ebond, i1, i2, nlocal);
  }
  if (TALLY == TALLY_ENERGY) energy += ebond_sum;
}

/* The contact force (over distance, as fbond) and energy of the two spheres of a bond that broke
   since the bondlist was built: pair bondgran/contact's contact list has them only from its
   next build on. Zero unless they overlap. */

double BondBondgran::contact_of_broken(int i1, int i2, double rsq, double &fpair)
{
  fpair = 0.0;
  if (!contact) return 0.0;
  return contact->single(i1, i2, atom->type[i1], atom->type[i2], rsq, 1.0, 1.0, fpair);
}

/* Collective: check every bond once per run before it exerts a force. A bond beyond its limits
   before the first run of this bond style means its reference positions belong to another
   configuration (later runs may start from anywhere, e.g. after displace_atoms). */

void BondBondgran::validate(double **ref)
{
  double **x = atom->x;
  tagint *tag = atom->tag;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;

  std::string problem;
  double longest = 0.0;    // longest length an intact bond can reach before it breaks
  for (int n = 0; n < nbondlist; n++) {
    const int btype = bondlist[n][2];
    if (btype <= 0) continue;
    const int i1 = bondlist[n][0], i2 = bondlist[n][1];
    const double r0 = rest_length(ref, i1, i2);
    const double dx = x[i1][0] - x[i2][0], dy = x[i1][1] - x[i2][1], dz = x[i1][2] - x[i2][2];
    const double stretch = sqrt(dx * dx + dy * dy + dz * dz) - r0;
    const double tension_limit = limit(tension[btype], strain_flag[btype], r0);
    const double compression_limit = limit(compression[btype], strain_flag[btype], r0);
    longest = MAX(longest, r0 + tension_limit);
    if (!problem.empty()) continue;
    if (!(r0 > 0.0) || !std::isfinite(r0))
      problem = fmt::format(
          "bond_style bondgran: bond {}-{} has rest length {}: its atoms' reference positions are "
          "missing or equal. Read the data file with bondgran/read_data, or create the bonds "
          "with bondgran/create", tag[i1], tag[i2], r0);
    else if (first_run && !breaks->replaying(tag[i1], tag[i2]) &&
             BondgranLaw::break_kind(stretch, tension_limit, compression_limit))
      problem = fmt::format(
          "bond_style bondgran: bond {}-{} starts with l - l0 = {} at step {}, beyond its break "
          "limits (+{} / -{}); the reference positions do not belong to this configuration or "
          "the limits are too small", tag[i1], tag[i2], stretch, update->ntimestep,
          tension_limit, compression_limit);
  }
  BondgranUtil::error_all_if(lmp, !problem.empty(), problem, FLERR);
  first_run = 0;

  double longest_all;
  MPI_Allreduce(&longest, &longest_all, 1, MPI_DOUBLE, MPI_MAX, world);
  const double cutghost = MAX(neighbor->cutneighmax, comm->cutghostuser);
  if (longest_all > cutghost)
    error->all(FLERR,
               "bond_style bondgran: a bond can stretch to {} before it breaks, longer than the "
               "ghost cut-off {}; a partner could go missing. Use 'comm_modify cutoff {}' or larger",
               longest_all, cutghost, longest_all);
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

/* bond_style bondgran [log FILE | log/append FILE] [dt/safety S|none] */

void BondBondgran::settings(int narg, char **arg)
{
  for (int iarg = 0; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg)
      error->all(FLERR, "bond_style bondgran: keyword {} needs a value", arg[iarg]);
    if (strcmp(arg[iarg], "log") == 0 || strcmp(arg[iarg], "log/append") == 0) {
      logname = arg[iarg + 1];
      log_append = strcmp(arg[iarg], "log/append") == 0;
    } else if (strcmp(arg[iarg], "dt/safety") == 0) {
      if (strcmp(arg[iarg + 1], "none") == 0) {
        dt_safety = 0.0;
      } else {
        dt_safety = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!(dt_safety > 0.0) || !std::isfinite(dt_safety))
          error->all(FLERR, "bond_style bondgran: dt/safety must be > 0 or 'none' (got {})",
                     arg[iarg + 1]);
      }
    } else {
      error->all(FLERR, "bond_style bondgran: unknown keyword {} (expected log, log/append or "
                        "dt/safety)", arg[iarg]);
    }
  }
  // here, where the script names the style, so that the companions take its place among the
  // fixes; a style read from a restart file (no settings) makes them in init_style, where
  // restart files still give them their state back
  if (domain->box_exist) create_companions();
}

/* What this style needs, made once: special_bonds lj/coul 0 1 1 where the weights are
   LAMMPS's defaults, the reference-position store where no data file made it, the break
   bookkeeper and the time-step check after it. */

void BondBondgran::create_companions()
{
  BondgranUtil::ensure_special_bonds(lmp, "bond_style bondgran");
  BondgranReference::require(lmp, "bond_style bondgran");
  if (modify->find_fix(FixBondgranBreaks::ID) < 0) {
    modify->add_fix(fmt::format("{} all BONDGRAN/BREAKS{}", FixBondgranBreaks::ID,
                                logname.empty() ? std::string()
                                : fmt::format(" {} {}", log_append ? "log/append" : "log",
                                              logname)));
    modify->add_fix(fmt::format("{} all BONDGRAN/TIMESTEP {:.17g}", FixBondgranTimestep::ID,
                                dt_safety));
    own_companions = true;
  }
}

void BondBondgran::init_style()
{
  BondgranUtil::check_spheres(lmp, 1, "bond_style bondgran");    // groupbit 1 = group all
  create_companions();
  const int ifix = modify->find_fix(FixBondgranBreaks::ID);
  if (ifix < 0 || strcmp(modify->fix[ifix]->style, "BONDGRAN/BREAKS") != 0)
    error->all(FLERR, "bond_style bondgran: fix {} is not its BONDGRAN/BREAKS fix; give your "
                      "own fix another ID", FixBondgranBreaks::ID);
  breaks = dynamic_cast<FixBondgranBreaks *>(modify->fix[ifix]);
  ref_index = BondgranReference::index(lmp, "bond_style bondgran");
  contact = dynamic_cast<PairBondgranContact *>(force->pair_match("^bondgran/contact", 0));
  for (int n = 1; n <= 3; n++)
    if (contact && (force->special_lj[n] != (n == 1 ? 0.0 : 1.0) ||
                    force->special_coul[n] != force->special_lj[n]))
      error->all(FLERR, "bond_style bondgran with pair bondgran/contact requires 'special_bonds "
                        "lj/coul 0 1 1': a bonded pair is not a contact, and the special lists "
                        "are just the bond partners (the bondgran styles set it where the weights "
                        "are LAMMPS's defaults)");
  if (force->pair && !contact && comm->me == 0)
    error->warning(FLERR, "bond_style bondgran: pair style {} also acts on bonded pairs",
                   force->pair_style);
  any_strain = 0;
  for (int t = 1; t <= atom->nbondtypes; t++) any_strain |= strain_flag[t];
  validate_pending = 1;
  longest_reach = -1.0;
}

/* the per-bond constants, in LAMMPS's memory report */

double BondBondgran::memory_usage()
{
  return Bond::memory_usage() + (double) springs.capacity() * sizeof(Spring);
}

/* LAMMPS's communication cut-off check (Comm::get_comm_cutoff, which multiplies by 1.5 and warns
   when the ghost cut-off is shorter): the longest length a bond can reach before it breaks, its
   rest length plus its tension limit, over the owned atoms' bonds whose partner is present; rest
   lengths are per bond (see the file comment), so this is the longest over all types, known once
   per run. validate() checks the same length against the ghost cut-off exactly. */

double BondBondgran::equilibrium_distance(int /*type*/)
{
  if (longest_reach < 0.0) {
    double mine = 0.0;
    if (modify->find_fix(BondgranReference::FIX_ID) >= 0) {
      double **ref = atom->darray[BondgranReference::index(lmp, "bond_style bondgran")];
      for (int i = 0; i < atom->nlocal; i++)
        for (int m = 0; m < atom->num_bond[i]; m++) {
          const int type = atom->bond_type[i][m], j = atom->map(atom->bond_atom[i][m]);
          if (type <= 0 || j < 0 || !setflag || !setflag[type]) continue;
          const double r0 = rest_length(ref, i, j);
          mine = MAX(mine, r0 + limit(tension[type], strain_flag[type], r0));
        }
    }
    MPI_Allreduce(&mine, &longest_reach, 1, MPI_DOUBLE, MPI_MAX, world);
  }
  return longest_reach / 1.5;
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

/* the dt/safety setting, for a style read from a restart file (the break log is not: a script
   that continues it names it again, with log/append) */

void BondBondgran::write_restart_settings(FILE *fp)
{
  fwrite(&dt_safety, sizeof(double), 1, fp);
}

void BondBondgran::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) utils::sfread(FLERR, &dt_safety, sizeof(double), 1, fp, nullptr, error);
  MPI_Bcast(&dt_safety, 1, MPI_DOUBLE, 0, world);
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
