/* bondgran: bookkeeping fix of bond_style bondgran. See doc/fix_bondgran_bonds.md.

   fix ID all bondgran/bonds [reference REFID] [log FILE | log/append FILE] [dt/safety S|none]

   - counts breaks by kind, keeps atom->nbonds (thermo keyword "bonds") equal to the intact bonds,
     optionally logs every break (step, atoms, kind, position, stretch, energy) to FILE;
   - keeps pair bondgran/contact off intact bonds: marks their pairs in its neighbour list after
     every build, and at the end of a step with breaks removes the broken bonds from both atoms'
     special 1-2 lists and unmarks their pairs on every rank;
   - writes the reference positions (rest lengths) into data files at full precision: the
     property/atom fix that stores them writes "%g" (6 digits) in this LAMMPS version, which would
     pre-stress every bond after a write_data/read_data round trip, so this fix writes that
     section instead and switches the property/atom copy off while it exists;
   - estimates the critical time step at setup and stops a run whose dt is too large. */

#include "fix_bondgran_bonds.h"

#include "bond_bondgran.h"
#include "bondgran_util.h"
#include "fix_wall_bondgran.h"
#include "pair_bondgran_contact.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_property_atom.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr double DEFAULT_DT_SAFETY = 0.5;

FixBondgranBonds::FixBondgranBonds(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), ref_fix_id(nullptr), ref_index(-1), energy_broken(0.0),
    dt_safety(DEFAULT_DT_SAFETY), dt_critical(INFINITY), logfp(nullptr), contact(nullptr)
{
  nbroken[0] = nbroken[1] = 0.0;
  nevery = 1;
  vector_flag = 1;
  size_vector = 5;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  wd_section = 1;

  std::string ref_id = "bgref";
  std::string logname;
  bool append = false;
  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 1 >= narg)
      error->all(FLERR, "fix bondgran/bonds: keyword {} needs a value", arg[iarg]);
    if (strcmp(arg[iarg], "reference") == 0) {
      ref_id = arg[iarg + 1];
    } else if (strcmp(arg[iarg], "log") == 0 || strcmp(arg[iarg], "log/append") == 0) {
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
      error->all(FLERR, "fix bondgran/bonds: unknown keyword {} (expected reference, log, "
                        "log/append or dt/safety)", arg[iarg]);
    }
    iarg += 2;
  }
  ref_fix_id = utils::strdup(ref_id);
  find_reference_fix();

  if (!logname.empty() && comm->me == 0) {
    logfp = fopen(logname.c_str(), append ? "a" : "w");
    if (!logfp) error->one(FLERR, "fix bondgran/bonds: cannot open log file {}", logname);
    if (!append)
      fprintf(logfp, "# bond breaks: step atom1 atom2 kind(1=tension,2=compression) x y z "
                     "stretch(l-l0) energy\n");
  }
}

FixBondgranBonds::~FixBondgranBonds()
{
  if (logfp) fclose(logfp);
  // give the reference fix its own data-file section back (it is still in the fix list here)
  const int ifix = modify->find_fix(ref_fix_id);
  if (ifix >= 0) modify->fix[ifix]->wd_section = 1;
  delete[] ref_fix_id;
}

int FixBondgranBonds::setmask()
{
  return POST_NEIGHBOR | END_OF_STEP;
}

