/* bondgran: a contact style for a central, repulsion-only contact law between spheres, written
   once for any such law. The law is a type with

     static constexpr const char *STYLE;                  the pair style's name, for messages
     static double stiffness(double k, double ri, double rj);   the contact's constant (k_c*A)
     static double force(double ka, double overlap);      the repulsion, > 0
     static double energy(double ka, double overlap);     its potential energy
     static double tangent(double ka, double overlap);    dF/d(overlap), for the time-step bound

   pair bondgran/contact is this style with the simplest model's law (bondgran_law.h); a test
   build adds a Hertzian law the same way (tests/cpp/), without touching this file. The style
   keeps its own contact list (bondgran_contacts.h), serves the bond styles and the break fix as
   their contact law (bondgran_contact_law.h) and the diagnostics as a force style
   (bondgran_diagnostics.h). See doc/pair_bondgran_contact.md and doc/design.md ("How to add a
   contact or bond law"). */

#ifndef LMP_PAIR_BONDGRAN_CENTRAL_H
#define LMP_PAIR_BONDGRAN_CENTRAL_H

#include "bondgran_contact_law.h"
#include "bondgran_contacts.h"
#include "bondgran_diagnostics.h"
#include "bondgran_ownership.h"
#include "bondgran_tally.h"
#include "bondgran_util.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <cmath>
#include <vector>

namespace LAMMPS_NS {

template <class Law>
class PairBondgranCentral : public Pair, public BondgranDiagnostics, public BondgranContactLaw {
 public:
  PairBondgranCentral(class LAMMPS *lmp) : Pair(lmp)
  {
    single_enable = 1;
    restartinfo = 1;
    writedata = 1;
    finitecutflag = 1;    // size-aware 'neighbor multi' collections use atom2cut/radii2cut
  }

  ~PairBondgranCentral() override
  {
    if (allocated) {
      memory->destroy(setflag);
      memory->destroy(cutsq);
      memory->destroy(kc);
      delete[] maxrad;
    }
  }

  void compute(int eflag, int vflag) override
  {
    ev_init(eflag, vflag);
    if (!contacts.built() || neighbor->ago == 0) contacts.build(lmp, exclude_bonded);
    contacts.refresh_near(lmp);
    using namespace BondgranTally;
    dispatch(mode(evflag, eflag_global, eflag_atom, vflag_either), force->newton_pair,
             [this](auto tally, auto newton) {
               eval<decltype(tally)::value, decltype(newton)::value>();
             });
    if (vflag_fdotr) virial_fdotr_compute();
  }

  /* pair_style <style> takes no settings */
  void settings(int narg, char **arg) override
  {
    if (narg != 0)
      error->all(FLERR, "pair_style {} takes no arguments (got '{}'); set the stiffness with "
                        "pair_coeff I J k_c", Law::STYLE, arg[0]);
  }

  /* pair_coeff I J k_c */
  void coeff(int narg, char **arg) override
  {
    if (narg != 3)
      error->all(FLERR, "pair_coeff for {} needs: I J k_c (got {} arguments)", Law::STYLE, narg);
    if (!allocated) allocate();
    int ilo, ihi, jlo, jhi;
    utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
    utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
    const double k_one = utils::numeric(FLERR, arg[2], false, lmp);
    if (!(k_one > 0.0) || !std::isfinite(k_one))
      error->all(FLERR, "pair_coeff {}: stiffness k_c = {} must be finite and > 0", Law::STYLE,
                 k_one);
    int count = 0;
    for (int i = ilo; i <= ihi; i++)
      for (int j = MAX(jlo, i); j <= jhi; j++) {
        kc[i][j] = k_one;
        setflag[i][j] = 1;
        count++;
      }
    if (count == 0)
      error->all(FLERR, "pair_coeff {}: no type pairs in {} {}", Law::STYLE, arg[0], arg[1]);
  }

