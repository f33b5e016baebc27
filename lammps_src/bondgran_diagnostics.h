/* bondgran: what each force style tells the diagnostics of the current state, each through a
   visitor the style fills with its interactions (intact bonds, overlapping contacts, touching
   walls): the springs, for the critical time step estimate (compute bondgran/dt), and the
   forces, for the unbalanced-force ratio of a quasi-static test (compute bondgran/balance).

   Springs. Velocity Verlet is stable for dt < 2 / omega_max. omega_max^2 is bounded from above by
   Gershgorin's theorem on the mass-weighted stiffness matrix M^-1/2 K M^-1/2 of the current
   springs: row i sums K_ij (1/m_i + 1/sqrt(m_i m_j)) over the springs between spheres i and j,
   plus K/m_i per spring to an immovable body (a wall). The bound is exact for a dimer of equal
   masses and never too large. Interactions that also turn the spheres (the second model's bonds,
   frictional contacts and platens) bound the rows of the translations and the rotations by the
   norms of their stiffness matrix's 3 x 3 blocks (block Gershgorin). The compute sums the ghost
   rows into their owners and takes the maximum.

   Forces. Each interaction adds its force to the net force of its spheres and its magnitude to
   the sum over interactions, counted once over all ranks. */

#ifndef LMP_BONDGRAN_DIAGNOSTICS_H
#define LMP_BONDGRAN_DIAGNOSTICS_H

#include "bondgran_util.h"

#include "atom.h"

#include <cmath>
#include <vector>

namespace LAMMPS_NS {

class BondgranRows {
 public:
  // rows: the translational row sums, rot: the rotational ones (solid spheres, I = 0.4 m r^2),
  // one per local atom, zeroed by the caller
  BondgranRows(LAMMPS *lmp, std::vector<double> &rows, std::vector<double> &rot) :
      lmp(lmp), rows(rows), rot(rot)
  {
  }

  // a spring of constant ka between local atoms i and j; the row of j only if this rank
  // accounts for it (owned j, or newton on: a ghost row is summed into its owner)
  void add_pair(int i, int j, double ka, bool add_j)
  {
    const double mi = BondgranUtil::atom_mass(lmp, i), mj = BondgranUtil::atom_mass(lmp, j);
    const double cross = 1.0 / sqrt(mi * mj);
    rows[i] += ka * (1.0 / mi + cross);
    if (add_j) rows[j] += ka * (1.0 / mj + cross);
  }

  // a spring of constant ka between owned atom i and an immovable body
  void add_fixed(int i, double ka) { rows[i] += ka / BondgranUtil::atom_mass(lmp, i); }

  // The stiffness matrix of an interaction that moves and turns both spheres, by the spectral
  // norms of its 3 x 3 blocks (block Gershgorin): xx of the translation blocks, xr_i of those
  // between a translation and the rotation of i (xr_j: of j), rr_i and rr_j of the rotation
  // blocks of i and j alone, rr_ij of the one between the two rotations.
  struct Blocks {
    double xx, xr_i, xr_j, rr_i, rr_j, rr_ij;
  };
  void add_pair(int i, int j, const Blocks &b, bool add_j)
  {
    const double mi = BondgranUtil::atom_mass(lmp, i), mj = BondgranUtil::atom_mass(lmp, j);
    const double ri = lmp->atom->radius[i], rj = lmp->atom->radius[j];
    const double Ii = 0.4 * mi * ri * ri, Ij = 0.4 * mj * rj * rj;
    const double mij = 1.0 / sqrt(mi * mj), Iij = 1.0 / sqrt(Ii * Ij);
    rows[i] += b.xx * (1.0 / mi + mij) + b.xr_i / sqrt(mi * Ii) + b.xr_j / sqrt(mi * Ij);
    rot[i] += b.xr_i * (1.0 / sqrt(Ii * mi) + 1.0 / sqrt(Ii * mj)) + b.rr_i / Ii + b.rr_ij * Iij;
    if (!add_j) return;
    rows[j] += b.xx * (1.0 / mj + mij) + b.xr_i / sqrt(mj * Ii) + b.xr_j / sqrt(mj * Ij);
    rot[j] += b.xr_j * (1.0 / sqrt(Ij * mi) + 1.0 / sqrt(Ij * mj)) + b.rr_j / Ij + b.rr_ij * Iij;
  }
  // the same between owned atom i and an immovable body: xx, xr and rr of i alone
  void add_fixed(int i, double xx, double xr, double rr)
  {
    const double mi = BondgranUtil::atom_mass(lmp, i), ri = lmp->atom->radius[i];
    const double Ii = 0.4 * mi * ri * ri;
    rows[i] += xx / mi + xr / sqrt(mi * Ii);
    rot[i] += xr / sqrt(Ii * mi) + rr / Ii;
  }

 private:
  LAMMPS *lmp;
  std::vector<double> &rows, &rot;
};

class BondgranForces {
 public:
  // net: 3 values per local atom (owned and ghost), zeroed by the caller
  explicit BondgranForces(std::vector<double> &net) : net(net) {}

  // force f on atom i (-f on j) of an interaction between local atoms i and j; add_i, add_j:
  // this rank accounts for that atom's net force (owned, or newton on: a ghost's is summed
  // into its owner); once: this rank counts the interaction (it is counted on one rank only)
  void add_pair(int i, int j, const double *f, bool add_i, bool add_j, bool once)
  {
    for (int d = 0; d < 3; d++) {
      if (add_i) net[3 * i + d] += f[d];
      if (add_j) net[3 * j + d] -= f[d];
    }
    if (once) count(f);
  }

  // force f on owned atom i from an immovable body
  void add_fixed(int i, const double *f)
  {
    for (int d = 0; d < 3; d++) net[3 * i + d] += f[d];
    count(f);
  }

  double magnitude_sum = 0.0;    // sum of |f| over the interactions this rank counts
  double interactions = 0.0;     // their number

 private:
  std::vector<double> &net;
  void count(const double *f)
  {
    magnitude_sum += sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    interactions += 1.0;
  }
};

class BondgranDiagnostics {
 public:
  virtual void add_springs(BondgranRows &rows) = 0;
  virtual void add_forces(BondgranForces &forces) = 0;

 protected:
  // not virtual, and not deleted through: a style is deleted as the LAMMPS class it is, whose
  // destructor is noexcept in LAMMPS 2021 and noexcept(false) from 2022 on
  ~BondgranDiagnostics() = default;
};

}    // namespace LAMMPS_NS

#endif
