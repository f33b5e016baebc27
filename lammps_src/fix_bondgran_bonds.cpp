/* bondgran: the owner of "a bond broke". See doc/fix_bondgran_bonds.md.

   fix ID all bondgran/bonds [log FILE | log/append FILE] [dt/safety S|none]

   - bond_style bondgran only tests its bonds against the limits and reports each break here
     (record_break); this fix marks the bond's bondlist entry broken (its type negated: the bond
     style treats the pair as a contact until the lists are built again), and at the end of the
     step applies all breaks on every rank: the bond leaves both atoms' bond lists and special
     1-2 lists (so pair bondgran/contact finds the pair at its next list build), the counts and
     atom->nbonds (thermo keyword "bonds") change, and the log gets one line per break (step,
     atoms, kind, position, stretch, energy);
   - writes the reference positions (rest lengths, see bondgran_reference.h) into data files at
     full precision: the property/atom fix that stores them writes "%g" (6 digits) in this LAMMPS
     version, which would pre-stress every bond after a write_data/read_data round trip, so this
     fix writes that section instead (as "Bond Reference Positions", which MDAnalysis skips) and
     switches the property/atom copy off while it exists; every write of the break log and of
     that section is checked;
   - stops a run whose dt is too large for the estimate of compute bondgran/dt. */

#include "fix_bondgran_bonds.h"

#include "bondgran_law.h"
#include "bondgran_reference.h"
#include "bondgran_util.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "neighbor.h"
#include "pair.h"
#include "special.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr double DEFAULT_DT_SAFETY = 0.5;

FixBondgranBonds::FixBondgranBonds(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), ref_index(-1), energy_broken(0.0),
    dt_safety(DEFAULT_DT_SAFETY), dt_critical(INFINITY), dt_compute_id(nullptr), logfp(nullptr),
    contact(nullptr), applied_step(-1), replay_step(-1), replay_active(false)
{
  nbroken[0] = nbroken[1] = 0.0;
  nevery = 1;
  vector_flag = 1;
  size_vector = 5;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  wd_section = 1;

  bool append = false;
  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 1 >= narg)
      error->all(FLERR, "fix bondgran/bonds: keyword {} needs a value", arg[iarg]);
    if (strcmp(arg[iarg], "log") == 0 || strcmp(arg[iarg], "log/append") == 0) {
      logname = arg[iarg + 1];
      append = strcmp(arg[iarg], "log/append") == 0;
    } else if (strcmp(arg[iarg], "dt/safety") == 0) {
      if (strcmp(arg[iarg + 1], "none") == 0) dt_safety = 0.0;
      else {
        dt_safety = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!(dt_safety > 0.0))
          error->all(FLERR, "fix bondgran/bonds: dt/safety must be > 0 or 'none' (got {})",
                     arg[iarg + 1]);
      }
    } else {
      error->all(FLERR, "fix bondgran/bonds: unknown keyword {} (expected log, log/append "
                        "or dt/safety)", arg[iarg]);
    }
    iarg += 2;
  }
  find_reference_fix();
  dt_compute_id = utils::strdup(std::string(id) + "_dt");
  modify->add_compute(fmt::format("{} all bondgran/dt", dt_compute_id));

  if (!logname.empty() && comm->me == 0) {
    logfp = fopen(logname.c_str(), append ? "a" : "w");
    if (!logfp)
      error->one(FLERR, "fix bondgran/bonds: cannot open log file {}: {}", logname,
                 utils::getsyserror());
    if (!append)
      fprintf(logfp, "# bond breaks: step atom1 atom2 kind(1=tension,2=compression) x y z "
                     "stretch(l-l0) energy\n");
    check_log();
  }
}

FixBondgranBonds::~FixBondgranBonds()
{
  if (logfp) fclose(logfp);
  // give the reference fix its own data-file section back (it is still in the fix list here)
  const int ifix = modify->find_fix(BondgranReference::FIX_ID);
  if (ifix >= 0) modify->fix[ifix]->wd_section = 1;
  modify->delete_compute(dt_compute_id);
  delete[] dt_compute_id;
}

int FixBondgranBonds::setmask()
{
  return PRE_EXCHANGE | END_OF_STEP;
}

void FixBondgranBonds::find_reference_fix()
{
  Fix *ref = BondgranReference::find_fix(lmp, "fix bondgran/bonds");
  ref_index = BondgranReference::index(lmp, "fix bondgran/bonds");
  ref->wd_section = 0;    // this fix writes the same section at full precision
}

/* a break log or data file that cannot be written stops the run instead of losing data */

static void check_written(LAMMPS *lmp, FILE *fp, const std::string &what)
{
  if (fflush(fp) != 0 || ferror(fp))
    lmp->error->one(FLERR, "fix bondgran/bonds: writing {} failed: {} (disk full?)", what,
                    utils::getsyserror());
}

