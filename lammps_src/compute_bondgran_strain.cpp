/* bondgran: compute ID group bondgran/strain

   The homogeneous strain that best fits the spheres' displacements since bonding: with X the
   reference positions (the positions when the bonds were made, bondgran_reference.h) and
   u = x - X, the least-squares fit u = G (X - <X>) + c over the group's spheres gives the
   displacement gradient G = Cov(u, X) Cov(X, X)^-1, and the strain is its symmetric part. It is
   the strain a gauge glued over the whole sample would read: every sphere counts, none is
   singled out as the sample's edge, and for an affine deformation it is exact. In a uniaxial
   test the lateral components give Poisson's ratio, the axial one the sample's own strain
   (free of the platens' seating and their contact springs). Spheres that have left the sample
   count too: read it where the sample is whole (before the peak).

   Global vector: exx eyy ezz exy exz eyz (engineering-small strain, the symmetric part of G),
   then the angle [degrees] of the rotation R of the polar decomposition I + G = R U: how far
   the sample has turned as a whole (a tilted cube, a disc tipped out of its plane), which the
   symmetric part cannot show. Positions are unwrapped with the image flags in periodic boxes. */

#include "compute_bondgran_strain.h"

#include "bondgran_reference.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "math_const.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;

ComputeBondgranStrain::ComputeBondgranStrain(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), ref_index(-1)
{
  if (narg != 3) error->all(FLERR, "compute bondgran/strain takes no arguments");
  vector_flag = 1;
  size_vector = 7;
  extvector = 0;
  vector = new double[size_vector];
}

ComputeBondgranStrain::~ComputeBondgranStrain()
{
  delete[] vector;
}

void ComputeBondgranStrain::init()
{
  ref_index = BondgranReference::index(lmp, "compute bondgran/strain");
}

static double det3(const double M[3][3])
{
  return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
      M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
      M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
}

/* the 3x3 system A G^T = B solved for G (A symmetric, positive definite for a 3D sample) */

static bool solve3(const double A[3][3], const double B[3][3], double G[3][3])
{
  const double det = det3(A);
  if (!(std::fabs(det) > 0.0)) return false;
  double inv[3][3];
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) {
      const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
      inv[r][c] = (A[r1][c1] * A[r2][c2] - A[r1][c2] * A[r2][c1]) / det;
    }
  // G[a][b] = sum_c Cov(u_a, X_c) inv(Cov(X, X))[c][b]
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      G[a][b] = 0.0;
      for (int c = 0; c < 3; c++) G[a][b] += B[a][c] * inv[c][b];
    }
  return true;
}

/* The angle [degrees] of R in F = R U (U symmetric positive definite), by Higham's iteration
   R <- (R + R^-T) / 2, which converges quadratically from R = F when det F > 0. A fit turned
   inside out (det F <= 0) has no rotation of that kind: 180, which every check reads as
   turned. atan2 of the axial vector's length and (tr R - 1) / 2 keeps small angles' digits. */

static double rotation_degrees(const double G[3][3])
{
  double R[3][3];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) R[a][b] = G[a][b] + (a == b ? 1.0 : 0.0);
  if (!(det3(R) > 0.0)) return 180.0;
  for (int iteration = 0; iteration < 100; iteration++) {
    const double det = det3(R);
    double next[3][3], change = 0.0;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) {
        // (R^-T)[a][b] = cofactor of R[a][b] / det
        const int a1 = (a + 1) % 3, a2 = (a + 2) % 3, b1 = (b + 1) % 3, b2 = (b + 2) % 3;
        const double inverse_transposed = (R[a1][b1] * R[a2][b2] - R[a1][b2] * R[a2][b1]) / det;
        next[a][b] = 0.5 * (R[a][b] + inverse_transposed);
        change = std::fmax(change, std::fabs(next[a][b] - R[a][b]));
      }
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) R[a][b] = next[a][b];
    if (change < 1e-15) break;
  }
  const double w[3] = {0.5 * (R[2][1] - R[1][2]), 0.5 * (R[0][2] - R[2][0]),
                       0.5 * (R[1][0] - R[0][1])};
  const double sine = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const double cosine = 0.5 * (R[0][0] + R[1][1] + R[2][2] - 1.0);
  return std::atan2(sine, cosine) * 180.0 / MathConst::MY_PI;
}

void ComputeBondgranStrain::compute_vector()
{
  invoked_vector = update->ntimestep;
  double **x = atom->x, **ref = atom->darray[ref_index];
  imageint *image = atom->image;
  const int *mask = atom->mask;
  const double centre[3] = {0.5 * (domain->boxlo[0] + domain->boxhi[0]),
                            0.5 * (domain->boxlo[1] + domain->boxhi[1]),
                            0.5 * (domain->boxlo[2] + domain->boxhi[2])};
  // sums: count, X (3), u (3), X X^T (9), u X^T (9)
  double mine[25] = {0.0}, all[25];
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double xi[3];
    domain->unmap(x[i], image[i], xi);
    const double u[3] = {xi[0] - ref[i][0], xi[1] - ref[i][1], xi[2] - ref[i][2]};
    // about the box centre: the covariances from raw sums then lose no digits to the origin
    const double X[3] = {ref[i][0] - centre[0], ref[i][1] - centre[1], ref[i][2] - centre[2]};
    mine[0] += 1.0;
    for (int a = 0; a < 3; a++) {
      mine[1 + a] += X[a];
      mine[4 + a] += u[a];
      for (int b = 0; b < 3; b++) {
        mine[7 + 3 * a + b] += X[a] * X[b];
        mine[16 + 3 * a + b] += u[a] * X[b];
      }
    }
  }
  MPI_Allreduce(mine, all, 25, MPI_DOUBLE, MPI_SUM, world);
  const double n = all[0];
  double covX[3][3], covuX[3][3], G[3][3];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      covX[a][b] = all[7 + 3 * a + b] / n - (all[1 + a] / n) * (all[1 + b] / n);
      covuX[a][b] = all[16 + 3 * a + b] / n - (all[4 + a] / n) * (all[1 + b] / n);
    }
  if (n < 4 || !solve3(covX, covuX, G)) {
    for (int k = 0; k < size_vector; k++) vector[k] = 0.0;
    return;
  }
  vector[0] = G[0][0];
  vector[1] = G[1][1];
  vector[2] = G[2][2];
  vector[3] = 0.5 * (G[0][1] + G[1][0]);
  vector[4] = 0.5 * (G[0][2] + G[2][0]);
  vector[5] = 0.5 * (G[1][2] + G[2][1]);
  vector[6] = rotation_degrees(G);
}
