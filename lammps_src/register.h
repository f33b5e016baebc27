/* bondgran: the styles, in one list, and two ways to make them known to a LAMMPS instance:
   bondgran_register() (any version: it inserts them into LAMMPS's public style maps; Debian 12's
   LAMMPS has no PLUGIN package), and, built against LAMMPS 2022 or later, the entry point
   lammpsplugin_init() of libbondgran_plugin.so (plugin.cpp), for 'plugin load' or
   LAMMPS_PLUGIN_PATH. The style headers keep LAMMPS's BondStyle/PairStyle/... lines by its
   convention; a build inside a LAMMPS source tree would use them, and none is made here. */

#ifndef LMP_BONDGRAN_REGISTER_H
#define LMP_BONDGRAN_REGISTER_H

/* X(kind, style, name, class): the styles and commands a script names; kind is the heading of
   LAMMPS's -h list, style the plugin style (pair, bond, fix, compute, dump or command) */
#define BONDGRAN_STYLE_LIST(X)                                                                 \
  X("Pair styles", pair, "bondgran/contact", PairBondgranContact)                      \
  X("Pair styles", pair, "bondgran/friction", PairBondgranFriction)                    \
  X("Bond styles", bond, "bondgran", BondBondgran)                                      \
  X("Bond styles", bond, "bondgran/parallel", BondBondgranParallel)                     \
  X("Fix styles", fix, "wall/bondgran", FixWallBondgran)                                 \
  X("Fix styles", fix, "bondgran/damping", FixBondgranDamping)                           \
  X("Compute styles", compute, "bondgran/dt", ComputeBondgranDt)                         \
  X("Compute styles", compute, "bondgran/bond/local", ComputeBondgranBondLocal)          \
  X("Compute styles", compute, "bondgran/bonds/atom", ComputeBondgranBondsAtom)          \
  X("Compute styles", compute, "bondgran/balance", ComputeBondgranBalance)               \
  X("Compute styles", compute, "bondgran/strain", ComputeBondgranStrain)                 \
  X("Dump styles", dump, "bondgran/custom", DumpBondgranCustom)                          \
  X("Dump styles", dump, "bondgran/local", DumpBondgranLocal)                            \
  X("Command styles", command, "bondgran/create", BondgranCreate)                        \
  X("Command styles", command, "bondgran/pack", BondgranPack)                            \
  X("Command styles", command, "bondgran/read_data", BondgranReadData)                   \
  X("Command styles", command, "bondgran/write_data", BondgranWriteData)

/* the companion fixes the styles create (upper-case IDs and names, which no script gives), and
   the retired fix bondgran/bonds, which stops an old script with the new way */
#define BONDGRAN_COMPANION_LIST(X)                                                             \
  X("", fix, "BONDGRAN/BREAKS", FixBondgranBreaks)                                       \
  X("", fix, "BONDGRAN/HISTORY", FixBondgranHistory)                                     \
  X("", fix, "BONDGRAN/ORIENTATION", FixBondgranOrientation)                             \
  X("", fix, "BONDGRAN/REFERENCE", FixBondgranReference)                                 \
  X("", fix, "BONDGRAN/TIMESTEP", FixBondgranTimestep)                                   \
  X("", fix, "bondgran/bonds", FixBondgranRetiredBonds)

extern "C" {
// lmp is a LAMMPS_NS::LAMMPS *, e.g. the handle of the Python lammps object (lammps.lmp)
void bondgran_register(void *lmp);
}

// the styles a script names, as (kind, name), for lmp_bondgran's -h list
struct BondgranStyleName {
  const char *kind, *name;
};
extern const BondgranStyleName BONDGRAN_STYLES[];
extern const int BONDGRAN_NSTYLES;

#endif