  void init_style() override
  {
    BondgranUtil::check_spheres(lmp, 1, Law::STYLE);
    // no LAMMPS neighbour list: the style finds its contacts itself (bondgran_contacts.h)
    contacts.invalidate();
    const bool molecular = atom->molecular == Atom::MOLECULAR;
    exclude_bonded = molecular && force->special_lj[1] == 0.0;
    if (molecular && force->special_lj[1] != force->special_coul[1])
      error->all(FLERR, "pair {}: special_bonds lj and coul weights of bonded pairs differ ({} "
                        "and {}); use 'special_bonds lj/coul 0 1 1'", Law::STYLE,
                 force->special_lj[1], force->special_coul[1]);
    if (molecular && force->special_lj[1] != 0.0 && force->special_lj[1] != 1.0)
      error->all(FLERR, "pair {}: a bonded pair is either a contact or not: special_bonds "
                        "lj/coul 0 (bonds exclude contacts) or 1, not {}", Law::STYLE,
                 force->special_lj[1]);
    // a list that is not rebuilt when needed misses contacts
    if ((neighbor->every > 1 || neighbor->delay > 0 || !neighbor->dist_check) && comm->me == 0)
      error->warning(FLERR, "pair {}: neigh_modify every {} delay {} check {} can miss contacts; "
                            "use 'neigh_modify every 1 delay 0 check yes'", Law::STYLE,
                     neighbor->every, neighbor->delay, neighbor->dist_check ? "yes" : "no");
    // the cut-off of type pair I,J is the largest possible radius sum
    const int n = atom->ntypes;
    std::vector<double> mine(n + 1, 0.0);
    for (int i = 0; i < atom->nlocal; i++)
      mine[atom->type[i]] = MAX(mine[atom->type[i]], atom->radius[i]);
    MPI_Allreduce(mine.data() + 1, maxrad + 1, n, MPI_DOUBLE, MPI_MAX, world);
  }

  /* unset I,J stiffness: geometric mean of the I,I and J,J values */
  double init_one(int i, int j) override
  {
    if (setflag[i][j] == 0) kc[i][j] = sqrt(kc[i][i] * kc[j][j]);
    kc[j][i] = kc[i][j];
    return maxrad[i] + maxrad[j];
  }

  void write_restart(FILE *fp) override
  {
    for (int i = 1; i <= atom->ntypes; i++)
      for (int j = i; j <= atom->ntypes; j++) {
        fwrite(&setflag[i][j], sizeof(int), 1, fp);
        if (setflag[i][j]) fwrite(&kc[i][j], sizeof(double), 1, fp);
      }
  }

  void read_restart(FILE *fp) override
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

  void write_data(FILE *fp) override
  {
    for (int i = 1; i <= atom->ntypes; i++) fprintf(fp, "%d %.17g\n", i, kc[i][i]);
  }

  void write_data_all(FILE *fp) override
  {
    for (int i = 1; i <= atom->ntypes; i++)
      for (int j = i; j <= atom->ntypes; j++) fprintf(fp, "%d %d %.17g\n", i, j, kc[i][j]);
  }

  double single(int i, int j, int itype, int jtype, double rsq, double /*factor_coul*/,
                double /*factor_lj*/, double &fforce) override
  {
    fforce = 0.0;
    const double radsum = atom->radius[i] + atom->radius[j];
    if (rsq >= radsum * radsum) return 0.0;
    const double r = sqrt(rsq);
    if (r == 0.0) return 0.0;
    return law(Law::stiffness(kc[itype][jtype], atom->radius[i], atom->radius[j]), radsum, r,
               fforce);
  }

  // no `override`: Pair's to LAMMPS 2025, gone in 2026 (bondgran_compat.h)
  /* interaction range of one sphere with an equal one, and of two spheres: neighbor multi */
  double atom2cut(int i) { return 2.0 * atom->radius[i]; }
  double radii2cut(double r1, double r2) { return r1 + r2; }

  /* the contact list and the search's arrays, in LAMMPS's memory report */
  double memory_usage() override { return Pair::memory_usage() + contacts.memory_usage(); }

  /* the overlapping contacts, for compute bondgran/dt */
  void add_springs(BondgranRows &rows) override
  {
    if (!contacts.built()) contacts.build(lmp, exclude_bonded);
    double **x = atom->x;
    const int nlocal = atom->nlocal;
    contacts.for_each([&](int i, int j) {
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double ka = contact_stiffness(i, j, dx * dx + dy * dy + dz * dz);
      if (ka == 0.0) return;
      if (force->newton_pair || i < nlocal)
        rows.add_pair(i, j, ka, force->newton_pair || j < nlocal);
      else
        rows.add_pair(j, i, ka, false);
    });
  }

