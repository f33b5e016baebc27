/* bondgran: the one place that inserts the styles into LAMMPS's style maps. In this LAMMPS
   version Force::bond_map / pair_map, Modify::fix_map / compute_map, Output::dump_map and
   Input::command_map are public maps from
   style name to creator, consulted whenever an input line names a style. */

#include "register.h"

#include "bond_bondgran.h"
#include "bondgran_create.h"
#include "bondgran_data_file.h"
#include "bondgran_pack.h"
#include "compute_bondgran_balance.h"
#include "compute_bondgran_bond_local.h"
#include "compute_bondgran_bonds_atom.h"
#include "compute_bondgran_dt.h"
#include "compute_bondgran_strain.h"
#include "dump_bondgran_custom.h"
#include "dump_bondgran_local.h"
#include "fix_bondgran_breaks.h"
#include "fix_bondgran_damping.h"
#include "fix_bondgran_reference.h"
#include "fix_bondgran_timestep.h"
#include "fix_wall_bondgran.h"
#include "pair_bondgran_contact.h"

#include "error.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "output.h"

using namespace LAMMPS_NS;

template <typename T> static Bond *bond_creator(LAMMPS *lmp)
{
  return new T(lmp);
}
template <typename T> static Pair *pair_creator(LAMMPS *lmp)
{
  return new T(lmp);
}
template <typename T> static Fix *fix_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}
template <typename T> static Compute *compute_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}
template <typename T> static Dump *dump_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}
template <typename T> static Command *command_creator(LAMMPS *lmp)
{
  return new T(lmp);
}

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

const BondgranStyleName BONDGRAN_STYLES[] = {
    {"Pair styles", "bondgran/contact"},    {"Bond styles", "bondgran"},
    {"Fix styles", "wall/bondgran"},        {"Fix styles", "bondgran/damping"},
    {"Compute styles", "bondgran/dt"},      {"Compute styles", "bondgran/bond/local"},
    {"Compute styles", "bondgran/bonds/atom"}, {"Compute styles", "bondgran/balance"},
    {"Compute styles", "bondgran/strain"}, {"Dump styles", "bondgran/custom"},
    {"Dump styles", "bondgran/local"},      {"Command styles", "bondgran/create"},
    {"Command styles", "bondgran/pack"},    {"Command styles", "bondgran/read_data"},
    {"Command styles", "bondgran/write_data"}};
const int BONDGRAN_NSTYLES = sizeof(BONDGRAN_STYLES) / sizeof(BONDGRAN_STYLES[0]);

void bondgran_register(void *ptr)
{
  auto *lmp = (LAMMPS *) ptr;
  (*lmp->force->bond_map)["bondgran"] = &bond_creator<BondBondgran>;
  (*lmp->force->pair_map)["bondgran/contact"] = &pair_creator<PairBondgranContact>;
  (*lmp->modify->fix_map)["bondgran/bonds"] = &retired_fix_bonds;
  (*lmp->modify->fix_map)["bondgran/damping"] = &fix_creator<FixBondgranDamping>;
  (*lmp->modify->fix_map)["BONDGRAN/BREAKS"] = &fix_creator<FixBondgranBreaks>;
  (*lmp->modify->fix_map)["BONDGRAN/REFERENCE"] = &fix_creator<FixBondgranReference>;
  (*lmp->modify->fix_map)["BONDGRAN/TIMESTEP"] = &fix_creator<FixBondgranTimestep>;
  (*lmp->modify->fix_map)["wall/bondgran"] = &fix_creator<FixWallBondgran>;
  (*lmp->modify->compute_map)["bondgran/dt"] = &compute_creator<ComputeBondgranDt>;
  (*lmp->modify->compute_map)["bondgran/bond/local"] = &compute_creator<ComputeBondgranBondLocal>;
  (*lmp->modify->compute_map)["bondgran/bonds/atom"] = &compute_creator<ComputeBondgranBondsAtom>;
  (*lmp->modify->compute_map)["bondgran/balance"] = &compute_creator<ComputeBondgranBalance>;
  (*lmp->modify->compute_map)["bondgran/strain"] = &compute_creator<ComputeBondgranStrain>;
  (*lmp->output->dump_map)["bondgran/custom"] = &dump_creator<DumpBondgranCustom>;
  (*lmp->output->dump_map)["bondgran/local"] = &dump_creator<DumpBondgranLocal>;
  (*lmp->input->command_map)["bondgran/create"] = &command_creator<BondgranCreate>;
  (*lmp->input->command_map)["bondgran/pack"] = &command_creator<BondgranPack>;
  (*lmp->input->command_map)["bondgran/read_data"] = &command_creator<BondgranReadData>;
  (*lmp->input->command_map)["bondgran/write_data"] = &command_creator<BondgranWriteData>;
}
