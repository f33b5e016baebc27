/* bondgran: critical time step estimate of the current springs. See doc/compute_bondgran_dt.md. */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(bondgran/dt,ComputeBondgranDt);
// clang-format on
#else

#ifndef LMP_COMPUTE_BONDGRAN_DT_H
#define LMP_COMPUTE_BONDGRAN_DT_H

#include "compute.h"

#include <vector>

namespace LAMMPS_NS {

class ComputeBondgranDt : public Compute {
 public:
  ComputeBondgranDt(class LAMMPS *, int, char **);
  void init() override;
  double compute_scalar() override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

 protected:
  // Gershgorin row sums of omega^2, owned and ghost atoms: translations and rotations
  std::vector<double> rows, rot;
  std::vector<class BondgranDiagnostics *> styles;
};

}    // namespace LAMMPS_NS

#endif
#endif
