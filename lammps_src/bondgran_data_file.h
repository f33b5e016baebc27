/* bondgran: read_data and write_data of bondgran data files, checked. See
   doc/bondgran_read_data.md and doc/bondgran_write_data.md. */

#ifdef COMMAND_CLASS
// clang-format off
CommandStyle(bondgran/read_data,BondgranReadData);
CommandStyle(bondgran/write_data,BondgranWriteData);
// clang-format on
#else

#ifndef LMP_BONDGRAN_DATA_FILE_H
#define LMP_BONDGRAN_DATA_FILE_H

#include "command.h"

#include <string>

namespace LAMMPS_NS {

// the first problem of a data file (empty if none), with its file:line, read on the calling
// rank: sections with fewer or more rows than the header announces, a cut-off last line,
// malformed or non-finite reference rows; with sphere_bond (atom_style hybrid sphere bond) also
// Atoms rows with a non-finite value or a diameter or density <= 0, and bonds to an atom the
// Atoms section lacks or of an atom to itself; orientations (if given): whether the file has
// the spheres' orientations (bondgran_store.h)
std::string bondgran_check_data_file(const std::string &file, bool sphere_bond,
                                     bool *orientations = nullptr);

class BondgranReadData : public Command {
 public:
  BondgranReadData(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

class BondgranWriteData : public Command {
 public:
  BondgranWriteData(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
