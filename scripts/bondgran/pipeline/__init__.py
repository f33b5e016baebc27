"""The stages of a run through LAMMPS: the pack and its bonds (stages), the loading between
platens with its checkpoints and resume (compress), a run folder read back (runfolder), the
pack's geometry, and the members of an ensemble over MPI groups (ensemble)."""
