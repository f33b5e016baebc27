/* bondgran: lmp_bondgran, Debian's LAMMPS with the bondgran styles; same command line as lmp. */

#include "register.h"

#include "input.h"
#include "lammps.h"

#include <mpi.h>

using namespace LAMMPS_NS;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  auto *lmp = new LAMMPS(argc, argv, MPI_COMM_WORLD);
  bondgran_register(lmp);
  lmp->input->file();
  delete lmp;
  MPI_Finalize();
  return 0;
}
