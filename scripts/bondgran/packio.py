"""Packs made elsewhere and the project's sphere files: the CSV id,x,y,z,r that the stages
write and 'bondgran import' reads, GenGeo's .geo files (particles and their connections), and
LAMMPS data files in atom_style hybrid sphere bond."""

import math
import warnings
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .engine import REFERENCE_SECTION
from .results import replacing, write_text
from .scene import UNITS

LENGTH_UNITS = UNITS["length"]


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


def register(commands):
    imp = commands.add_parser(
        "import", help="convert a CSV id,x,y,z,r or a GenGeo .geo pack to a data file",
        description="Reads a pack made elsewhere, checks every row and writes a LAMMPS data "
                    "file that 'bond', 'compress' and 'run --pack' accept. CSV: id,x,y,z,r "
                    "rows after that header line, in metres unless --unit says otherwise. "
                    "GenGeo .geo (LSMGeometry): the 'Simple' particles x y z r id tag and, with "
                    "--bonds file, the BeginConnect pairs as bonds; the file has no unit, so "
                    "--unit is required. Ids numbered from 0 (GenGeo, ESyS-Particle; a CSV "
                    "whose first row has id 0) are shifted by 1.")
    imp.add_argument("pack", type=Path, help="input: a .csv or a .geo file")
    imp.add_argument("data", type=Path, help="output data file")
    add_pack_arguments(imp, bonds=True)
    imp.add_argument("--density", type=float, default=1000.0, help="kg/m^3 (default 1000)")
    imp.set_defaults(func=cmd_import)


def add_pack_arguments(parser, bonds):
    """--unit (and --bonds) of the commands that read a pack file."""
    parser.add_argument("--unit", choices=LENGTH_UNITS,
                        help="length unit of the pack file (CSV default m; required for .geo)")
    if bonds:
        parser.add_argument("--bonds", choices=("gap", "file"), default="gap",
                            help="gap: no bonds in the pack, the bond stage's gap rule makes "
                                 "them (default); file: a .geo file's connections are the "
                                 "bonds (rest length = distance in the file)")


def cmd_import(args):
    pack = read_pack(args.pack, args.unit, args.bonds)
    import_pack(pack, args.pack, args.data, args.density, args.bonds)
    print(f"{len(pack.ids)} spheres from {args.pack} -> {args.data}" + describe(pack))
    if args.bonds == "file":
        d0 = longest_bond_gap(pack)
        print(f"{len(pack.bonds)} bonds from the file; the longest gap is {d0:.3g} m: "
              f"compress with --d0 {d0:.3g}")


def describe(pack):
    """What the import changed, for its report: the id shift and the size of the spheres."""
    note = f" (ids {pack.first_id}..{pack.ids.max() - 1} shifted to 1..{pack.ids.max()})" \
        if pack.first_id == 0 else ""
    return note + f", radii {pack.radii.min():.4g} to {pack.radii.max():.4g} m"


def read_pack(path, unit=None, bonds="gap"):
    """The spheres of a CSV or GenGeo .geo file in metres, ids from 1 (a Pack); bonds="file"
    requires the file's own bonds (GenGeo's connections)."""
    path = Path(path)
    if path.suffix.lower() == ".geo":
        if unit is None:
            raise PackFormatError(f"{path}: a .geo file has no length unit: give --unit "
                                  f"({', '.join(LENGTH_UNITS)}; GenGeo packs are often in mm)")
        pack = read_geo(path)
    else:
        pack = _read_csv(path)
    if bonds == "file" and pack.bonds is None:
        raise PackFormatError(f"{path}: --bonds file needs a .geo file with a BeginConnect "
                              "section; this file gives no bonds")
    scale = LENGTH_UNITS[unit or "m"]
    return pack._replace(positions=pack.positions * scale, radii=pack.radii * scale,
                         bonds=pack.bonds if bonds == "file" else None)


def read_sphere_csv(path):
    """ids (int, from 1), positions (N, 3) and radii (N,) from a CSV with the header
    id,x,y,z,r."""
    pack = _read_csv(path)
    return pack.ids, pack.positions, pack.radii


