"""One module per file format bondgran reads or writes: the result files (files), data files,
dumps, the per-step table, the break log, sphere CSVs, GenGeo files, packs made elsewhere, VTK
for ParaView, MDAnalysis Universes, and what a run folder holds (runinfo)."""
