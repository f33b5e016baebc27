/* bondgran: the machinery every bondgran bond style shares. See bond_bondgran_base.h.

   Rest lengths: l0 of a bond is the distance of its two atoms' reference positions, which are
   per-atom values (bondgran_reference.h) set when the bonds are created. All bonds are created
   at once from one configuration, so this equals "the initial centre distance" and, unlike
   per-slot storage, does not depend on bond list order or the newton_bond setting.

   Breaking: a bond style only tests each bond against its limits and reports a break to its
   companion fix BONDGRAN/BREAKS (the handshake: bondgran_breaks.h), which applies it everywhere
   (bond and special lists, the contact style's neighbour list, counts and log). The pair of a
   broken bond is a contact from the evaluation in which it breaks: in that evaluation the bond
   style applies the contact law to it (the contact style has already run and skipped the
   pair), from the next list build on the contact style does. So a compression break never
   leaves a step without force.

   Companions: like LAMMPS's BPM bond styles, a bond style creates what it needs, so that a script
   names only the styles: fix BONDGRAN/BREAKS (ID bondgran) with the break log, fix
   BONDGRAN/TIMESTEP (ID bondgran_dt) with the dt/safety check, and the reference-position store
   where no data file made it (after read_restart). */

#include "bond_bondgran_base.h"

#include "bondgran_compat.h"
#include "bondgran_contact_law.h"
#include "bondgran_reference.h"
#include "bondgran_util.h"
#include "fix_bondgran_breaks.h"
#include "fix_bondgran_timestep.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

static constexpr double DEFAULT_DT_SAFETY = 0.5;

BondBondgranBase::BondBondgranBase(LAMMPS *lmp, const char *who) :
    Bond(lmp), who(who), ref_index(-1), validate_pending(1), first_run(1), longest_reach(-1.0),
    breaks(nullptr), contact(nullptr), log_append(false), dt_safety(DEFAULT_DT_SAFETY),
    own_companions(false), shear_breaks(false)
{
  writedata = 1;
}

BondBondgranBase::~BondBondgranBase()
{
  if (own_companions) {
    modify->delete_fix(FixBondgranTimestep::ID);
    modify->delete_fix(FixBondgranBreaks::ID);
  }
}

/* the distance of the reference positions of atoms i and j (periodic: whether any dimension is) */

double BondBondgranBase::rest_length(double **ref, int i, int j) const
{
  double d[3] = {ref[i][0] - ref[j][0], ref[i][1] - ref[j][1], ref[i][2] - ref[j][2]};
  if (domain->xperiodic || domain->yperiodic || domain->zperiodic)
    BondgranCompat::minimum_image(domain, d);
  return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

double BondBondgranBase::rest_length(int i, int j) const
{
  return rest_length(atom->darray[ref_index], i, j);
}

double BondBondgranBase::contact_of_broken(int i1, int i2, double rsq, double &fpair,
                                           bool breaking)
{
  fpair = 0.0;
  if (!contact || (!breaking && contact->sees_broken_pairs())) return 0.0;
  return contact->central_contact(i1, i2, rsq, fpair);
}

/* Collective: the longest length a bond reaches before it breaks, over the bonds that owned atoms
   store and whose partner is present, on all ranks (the one computation of the ghost reach: at
   init for LAMMPS's check, when the first run's ghosts do not exist yet, and again by validate,
   when they do) */

double BondBondgranBase::longest_reach_now()
{
  double mine = 0.0, all;
  if (modify->find_fix(BondgranReference::FIX_ID) >= 0) {
    double **ref = atom->darray[BondgranReference::index(lmp, who)];
    for (int i = 0; i < atom->nlocal; i++)
      for (int m = 0; m < atom->num_bond[i]; m++) {
        const int type = atom->bond_type[i][m], j = atom->map(atom->bond_atom[i][m]);
        if (type <= 0 || j < 0 || !setflag || !setflag[type]) continue;
        mine = MAX(mine, reach(type, rest_length(ref, i, j)));
      }
  }
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  return all;
}

/* Collective: check every bond once per run before it exerts a force. A bond beyond its limits
   before the first run of this bond style means its reference positions belong to another
   configuration (later runs may start from anywhere, e.g. after displace_atoms). */

void BondBondgranBase::validate(double **ref)
{
  tagint *tag = atom->tag;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;

  std::string problem;
  for (int n = 0; n < nbondlist && problem.empty(); n++) {
    if (bondlist[n][2] <= 0) continue;
    const int i1 = bondlist[n][0], i2 = bondlist[n][1];
    const double r0 = rest_length(ref, i1, i2);
    if (!(r0 > 0.0) || !std::isfinite(r0))
      problem = fmt::format(
          "{}: bond {}-{} has rest length {}: its atoms' reference positions are missing or "
          "equal. Read the data file with bondgran/read_data, or create the bonds with "
          "bondgran/create", who, tag[i1], tag[i2], r0);
    else if (first_run && !breaks->replaying(tag[i1], tag[i2]))
      problem = starts_broken(n, r0);
  }
  BondgranUtil::error_all_if(lmp, !problem.empty(), problem, FLERR);
  first_run = 0;

  longest_reach = longest_reach_now();
  const double cutghost = MAX(neighbor->cutneighmax, comm->cutghostuser);
  if (longest_reach > cutghost)
    error->all(FLERR,
               "{}: a bond can stretch to {} before it breaks, longer than the ghost cut-off {}; "
               "a partner could go missing. Use 'comm_modify cutoff {}' or larger", who,
               longest_reach, cutghost, longest_reach);
}

/* bond_style NAME [log FILE | log/append FILE] [dt/safety S|none] */

void BondBondgranBase::settings(int narg, char **arg)
{
  for (int iarg = 0; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg) error->all(FLERR, "{}: keyword {} needs a value", who, arg[iarg]);
    if (strcmp(arg[iarg], "log") == 0 || strcmp(arg[iarg], "log/append") == 0) {
      logname = arg[iarg + 1];
      log_append = strcmp(arg[iarg], "log/append") == 0;
    } else if (strcmp(arg[iarg], "dt/safety") == 0) {
      if (strcmp(arg[iarg + 1], "none") == 0) {
        dt_safety = 0.0;
      } else {
        dt_safety = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!(dt_safety > 0.0) || !std::isfinite(dt_safety))
          error->all(FLERR, "{}: dt/safety must be > 0 or 'none' (got {})", who, arg[iarg + 1]);
      }
    } else {
      error->all(FLERR, "{}: unknown keyword {} (expected log, log/append or dt/safety)", who,
                 arg[iarg]);
    }
  }
  // here, where the script names the style, so that the companions take its place among the
  // fixes; a style read from a restart file (no settings) makes them in init_style, where
  // restart files still give them their state back
  if (domain->box_exist) create_companions();
}

