/* bondgran: fix BONDGRAN/REFERENCE, a per-atom store (the reference positions, the orientations)
   in data files at full precision. Created by the bondgran styles (bondgran_store.h), not by
   input scripts. */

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
  const struct BondgranStore *store;    // the store it writes
  int store_index;                      // its atom->darray index
};

}    // namespace LAMMPS_NS

#endif
#endif
