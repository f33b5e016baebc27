/* bondgran: every style class, and for each plugin style (the X lists' style token) its LAMMPS
   base class and map, and creators: Make<style>::create<T> with the map's signature (register.cpp),
   Make<style>::plugin<T> with the plugin API's, returning the object as its LAMMPS base
   (plugin.cpp). */

#ifndef LMP_BONDGRAN_STYLES_H
#define LMP_BONDGRAN_STYLES_H

#include "bond_bondgran.h"
#include "bond_bondgran_parallel.h"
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
#include "fix_bondgran_history.h"
#include "fix_bondgran_orientation.h"
#include "fix_bondgran_reference.h"
#include "fix_bondgran_timestep.h"
#include "fix_wall_bondgran.h"
#include "pair_bondgran_contact.h"
#include "pair_bondgran_friction.h"

#include "error.h"

#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "output.h"

namespace LAMMPS_NS {

/* fix bondgran/bonds, which scripts defined by hand before bond_style bondgran created its
   companions: an old script stops with the new way */
class FixBondgranRetiredBonds : public Fix {
 public:
  FixBondgranRetiredBonds(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
  {
    error->all(FLERR, "fix bondgran/bonds is no longer needed: bond_style bondgran creates its "
                      "companion fixes itself. Remove the fix, give its keywords to the bond "
                      "style ('bond_style bondgran log FILE dt/safety S') and read its values "
                      "as f_bondgran[1..4] (intact, broken in tension, in compression, "
                      "released energy)");
  }
  int setmask() override { return 0; }
};

namespace BondgranStyles {

  // styles whose constructor is (LAMMPS *): pair, bond, command
  template <typename Base> struct Make1 {
    template <typename T> static Base *create(LAMMPS *lmp) { return new T(lmp); }
    template <typename T> static void *plugin(void *lmp)
    {
      return static_cast<Base *>(new T((LAMMPS *) lmp));
    }
  };
  // styles whose constructor is (LAMMPS *, int, char **): fix, compute, dump
  template <typename Base> struct Make2 {
    template <typename T> static Base *create(LAMMPS *lmp, int narg, char **arg)
    {
      return new T(lmp, narg, arg);
    }
    template <typename T> static void *plugin(void *lmp, int narg, char **arg)
    {
      return static_cast<Base *>(new T((LAMMPS *) lmp, narg, arg));
    }
  };
  using pair = Make1<Pair>;
  using bond = Make1<Bond>;
  using command = Make1<Command>;
  using fix = Make2<Fix>;
  using compute = Make2<Compute>;
  using dump = Make2<Dump>;

  // the map of each style in a LAMMPS instance
  inline Force::PairCreatorMap &map(pair *, LAMMPS *lmp) { return *lmp->force->pair_map; }
  inline Force::BondCreatorMap &map(bond *, LAMMPS *lmp) { return *lmp->force->bond_map; }
  inline Input::CommandCreatorMap &map(command *, LAMMPS *lmp)
  {
    return *lmp->input->command_map;
  }
  inline Modify::FixCreatorMap &map(fix *, LAMMPS *lmp) { return *lmp->modify->fix_map; }
  inline Modify::ComputeCreatorMap &map(compute *, LAMMPS *lmp)
  {
    return *lmp->modify->compute_map;
  }
  inline Output::DumpCreatorMap &map(dump *, LAMMPS *lmp) { return *lmp->output->dump_map; }

}    // namespace BondgranStyles
}    // namespace LAMMPS_NS

#endif