/* What a bond style needs, made once: special_bonds lj/coul 0 1 1 where the weights are
   LAMMPS's defaults, the reference-position store where no data file made it, the break
   bookkeeper and the time-step check after it. */

void BondBondgranBase::create_companions()
{
  BondgranUtil::ensure_special_bonds(lmp, who);
  BondgranReference::require(lmp, who);
  if (modify->find_fix(FixBondgranBreaks::ID) < 0) {
    modify->add_fix(fmt::format("{} all BONDGRAN/BREAKS{}{}", FixBondgranBreaks::ID,
                                logname.empty() ? std::string()
                                : fmt::format(" {} {}", log_append ? "log/append" : "log",
                                              logname),
                                shear_breaks ? " shear" : ""));
    modify->add_fix(fmt::format("{} all BONDGRAN/TIMESTEP {:.17g}", FixBondgranTimestep::ID,
                                dt_safety));
    own_companions = true;
  }
}

void BondBondgranBase::init_style()
{
  BondgranUtil::check_spheres(lmp, 1, who);    // groupbit 1 = group all
  create_companions();
  const int ifix = modify->find_fix(FixBondgranBreaks::ID);
  if (ifix < 0 || strcmp(modify->fix[ifix]->style, "BONDGRAN/BREAKS") != 0)
    error->all(FLERR, "{}: fix {} is not its BONDGRAN/BREAKS fix; give your own fix another ID",
               who, FixBondgranBreaks::ID);
  breaks = dynamic_cast<FixBondgranBreaks *>(modify->fix[ifix]);
  ref_index = BondgranReference::index(lmp, who);
  contact = BondgranContactLaw::of(lmp);
  for (int n = 1; n <= 3; n++)
    if (contact && (force->special_lj[n] != (n == 1 ? 0.0 : 1.0) ||
                    force->special_coul[n] != force->special_lj[n]))
      error->all(FLERR, "{} with pair {} requires 'special_bonds lj/coul 0 1 1': a bonded pair "
                        "is not a contact, and the special lists are just the bond partners "
                        "(the bondgran styles set it where the weights are LAMMPS's defaults)",
                 who, force->pair_style);
  if (force->pair && !contact && comm->me == 0)
    error->warning(FLERR, "{}: pair style {} also acts on bonded pairs", who, force->pair_style);
  validate_pending = 1;
  longest_reach = -1.0;
}

/* LAMMPS's communication cut-off check (Comm::get_comm_cutoff, which multiplies by 1.5 and warns
   when the ghost cut-off is shorter): the longest length a bond can reach before it breaks, its
   rest length plus its tension limit; rest lengths are per bond (see the file comment), so this
   is the longest over all types. validate() checks the same length against the ghost cut-off
   exactly. */

double BondBondgranBase::equilibrium_distance(int /*type*/)
{
  if (longest_reach < 0.0) longest_reach = longest_reach_now();
  return longest_reach / 1.5;
}

/* the dt/safety setting, for a style read from a restart file (the break log is not: a script
   that continues it names it again, with log/append) */

void BondBondgranBase::write_restart_settings(FILE *fp)
{
  fwrite(&dt_safety, sizeof(double), 1, fp);
}

void BondBondgranBase::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) utils::sfread(FLERR, &dt_safety, sizeof(double), 1, fp, nullptr, error);
  MPI_Bcast(&dt_safety, 1, MPI_DOUBLE, 0, world);
}
