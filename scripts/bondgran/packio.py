"""Packs made elsewhere: a CSV of id,x,y,z,r (metres) to a LAMMPS data file for bond.in."""

import math
from pathlib import Path

import numpy as np


class PackFormatError(ValueError):
    """A row of the CSV is malformed; the message names the file and line."""


def read_sphere_csv(path):
    """ids (int), positions (N, 3) and radii (N,) from a CSV with the header id,x,y,z,r."""
    path = Path(path)
    lines = path.read_text(encoding="utf-8-sig").splitlines()    # -sig: a spreadsheet's BOM
    if not lines or [c.strip() for c in lines[0].split(",")] != ["id", "x", "y", "z", "r"]:
        got = lines[0][:60] if lines else "an empty file"
        raise PackFormatError(f"{path}:1: the first line must be the header 'id,x,y,z,r' "
                              f"(comma-separated, in that order), got {got!r}")
    ids, rows, seen = [], [], {}
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        fields = [f.strip() for f in line.split(",")]
        if len(fields) != 5:
            raise PackFormatError(f"{path}:{number}: expected 5 values id,x,y,z,r, got "
                                  f"{len(fields)}: {line!r}")
        try:
            x, y, z, r = (float(f) for f in fields[1:])
        except ValueError:
            raise PackFormatError(f"{path}:{number}: not numbers: {line!r}") from None
        try:
            atom = int(fields[0])
        except ValueError:
            raise PackFormatError(f"{path}:{number}: id {fields[0]!r} must be a positive "
                                  "integer") from None
        if atom <= 0:
            raise PackFormatError(f"{path}:{number}: id {atom} must be a positive integer")
        if atom in seen:
            raise PackFormatError(f"{path}:{number}: id {atom} repeats line {seen[atom]}")
        if not all(math.isfinite(v) for v in (x, y, z, r)):
            raise PackFormatError(f"{path}:{number}: non-finite value in {line!r}")
        if r <= 0:
            raise PackFormatError(f"{path}:{number}: radius {r} must be > 0")
        seen[atom] = number
        ids.append(atom)
        rows.append((x, y, z, r))
    if not rows:
        raise PackFormatError(f"{path}: no spheres")
    table = np.array(rows)
    return np.array(ids), table[:, :3], table[:, 3]


def write_pack_data(path, ids, positions, radii, density, source):
    """A data file in atom_style hybrid sphere bond, box with room around the pack (the
    compression stage keeps z fixed and lets debris fly sideways)."""
    lo = (positions - radii[:, None]).min(axis=0)
    hi = (positions + radii[:, None]).max(axis=0)
    margin = 0.6 * (hi - lo).max()
    lines = [f"LAMMPS data file: spheres from {source}, written by bondgran import", "",
             f"{len(ids)} atoms", "1 atom types", ""]
    for axis, name in enumerate("xyz"):
        lines.append(f"{lo[axis] - margin:.17g} {hi[axis] + margin:.17g} {name}lo {name}hi")
    lines += ["", "Masses", "", "1 1.0", "", "Atoms # hybrid", ""]
    for atom, (x, y, z), r in zip(ids, positions, radii):
        lines.append(f"{atom} 1 {x:.17g} {y:.17g} {z:.17g} {2 * r:.17g} {density:.17g} 0")
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text("\n".join(lines) + "\n")
