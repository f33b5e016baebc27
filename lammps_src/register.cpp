/* bondgran: the styles into LAMMPS's style maps. In every LAMMPS version built here
   Force::bond_map / pair_map, Modify::fix_map / compute_map, Output::dump_map and
   Input::command_map are public maps from style name to creator, consulted whenever an input
   line names a style (the PLUGIN package registers into the same maps). */

#include "register.h"

#include "bondgran_styles.h"

using namespace LAMMPS_NS;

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
  BONDGRAN_STYLE_LIST(BONDGRAN_INSERT)
  BONDGRAN_COMPANION_LIST(BONDGRAN_INSERT)
}
