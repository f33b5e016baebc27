"""bondgran: bonded-sphere DEM on Debian's LAMMPS (styles in lammps_src/, inputs in inputs/)."""

import os

# The bondgran styles use no OpenMP threads; LAMMPS would still size its force arrays for as
# many as the OpenMP runtime reports, and that runtime reads this variable when it is first
# loaded (by numpy's BLAS, before the lammps module), so it is set before anything is imported.
os.environ.setdefault("OMP_NUM_THREADS", "1")
