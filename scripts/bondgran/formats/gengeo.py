"""GenGeo's geometry files (LSMGeometry, as ESyS-Particle's packer writes them): particles and
their connections, every row checked and refused with its line number. Lengths are in the
file's own unit (the caller scales them)."""

import math
from pathlib import Path

import numpy as np

from ..errors import PackFormatError


def read(path):
    """A GenGeo geometry file (LSMGeometry: header lines, BeginParticles / Simple / N / N rows
    'x y z r id tag' with ids from 0 / EndParticles, then optionally BeginConnect / M / M rows
    'id1 id2 tag' / EndConnect) as the fields of a packs.Pack (ids, positions, radii, bonds,
    first id) in the file's unit, ids shifted to 1.. and its connections as bonds (None without
    a BeginConnect section). Tags are not used."""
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
    return table[:, 4].astype(np.int64) + 1, table[:, :3], table[:, 3], bonds, 0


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
