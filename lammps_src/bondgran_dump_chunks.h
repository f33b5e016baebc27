/* bondgran: writing a dump frame in chunks of rows (dump bondgran/custom, bondgran/local).

   Instead of one buffer of the whole frame on each rank (and rank 0 receiving each rank's whole
   frame), the rows are packed, sent to rank 0 and written at most `chunk` rows at a time: the
   frame costs chunk x size_one doubles per rank, whatever its size. */

#ifndef LMP_BONDGRAN_DUMP_CHUNKS_H
#define LMP_BONDGRAN_DUMP_CHUNKS_H

#include "bondgran_compat.h"

#include "domain.h"
#include "lmptype.h"

#include <charconv>
#include <cstdio>
#include <cstring>
#include <mpi.h>
#include <string>
#include <vector>

namespace LAMMPS_NS {
namespace BondgranDump {

  // The rows in rank order, as LAMMPS's Dump::write gathers them without sorting: rank 0
  // writes its own, then each other rank in turn sends its rows (after rank 0 asks for them),
  // one message per chunk and an empty one at its end. pack(maxrows) puts this rank's next rows
  // (at most maxrows, 0 when none are left) into buf and returns how many; write(n) writes n
  // rows from buf (rank 0 only). buf holds chunk * size_one doubles.
  template <class Pack, class Write>
  void write_rank_order(MPI_Comm world, int me, int nprocs, int size_one, int chunk, double *buf,
                        Pack pack, Write write)
  {
    const int tag = 0;
    if (me == 0) {
      int n;
      while ((n = pack(chunk)) > 0) write(n);
      for (int p = 1; p < nprocs; p++) {
        MPI_Send(nullptr, 0, MPI_INT, p, tag, world);
        while (true) {
          MPI_Status status;
          MPI_Recv(buf, chunk * size_one, MPI_DOUBLE, p, tag, world, &status);
          int ndouble;
          MPI_Get_count(&status, MPI_DOUBLE, &ndouble);
          if (ndouble == 0) break;
          write(ndouble / size_one);
        }
      }
    } else {
      MPI_Recv(nullptr, 0, MPI_INT, 0, tag, world, MPI_STATUS_IGNORE);
      int n;
      while ((n = pack(chunk)) > 0) MPI_Send(buf, n * size_one, MPI_DOUBLE, 0, tag, world);
      MPI_Send(buf, 0, MPI_DOUBLE, 0, tag, world);
    }
  }

  // The rows as dump custom and dump local print them (fprintf of each column's format, a space
  // after each value, a newline after each row), with the same bytes at a fraction of the
  // time: a column of "%.17g " (every double of the run scripts' dumps) or "%d " goes through
  // std::to_chars, which is specified to give printf's text for the same precision and takes
  // a third of glibc's time (50 against 150 ns a double, measured); any other format through
  // snprintf. The rows are formatted into one text and written with one fwrite per 64 kB.
  // usable() is false for a string column (element names, type labels): the caller then
  // leaves the rows to LAMMPS's own writer.
  class RowText {
   public:
    // type_int, type_bigint, type_double: Dump's (protected) names of the column types
    RowText(int nfield, const int *vtype, char *const *vformat, int type_int, int type_bigint,
            int type_double)
    {
      const std::string bigint_format = std::string(BIGINT_FORMAT) + " ";
      for (int j = 0; j < nfield; j++) {
        const std::string format = vformat[j];
        Kind kind = UNUSABLE;
        if (vtype[j] == type_double)
          kind = format == "%.17g " ? DOUBLE17 : DOUBLE_PRINTF;
        else if (vtype[j] == type_int)
          kind = format == "%d " ? INT_FAST : INT_PRINTF;
        else if (vtype[j] == type_bigint)
          kind = format == bigint_format ? BIGINT_FAST : BIGINT_PRINTF;
        kinds.push_back(kind);
        formats.push_back(format);
        if (kind == UNUSABLE) usable_ = false;
      }
    }

    bool usable() const { return usable_; }

    void write(FILE *fp, int n, const double *rows)
    {
      text.clear();
      const int nfield = (int) kinds.size();
      for (int i = 0, m = 0; i < n; i++) {
        for (int j = 0; j < nfield; j++, m++) append(j, rows[m]);
        text.push_back('\n');
        if (text.size() > FLUSH_BYTES) {
          fwrite(text.data(), 1, text.size(), fp);
          text.clear();
        }
      }
      fwrite(text.data(), 1, text.size(), fp);
    }

   private:
    enum Kind { DOUBLE17, INT_FAST, BIGINT_FAST, DOUBLE_PRINTF, INT_PRINTF, BIGINT_PRINTF, UNUSABLE };
    static constexpr std::size_t FLUSH_BYTES = 65536;
    std::vector<Kind> kinds;
    std::vector<std::string> formats;
    std::string text;
    bool usable_ = true;

    // a packed value as dump custom prints it: the double, or cast to int or bigint
    void append(int j, double value)
    {
      char field[32];
      std::to_chars_result done;
      switch (kinds[j]) {
        case DOUBLE17:
          done = std::to_chars(field, field + sizeof(field), value, std::chars_format::general, 17);
          break;
        case INT_FAST:
          done = std::to_chars(field, field + sizeof(field), static_cast<int>(value));
          break;
        case BIGINT_FAST:
          done = std::to_chars(field, field + sizeof(field), static_cast<bigint>(value));
          break;
        case INT_PRINTF:
          return append_printf(formats[j].c_str(), static_cast<int>(value));
        case BIGINT_PRINTF:
          return append_printf(formats[j].c_str(), static_cast<bigint>(value));
        default:
          return append_printf(formats[j].c_str(), value);
      }
      text.append(field, done.ptr - field);
      text.push_back(' ');
    }

    template <typename T> void append_printf(const char *format, T value)
    {
      const int len = snprintf(nullptr, 0, format, value);
      const std::size_t at = text.size();
      text.resize(at + len + 1);
      snprintf(&text[at], len + 1, format, value);
      text.resize(at + len);
    }
  };

  // The box a dump header shows, as Dump::write sets it (into the Dump's protected members,
  // passed here): the box bounds, or for a triclinic box its bounding box and tilts.
  inline void set_header_box(const Domain *domain, double &xlo, double &xhi, double &ylo,
                             double &yhi, double &zlo, double &zhi, double &xy, double &xz,
                             double &yz)
  {
    const double *lo = domain->triclinic ? domain->boxlo_bound : domain->boxlo;
    const double *hi = domain->triclinic ? domain->boxhi_bound : domain->boxhi;
    xlo = lo[0];
    xhi = hi[0];
    ylo = lo[1];
    yhi = hi[1];
    zlo = lo[2];
    zhi = hi[2];
    if (domain->triclinic) {
      xy = domain->xy;
      xz = domain->xz;
      yz = domain->yz;
    }
  }

  // The end of a frame, as Dump::write ends it: flushed if asked, a file per frame closed (fp
  // is a FILE * or, from LAMMPS 2026 on, a SafeFilePtr: bondgran_compat.h)
  template <typename File>
  void finish_frame(int me, int flush_flag, int multifile, int compressed, File &fp)
  {
    if (me == 0 && flush_flag && fp) fflush(fp);
    if (multifile) {
      if (me == 0)
        BondgranCompat::close_dump_file(fp, compressed);
      else
        fp = nullptr;
    }
  }

}    // namespace BondgranDump
}    // namespace LAMMPS_NS

#endif
