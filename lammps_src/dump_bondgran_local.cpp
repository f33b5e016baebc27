/* bondgran: dump ID group bondgran/local N file c_ID[k] ...

   The file of 'dump local' of the columns of compute bondgran/bond/local (same header, rows,
   row order and dump_modify keywords), but the compute's rows are computed, packed, sent to rank
   0 and printed at most `chunk` rows at a time (dump_modify chunk, default 10000) instead of
   the compute holding every row of the rank and the dump a copy of them: a frame costs
   2 x chunk rows per rank whatever the number of bonds. Every column must be a column of a
   compute bondgran/bond/local. Text output only. See doc/dump_bondgran_local.md. */

#include "dump_bondgran_local.h"

#include "bondgran_dump_chunks.h"
#include "compute_bondgran_bond_local.h"

#include "compute.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "update.h"
#include "utils.h"

#include <cstring>

using namespace LAMMPS_NS;

static constexpr int DEFAULT_CHUNK = 10000;

DumpBondgranLocal::DumpBondgranLocal(LAMMPS *lmp, int narg, char **arg) :
    DumpLocal(lmp, narg, arg), chunk(DEFAULT_CHUNK), maxchunk(0), bondcompute(nullptr)
{
  if (binary) error->all(FLERR, "Dump bondgran/local writes text only: name the file without .bin");
  for (int i = 5; i < narg; i++)
    if (strncmp(arg[i], "c_", 2) != 0)
      error->all(FLERR, "Dump bondgran/local column {} is not a compute's: list columns c_ID[k] "
                 "of compute bondgran/bond/local (or use dump local)", arg[i]);
  // the rows are printed chunk by chunk, never formatted into one text of the frame
  buffer_allow = 0;
  buffer_flag = 0;
}

DumpBondgranLocal::~DumpBondgranLocal()
{
  delete[] bondcompute;
}

void DumpBondgranLocal::init_style()
{
  if (multiproc)
    error->all(FLERR, "Dump bondgran/local writes one file from rank 0: remove the % from the "
                      "file name");
  if (refreshflag) error->all(FLERR, "Dump bondgran/local does not support dump_modify refresh");
  DumpLocal::init_style();
  rowtext = std::make_unique<BondgranDump::RowText>(nfield, vtype, vformat, INT, BIGINT, DOUBLE);
  delete[] bondcompute;
  bondcompute = new ComputeBondgranBondLocal *[ncompute];
  for (int i = 0; i < ncompute; i++) {
    bondcompute[i] = dynamic_cast<ComputeBondgranBondLocal *>(compute[i]);
    if (!bondcompute[i])
      error->all(FLERR, "Dump bondgran/local needs compute bondgran/bond/local: compute {} is {} "
                 "(use dump local)", compute[i]->id, compute[i]->style);
  }
}

/* the rows of a chunk (rank 0): LAMMPS's bytes, formatted by BondgranDump::RowText */

void DumpBondgranLocal::write_data(int n, double *mybuf)
{
  if (rowtext->usable())
    rowtext->write(fp, n, mybuf);
  else
    DumpLocal::write_data(n, mybuf);
}

int DumpBondgranLocal::modify_param(int narg, char **arg)
{
  if (strcmp(arg[0], "chunk") == 0) {
    if (narg < 2) error->all(FLERR, "Illegal dump_modify chunk command: chunk N (rows at a time)");
    chunk = utils::inumeric(FLERR, arg[1], false, lmp);
    if (chunk < 1 || (bigint) chunk * size_one > MAXSMALLINT / 2)
      error->all(FLERR, "Dump_modify chunk {} out of range: 1 to {} rows", chunk,
                 MAXSMALLINT / 2 / size_one);
    return 2;
  }
  return DumpLocal::modify_param(narg, arg);
}

/* the next rows of every compute into its array_local, then into buf */

int DumpBondgranLocal::next_rows(int maxrows)
{
  int n = -1;
  for (int i = 0; i < ncompute; i++) {
    const int ni = bondcompute[i]->rows_next(maxrows);
    if (n >= 0 && ni != n)
      error->one(FLERR, "Dump bondgran/local computes give different rows: give them the same "
                        "group");
    n = ni;
  }
  nmine = n;
  if (n > 0) pack(nullptr);
  return n;
}

/* the steps of Dump::write() (box, count, header, flush or close), the rows in chunks */

void DumpBondgranLocal::write()
{
  if (delay_flag && update->ntimestep < delaystep) return;
  if (multifile) openfile();

  BondgranDump::set_header_box(domain, boxxlo, boxxhi, boxylo, boxyhi, boxzlo, boxzhi, boxxy,
                               boxxz, boxyz);

  nme = bondcompute[0]->count_rows();
  for (int i = 1; i < ncompute; i++)
    if (bondcompute[i]->count_rows() != nme)
      error->one(FLERR, "Dump bondgran/local computes give different rows: give them the same "
                        "group");
  bigint bnme = nme;
  MPI_Allreduce(&bnme, &ntotal, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (chunk != maxchunk) {
    maxchunk = chunk;
    memory->destroy(buf);
    memory->create(buf, maxchunk * size_one, "dump:buf");
    maxbuf = maxchunk;
  }
  if (write_header_flag) write_header(ntotal);

  for (int i = 0; i < ncompute; i++) bondcompute[i]->rows_begin();
  auto pack_next = [this](int maxrows) { return next_rows(maxrows); };
  auto write_rows = [this](int n) { write_data(n, buf); };
  BondgranDump::write_rank_order(world, me, nprocs, size_one, maxchunk, buf, pack_next, write_rows);

  BondgranDump::finish_frame(me, flush_flag, multifile, compressed, fp);
}