FixPropertyAtom *FixBondgranBonds::find_reference_fix()
{
  const int ifix = modify->find_fix(ref_fix_id);
  if (ifix < 0 || strcmp(modify->fix[ifix]->style, "property/atom") != 0)
    error->all(FLERR, "fix bondgran/bonds: no property/atom fix with ID {}. The rest lengths "
                      "need 'fix {} all property/atom d2_bgref 3 ghost yes' before read_data "
                      "(and 'read_data FILE fix {} NULL {}' to read them)",
               ref_fix_id, ref_fix_id, ref_fix_id, ref_fix_id);
  Fix *ref = modify->fix[ifix];
  int flag, cols;
  ref_index = atom->find_custom("bgref", flag, cols);
  if (ref_index < 0 || flag != 1 || cols != 3 || ref->comm_border != 3)
    error->all(FLERR, "fix bondgran/bonds: fix {} must be exactly 'property/atom d2_bgref 3 "
                      "ghost yes' (bond partners that are ghost atoms need their reference "
                      "positions too)", ref_fix_id);
  ref->wd_section = 0;    // this fix writes the same section at full precision
  return (FixPropertyAtom *) ref;
}

void FixBondgranBonds::init()
{
  find_reference_fix();
  contact = (PairBondgranContact *) force->pair_match("^bondgran/contact", 0);
  if (strcmp(group->names[igroup], "all") != 0)
    error->all(FLERR, "fix bondgran/bonds must be defined for group all");
}

void FixBondgranBonds::setup(int /*vflag*/)
{
  flush_breaks();
  if (force->bond_match("bondgran")) estimate_dt();
}

void FixBondgranBonds::setup_post_neighbor()
{
  post_neighbor();
}

void FixBondgranBonds::post_neighbor()
{
  if (contact) contact->mark_bonded();
}

void FixBondgranBonds::end_of_step()
{
  flush_breaks();
}

void FixBondgranBonds::record_break(tagint t1, tagint t2, int kind, const double *where,
                                    double stretch, double energy)
{
  pending.push_back({(double) update->ntimestep, (double) MIN(t1, t2), (double) MAX(t1, t2),
                     (double) kind, where[0], where[1], where[2], stretch, energy});
}

/* Collective: add this step's breaks to the totals, keep atom->nbonds in step, write the log. */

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
    forget_bonds(gathered);
    if (logfp) {
      // the same order for any number of ranks
      std::sort(gathered.begin(), gathered.end(), [](const Break &a, const Break &b) {
        return a.tag1 != b.tag1 ? a.tag1 < b.tag1 : a.tag2 < b.tag2;
      });
      for (const Break &b : gathered)
        fprintf(logfp, "%.0f %.0f %.0f %.0f %.17g %.17g %.17g %.17g %.17g\n", b.step, b.tag1,
                b.tag2, b.kind, b.x, b.y, b.z, b.stretch, b.energy);
      fflush(logfp);
    }
  }
  pending.clear();
}

/* Broken bonds leave the special 1-2 lists of their owned atoms, and their pairs become contacts
   of pair bondgran/contact from the next force evaluation on. */

void FixBondgranBonds::forget_bonds(const std::vector<Break> &breaks)
{
  int **nspecial = atom->nspecial;
  tagint **special = atom->special;
  for (const Break &b : breaks) {
    const tagint pair[2] = {(tagint) b.tag1, (tagint) b.tag2};
    for (int side = 0; side < 2; side++) {
      const int i = atom->map(pair[side]);
      if (i < 0 || i >= atom->nlocal) continue;
      const tagint partner = pair[1 - side];
      int m = 0;
      while (m < nspecial[i][0] && special[i][m] != partner) m++;
      if (m == nspecial[i][0]) continue;
      for (int q = m; q < nspecial[i][2] - 1; q++) special[i][q] = special[i][q + 1];
      for (int c = 0; c < 3; c++) nspecial[i][c]--;
    }
    if (contact) contact->unmark(pair[0], pair[1]);
  }
}

/* Critical time step of velocity Verlet, dt_c = 2 / omega_max. omega_max^2 is bounded from above
   by Gershgorin's theorem on the mass-weighted stiffness matrix M^-1/2 K M^-1/2 of the current
   springs (intact bonds, overlapping contacts, wall contacts): row i sums
   K_ij (1/m_i + 1/sqrt(m_i m_j)) over its springs, plus K/m_i per wall. The bound is exact for a
   dimer of equal masses and safe (never too large) for any pack. Collective. */

