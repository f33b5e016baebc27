/* bondgran: fix BONDGRAN/BREAKS. See bondgran_breaks.h for the handshake with bond_style
   bondgran, and doc/bond_bondgran.md.

   fix bondgran all BONDGRAN/BREAKS [log FILE | log/append FILE]    (made by bond_style bondgran)

   - record_break marks the bond's bondlist entry broken (the bond style treats the pair as a
     contact until the lists are built again); once the force evaluation is over (pre_reverse,
     before any fix or output reads the counts) all breaks are applied on every rank: the bond
     leaves both atoms' bond lists and special 1-2 lists (so pair bondgran/contact finds the pair
     at its next list build), the counts and atom->nbonds (thermo keyword "bonds") change, and
     the log gets one line per break (step, atoms, kind, position, stretch, energy); every write
     of the log is checked;
   - a restart file written at a step with breaks carries them, and a run resumed from it puts
     them back for its set-up evaluation (setup_pre_exchange), which breaks them again. */

#include "fix_bondgran_breaks.h"

#include "bondgran_contact_law.h"
#include "bondgran_ownership.h"
#include "bondgran_util.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "neighbor.h"
#include "special.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixBondgranBreaks::FixBondgranBreaks(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), energy_broken(0.0), shear(false), logfp(nullptr), contact(nullptr),
    applied_step(-1), replay_step(-1), replay_active(false)
{
  if (strcmp(id, ID) != 0)
    error->all(FLERR, "fix {} is created by bond_style bondgran itself (as fix {}), not by input "
                      "scripts; give its options to the bond style: 'bond_style bondgran log "
                      "FILE'", style, ID);
  nbroken[0] = nbroken[1] = nbroken[2] = 0.0;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;

  bool append = false;
  int iarg = 3;
  if (iarg + 1 < narg && (strcmp(arg[iarg], "log") == 0 || strcmp(arg[iarg], "log/append") == 0)) {
    logname = arg[iarg + 1];
    append = strcmp(arg[iarg], "log/append") == 0;
    iarg += 2;
  }
  if (iarg < narg && strcmp(arg[iarg], "shear") == 0) {
    shear = true;
    iarg++;
  }
  if (iarg != narg)
    error->all(FLERR, "fix {}: expected [log FILE | log/append FILE] [shear]", style);
  vector_flag = 1;
  size_vector = shear ? 5 : 4;
  if (!logname.empty() && comm->me == 0) {
    logfp = fopen(logname.c_str(), append ? "a" : "w");
    if (!logfp)
      error->one(FLERR, "bond_style bondgran: cannot open the break log {}: {}", logname,
                 utils::getsyserror());
    if (!append)
      fprintf(logfp, "# bond breaks: step atom1 atom2 kind(1=tension,2=compression%s) x y z "
                     "stretch(l-l0) energy\n", shear ? ",3=shear" : "");
    check_log();
  }
}

FixBondgranBreaks::~FixBondgranBreaks()
{
  if (logfp) fclose(logfp);
}

int FixBondgranBreaks::setmask()
{
  return PRE_EXCHANGE | PRE_REVERSE;
}

/* a break log that cannot be written stops the run instead of losing data */

void FixBondgranBreaks::check_log()
{
  if (fflush(logfp) != 0 || ferror(logfp))
    error->one(FLERR, "bond_style bondgran: writing the break log {} failed: {} (disk full?)",
               logname, utils::getsyserror());
}

void FixBondgranBreaks::init()
{
  contact = BondgranContactLaw::of(lmp);
}

/* A run that starts at the step a restart file was written, which broke bonds: put those bonds
   back into their slots (and the special lists) before the set-up makes ghosts and lists
   (Special::build drops the ghosts; the set-up makes them anew after this), so that
   the lists and the set-up evaluation are those of the uninterrupted run at that step; the
   evaluation then finds the same breaks, which setup_pre_reverse applies as pre_reverse did. */

void FixBondgranBreaks::setup_pre_exchange()
{
  if (replay_pairs.empty() || replay_step != update->ntimestep) return;
  int *num_bond = atom->num_bond;
  int **bond_type = atom->bond_type;
  tagint **bond_atom = atom->bond_atom;
  for (auto s = replay_slots.rbegin(); s != replay_slots.rend(); ++s) {    // undo in reverse
    const int i = atom->map((tagint) s->owner);
    if (i < 0 || i >= atom->nlocal) continue;
    const int slot = (int) s->slot;
    if (num_bond[i] >= atom->bond_per_atom || slot > num_bond[i])
      error->one(FLERR, "bond_style bondgran: restart file lists a broken bond {}-{} in slot "
                        "{} that atom {} cannot hold", (tagint) s->owner, (tagint) s->partner,
                 slot, (tagint) s->owner);
    for (int m = num_bond[i]; m > slot; m--) {
      bond_atom[i][m] = bond_atom[i][m - 1];
      bond_type[i][m] = bond_type[i][m - 1];
    }
    bond_atom[i][slot] = (tagint) s->partner;
    bond_type[i][slot] = (int) s->type;
    num_bond[i]++;
  }
  Special special(lmp);
  special.build();
  replay_active = true;
}

