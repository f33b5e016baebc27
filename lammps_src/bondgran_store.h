/* bondgran: the per-atom stores the styles keep, each a 'fix property/atom d2_NAME C ghost yes'
   of ID NAME: the one per-atom store LAMMPS lets a data file fill before the box exists, which
   restart files carry and which reaches the ghosts when they are made.

   - the reference positions (bgref, 3 columns): each atom's position when its bonds were made;
     a bond's rest length is the distance of its atoms' (bondgran_reference.h);
   - the orientations (bgquat, 4 columns): each sphere's rotation since its bonds were made, a
     unit quaternion (w, x, y, z), for the bonds that resist rotation (bond_style
     bondgran/parallel); it changes every step and fix BONDGRAN/ORIENTATION integrates it.

   The styles create a store themselves (require): bondgran/read_data before it reads a file
   that has its section, bondgran/create, the bond styles (after read_restart, where it must be
   defined anew to get its values back). In data files a store is its section (rows "ID v1 v2
   ..."), written at full precision by its writer, fix BONDGRAN/REFERENCE (fix property/atom
   writes 6 digits in this LAMMPS version), and read by bondgran/read_data. The sections' names
   start with "Bond", which MDAnalysis's data-file parser takes for force-field sections and
   skips, so the data files open there as written. */

#ifndef LMP_BONDGRAN_STORE_H
#define LMP_BONDGRAN_STORE_H

namespace LAMMPS_NS {
class Fix;
class LAMMPS;

struct BondgranStore {
  const char *name;         // its fix ID, and its array: d2_<name>
  const char *what;         // what it holds, for messages
  int columns;
  const char *section;      // its data-file section
  const char *comment;      // the comment on the section's keyword line
  const char *writer_id;    // the ID of the BONDGRAN/REFERENCE fix that writes it
  const char *needs;        // what a style that finds no store should do, for its message

  // the store, created if missing (checked if present); once the box exists, also its writer;
  // `who` names the caller in errors
  Fix *require(LAMMPS *lmp, const char *who) const;
  // the store, or an error naming `who`
  Fix *find_fix(LAMMPS *lmp, const char *who) const;
  bool exists(LAMMPS *lmp) const;
  // index of the values in atom->darray (checks the store)
  int index(LAMMPS *lmp, const char *who) const;

  static const BondgranStore REFERENCE, ORIENTATION;
  // the store whose name is `name`, or null
  static const BondgranStore *named(const char *name);
};

}    // namespace LAMMPS_NS

#endif
