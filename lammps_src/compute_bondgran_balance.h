/* bondgran: the unbalanced-force ratio, a quasi-static criterion. See
   doc/compute_bondgran_balance.md. */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(bondgran/balance,ComputeBondgranBalance);
// clang-format on
#else

#ifndef LMP_COMPUTE_BONDGRAN_BALANCE_H
#define LMP_COMPUTE_BONDGRAN_BALANCE_H

#include "compute.h"

#include <vector>

namespace LAMMPS_NS {

class ComputeBondgranBalance : public Compute {
 public:
  ComputeBondgranBalance(class LAMMPS *, int, char **);
  ~ComputeBondgranBalance() override;
  void init() override;
  void compute_vector() override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

 protected:
  std::vector<double> net;    // net force of each local atom (owned and ghost), 3 a row
  std::vector<class BondgranDiagnostics *> styles;
};

}    // namespace LAMMPS_NS

#endif
#endif
