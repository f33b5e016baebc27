/* bondgran: writing a dump frame in chunks of rows (dump bondgran/custom, bondgran/local).

   Instead of one buffer of the whole frame on each rank (and rank 0 receiving each rank's whole
   frame), the rows are packed, sent to rank 0 and written at most `chunk` rows at a time: the
   frame costs chunk x size_one doubles per rank, whatever its size. */

#ifndef LMP_BONDGRAN_DUMP_CHUNKS_H
#define LMP_BONDGRAN_DUMP_CHUNKS_H

#include "bondgran_compat.h"

#include "domain.h"

#include <cstdio>
#include <mpi.h>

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
