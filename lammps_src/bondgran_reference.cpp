#include "bondgran_reference.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "lammps.h"
#include "modify.h"

#include <cstring>

using namespace LAMMPS_NS;

// the store as the styles define it
static std::string store_command()
{
  using namespace BondgranReference;
  return fmt::format("{} all property/atom d2_{} 3 ghost yes", FIX_ID, NAME);
}

static void check_store(LAMMPS *lmp, Fix *fix, const char *who)
{
  using namespace BondgranReference;
  int flag, cols;
  if (strcmp(fix->style, "property/atom") != 0 ||
      lmp->atom->find_custom(NAME, flag, cols) < 0 || flag != 1 || cols != 3 ||
      fix->comm_border != 3)
    lmp->error->all(FLERR, "{}: fix {} is the store of the bonds' reference positions, which the "
                           "bondgran styles create as 'fix {}' (bond partners that are ghost "
                           "atoms need theirs too); remove your own fix {} or give it another ID",
                    who, FIX_ID, store_command(), FIX_ID);
}

Fix *BondgranReference::require(LAMMPS *lmp, const char *who)
{
  Modify *modify = lmp->modify;
  int ifix = modify->find_fix(FIX_ID);
  Fix *store = ifix >= 0 ? modify->fix[ifix] : modify->add_fix(store_command());
  check_store(lmp, store, who);
  if (lmp->domain->box_exist && modify->find_fix(WRITER_ID) < 0)
    modify->add_fix(fmt::format("{} all {}", WRITER_ID, WRITER_STYLE));
  return store;
}

Fix *BondgranReference::find_fix(LAMMPS *lmp, const char *who)
{
  const int ifix = lmp->modify->find_fix(FIX_ID);
  if (ifix < 0)
    lmp->error->all(FLERR, "{} needs the reference positions of the bonds, which none of "
                           "bondgran/read_data, bondgran/create and bond_style bondgran has made "
                           "yet: read the data file with bondgran/read_data, or create the bonds "
                           "with bondgran/create", who);
  check_store(lmp, lmp->modify->fix[ifix], who);
  return lmp->modify->fix[ifix];
}

int BondgranReference::index(LAMMPS *lmp, const char *who)
{
  find_fix(lmp, who);
  int flag, cols;
  return lmp->atom->find_custom(NAME, flag, cols);
}
