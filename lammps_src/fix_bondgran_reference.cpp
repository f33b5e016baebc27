/* bondgran: fix BONDGRAN/REFERENCE writes the reference positions (rest lengths, see
   bondgran_reference.h) into data files at full precision, as the section "Bond Reference
   Positions" (rows "ID x y z" in the layout fix property/atom reads), in place of the store's
   own "%g" section, which would pre-stress every bond after a write_data/read_data round trip.
   Every write of the section is checked: a full disk stops write_data instead of leaving a file
   that looks complete. */

#include "fix_bondgran_reference.h"

#include "bondgran_reference.h"

#include "atom.h"
#include "error.h"
#include "modify.h"

#include <cstring>

using namespace LAMMPS_NS;

FixBondgranReference::FixBondgranReference(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg)
{
  if (narg != 3 || strcmp(id, BondgranReference::WRITER_ID) != 0)
    error->all(FLERR, "fix {} is created by the bondgran styles themselves (bondgran/read_data, "
                      "bondgran/create, bond_style bondgran), not by input scripts", style);
  wd_section = 1;
  Fix *store = BondgranReference::find_fix(lmp, "fix BONDGRAN/REFERENCE");
  store->wd_section = 0;    // this fix writes the same section at full precision
  ref_index = BondgranReference::index(lmp, "fix BONDGRAN/REFERENCE");
}

FixBondgranReference::~FixBondgranReference()
{
  // give the store its own data-file section back (it may be deleted before this fix)
  const int ifix = modify->find_fix(BondgranReference::FIX_ID);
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
  ny = 4;
}

void FixBondgranReference::write_data_section_pack(int /*mth*/, double **buf)
{
  double **ref = atom->darray[ref_index];
  for (int i = 0; i < atom->nlocal; i++) {
    buf[i][0] = ubuf(atom->tag[i]).d;
    for (int d = 0; d < 3; d++) buf[i][1 + d] = ref[i][d];
  }
}

void FixBondgranReference::write_data_section_keyword(int /*mth*/, FILE *fp)
{
  // fprintf, not fmt::print, which throws on a full disk: check_written reports it instead
  fprintf(fp, "\n%s # x y z of each atom when its bonds were made (rest lengths); read with "
              "bondgran/read_data\n\n", BondgranReference::SECTION);
}

void FixBondgranReference::write_data_section(int /*mth*/, FILE *fp, int n, double **buf,
                                              int /*index*/)
{
  for (int i = 0; i < n; i++)
    fprintf(fp, TAGINT_FORMAT " %.17g %.17g %.17g\n", (tagint) ubuf(buf[i][0]).i, buf[i][1],
            buf[i][2], buf[i][3]);
  // the last section write_data writes: once it is flushed, a full disk cannot truncate the file
  // unnoticed
  check_written(lmp, fp);
}
