/* bondgran: per-bond state of bond_style bondgran. See doc/compute_bondgran_bond_local.md. */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(bondgran/bond/local,ComputeBondgranBondLocal);
// clang-format on
#else

#ifndef LMP_COMPUTE_BONDGRAN_BOND_LOCAL_H
#define LMP_COMPUTE_BONDGRAN_BOND_LOCAL_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeBondgranBondLocal : public Compute {
 public:
  static constexpr int NVALUES = 6;    // atom1 atom2 l0 l stretch force

  ComputeBondgranBondLocal(class LAMMPS *, int, char **);
  ~ComputeBondgranBondLocal() override;
  void init() override;
  void compute_local() override;
  double memory_usage() override;

  // chunk by chunk, for dump bondgran/local: the rows this rank holds, then from the first of
  // them up to maxrows rows at a time into array_local (size_local_rows of them, 0 at the end),
  // in the order of compute_local()
  int count_rows();
  void rows_begin();
  int rows_next(int maxrows);

 protected:
  int nmax;
  double **values;
  class BondBondgranBase *bond;
  int next_atom, next_slot;    // where rows_next() continues

  int scan(int &i, int &m, int maxrows, bool fill);
  void grow(int n);
};

}    // namespace LAMMPS_NS

#endif
#endif
