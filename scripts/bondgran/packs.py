"""Spheres read from a pack file made elsewhere (packfiles.read_pack): their type, the error a
malformed file raises, and what the bond stage needs of a file's own bonds."""

from typing import NamedTuple

import numpy as np


class PackFormatError(ValueError):
    """A pack file is malformed or unusable; the message names the file and line."""


class Pack(NamedTuple):
    """Spheres read from a pack file with atom IDs from 1, in metres (read_pack; read_geo
    gives the file's unit)."""
    ids: np.ndarray
    positions: np.ndarray       # (N, 3)
    radii: np.ndarray
    bonds: np.ndarray           # (n, 2) atom-ID pairs the file gives (GenGeo), or None
    first_id: int               # the file's own numbering: 0 (shifted by 1 here) or 1


def describe(pack):
    """What the import changed, for its report: the id shift and the size of the spheres."""
    note = f" (ids {pack.first_id}..{pack.ids.max() - 1} shifted to 1..{pack.ids.max()})" \
        if pack.first_id == 0 else ""
    return note + f", radii {pack.radii.min():.4g} to {pack.radii.max():.4g} m"


def bond_gaps(pack):
    """Surface gap |x_i - x_j| - r_i - r_j of each of the pack's bonds [m]."""
    index = {atom: i for i, atom in enumerate(pack.ids)}
    i = np.array([index[a] for a in pack.bonds[:, 0]], dtype=np.int64)
    j = np.array([index[b] for b in pack.bonds[:, 1]], dtype=np.int64)
    distance = np.linalg.norm(pack.positions[i] - pack.positions[j], axis=1)
    return distance - pack.radii[i] - pack.radii[j]


def longest_bond_gap(pack):
    """The largest surface gap of the pack's bonds, >= 0: the d0 that sets the compress
    stage's ghost cut-off for them."""
    gaps = bond_gaps(pack)
    return float(max(gaps.max(), 0.0)) if gaps.size else 0.0