void FixBondgranBreaks::setup_pre_reverse(int /*eflag*/, int /*vflag*/)
{
  if (replay_active) {    // the set-up evaluation re-derived them: now they break as before
    apply_breaks(replay_pairs);
    replay_active = false;
  }
  replay_pairs.clear();
  replay_slots.clear();
  flush_breaks();
}

void FixBondgranBreaks::pre_reverse(int /*eflag*/, int /*vflag*/)
{
  flush_breaks();
}

bool FixBondgranBreaks::replaying(tagint t1, tagint t2) const
{
  if (!replay_active) return false;
  const tagint lo = MIN(t1, t2), hi = MAX(t1, t2);
  for (size_t p = 0; p < replay_pairs.size(); p += 2)
    if (replay_pairs[p] == lo && replay_pairs[p + 1] == hi) return true;
  return false;
}

/* With newton_bond off a bond between two ranks is in both ranks' bondlists; one reports it
   (bondgran_ownership.h). */

void FixBondgranBreaks::record_break(int n, int kind, double stretch, double energy)
{
  int *entry = neighbor->bondlist[n];
  const int i1 = entry[0], i2 = entry[1];
  BondgranBreaks::mark_broken(entry);
  double **x = atom->x;
  tagint *tag = atom->tag;
  if (replaying(tag[i1], tag[i2])) return;    // counted and logged before the restart file
  if (!BondgranOwnership::counts(force->newton_bond, i1, i2, atom->nlocal, tag)) return;

  // the potential energy the break removes: the bond's, less the contact's that the pair
  // keeps from the next evaluation on (a compression break leaves the spheres overlapping)
  double released = energy;
  const double dx = x[i1][0] - x[i2][0], dy = x[i1][1] - x[i2][1], dz = x[i1][2] - x[i2][2];
  const double rsq = dx * dx + dy * dy + dz * dz;
  const double radsum = atom->radius[i1] + atom->radius[i2];
  if (contact && rsq < radsum * radsum) {
    double fpair;
    released -= contact->central_contact(i1, i2, rsq, fpair);
  }
  pending.push_back({(double) update->ntimestep, (double) MIN(tag[i1], tag[i2]),
                     (double) MAX(tag[i1], tag[i2]), (double) kind,
                     0.5 * (x[i1][0] + x[i2][0]), 0.5 * (x[i1][1] + x[i2][1]),
                     0.5 * (x[i1][2] + x[i2][2]), stretch, released});
}

/* Collective: add this evaluation's breaks to the totals, keep atom->nbonds in step, apply them
   on every rank, write the log. */

void FixBondgranBreaks::flush_breaks()
{
  double mine[4] = {0.0, 0.0, 0.0, 0.0}, all[4];
  for (const Break &b : pending) {
    mine[(int) b.kind - 1] += 1.0;
    mine[3] += b.energy;
  }
  MPI_Allreduce(mine, all, 4, MPI_DOUBLE, MPI_SUM, world);
  for (int k = 0; k < 3; k++) nbroken[k] += all[k];
  energy_broken += all[3];
  const bigint nbreak = (bigint) (all[0] + all[1] + all[2]);
  atom->nbonds -= nbreak;

  if (nbreak > 0) {
    // every rank learns every break: either atom of a broken bond may be owned anywhere
    const double *first = (const double *) pending.data();
    const std::vector<double> values = BondgranUtil::gather(
        lmp, std::vector<double>(first, first + pending.size() * BREAK_VALUES), true);
    const auto *begin = (const Break *) values.data();
    std::vector<Break> gathered(begin, begin + values.size() / BREAK_VALUES);
    std::vector<tagint> pairs;
    for (const Break &b : gathered) {
      pairs.push_back((tagint) b.tag1);
      pairs.push_back((tagint) b.tag2);
    }
    apply_breaks(pairs);
    if (logfp) {
      // the same order for any number of ranks
      std::sort(gathered.begin(), gathered.end(), [](const Break &a, const Break &b) {
        return a.tag1 != b.tag1 ? a.tag1 < b.tag1 : a.tag2 < b.tag2;
      });
      for (const Break &b : gathered)
        fprintf(logfp, "%.0f %.0f %.0f %.0f %.17g %.17g %.17g %.17g %.17g\n", b.step, b.tag1,
                b.tag2, b.kind, b.x, b.y, b.z, b.stretch, b.energy);
      check_log();
    }
  }
  pending.clear();
}

