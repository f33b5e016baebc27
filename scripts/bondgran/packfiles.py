"""Packs made elsewhere into the stages: a sphere CSV or a GenGeo .geo file read in metres
(read_pack) and written as a data file the bond and compress stages take (import_pack)."""

from pathlib import Path

from . import datafile, gengeo, spherecsv
from .packs import PackFormatError
from .scene import UNITS

LENGTH_UNITS = UNITS["length"]


def read_pack(path, unit=None, bonds="gap"):
    """The spheres of a CSV or GenGeo .geo file in metres, ids from 1 (a Pack); bonds="file"
    requires the file's own bonds (GenGeo's connections)."""
    path = Path(path)
    if path.suffix.lower() == ".geo":
        if unit is None:
            raise PackFormatError(f"{path}: a .geo file has no length unit: give --unit "
                                  f"({', '.join(LENGTH_UNITS)}; GenGeo packs are often in mm)")
        pack = gengeo.read(path)
    else:
        pack = spherecsv.read(path)
    if bonds == "file" and pack.bonds is None:
        raise PackFormatError(f"{path}: --bonds file needs a .geo file with a BeginConnect "
                              "section; this file gives no bonds")
    scale = LENGTH_UNITS[unit or "m"]
    return pack._replace(positions=pack.positions * scale, radii=pack.radii * scale,
                         bonds=pack.bonds if bonds == "file" else None)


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
