/* bondgran: compute ID group bondgran/bond/local

   One row per intact bond of bond_style bondgran with both atoms in the group: atom IDs (the
   smaller first), rest length l0, length l, stretch l - l0 and the force k*A*(l - l0) (> 0 in
   tension), e.g. for 'dump local'. See doc/compute_bondgran_bond_local.md. */

#include "compute_bondgran_bond_local.h"

#include "bond_bondgran_base.h"

#include "atom.h"
#include "atom_vec.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;

ComputeBondgranBondLocal::ComputeBondgranBondLocal(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), values(nullptr), bond(nullptr), next_atom(0), next_slot(0)
{
  if (narg != 3) error->all(FLERR, "compute bondgran/bond/local takes no arguments");
  if (!atom->avec->bonds_allow)
    error->all(FLERR, "compute bondgran/bond/local needs an atom style with bonds");
  local_flag = 1;
  size_local_cols = NVALUES;
}

ComputeBondgranBondLocal::~ComputeBondgranBondLocal()
{
  memory->destroy(values);
}

void ComputeBondgranBondLocal::init()
{
  bond = dynamic_cast<BondBondgranBase *>(force->bond);
  if (!bond)
    error->all(FLERR, "compute bondgran/bond/local needs a bondgran bond style (bondgran or "
                      "bondgran/parallel)");
}

void ComputeBondgranBondLocal::compute_local()
{
  invoked_local = update->ntimestep;
  size_local_rows = count_rows();
  grow(size_local_rows);
  int i = 0, m = 0;
  scan(i, m, size_local_rows, true);
}

void ComputeBondgranBondLocal::grow(int n)
{
  if (n > nmax || !values) {
    nmax = MAX(n, 1);
    memory->destroy(values);
    memory->create(values, nmax, NVALUES, "bondgran/bond/local:values");
  }
  array_local = values;
}

int ComputeBondgranBondLocal::count_rows()
{
  int i = 0, m = 0;
  return scan(i, m, MAXSMALLINT, false);
}

void ComputeBondgranBondLocal::rows_begin()
{
  next_atom = next_slot = 0;
}

/* the next rows into array_local; its values are a chunk, not the whole array: a later
   consumer of this compute on the same step computes it anew (invoked_local reset) */

int ComputeBondgranBondLocal::rows_next(int maxrows)
{
  invoked_local = -1;
  invoked_flag &= ~INVOKED_LOCAL;
  grow(maxrows);
  size_local_rows = scan(next_atom, next_slot, maxrows, true);
  return size_local_rows;
}

/* each bond once: on its storing atom with newton_bond on, on the atom of smaller ID with it
   off (then both store it); from bond slot m of local atom i on, at most maxrows rows (into
   values if fill); i and m are left at the first slot not yet looked at */

int ComputeBondgranBondLocal::scan(int &i, int &m, int maxrows, bool fill)
{
  double **x = atom->x;
  tagint *tag = atom->tag;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  int n = 0;
  for (; i < nlocal; i++, m = 0) {
    if (!(mask[i] & groupbit)) continue;
    for (; m < atom->num_bond[i]; m++) {
      if (n == maxrows) return n;
      const int type = atom->bond_type[i][m];
      int j = atom->map(atom->bond_atom[i][m]);
      if (type <= 0 || j < 0 || !(mask[j] & groupbit)) continue;
      if (!force->newton_bond && tag[i] > tag[j]) continue;
      if (fill) {
        j = domain->closest_image(i, j);
        double d[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
        const double rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        double fbond;    // single(): -F/l
        bond->single(type, rsq, i, j, fbond);
        const double l = sqrt(rsq), l0 = bond->rest_length(i, j);
        double *row = values[n];
        row[0] = (double) MIN(tag[i], tag[j]);
        row[1] = (double) MAX(tag[i], tag[j]);
        row[2] = l0;
        row[3] = l;
        row[4] = l - l0;
        row[5] = -fbond * l;
      }
      n++;
    }
  }
  return n;
}

double ComputeBondgranBondLocal::memory_usage()
{
  return (double) nmax * NVALUES * sizeof(double);
}
