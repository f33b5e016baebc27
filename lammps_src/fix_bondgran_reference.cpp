/* bondgran: fix BONDGRAN/REFERENCE writes a per-atom store of the bondgran styles
   (bondgran_store.h: the reference positions, the orientations) into data files at full
   precision, as its section (rows "ID v1 v2 ..." in the layout fix property/atom reads), in
   place of the store's own "%g" section, which would pre-stress every bond after a
   write_data/read_data round trip. Every write of the section is checked: a full disk stops
   write_data instead of leaving a file that looks complete.

   fix <writer ID> all BONDGRAN/REFERENCE [store]    (made by the styles; store: bgref (default)
                                                      or bgquat) */

#include "fix_bondgran_reference.h"

#include "bondgran_store.h"

#include "atom.h"
#include "error.h"
#include "modify.h"

#include <cstring>

using namespace LAMMPS_NS;

FixBondgranReference::FixBondgranReference(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg)
{
  store = narg == 4 ? BondgranStore::named(arg[3]) : &BondgranStore::REFERENCE;
  if (narg > 4 || !store || strcmp(id, store->writer_id) != 0)
    error->all(FLERR, "fix {} is created by the bondgran styles themselves (bondgran/read_data, "
                      "bondgran/create, the bond styles), not by input scripts", style);
  wd_section = 1;
  Fix *values = store->find_fix(lmp, "fix BONDGRAN/REFERENCE");
  values->wd_section = 0;    // this fix writes the same section at full precision
  store_index = store->index(lmp, "fix BONDGRAN/REFERENCE");
}

FixBondgranReference::~FixBondgranReference()
{
  // give the store its own data-file section back (it may be deleted before this fix)
  const int ifix = modify->find_fix(store->name);
  if (ifix >= 0) modify->fix[ifix]->wd_section = 1;
}

/* a data file that cannot be written stops the run instead of losing data */

static void check_written(LAMMPS *lmp, FILE *fp)
{
  if (fflush(fp) != 0 || ferror(fp))
    lmp->error->one(FLERR, "fix BONDGRAN/REFERENCE: writing the data file failed: {} (disk "
                           "full?)", utils::getsyserror());
}

void FixBondgranReference::write_data_section_size(int /*mth*/, int &nx, int &ny)
{
  nx = atom->nlocal;
  ny = 1 + store->columns;
}

void FixBondgranReference::write_data_section_pack(int /*mth*/, double **buf)
{
  double **values = atom->darray[store_index];
  for (int i = 0; i < atom->nlocal; i++) {
    buf[i][0] = ubuf(atom->tag[i]).d;
    for (int c = 0; c < store->columns; c++) buf[i][1 + c] = values[i][c];
  }
}

void FixBondgranReference::write_data_section_keyword(int /*mth*/, FILE *fp)
{
  // fprintf, not fmt::print, which throws on a full disk: check_written reports it instead
  fprintf(fp, "\n%s # %s\n\n", store->section, store->comment);
}

void FixBondgranReference::write_data_section(int /*mth*/, FILE *fp, int n, double **buf,
                                              int /*index*/)
{
  for (int i = 0; i < n; i++) {
    fprintf(fp, TAGINT_FORMAT, (tagint) ubuf(buf[i][0]).i);
    for (int c = 0; c < store->columns; c++) fprintf(fp, " %.17g", buf[i][1 + c]);
    fputc('\n', fp);
  }
  // the last section write_data writes: once it is flushed, a full disk cannot truncate the file
  // unnoticed
  check_written(lmp, fp);
}
