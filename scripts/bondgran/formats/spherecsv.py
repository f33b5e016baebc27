"""The sphere CSV `id,x,y,z,r` (metres unless the reader is told otherwise): what the stages
write (spheres.csv of a pack and of a run's end) and what 'bondgran import' and 'run --pack'
read, every row checked and refused with its line number."""

import math
import warnings
from pathlib import Path

import numpy as np

from ..errors import PackFormatError
from .files import replacing


def read_spheres(path):
    """ids (int, from 1), positions (N, 3) and radii (N,) of a sphere CSV."""
    ids, positions, radii, _, _ = read(path)
    return ids, positions, radii


def read(path):
    """A CSV id,x,y,z,r as the fields of a packs.Pack (ids, positions, radii, bonds = None,
    the file's first id): ids count from 1, or from 0 if the first row's id is 0
    (every id is then shifted by 1)."""
    path = Path(path)
    text = path.read_text(encoding="utf-8-sig")    # -sig: a spreadsheet's BOM
    lines = text.splitlines()
    if not lines or [c.strip() for c in lines[0].split(",")] != ["id", "x", "y", "z", "r"]:
        got = lines[0][:60] if lines else "an empty file"
        raise PackFormatError(f"{path}:1: the first line must be the header 'id,x,y,z,r' "
                              f"(comma-separated, in that order), got {got!r}")
    pack = _read_plain_csv(text, lines)
    return pack if pack is not None else _read_csv_lines(path, lines)


def _read_plain_csv(text, lines):
    """The fields of a CSV (its text and lines) that passes every check of _read_csv_lines, read
    at numpy's speed (a 10^6-sphere file in 1 s instead of 12 s); None for any other file,
    which _read_csv_lines then reads line by line to say what is wrong where."""
    body = text.partition("\n")[2]
    if "#" in body or "\n\n" in body.strip("\n"):
        return None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")      # a short row is an error, not a warning
            # the lines read already: a StringIO would hold the text again, 4 bytes a character
            table = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    except (ValueError, UserWarning):
        return None
    if table.shape[1] != 5 or len(table) == 0:
        return None
    ids = table[:, 0].astype(np.int64)
    first_id = 0 if ids[0] == 0 else 1
    values = table[:, 1:]
    if (not np.array_equal(ids, table[:, 0]) or ids.min() < first_id or
            len(np.unique(ids)) != len(ids) or not np.isfinite(values).all() or
            (values[:, 3] <= 0).any()):
        return None
    return ids + 1 - first_id, values[:, :3].copy(), values[:, 3].copy(), None, first_id


def _read_csv_lines(path, lines):
    """_read_csv of a file that the fast path refused: row by row, the first problem as
    PackFormatError with its line number."""
    ids, rows, seen, first_id = [], [], {}, None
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
        if first_id is None:
            first_id = 0 if atom == 0 else 1
        if atom < first_id:
            raise PackFormatError(
                f"{path}:{number}: id {atom} must be a positive integer" if first_id else
                f"{path}:{number}: id {atom} must be >= 0 (the first row's id 0 numbers the "
                "file from 0)")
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
    return np.array(ids) + 1 - first_id, table[:, :3], table[:, 3], None, first_id


def write(path, x, r):
    """id,x,y,z,r of every sphere, IDs 1..N in the order given."""
    with replacing(path) as handle:
        np.savetxt(handle, np.column_stack([np.arange(1, len(r) + 1), x, r]), delimiter=",",
                   header="id,x,y,z,r", comments="", fmt=["%d"] + ["%.17g"] * 4)