/* A broken bond leaves the bond lists and the special 1-2 lists of its owned atoms (the
   special lists then hold just the intact bonds: pair bondgran/contact takes the pair into its
   contact list at its next build). pairs: t1 t2 of each break. */

void FixBondgranBreaks::apply_breaks(const std::vector<tagint> &pairs)
{
  using BondgranUtil::erase_at;
  using BondgranUtil::find_tag;
  if (update->ntimestep != applied_step) {
    applied_step = update->ntimestep;
    applied_pairs.clear();
    emptied.clear();
  }
  applied_pairs.insert(applied_pairs.end(), pairs.begin(), pairs.end());
  int *num_bond = atom->num_bond;
  int **bond_type = atom->bond_type;
  tagint **bond_atom = atom->bond_atom;
  int **nspecial = atom->nspecial;
  tagint **special = atom->special;
  for (size_t p = 0; p < pairs.size(); p += 2) {
    for (int side = 0; side < 2; side++) {
      const int i = atom->map(pairs[p + side]);
      if (i < 0 || i >= atom->nlocal) continue;
      const tagint partner = pairs[p + 1 - side];
      int m = find_tag(bond_atom[i], num_bond[i], partner);
      if (m >= 0) {    // one atom stores the bond with newton_bond on, both with it off
        emptied.push_back({(double) atom->tag[i], (double) partner, (double) bond_type[i][m],
                           (double) m});
        erase_at(bond_atom[i], num_bond[i], m);
        erase_at(bond_type[i], num_bond[i], m);
        num_bond[i]--;
      }
      m = find_tag(special[i], nspecial[i][0], partner);
      if (m >= 0) {
        erase_at(special[i], nspecial[i][2], m);
        for (int c = 0; c < 3; c++) nspecial[i][c]--;
      }
    }
  }
}

/* 1 = intact bonds, 2 = broken in tension, 3 = broken in compression,
   4 = potential energy the breaks released (bond energy less the contact energy a compression
   break leaves), 5 = broken in shear (with a law that breaks bonds in shear) */

double FixBondgranBreaks::compute_vector(int n)
{
  switch (n) {
    case 0: return (double) atom->nbonds;
    case 1: return nbroken[0];
    case 2: return nbroken[1];
    case 3: return energy_broken;
    default: return nbroken[2];
  }
}

/* Collective. The break counts and, if this step broke bonds, those breaks (in the order
   they were applied) and the bond slots they emptied (gathered from every rank): a run resumed
   from this file puts them back before its set-up (setup_pre_exchange), so that its first
   evaluation is that of the uninterrupted run. */

void FixBondgranBreaks::write_restart(FILE *fp)
{
  const bool broke_now = applied_step == update->ntimestep;
  const double *first = (const double *) emptied.data();
  const std::vector<double> slots = BondgranUtil::gather(
      lmp, std::vector<double>(first, first + (broke_now ? emptied.size() * SLOT_VALUES : 0)),
      false);
  if (comm->me != 0) return;

  // a law with shear breaks puts its count first, flagged by -1 (a count is never negative), so
  // that the simplest model's restart files stay as they were
  std::vector<double> list;
  if (shear) list = {-1.0, nbroken[2]};
  list.insert(list.end(), {nbroken[0], nbroken[1], energy_broken, (double) applied_step});
  const size_t npairs = broke_now ? applied_pairs.size() : 0;
  list.push_back((double) npairs);
  for (size_t p = 0; p < npairs; p++) list.push_back((double) applied_pairs[p]);
  list.push_back((double) slots.size());
  list.insert(list.end(), slots.begin(), slots.end());
  const int size = (int) (list.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list.data(), sizeof(double), list.size(), fp);
}

void FixBondgranBreaks::restart(char *buf)
{
  const auto *list = (const double *) buf;
  nbroken[2] = 0.0;
  if (list[0] < 0.0) {
    nbroken[2] = list[1];
    list += 2;
  }
  nbroken[0] = list[0];
  nbroken[1] = list[1];
  energy_broken = list[2];
  replay_step = (bigint) list[3];
  const int npairs = (int) list[4];
  replay_pairs.assign(list + 5, list + 5 + npairs);
  const int nslots = (int) list[5 + npairs];
  const auto *slots = (const Slot *) (list + 6 + npairs);
  replay_slots.assign(slots, slots + nslots / SLOT_VALUES);
}
