/* bondgran: the reference positions, which define the rest lengths of bond_style bondgran.

   Each atom carries its position at bonding in a 'fix property/atom d2_bgref 3 ghost yes' of ID
   FIX_ID: the one per-atom store LAMMPS lets a data file fill before the box exists, and which
   restart files carry. A bond's rest length is the distance of its atoms' reference positions.
   The styles create the store themselves (require): bondgran/read_data before it reads a file,
   bondgran/create, and bond_style bondgran (after read_restart, where it must be defined anew
   to get its values back). In data files the positions are the section SECTION (rows
   "ID x y z"), written at full precision by the companion fix BONDGRAN/REFERENCE (fix
   property/atom writes 6 digits in this LAMMPS version) and read by bondgran/read_data. The
   section's name starts with "Bond", which MDAnalysis's data-file parser takes for a
   force-field section and skips, so the data files open there as written. */

#ifndef LMP_BONDGRAN_REFERENCE_H
#define LMP_BONDGRAN_REFERENCE_H

namespace LAMMPS_NS {
class Fix;
class LAMMPS;

namespace BondgranReference {

  constexpr const char *FIX_ID = "bgref";                     // ID of the property/atom fix
  constexpr const char *NAME = "bgref";                       // its array: d2_bgref
  constexpr const char *SECTION = "Bond Reference Positions";  // its data-file section
  constexpr const char *WRITER_ID = "bgref_data";             // the BONDGRAN/REFERENCE fix
  constexpr const char *WRITER_STYLE = "BONDGRAN/REFERENCE";

  // The store, created if missing (checked if present); once the box exists, also the fix
  // that writes it into data files. `who` names the caller in errors.
  Fix *require(LAMMPS *lmp, const char *who);
  // the store, or an error naming `who` (it was never created: no data file read, no bonds)
  Fix *find_fix(LAMMPS *lmp, const char *who);
  // index of the positions in atom->darray (checks the store)
  int index(LAMMPS *lmp, const char *who);

}    // namespace BondgranReference
}    // namespace LAMMPS_NS

#endif
