"""Figures, in one style (style): of packs and compress runs (runs), of the laboratory tests and
the studies (studies), of a 'run' results folder (reference). They draw what the tests,
analyses and studies return."""
