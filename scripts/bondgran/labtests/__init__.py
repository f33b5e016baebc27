"""The laboratory tests of a bonded sample: what they share (base), the reading of a loading to
past its peak (loading), uniaxial compression, direct tension, the Brazilian disc, triaxial
compression, and running them on packs (ensembles). They return what they read; figures draws."""