def _read_csv(path):
    """A CSV id,x,y,z,r as a Pack: ids count from 1, or from 0 if the first row's id is 0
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
    """The Pack of a CSV (its text and lines) that passes every check of _read_csv_lines, read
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
    return Pack(ids + 1 - first_id, values[:, :3].copy(), values[:, 3].copy(), None, first_id)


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
    return Pack(np.array(ids) + 1 - first_id, table[:, :3], table[:, 3], None, first_id)


def read_geo(path):
    """A GenGeo geometry file (LSMGeometry: header lines, BeginParticles / Simple / N / N rows
    'x y z r id tag' with ids from 0 / EndParticles, then optionally BeginConnect / M / M rows
    'id1 id2 tag' / EndConnect) as a Pack in the file's unit, ids shifted to 1.. and
    its connections as bonds (None without a BeginConnect section). Tags are not used."""
    path = Path(path)
    lines = path.read_text().splitlines()
    rows = iter(enumerate(lines, start=1))

    def fail(number, message):
        raise PackFormatError(f"{path}:{number}: {message}")

    def next_row(what):
        for number, line in rows:
            if line.strip():
                return number, line.split()
        fail(len(lines), f"the file ends before {what}")

    number, fields = next_row("the LSMGeometry header")
    if fields[0] != "LSMGeometry":
        fail(number, f"not a GenGeo geometry file: the first line is {lines[number - 1]!r}, "
                     "expected 'LSMGeometry <version>'")
    while fields[0] != "BeginParticles":
        if fields[0] == "PeriodicBoundaries" and any(f != "0" for f in fields[1:]):
            fail(number, "periodic boundaries are not supported (bonds across the boundary "
                         "would join spheres on opposite sides)")
        number, fields = next_row("BeginParticles")
    number, fields = next_row("the particle type")
    if fields != ["Simple"]:
        fail(number, f"particle type {' '.join(fields)!r}: only 'Simple' particles "
                     "(x y z r id tag) are supported")
    count = _count(fail, *next_row("the particle count"))
    table, seen = np.empty((count, 5)), {}
    for i in range(count):
        number, fields = next_row(f"particle {i + 1} of {count}")
        if len(fields) != 6:
            fail(number, f"expected 6 values 'x y z r id tag', got {len(fields)}: "
                         f"{lines[number - 1]!r}")
        try:
            x, y, z, r = (float(f) for f in fields[:4])
            atom = int(fields[4])
        except ValueError:
            fail(number, f"not numbers: {lines[number - 1]!r}")
        if not all(math.isfinite(v) for v in (x, y, z, r)):
            fail(number, f"non-finite value in {lines[number - 1]!r}")
        if r <= 0:
            fail(number, f"radius {r} must be > 0")
        if atom < 0:
            fail(number, f"id {atom} must be >= 0 (GenGeo numbers from 0)")
        if atom in seen:
            fail(number, f"id {atom} repeats line {seen[atom]}")
        seen[atom] = number
        table[i] = (x, y, z, r, atom)
    number, fields = next_row("EndParticles")
    if fields != ["EndParticles"]:
        fail(number, f"expected EndParticles after {count} particles, got "
                     f"{lines[number - 1]!r}")
    if count == 0:
        raise PackFormatError(f"{path}: no spheres")
    bonds = None
    for number, line in rows:
        if line.split() == ["BeginConnect"]:
            bonds = _read_connections(fail, next_row, seen)
            break
    return Pack(table[:, 4].astype(np.int64) + 1, table[:, :3], table[:, 3], bonds, 0)


def _count(fail, number, fields):
    if len(fields) != 1 or not fields[0].isdigit():
        fail(number, f"expected a count, got {' '.join(fields)!r}")
    return int(fields[0])


