"""Packs made elsewhere into the stages: a sphere CSV or a GenGeo .geo file read in metres
(read_pack, a Pack), what the import changed (describe), the gaps of a file's own bonds, and the
pack written as a data file the bond and compress stages take (import_pack)."""

from pathlib import Path
from typing import NamedTuple

import numpy as np

from . import datafile, gengeo, spherecsv
from ..errors import PackFormatError
from ..scene import UNITS

LENGTH_UNITS = UNITS["length"]
# a radius above this, read in metres because no unit was given, is taken for a file in mm
LARGEST_RADIUS_WITHOUT_UNIT = 0.1


class Pack(NamedTuple):
    """Spheres read from a pack file with atom IDs from 1, in metres (read_pack; gengeo.read
    gives the file's unit)."""
    ids: np.ndarray
    positions: np.ndarray       # (N, 3)
    radii: np.ndarray
    bonds: np.ndarray           # (n, 2) atom-ID pairs the file gives (GenGeo), or None
    first_id: int               # the file's own numbering: 0 (shifted by 1 here) or 1


def read_pack(path, unit=None, bonds="gap"):
    """The spheres of a CSV or GenGeo .geo file in metres, ids from 1 (a Pack); bonds="file"
    requires the file's own bonds (GenGeo's connections). A CSV read without a unit whose
    radii exceed LARGEST_RADIUS_WITHOUT_UNIT is refused (a file in mm, most likely)."""
    path = Path(path)
    if path.suffix.lower() == ".geo":
        if unit is None:
            raise PackFormatError(f"{path}: a .geo file has no length unit: give --unit "
                                  f"({', '.join(LENGTH_UNITS)}; GenGeo packs are often in mm)")
        pack = Pack(*gengeo.read(path))
    else:
        pack = Pack(*spherecsv.read(path))
    if bonds == "file" and pack.bonds is None:
        raise PackFormatError(f"{path}: --bonds file needs a .geo file with a BeginConnect "
                              "section; this file gives no bonds")
    if unit is None and pack.radii.max() > LARGEST_RADIUS_WITHOUT_UNIT:
        raise PackFormatError(
            f"{path}: radii up to {pack.radii.max():.4g}, read in metres (no --unit given): "
            f"spheres over {LARGEST_RADIUS_WITHOUT_UNIT:g} m are no lab sample's; give the "
            f"file's unit, e.g. --unit mm (--unit m reads it in metres as it is)")
    scale = LENGTH_UNITS[unit or "m"]
    return pack._replace(positions=pack.positions * scale, radii=pack.radii * scale,
                         bonds=pack.bonds if bonds == "file" else None)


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


def import_pack(pack, source, data, density, bonds="gap"):
    """A Pack as a data file in a box with room around the pack (the compression stage keeps
    z fixed and lets debris fly sideways): without bonds for the bond stage, or with
    bonds="file" with the pack's bonds and reference positions = positions, ready for the
    compress stage."""
    lo = (pack.positions - pack.radii[:, None]).min(axis=0)
    hi = (pack.positions + pack.radii[:, None]).max(axis=0)
    margin = 0.6 * (hi - lo).max()
    with_bonds = bonds == "file"
    datafile.write(data, f"LAMMPS data file: spheres from {source}, written by bondgran import",
                   (lo - margin, hi + margin), pack.ids, pack.positions, pack.radii, density,
                   bonds=pack.bonds if with_bonds else None,
                   reference=pack.positions if with_bonds else None)