void FixBondgranBonds::check_log()
{
  check_written(lmp, logfp, "the break log " + logname);
}

void FixBondgranBonds::init()
{
  find_reference_fix();
  if (strcmp(group->names[igroup], "all") != 0)
    error->all(FLERR, "fix bondgran/bonds must be defined for group all");
  contact = force->pair_match("^bondgran/contact", 0);
}

void FixBondgranBonds::setup(int /*vflag*/)
{
  if (replay_active) {    // the set-up evaluation re-derived them: now they break as before
    apply_breaks(replay_pairs);
    replay_active = false;
  }
  replay_pairs.clear();
  replay_slots.clear();
  flush_breaks();

  const int icompute = modify->find_compute(dt_compute_id);
  dt_critical = modify->compute[icompute]->compute_scalar();
  const double dt = update->dt;
  if (comm->me == 0)
    utils::logmesg(lmp, "fix bondgran/bonds: critical time step estimate {:.6g} (Gershgorin "
                        "bound over intact bonds and current contacts); dt = {:.6g} = {:.4g} of "
                        "it\n", dt_critical, dt, dt / dt_critical);
  if (dt_safety > 0.0 && dt > dt_safety * dt_critical)
    error->all(FLERR, "fix bondgran/bonds: timestep {} exceeds {} x the critical time step {} "
                      "of the stiffest spring and lightest sphere; velocity Verlet would be "
                      "unstable or inaccurate. Reduce the timestep, or override with "
                      "'dt/safety none'", dt, dt_safety, dt_critical);
}

/* A run that starts at the step a restart file was written, which broke bonds: put those bonds
   back into their slots (and the special lists) before the set-up makes ghosts and lists
   (Special::build drops the ghosts; the set-up makes them anew after this), so that
   the lists and the set-up evaluation are those of the uninterrupted run at that step; the
   evaluation then finds the same breaks, which setup() applies as end_of_step() did. */

