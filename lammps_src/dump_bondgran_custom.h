/* bondgran: dump ID group bondgran/custom N file fields ... -- dump custom written in chunks.
   See doc/dump_bondgran_custom.md. */

#ifdef DUMP_CLASS
// clang-format off
DumpStyle(bondgran/custom,DumpBondgranCustom);
// clang-format on
#else

#ifndef LMP_DUMP_BONDGRAN_CUSTOM_H
#define LMP_DUMP_BONDGRAN_CUSTOM_H

#include "dump_custom.h"

#include <memory>

namespace LAMMPS_NS {
namespace BondgranDump {
  class RowText;
}

class DumpBondgranCustom : public DumpCustom {
 public:
  DumpBondgranCustom(class LAMMPS *, int, char **);
  ~DumpBondgranCustom() override;
  void write() override;
  double memory_usage() override;

 protected:
  int chunk;         // rows packed, sent and written at a time (dump_modify chunk)
  int maxchunk;      // chunk the buffers below hold
  double *rowbuf;    // sorted windows on several ranks: rows gathered on rank 0, in ID order
  tagint *tagbuf, *tagall;
  int *counts, *displs;
  char *present;
  int maxlist;       // size of list
  int *list;         // the chosen atoms when no region, threshold or variable needs dump custom's
  int *selected;     // the chosen atoms of the last count(): list or dump custom's clist

  std::unique_ptr<BondgranDump::RowText> rowtext;    // the rows' formatter of this run

  void init_style() override;
  void write_data(int, double *) override;
  int modify_param(int, char **) override;
  int count() override;
  void grow_chunk();
  void write_sorted_windows(int nall, int *all);
};

}    // namespace LAMMPS_NS

#endif
#endif
