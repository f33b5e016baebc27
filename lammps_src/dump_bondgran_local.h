/* bondgran: dump ID group bondgran/local N file c_ID[k] ... -- dump local of
   compute bondgran/bond/local, computed and written in chunks. See doc/dump_bondgran_local.md. */

#ifdef DUMP_CLASS
// clang-format off
DumpStyle(bondgran/local,DumpBondgranLocal);
// clang-format on
#else

#ifndef LMP_DUMP_BONDGRAN_LOCAL_H
#define LMP_DUMP_BONDGRAN_LOCAL_H

#include "dump_local.h"

#include <memory>

namespace LAMMPS_NS {
namespace BondgranDump {
  class RowText;
}

class DumpBondgranLocal : public DumpLocal {
 public:
  DumpBondgranLocal(class LAMMPS *, int, char **);
  ~DumpBondgranLocal() override;
  void write() override;

 protected:
  int chunk;       // rows computed, sent and written at a time (dump_modify chunk)
  int maxchunk;    // chunk buf holds
  class ComputeBondgranBondLocal **bondcompute;

  std::unique_ptr<BondgranDump::RowText> rowtext;    // the rows' formatter of this run

  void init_style() override;
  void write_data(int, double *) override;
  int modify_param(int, char **) override;
  int next_rows(int maxrows);
};

}    // namespace LAMMPS_NS

#endif
#endif
