/* bondgran: fix BONDGRAN/HISTORY. See fix_bondgran_history.h.

   fix bondgran_history all BONDGRAN/HISTORY    (made by pair_style bondgran/friction)

   Between list builds the contact style holds its springs (one per contact of its list); the
   store holds them while atoms change ranks and in restart files. The style saves them:
   - before atoms move (pre_exchange, on every step LAMMPS rebuilds its lists, and at a run's
     set-up if the style's springs belong to the atoms as they are: the run before left them);
   - before a restart file is written (end_of_step of a step with one, and after a run, for
     write_restart), so that the file holds the springs of its step exactly; a run resumed from
     it computes the forces of that step again from those springs, without moving them
     (the set-up does not increment a spring), as the uninterrupted run computed them. */

#include "fix_bondgran_history.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "output.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixBondgranHistory::FixBondgranHistory(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), holder(nullptr), most(0), slip(0.0), slip_local(0.0)
{
  if (narg != 3 || strcmp(id, ID) != 0)
    error->all(FLERR, "fix {} is created by pair_style bondgran/friction itself (as fix {}), "
                      "not by input scripts", style, ID);
  restart_peratom = 1;
  restart_global = 1;
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 1;
  maxexchange_dynamic = 1;
  nevery = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  update_maxexchange();
}

FixBondgranHistory::~FixBondgranHistory()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
}

int FixBondgranHistory::setmask()
{
  return PRE_EXCHANGE | END_OF_STEP;
}

void FixBondgranHistory::init()
{
  if (!holder)
    error->all(FLERR, "fix {} keeps the springs of pair_style bondgran/friction, which is not "
                      "the pair style", ID);
}

/* the holder's springs into the store; `moving`: the atoms may move or change ranks next, so
   the holder's springs no longer belong to them until it builds its list again */

void FixBondgranHistory::save(bool moving)
{
  if (!holder || !live) return;
  clear();
  holder->save_history();
  update_maxexchange();
  if (moving) live = false;
}

void FixBondgranHistory::setup_pre_exchange()
{
  save(true);
}

void FixBondgranHistory::pre_exchange()
{
  save(true);
}

void FixBondgranHistory::end_of_step()
{
  if (output->next_restart == update->ntimestep) save(false);
}

void FixBondgranHistory::post_run()
{
  save(true);
}

void FixBondgranHistory::clear()
{
  for (int i = 0; i < atom->nlocal; i++) springs[i].clear();
  most = 0;
}

void FixBondgranHistory::store(int i, tagint partner, const double *value)
{
  Spring s;
  s.partner = partner;
  for (int k = 0; k < VALUES; k++) s.value[k] = value[k];
  springs[i].push_back(s);
  most = MAX(most, (int) springs[i].size());
}

bool FixBondgranHistory::find(int i, tagint partner, double *value) const
{
  for (const Spring &s : springs[i])
    if (s.partner == partner) {
      for (int k = 0; k < VALUES; k++) value[k] = s.value[k];
      return true;
    }
  for (int k = 0; k < VALUES; k++) value[k] = 0.0;
  return false;
}

/* the most values an atom packs for an exchange: its count, then partner and values of each */

void FixBondgranHistory::update_maxexchange()
{
  maxexchange = 1 + (1 + VALUES) * MAX(most, 1);
}

void FixBondgranHistory::grow_arrays(int nmax)
{
  springs.resize(nmax);
}

void FixBondgranHistory::copy_arrays(int i, int j, int /*delflag*/)
{
  if (i != j) springs[j] = springs[i];
}

int FixBondgranHistory::pack_exchange(int i, double *buf)
{
  int m = 0;
  buf[m++] = (double) springs[i].size();
  for (const Spring &s : springs[i]) {
    buf[m++] = ubuf(s.partner).d;
    for (int k = 0; k < VALUES; k++) buf[m++] = s.value[k];
  }
  return m;
}

int FixBondgranHistory::unpack_exchange(int nlocal, double *buf)
{
  int m = 0;
  const int n = (int) buf[m++];
  springs[nlocal].clear();
  for (int p = 0; p < n; p++) {
    Spring s;
    s.partner = (tagint) ubuf(buf[m++]).i;
    for (int k = 0; k < VALUES; k++) s.value[k] = buf[m++];
    springs[nlocal].push_back(s);
  }
  most = MAX(most, n);
  return m;
}

/* restart: the number of values (this one included), the count, then partner and values */

int FixBondgranHistory::pack_restart(int i, double *buf)
{
  const int m = pack_exchange(i, buf + 1) + 1;
  buf[0] = m;
  return m;
}

void FixBondgranHistory::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  // a file of another layout (before the rolling springs: 4 values a contact) would be read
  // shifted: refused
  const int size = static_cast<int>(extra[nlocal][m]), count = static_cast<int>(extra[nlocal][m + 1]);
  if (size != 2 + (1 + VALUES) * count)
    error->one(FLERR, "fix {}: atom {} holds {} contact values for {} contacts in the restart "
                      "file, not {} a contact: the file was written by another version of the "
                      "bondgran styles; start again from its data file", ID,
               atom->tag[nlocal], size - 2, count, 1 + VALUES);
  unpack_exchange(nlocal, &extra[nlocal][m + 1]);
}

int FixBondgranHistory::size_restart(int nlocal)
{
  return 2 + (1 + VALUES) * (int) springs[nlocal].size();
}

int FixBondgranHistory::maxsize_restart()
{
  int mine = 0, all;
  for (int i = 0; i < atom->nlocal; i++) mine = MAX(mine, (int) springs[i].size());
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MAX, world);
  return 2 + (1 + VALUES) * all;
}

/* collective: the energy the slips have dissipated so far */

double FixBondgranHistory::compute_scalar()
{
  double all;
  MPI_Allreduce(&slip_local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  slip += all;
  slip_local = 0.0;
  return slip;
}

void FixBondgranHistory::write_restart(FILE *fp)
{
  const double total = compute_scalar();    // collective, on every rank
  if (comm->me != 0) return;
  const int size = sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(&total, sizeof(double), 1, fp);
}

void FixBondgranHistory::restart(char *buf)
{
  slip = *(const double *) buf;
  slip_local = 0.0;
}

double FixBondgranHistory::memory_usage()
{
  double bytes = (double) springs.capacity() * sizeof(std::vector<Spring>);
  for (const auto &list : springs) bytes += (double) list.capacity() * sizeof(Spring);
  return bytes;
}
