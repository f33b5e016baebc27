"""bondgran: bonded-sphere DEM on Debian's LAMMPS (styles in lammps_src/, inputs in inputs/)."""
