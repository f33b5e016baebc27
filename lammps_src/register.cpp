/* bondgran: the styles into LAMMPS's style maps. In every LAMMPS version built here
   Force::bond_map / pair_map, Modify::fix_map / compute_map, Output::dump_map and
   Input::command_map are public maps from style name to creator, consulted whenever an input
   line names a style (the PLUGIN package registers into the same maps). */

#include "register.h"

#include "bondgran_styles.h"

#include "error.h"

using namespace LAMMPS_NS;

/* fix bondgran/bonds, which scripts defined by hand before bond_style bondgran created its
   companions: an old script stops with the new way */
static Fix *retired_fix_bonds(LAMMPS *lmp, int, char **)
{
  lmp->error->all(FLERR, "fix bondgran/bonds is no longer needed: bond_style bondgran creates its "
                         "companion fixes itself. Remove the fix, give its keywords to the bond "
                         "style ('bond_style bondgran log FILE dt/safety S') and read its values "
                         "as f_bondgran[1..4] (intact, broken in tension, in compression, "
                         "released energy)");
  return nullptr;
}

#define BONDGRAN_NAME(KIND, STYLE, NAME, CLASS) {KIND, NAME},
const BondgranStyleName BONDGRAN_STYLES[] = {BONDGRAN_STYLE_LIST(BONDGRAN_NAME)};
#undef BONDGRAN_NAME
const int BONDGRAN_NSTYLES = sizeof(BONDGRAN_STYLES) / sizeof(BONDGRAN_STYLES[0]);

#define BONDGRAN_INSERT(KIND, STYLE, NAME, CLASS)                                         \
  BondgranStyles::map((BondgranStyles::STYLE *) nullptr, lmp)[NAME] =                     \
      &BondgranStyles::STYLE::create<CLASS>;

void bondgran_register(void *ptr)
{
  auto *lmp = (LAMMPS *) ptr;
  (*lmp->modify->fix_map)["bondgran/bonds"] = &retired_fix_bonds;
  BONDGRAN_STYLE_LIST(BONDGRAN_INSERT)
  BONDGRAN_COMPANION_LIST(BONDGRAN_INSERT)
}
