/* bondgran: dump ID group bondgran/custom N file fields ...

   The rows, header and format of dump custom (same fields and dump_modify keywords), written at
   most `chunk` rows at a time (dump_modify chunk, default 10000) instead of from one buffer of
   the whole frame: packed into a buffer of chunk rows, sent to rank 0 and printed. With
   'dump_modify sort id' this rank's atoms are ordered by ID in place (no copy of the frame);
   on several ranks rank 0 gathers one window of `chunk` IDs at a time from all ranks. Text
   output only (no binary, buffer yes, pbc yes, multiple files per rank, sorting on a column).
   See doc/dump_bondgran_custom.md. */

#include "dump_bondgran_custom.h"

#include "bondgran_dump_chunks.h"

#include "atom.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cstring>

using namespace LAMMPS_NS;

static constexpr int DEFAULT_CHUNK = 10000;

DumpBondgranCustom::DumpBondgranCustom(LAMMPS *lmp, int narg, char **arg) :
    DumpCustom(lmp, narg, arg), chunk(DEFAULT_CHUNK), maxchunk(0), rowbuf(nullptr),
    tagbuf(nullptr), tagall(nullptr), counts(nullptr), displs(nullptr), present(nullptr),
    maxlist(0), list(nullptr), selected(nullptr)
{
  if (binary)
    error->all(FLERR, "Dump bondgran/custom writes text only: name the file without .bin");
  // the rows are printed chunk by chunk, never formatted into one text of the frame
  buffer_allow = 0;
  buffer_flag = 0;
  memory->create(counts, nprocs, "dump:counts");
  memory->create(displs, nprocs, "dump:displs");
}

DumpBondgranCustom::~DumpBondgranCustom()
{
  memory->destroy(rowbuf);
  memory->destroy(tagbuf);
  memory->destroy(tagall);
  memory->destroy(counts);
  memory->destroy(displs);
  memory->destroy(present);
  memory->destroy(list);
}

void DumpBondgranCustom::init_style()
{
  if (multiproc)
    error->all(FLERR, "Dump bondgran/custom writes one file from rank 0: remove the % from the "
                      "file name or dump_modify nfile/fileper");
  if (pbcflag)
    error->all(FLERR, "Dump bondgran/custom does not remap atoms: use dump_modify pbc no");
  if (sort_flag && sortcol != 0)
    error->all(FLERR,
               "Dump bondgran/custom sorts on atom IDs only: use dump_modify sort id or off");
  if (refreshflag) error->all(FLERR, "Dump bondgran/custom does not support dump_modify refresh");
  DumpCustom::init_style();
  rowtext = std::make_unique<BondgranDump::RowText>(nfield, vtype, vformat, INT, BIGINT, DOUBLE);
}

/* the rows of a chunk (rank 0): LAMMPS's bytes, formatted by BondgranDump::RowText */

void DumpBondgranCustom::write_data(int n, double *mybuf)
{
  if (rowtext->usable())
    rowtext->write(fp, n, mybuf);
  else
    DumpCustom::write_data(n, mybuf);
}

int DumpBondgranCustom::modify_param(int narg, char **arg)
{
  if (strcmp(arg[0], "chunk") == 0) {
    if (narg < 2) error->all(FLERR, "Illegal dump_modify chunk command: chunk N (rows at a time)");
    chunk = utils::inumeric(FLERR, arg[1], false, lmp);
    if (chunk < 1 || (bigint) chunk * size_one > MAXSMALLINT / 2)
      error->all(FLERR, "Dump_modify chunk {} out of range: 1 to {} rows", chunk,
                 MAXSMALLINT / 2 / size_one);
    return 2;
  }
  return DumpCustom::modify_param(narg, arg);
}

void DumpBondgranCustom::grow_chunk()
{
  if (chunk != maxchunk) {
    maxchunk = chunk;
    memory->destroy(buf);
    memory->create(buf, maxchunk * size_one, "dump:buf");
    maxbuf = maxchunk;
    memory->destroy(tagbuf);
    memory->destroy(rowbuf);
    memory->destroy(tagall);
    memory->destroy(present);
  }
  if (sort_flag && nprocs > 1 && !tagbuf) {
    memory->create(tagbuf, maxchunk, "dump:tagbuf");
    if (me == 0) {
      memory->create(rowbuf, maxchunk * size_one, "dump:rowbuf");
      memory->create(tagall, maxchunk, "dump:tagall");
      memory->create(present, maxchunk, "dump:present");
    }
  }
}

/* the chosen atoms: the group's, in one list of local indices (dump custom keeps three arrays
   per atom for its selection: 16 bytes per atom; here 4), or with a region, thresholds or
   variables dump custom's own selection */

int DumpBondgranCustom::count()
{
  // idregion (not the region index or pointer): set by dump_modify region in every version
  if (idregion || nthresh || nvariable) {
    const int n = DumpCustom::count();
    selected = clist;
    return n;
  }
  // the per-atom computes, current as dump custom requires them
  for (int i = 0; i < ncompute; i++) {
    if (update->whichflag == 0) {
      if (compute[i]->invoked_peratom != update->ntimestep)
        error->all(FLERR, "Compute {} used in dump {} between runs is not current: run 0 first",
                   compute[i]->id, id);
    } else if (!(compute[i]->invoked_flag & Compute::INVOKED_PERATOM)) {
      compute[i]->compute_peratom();
      compute[i]->invoked_flag |= Compute::INVOKED_PERATOM;
    }
  }
  if (atom->nmax > maxlist) {
    maxlist = atom->nmax;
    memory->destroy(list);
    memory->create(list, maxlist, "dump:list");
  }
  int *mask = atom->mask;
  int n = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) list[n++] = i;
  nchoose = n;
  selected = list;
  return n;
}

