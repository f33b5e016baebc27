#include "bondgran_util.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "special.h"

#include <cmath>
#include <vector>

using namespace LAMMPS_NS;

void BondgranUtil::error_all_if(LAMMPS *lmp, bool found, const std::string &message,
                                const std::string &file, int line)
{
  MPI_Comm world = lmp->world;
  const int me = lmp->comm->me, nprocs = lmp->comm->nprocs;
  int mine = found ? me : nprocs, root;
  MPI_Allreduce(&mine, &root, 1, MPI_INT, MPI_MIN, world);
  if (root == nprocs) return;

  int n = (me == root) ? (int) message.size() : 0;
  MPI_Bcast(&n, 1, MPI_INT, root, world);
  std::vector<char> text(n + 1, '\0');
  if (me == root) message.copy(text.data(), n);
  MPI_Bcast(text.data(), n, MPI_CHAR, root, world);
  lmp->error->all(file, line, std::string(text.data(), n));
}

void BondgranUtil::check_spheres(LAMMPS *lmp, int groupbit, const char *who)
{
  Atom *atom = lmp->atom;
  Domain *domain = lmp->domain;
  if (!atom->radius_flag)
    lmp->error->all(FLERR, std::string(who) +
                    " requires per-atom radius (use atom_style sphere or hybrid sphere bond)");

  std::string problem;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal && problem.empty(); i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double *x = atom->x[i];
    const double r = atom->radius[i];
    const double m = atom->rmass_flag ? atom->rmass[i] : 1.0;
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      problem = fmt::format("{}: atom {} has a non-finite position ({} {} {})", who,
                            atom->tag[i], x[0], x[1], x[2]);
    else if (!(r > 0.0) || !std::isfinite(r))
      problem = fmt::format("{}: atom {} has radius {}; radii must be finite and > 0", who,
                            atom->tag[i], r);
    else if (!(m > 0.0) || !std::isfinite(m))
      problem = fmt::format("{}: atom {} has mass {}; masses must be finite and > 0 "
                            "(check the density column of the data file)", who, atom->tag[i], m);
    else
      for (int d = 0; d < 3 && problem.empty(); d++)
        // a periodic or fixed box side shorter than a sphere: a units mistake (a shrink-wrapped
        // side follows the centres, so a flat layer of spheres is fine)
        if (domain->boundary[d][0] <= 1 && 2.0 * r > domain->prd[d])
          problem = fmt::format("{}: atom {} has diameter {}, larger than the box ({} along {}); "
                                "check the units of the radii", who, atom->tag[i], 2.0 * r,
                                domain->prd[d], "xyz"[d]);
  }
  error_all_if(lmp, !problem.empty(), problem, FLERR);
}

double BondgranUtil::atom_mass(LAMMPS *lmp, int i)
{
  Atom *atom = lmp->atom;
  return atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]];
}

std::vector<double> BondgranUtil::gather(LAMMPS *lmp, const std::vector<double> &mine,
                                         bool everyone)
{
  MPI_Comm world = lmp->world;
  const int nprocs = lmp->comm->nprocs, me = lmp->comm->me;
  int nsend = (int) mine.size();
  std::vector<int> counts(nprocs), displs(nprocs);
  if (everyone)
    MPI_Allgather(&nsend, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  else
    MPI_Gather(&nsend, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  int ntotal = 0;
  for (int p = 0; p < nprocs; p++) {
    displs[p] = ntotal;
    ntotal += counts[p];
  }
  std::vector<double> all(everyone || me == 0 ? ntotal : 0);
  if (everyone)
    MPI_Allgatherv(mine.data(), nsend, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                   MPI_DOUBLE, world);
  else
    MPI_Gatherv(mine.data(), nsend, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                MPI_DOUBLE, 0, world);
  return all;
}

void BondgranUtil::ensure_special_bonds(LAMMPS *lmp, const char *who)
{
  Force *force = lmp->force;
  for (int n = 1; n <= 3; n++)
    if (force->special_lj[n] != 0.0 || force->special_coul[n] != 0.0) return;
  if (lmp->comm->me == 0)
    utils::logmesg(lmp, "{}: special_bonds lj/coul 0 1 1 (a bonded pair is no contact, the "
                        "special lists hold just the bond partners)\n", who);
  // set_special, not input->one: a command run here would overwrite the caller's arguments
  char lj_coul[] = "lj/coul", zero[] = "0", one[] = "1";
  char *args[] = {lj_coul, zero, one, one};
  force->set_special(4, args);
  // lists built with the old weights are built again, as the special_bonds command does
  if (lmp->domain->box_exist && lmp->atom->molecular == Atom::MOLECULAR && lmp->atom->nbonds > 0) {
    Special special(lmp);
    special.build();
  }
}
