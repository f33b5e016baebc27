/* bondgran: fix BONDGRAN/REFERENCE, the reference positions in data files at full precision.
   Created by the bondgran styles (bondgran_reference.h), not by input scripts. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(BONDGRAN/REFERENCE,FixBondgranReference);
// clang-format on
#else

#ifndef LMP_FIX_BONDGRAN_REFERENCE_H
#define LMP_FIX_BONDGRAN_REFERENCE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixBondgranReference : public Fix {
 public:
  FixBondgranReference(class LAMMPS *, int, char **);
  ~FixBondgranReference() override;
  int setmask() override { return 0; }

  void write_data_section_size(int, int &, int &) override;
  void write_data_section_pack(int, double **) override;
  void write_data_section_keyword(int, FILE *) override;
  void write_data_section(int, FILE *, int, double **, int) override;

 protected:
  int ref_index;    // atom->darray index of the reference positions
};

}    // namespace LAMMPS_NS

#endif
#endif
