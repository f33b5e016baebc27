/* bondgran: the best-fit homogeneous strain of the spheres. See
   doc/compute_bondgran_strain.md. */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(bondgran/strain,ComputeBondgranStrain);
// clang-format on
#else

#ifndef LMP_COMPUTE_BONDGRAN_STRAIN_H
#define LMP_COMPUTE_BONDGRAN_STRAIN_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeBondgranStrain : public Compute {
 public:
  ComputeBondgranStrain(class LAMMPS *, int, char **);
  ~ComputeBondgranStrain() override;
  void init() override;
  void compute_vector() override;

 protected:
  int ref_index;    // atom->darray index of the reference positions
};

}    // namespace LAMMPS_NS

#endif
#endif