  /* the forces of the overlapping contacts, for compute bondgran/balance (each counted once:
     bondgran_ownership.h) */
  void add_forces(BondgranForces &forces) override
  {
    if (!contacts.built()) contacts.build(lmp, exclude_bonded);
    double **x = atom->x;
    tagint *tag = atom->tag;
    const int nlocal = atom->nlocal, newton_pair = force->newton_pair;
    double *radius = atom->radius;
    contacts.for_each([&](int i, int j) {
      const double del[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
      const double radsum = radius[i] + radius[j];
      if (rsq >= radsum * radsum || rsq == 0.0) return;
      double fpair;
      central_contact(i, j, rsq, fpair);
      const double f[3] = {del[0] * fpair, del[1] * fpair, del[2] * fpair};
      forces.add_pair(i, j, f, newton_pair || i < nlocal, newton_pair || j < nlocal,
                      BondgranOwnership::counts(newton_pair, i, j, nlocal, tag));
    });
  }

  /* BondgranContactLaw: the law of a pair of local atoms */
  double central_contact(int i, int j, double rsq, double &fpair) override
  {
    return single(i, j, atom->type[i], atom->type[j], rsq, 1.0, 1.0, fpair);
  }

  double contact_stiffness(int i, int j, double rsq) override
  {
    const double radsum = atom->radius[i] + atom->radius[j];
    if (rsq >= radsum * radsum) return 0.0;
    const double ka =
        Law::stiffness(kc[atom->type[i]][atom->type[j]], atom->radius[i], atom->radius[j]);
    return Law::tangent(ka, radsum - sqrt(rsq));
  }

 protected:
  double **kc = nullptr;        // contact stiffness per type pair (force / length^3)
  double *maxrad = nullptr;     // largest radius of each atom type, sets the neighbour cut-off
  BondgranContacts contacts;    // the contact list and the near list the force loop walks
  bool exclude_bonded = false;  // special 1-2 partners (bonds) get no contact force

  /* force over distance (fpair) and energy of a pair with radius sum radsum at distance
     r < radsum */
  static double law(double ka, double radsum, double r, double &fpair)
  {
    const double overlap = radsum - r;
    fpair = Law::force(ka, overlap) / r;
    return Law::energy(ka, overlap);
  }

  void allocate()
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

  template <int TALLY, int NEWTON_PAIR> void eval()
  {
    double **x = atom->x;
    double **f = atom->f;
    double *radius = atom->radius;
    int *type = atom->type;
    const int nlocal = atom->nlocal;

    double energy_sum = 0.0;    // TALLY ENERGY: eng_vdwl, which ev_init set to 0
    contacts.for_each_near([&](int i, int j) {
      const double delx = x[i][0] - x[j][0];
      const double dely = x[i][1] - x[j][1];
      const double delz = x[i][2] - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double radsum = radius[i] + radius[j];
      if (rsq >= radsum * radsum) return;    // no overlap, no force: never attractive

      const double r = sqrt(rsq);
      if (r == 0.0)
        error->one(FLERR, "pair {}: atoms {} {} have coincident centres at step {}", Law::STYLE,
                   MIN(atom->tag[i], atom->tag[j]), MAX(atom->tag[i], atom->tag[j]),
                   update->ntimestep);
      const double ka = Law::stiffness(kc[type[i]][type[j]], radius[i], radius[j]);
      double fpair;
      const double e = law(ka, radsum, r, fpair);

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
      if (TALLY == BondgranTally::ALL)
        ev_tally(i, j, nlocal, NEWTON_PAIR, e, 0.0, fpair, delx, dely, delz);
      if (TALLY == BondgranTally::ENERGY)
        BondgranTally::energy<NEWTON_PAIR>(energy_sum, e, i, j, nlocal);
    });
    if (TALLY == BondgranTally::ENERGY) eng_vdwl += energy_sum;
  }
};

}    // namespace LAMMPS_NS

#endif