/* the steps of Dump::write() (box, count, header, flush or close), the rows in chunks */

void DumpBondgranCustom::write()
{
  if (delay_flag && update->ntimestep < delaystep) return;
  if (multifile) openfile();

  BondgranDump::set_header_box(domain, boxxlo, boxxhi, boxylo, boxyhi, boxzlo, boxzhi, boxxy,
                               boxxz, boxyz);

  nme = count();    // the chosen atoms: clist[0..nchoose)
  bigint bnme = nme;
  MPI_Allreduce(&bnme, &ntotal, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  grow_chunk();
  if (write_header_flag) write_header(ntotal);

  // pack() packs nchoose rows from clist: point both at the next rows of the whole list
  int *own = clist;    // dump custom's array, given back below
  int *all = selected;
  const int nall = nchoose;
  if (sort_flag) {
    tagint *tag = atom->tag;
    std::sort(all, all + nall, [tag](int a, int b) { return tag[a] < tag[b]; });
  }
  if (sort_flag && nprocs > 1)
    write_sorted_windows(nall, all);
  else {
    int next = 0;
    auto pack_next = [&](int maxrows) {
      nchoose = MIN(maxrows, nall - next);
      clist = all + next;
      if (nchoose > 0) pack(nullptr);
      next += nchoose;
      return nchoose;
    };
    auto write_rows = [&](int n) { write_data(n, buf); };
    BondgranDump::write_rank_order(world, me, nprocs, size_one, maxchunk, buf, pack_next,
                                   write_rows);
  }
  clist = own;
  nchoose = nall;

  BondgranDump::finish_frame(me, flush_flag, multifile, compressed, fp);
}

/* sorted on several ranks: window after window of `chunk` IDs, every rank sends rank 0 its
   rows of the window (a slice of its ID-ordered list), rank 0 puts each at its ID's place and
   prints them in ID order */

void DumpBondgranCustom::write_sorted_windows(int nall, int *all)
{
  tagint *tag = atom->tag;
  tagint maxtag = nall ? tag[all[nall - 1]] : 0, maxall;
  MPI_Allreduce(&maxtag, &maxall, 1, MPI_LMP_TAGINT, MPI_MAX, world);

  int next = 0;
  for (tagint lo = 1; lo <= maxall; lo += maxchunk) {
    const tagint hi = lo + maxchunk;
    int end = next;
    while (end < nall && tag[all[end]] < hi) end++;
    nchoose = end - next;
    clist = all + next;
    if (nchoose > 0) pack(nullptr);
    for (int i = 0; i < nchoose; i++) tagbuf[i] = tag[clist[i]];
    next = end;

    int n = nchoose, nsum = 0;
    MPI_Gather(&n, 1, MPI_INT, counts, 1, MPI_INT, 0, world);
    if (me == 0) {
      for (int p = 0; p < nprocs; p++) {
        displs[p] = nsum;
        nsum += counts[p];
      }
      if (nsum > maxchunk)
        error->one(FLERR, "Dump bondgran/custom found {} atoms with IDs {} to {}: atom IDs "
                   "must be unique", nsum, lo, hi - 1);
    }
    MPI_Gatherv(tagbuf, n, MPI_LMP_TAGINT, tagall, counts, displs, MPI_LMP_TAGINT, 0, world);
    if (me == 0)
      for (int p = 0; p < nprocs; p++) {
        counts[p] *= size_one;
        displs[p] *= size_one;
      }
    MPI_Gatherv(buf, n * size_one, MPI_DOUBLE, rowbuf, counts, displs, MPI_DOUBLE, 0, world);
    if (me != 0 || nsum == 0) continue;

    // rowbuf's rows go to their place (ID - lo) in buf, then the runs of present IDs are printed
    memset(present, 0, maxchunk);
    for (int k = 0; k < nsum; k++) {
      const int slot = (int) (tagall[k] - lo);
      present[slot] = 1;
      memcpy(&buf[(bigint) slot * size_one], &rowbuf[(bigint) k * size_one],
             size_one * sizeof(double));
    }
    int slot = 0;
    while (slot < maxchunk) {
      if (!present[slot]) {
        slot++;
        continue;
      }
      int run = slot;
      while (run < maxchunk && present[run]) run++;
      write_data(run - slot, &buf[(bigint) slot * size_one]);
      slot = run;
    }
  }
}

double DumpBondgranCustom::memory_usage()
{
  double bytes = DumpCustom::memory_usage();
  bytes += (double) maxlist * sizeof(int);
  bytes += (double) maxchunk * size_one * sizeof(double) * (rowbuf ? 1 : 0);
  bytes += (double) maxchunk *
      (sizeof(tagint) * ((tagbuf ? 1 : 0) + (tagall ? 1 : 0)) + (present ? 1 : 0));
  return bytes;
}