void FixBondgranBonds::setup_pre_exchange()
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
      error->one(FLERR, "fix bondgran/bonds: restart file lists a broken bond {}-{} in slot "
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

bool FixBondgranBonds::replaying(tagint t1, tagint t2) const
{
  if (!replay_active) return false;
  const tagint lo = MIN(t1, t2), hi = MAX(t1, t2);
  for (size_t p = 0; p < replay_pairs.size(); p += 2)
    if (replay_pairs[p] == lo && replay_pairs[p + 1] == hi) return true;
  return false;
}

void FixBondgranBonds::end_of_step()
{
  flush_breaks();
}

/* Bond n of the bondlist broke: its type is negated, which bond_style bondgran reads as "a
   contact until the bondlist is built again"; the rest is applied at the end of the step.
   With newton_bond off a bond between two ranks is in both ranks' bondlists; the rank of its
   first atom reports it. */

void FixBondgranBonds::record_break(int n, int kind, double stretch, double ka)
{
  int **bondlist = neighbor->bondlist;
  const int i1 = bondlist[n][0], i2 = bondlist[n][1];
  bondlist[n][2] = -bondlist[n][2];
  double **x = atom->x;
  tagint *tag = atom->tag;
  if (replaying(tag[i1], tag[i2])) return;    // counted and logged before the restart file
  if (!(force->newton_bond || i2 < atom->nlocal || tag[i1] < tag[i2])) return;

  // the potential energy the break removes: the bond's, less the contact's that the pair
  // keeps from the next evaluation on (a compression break leaves the spheres overlapping)
  double released = BondgranLaw::energy(ka, stretch);
  const double dx = x[i1][0] - x[i2][0], dy = x[i1][1] - x[i2][1], dz = x[i1][2] - x[i2][2];
  const double rsq = dx * dx + dy * dy + dz * dz;
  const double radsum = atom->radius[i1] + atom->radius[i2];
  if (contact && rsq < radsum * radsum) {
    double fpair;
    released -= contact->single(i1, i2, atom->type[i1], atom->type[i2], rsq, 1.0, 1.0, fpair);
  }
  pending.push_back({(double) update->ntimestep, (double) MIN(tag[i1], tag[i2]),
                     (double) MAX(tag[i1], tag[i2]), (double) kind,
                     0.5 * (x[i1][0] + x[i2][0]), 0.5 * (x[i1][1] + x[i2][1]),
                     0.5 * (x[i1][2] + x[i2][2]), stretch, released});
}

/* Collective: add this step's breaks to the totals, keep atom->nbonds in step, apply them on
   every rank, write the log. */

void FixBondgranBonds::flush_breaks()
{
  double mine[3] = {0.0, 0.0, 0.0}, all[3];
  for (const Break &b : pending) {
    mine[(int) b.kind - 1] += 1.0;
    mine[2] += b.energy;
  }
  MPI_Allreduce(mine, all, 3, MPI_DOUBLE, MPI_SUM, world);
  nbroken[0] += all[0];
  nbroken[1] += all[1];
  energy_broken += all[2];
  const bigint nbreak = (bigint) (all[0] + all[1]);
  atom->nbonds -= nbreak;

  if (nbreak > 0) {
    // every rank learns every break: either atom of a broken bond may be owned anywhere
    const int nprocs = comm->nprocs;
    int nsend = (int) pending.size() * BREAK_VALUES;
    std::vector<int> counts(nprocs), displs(nprocs);
    MPI_Allgather(&nsend, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
    int ntotal = 0;
    for (int p = 0; p < nprocs; p++) {
      displs[p] = ntotal;
      ntotal += counts[p];
    }
    std::vector<Break> gathered(ntotal / BREAK_VALUES);
    MPI_Allgatherv((double *) pending.data(), nsend, MPI_DOUBLE, (double *) gathered.data(),
                   counts.data(), displs.data(), MPI_DOUBLE, world);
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

void FixBondgranBonds::apply_breaks(const std::vector<tagint> &pairs)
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
   break leaves), 5 = critical time step estimate */

double FixBondgranBonds::compute_vector(int n)
{
  switch (n) {
    case 0: return (double) atom->nbonds;
    case 1: return nbroken[0];
    case 2: return nbroken[1];
    case 3: return energy_broken;
    default: return dt_critical;
  }
}

/* Collective. The break counts and, if this step broke bonds, those breaks (in the order
   they were applied) and the bond slots they emptied (gathered from every rank): a run resumed
   from this file puts them back before its set-up (setup_pre_exchange), so that its first
   evaluation is that of the uninterrupted run. */

void FixBondgranBonds::write_restart(FILE *fp)
{
  const bool broke_now = applied_step == update->ntimestep;
  std::vector<double> slots;
  int nsend = broke_now ? (int) emptied.size() * SLOT_VALUES : 0;
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs);
  MPI_Gather(&nsend, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  int ntotal = 0;
  for (int p = 0; p < comm->nprocs; p++) {
    displs[p] = ntotal;
    ntotal += counts[p];
  }
  if (comm->me == 0) slots.resize(ntotal);
  MPI_Gatherv((double *) emptied.data(), nsend, MPI_DOUBLE, slots.data(), counts.data(),
              displs.data(), MPI_DOUBLE, 0, world);
  if (comm->me != 0) return;

  std::vector<double> list = {nbroken[0], nbroken[1], energy_broken, (double) applied_step};
  const size_t npairs = broke_now ? applied_pairs.size() : 0;
  list.push_back((double) npairs);
  for (size_t p = 0; p < npairs; p++) list.push_back((double) applied_pairs[p]);
  list.push_back((double) slots.size());
  list.insert(list.end(), slots.begin(), slots.end());
  const int size = (int) (list.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list.data(), sizeof(double), list.size(), fp);
}

void FixBondgranBonds::restart(char *buf)
{
  const auto *list = (const double *) buf;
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

/* data file section with the reference positions, in the layout fix property/atom reads */

void FixBondgranBonds::write_data_section_size(int /*mth*/, int &nx, int &ny)
{
  nx = atom->nlocal;
  ny = 4;
}

void FixBondgranBonds::write_data_section_pack(int /*mth*/, double **buf)
{
  double **ref = atom->darray[ref_index];
  for (int i = 0; i < atom->nlocal; i++) {
    buf[i][0] = ubuf(atom->tag[i]).d;
    for (int d = 0; d < 3; d++) buf[i][1 + d] = ref[i][d];
  }
}

void FixBondgranBonds::write_data_section_keyword(int /*mth*/, FILE *fp)
{
  // fprintf, not fmt::print, which throws on a full disk: check_written reports it instead
  fprintf(fp, "\n%s # x y z of each atom when its bonds were made (rest lengths); read with "
              "bondgran/read_data\n\n", BondgranReference::SECTION);
}

void FixBondgranBonds::write_data_section(int /*mth*/, FILE *fp, int n, double **buf,
                                          int /*index*/)
{
  for (int i = 0; i < n; i++)
    fprintf(fp, TAGINT_FORMAT " %.17g %.17g %.17g\n", (tagint) ubuf(buf[i][0]).i, buf[i][1],
            buf[i][2], buf[i][3]);
  // the last section write_data writes: once it is flushed, a full disk cannot truncate the file
  // unnoticed
  check_written(lmp, fp, "the data file");
}
