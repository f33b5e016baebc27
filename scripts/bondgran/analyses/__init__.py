"""Analyses that compute numbers only: a run's tables (tables), its frames as MDAnalysis analyses
(frames), statistics over ensembles, and the affine stiffness of a bond network."""
