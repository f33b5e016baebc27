/* bondgran: make the bondgran styles known to a LAMMPS instance (Debian's LAMMPS has no PLUGIN
   package). Call before the first input line that uses them. The style headers keep LAMMPS's
   BondStyle/PairStyle/FixStyle/CommandStyle lines by LAMMPS's convention, but no build here
   uses them: register.cpp does their job (an in-tree or plugin build is not made or tested). */

#ifndef LMP_BONDGRAN_REGISTER_H
#define LMP_BONDGRAN_REGISTER_H

extern "C" {
// lmp is a LAMMPS_NS::LAMMPS *, e.g. the handle of the Python lammps object (lammps.lmp)
void bondgran_register(void *lmp);
}

// the styles bondgran_register() adds, as (kind, name); kind is the heading of LAMMPS's -h list
// ("Pair styles", "Bond styles", "Fix styles", "Compute styles", "Command styles")
struct BondgranStyleName {
  const char *kind, *name;
};
extern const BondgranStyleName BONDGRAN_STYLES[];
extern const int BONDGRAN_NSTYLES;

#endif
