/* bondgran: the gap/overlap bond rule. See doc/bondgran_create.md. */

#ifdef COMMAND_CLASS
// clang-format off
CommandStyle(bondgran/create,BondgranCreate);
// clang-format on
#else

#ifndef LMP_BONDGRAN_CREATE_H
#define LMP_BONDGRAN_CREATE_H

#include "command.h"

namespace LAMMPS_NS {

class BondgranCreate : public Command {
 public:
  BondgranCreate(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
