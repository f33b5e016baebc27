#include "bondgran_store.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "lammps.h"
#include "modify.h"

#include <cstring>

using namespace LAMMPS_NS;

const BondgranStore BondgranStore::REFERENCE = {
    "bgref", "the bonds' reference positions", 3, "Bond Reference Positions",
    "x y z of each atom when its bonds were made (rest lengths); read with bondgran/read_data",
    "bgref_data",
    "read the data file with bondgran/read_data, or create the bonds with bondgran/create"};

const BondgranStore BondgranStore::ORIENTATION = {
    "bgquat", "the spheres' orientations", 4, "Bond Orientations",
    "w x y z of each sphere's rotation since its bonds were made; read with bondgran/read_data",
    "bgquat_data", "define bond_style bondgran/parallel before the run"};

const BondgranStore *BondgranStore::named(const char *name)
{
  for (const BondgranStore *store : {&REFERENCE, &ORIENTATION})
    if (strcmp(name, store->name) == 0) return store;
  return nullptr;
}

// the store as the styles define it
static std::string store_command(const BondgranStore &store)
{
  return fmt::format("{} all property/atom d2_{} {} ghost yes", store.name, store.name,
                     store.columns);
}

static void check_store(LAMMPS *lmp, const BondgranStore &store, Fix *fix, const char *who)
{
  int flag, cols;
  if (strcmp(fix->style, "property/atom") != 0 ||
      lmp->atom->find_custom(store.name, flag, cols) < 0 || flag != 1 || cols != store.columns ||
      fix->comm_border != store.columns)
    lmp->error->all(FLERR, "{}: fix {} is the store of {}, which the bondgran styles create as "
                           "'fix {}' (bond partners that are ghost atoms need theirs too); remove "
                           "your own fix {} or give it another ID",
                    who, store.name, store.what, store_command(store), store.name);
}

Fix *BondgranStore::require(LAMMPS *lmp, const char *who) const
{
  Modify *modify = lmp->modify;
  int ifix = modify->find_fix(name);
  Fix *store = ifix >= 0 ? modify->fix[ifix] : modify->add_fix(store_command(*this));
  check_store(lmp, *this, store, who);
  if (lmp->domain->box_exist && modify->find_fix(writer_id) < 0)
    modify->add_fix(fmt::format("{} all BONDGRAN/REFERENCE {}", writer_id, name));
  return store;
}

bool BondgranStore::exists(LAMMPS *lmp) const
{
  return lmp->modify->find_fix(name) >= 0;
}

Fix *BondgranStore::find_fix(LAMMPS *lmp, const char *who) const
{
  const int ifix = lmp->modify->find_fix(name);
  if (ifix < 0)
    lmp->error->all(FLERR, "{} needs {}, which none of the bondgran styles has made yet: {}",
                    who, what, needs);
  check_store(lmp, *this, lmp->modify->fix[ifix], who);
  return lmp->modify->fix[ifix];
}

int BondgranStore::index(LAMMPS *lmp, const char *who) const
{
  find_fix(lmp, who);
  int flag, cols;
  return lmp->atom->find_custom(name, flag, cols);
}
