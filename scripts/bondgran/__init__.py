"""bondgran: bonded-sphere DEM on Debian's LAMMPS (styles in lammps_src/, inputs in inputs/).

The library: engine (LAMMPS with the styles), scene (parameters), stages (pack, bond, compress),
run (a run folder), the file formats (datafile, dumpfile, steptable, breaklog, spherecsv,
gengeo), the analyses (analysis, frame_analysis, statistics) and the studies built on them;
the command line is __main__.py over commands/. Importing the package has no side effects."""
