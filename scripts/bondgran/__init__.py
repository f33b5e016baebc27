"""bondgran: bonded-sphere DEM on Debian's LAMMPS (styles in lammps_src/, inputs in inputs/).

The library, from the bottom up (each subpackage imports only those below it; tested):
errors, scene (parameters), engine (LAMMPS with the styles) and model (the material's path to
the scripts) at the root; formats (one module per file format); analyses (numbers of a run's
tables and frames, statistics); pipeline (the stages, a run folder, ensembles over MPI);
labtests (the laboratory tests); studies (crush ensembles, calibration, accuracy, ...);
figures; bench. The command line is __main__.py over commands/. Importing the package has no
side effects."""
