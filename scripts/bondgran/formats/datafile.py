"""LAMMPS data files in atom_style hybrid sphere bond, as bondgran and LAMMPS's write_data write
them: read at full precision with numpy, and written (packs made elsewhere, replicated packs).

Atoms rows are `id type x y z diameter density molecule`; a bonded file ends with the section
REFERENCE_SECTION (`id x y z`: the positions at bonding, which define the rest lengths; see
lammps_src/bondgran_reference.h), which bondgran/read_data routes to its store; the parallel
model's adds ORIENTATION_SECTION (`id w x y z`: each sphere's orientation quaternion)."""

import re
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .files import write_text

# the reference positions' section; its name must match lammps_src/bondgran_reference.h
REFERENCE_SECTION = "Bond Reference Positions"
# the parallel bond's orientations (lammps_src/bondgran_store.h)
ORIENTATION_SECTION = "Bond Orientations"


class DataFile(NamedTuple):
    """A data file's atoms sorted by ID, in double precision."""
    step: int               # the timestep in the title line of write_data, else 0
    box: tuple              # (lower corner, upper corner)
    ids: np.ndarray
    positions: np.ndarray   # (N, 3)
    diameters: np.ndarray
    densities: np.ndarray
    bonds: np.ndarray       # (n, 2) atom-ID pairs, in the file's order
    reference: np.ndarray   # (N, 3) reference positions, or None without that section
    types: np.ndarray       # atom types
    molecules: np.ndarray   # molecule IDs
    velocities: np.ndarray  # (N, 3), or None without that section
    orientations: np.ndarray = None   # (N, 4) quaternions w x y z, or None without that section


# rows of each data-file section: the header count that gives it, the columns read and their
# type (a Bonds row's atom IDs as integers: 3 x 10^6 rows of 4 floats were 96 MB)
SECTIONS = {"Masses": ("atom types", (0,), float),
            "Pair Coeffs": ("atom types", (0,), float),
            "Bond Coeffs": ("bond types", (0,), float),
            "Atoms": ("atoms", range(8), float), "Velocities": ("atoms", range(4), float),
            "Bonds": ("bonds", (2, 3), np.int64),
            REFERENCE_SECTION: ("atoms", range(4), float),
            ORIENTATION_SECTION: ("atoms", range(5), float)}


def read(path, sections=None):
    """The atoms, bonds and reference positions of a data file. Each section is read by numpy
    as the header's count of rows, so a 10^6-sphere file takes no more memory than its arrays.
    sections: the sections to read (default: all); the rows of the others are passed over
    unread, as if the file had none."""
    path = Path(path)
    counts, box, tables = {}, [[0.0] * 3, [0.0] * 3], {}
    with open(path) as f:
        title = f.readline()
        while True:
            line = f.readline()
            if not line:
                break
            text = line.partition("#")[0].strip()
            if not text:
                continue
            fields = text.split()
            if text[0].isalpha():                   # a section keyword; rows are numbers
                if text not in SECTIONS:
                    raise ValueError(f"{path}: section {text!r} is not one this atom style's "
                                     "data files have")
                count_key, columns, dtype = SECTIONS[text]
                count = counts.get(count_key, 0)
                if f.readline().strip():
                    raise ValueError(f"{path}: the line after {text!r} must be blank")
                if sections is not None and text not in sections:
                    for _ in range(count):
                        f.readline()
                    continue
                table = np.loadtxt(f, max_rows=count, ndmin=2, usecols=columns, dtype=dtype)
                if len(table) != count:
                    raise ValueError(f"{path}: section {text} holds {len(table)} rows, the "
                                     f"header says {count} {count_key}")
                tables[text] = table
            elif fields[-1] in ("xhi", "yhi", "zhi"):
                axis = "xyz".index(fields[-1][0])
                box[0][axis], box[1][axis] = float(fields[0]), float(fields[1])
            elif len(fields) >= 2:
                counts[" ".join(fields[1:])] = int(fields[0])

    atoms = tables.get("Atoms", np.zeros((0, 8)))
    if np.any(atoms[1:, 0] < atoms[:-1, 0]):       # sorted already: no copy
        atoms = atoms[np.argsort(atoms[:, 0], kind="stable")]
    ids = atoms[:, 0].astype(np.int64)
    by_id = {name: table[np.argsort(table[:, 0], kind="stable"), 1:] for name, table in
             tables.items() if name in (REFERENCE_SECTION, ORIENTATION_SECTION, "Velocities")}
    bonds = tables.get("Bonds", np.zeros((0, 2), dtype=np.int64))
    step = re.search(r"timestep = (\d+)", title)
    return DataFile(step=int(step.group(1)) if step else 0,
                    box=(np.array(box[0]), np.array(box[1])), ids=ids,
                    positions=atoms[:, 2:5], diameters=atoms[:, 5], densities=atoms[:, 6],
                    bonds=bonds, reference=by_id.get(REFERENCE_SECTION),
                    types=atoms[:, 1].astype(np.int64), molecules=atoms[:, 7].astype(np.int64),
                    velocities=by_id.get("Velocities"),
                    orientations=by_id.get(ORIENTATION_SECTION))


def write(path, title, box, ids, positions, radii, density, bonds=None, reference=None):
    """A data file with one atom type: Atoms rows `id type x y z diameter density 0` in the box
    (lo, hi); then, if given, the bonds (atom-ID pairs, bond type 1) and the atoms' reference
    positions, in the section that bondgran/read_data routes to the reference store."""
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


def atom_count(path):
    """The atom count in a data file's header."""
    with open(path) as handle:
        for line in handle:
            if line.strip().endswith(" atoms"):
                return int(line.split()[0])
    raise ValueError(f"{path}: no 'N atoms' header line")