void FixBondgranBonds::estimate_dt()
{
  auto *bond = (BondBondgran *) force->bond_match("bondgran");
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  omega2.assign(nall, 0.0);

  int **bondlist = neighbor->bondlist;
  for (int n = 0; n < neighbor->nbondlist; n++) {
    if (bondlist[n][2] <= 0) continue;
    const int i = bondlist[n][0], j = bondlist[n][1];
    const double mi = BondgranUtil::atom_mass(lmp, i), mj = BondgranUtil::atom_mass(lmp, j);
    const double ka = bond->spring_constant(bondlist[n][2], i, j);
    const double cross = 1.0 / sqrt(mi * mj);
    omega2[i] += ka * (1.0 / mi + cross);
    if (force->newton_bond || j < nlocal) omega2[j] += ka * (1.0 / mj + cross);
  }

  PairBondgranContact *pair = contact;
  if (pair && pair->list) {
    NeighList *list = pair->list;
    double **x = atom->x;
    double *radius = atom->radius;
    for (int ii = 0; ii < list->inum; ii++) {
      const int i = list->ilist[ii];
      for (int jj = 0; jj < list->numneigh[i]; jj++) {
        const int j = list->firstneigh[i][jj];
        if (j & PairBondgranContact::BONDED) continue;    // counted with the bonds
        const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
        const double radsum = radius[i] + radius[j];
        if (dx * dx + dy * dy + dz * dz >= radsum * radsum) continue;
        const double mi = BondgranUtil::atom_mass(lmp, i), mj = BondgranUtil::atom_mass(lmp, j);
        const double ka = pair->spring_constant(i, j);
        const double cross = 1.0 / sqrt(mi * mj);
        omega2[i] += ka * (1.0 / mi + cross);
        if (force->newton_pair || j < nlocal) omega2[j] += ka * (1.0 / mj + cross);
      }
    }
  }
  if (force->newton_bond || force->newton_pair) comm->reverse_comm_fix(this, 1);

  for (int ifix = 0; ifix < modify->nfix; ifix++)
    if (strcmp(modify->fix[ifix]->style, "wall/bondgran") == 0)
      ((FixWallBondgran *) modify->fix[ifix])->add_omega2(omega2.data());

  double mine = 0.0, worst;
  for (int i = 0; i < nlocal; i++) mine = MAX(mine, omega2[i]);
  MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE, MPI_MAX, world);
  dt_critical = worst > 0.0 ? 2.0 / sqrt(worst) : INFINITY;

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

int FixBondgranBonds::pack_reverse_comm(int n, int first, double *buf)
{
  for (int i = 0; i < n; i++) buf[i] = omega2[first + i];
  return n;
}

void FixBondgranBonds::unpack_reverse_comm(int n, int *list, double *buf)
{
  for (int i = 0; i < n; i++) omega2[list[i]] += buf[i];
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

void FixBondgranBonds::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double list[3] = {nbroken[0], nbroken[1], energy_broken};
  const int size = sizeof(list);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 3, fp);
}

void FixBondgranBonds::restart(char *buf)
{
  const auto *list = (const double *) buf;
  nbroken[0] = list[0];
  nbroken[1] = list[1];
  energy_broken = list[2];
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
  fprintf(fp, "\n%s # d_bgref: bondgran reference positions (rest lengths), read with "
              "'read_data FILE fix %s NULL %s'\n\n", ref_fix_id, ref_fix_id, ref_fix_id);
}

void FixBondgranBonds::write_data_section(int /*mth*/, FILE *fp, int n, double **buf,
                                          int /*index*/)
{
  for (int i = 0; i < n; i++)
    fprintf(fp, TAGINT_FORMAT " %.17g %.17g %.17g\n", (tagint) ubuf(buf[i][0]).i, buf[i][1],
            buf[i][2], buf[i][3]);
}