def _read_connections(fail, next_row, particles):
    """The M rows 'id1 id2 tag' after BeginConnect, as (M, 2) atom IDs from 1."""
    count = _count(fail, *next_row("the connection count"))
    pairs, seen = np.empty((count, 2), dtype=np.int64), {}
    for i in range(count):
        number, fields = next_row(f"connection {i + 1} of {count}")
        if len(fields) != 3 or not all(f.lstrip("-").isdigit() for f in fields):
            fail(number, f"expected 3 integers 'id1 id2 tag', got {' '.join(fields)!r}")
        a, b = int(fields[0]), int(fields[1])
        for atom in (a, b):
            if atom not in particles:
                fail(number, f"connection to particle id {atom}, which the file does not have")
        if a == b:
            fail(number, f"particle {a} connected to itself")
        key = (min(a, b), max(a, b))
        if key in seen:
            fail(number, f"connection {a} {b} repeats line {seen[key]}")
        seen[key] = number
        pairs[i] = (a + 1, b + 1)
    number, fields = next_row("EndConnect")
    if fields != ["EndConnect"]:
        fail(number, f"expected EndConnect after {count} connections, got {' '.join(fields)!r}")
    return pairs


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


def write_sphere_csv(path, x, r):
    """id,x,y,z,r of every sphere, IDs 1..N in the order given."""
    with replacing(path) as handle:
        np.savetxt(handle, np.column_stack([np.arange(1, len(r) + 1), x, r]), delimiter=",",
                   header="id,x,y,z,r", comments="", fmt=["%d"] + ["%.17g"] * 4)


def write_data(path, title, box, ids, positions, radii, density, bonds=None, reference=None):
    """A LAMMPS data file in atom_style hybrid sphere bond with one atom type: Atoms rows
    `id type x y z diameter density 0` in the box (lo, hi); then, if given, the bonds (atom-ID
    pairs, bond type 1) and the atoms' reference positions, in the section that
    bondgran/read_data routes to the reference fix."""
    lo, hi = box
    lines = [title, "", f"{len(ids)} atoms", "1 atom types"]
    if bonds is not None:
        lines += [f"{len(bonds)} bonds", "1 bond types"]
    lines.append("")
    for axis, name in enumerate("xyz"):
        lines.append(f"{lo[axis]:.17g} {hi[axis]:.17g} {name}lo {name}hi")
    lines += ["", "Masses", "", "1 1.0", "", "Atoms # hybrid", ""]
    lines += [f"{atom} 1 {x:.17g} {y:.17g} {z:.17g} {2 * r:.17g} {density:.17g} 0"
              for atom, (x, y, z), r in zip(ids, positions, radii)]
    if bonds is not None:
        lines += ["", "Bonds", ""]
        lines += [f"{n} 1 {a} {b}" for n, (a, b) in enumerate(bonds, start=1)]
    if reference is not None:
        lines += ["", REFERENCE_SECTION, ""]
        lines += [f"{atom} {x:.17g} {y:.17g} {z:.17g}" for atom, (x, y, z) in zip(ids, reference)]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    write_text(path, "\n".join(lines) + "\n")


def import_pack(pack, source, data, density, bonds="gap"):
    """A Pack as a data file in a box with room around the pack (the compression stage keeps
    z fixed and lets debris fly sideways): without bonds for the bond stage, or with
    bonds="file" with the pack's bonds and reference positions = positions, ready for the
    compress stage."""
    lo = (pack.positions - pack.radii[:, None]).min(axis=0)
    hi = (pack.positions + pack.radii[:, None]).max(axis=0)
    margin = 0.6 * (hi - lo).max()
    with_bonds = bonds == "file"
    write_data(data, f"LAMMPS data file: spheres from {source}, written by bondgran import",
               (lo - margin, hi + margin), pack.ids, pack.positions, pack.radii, density,
               bonds=pack.bonds if with_bonds else None,
               reference=pack.positions if with_bonds else None)


def data_atoms(path):
    """The atom count in a data file's header."""
    with open(path) as handle:
        for line in handle:
            if line.strip().endswith(" atoms"):
                return int(line.split()[0])
    raise ValueError(f"{path}: no 'N atoms' header line")
