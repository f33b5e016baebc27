"""The project's files in its users' tools: data files and dumps read at full precision with
numpy, and MDAnalysis Universes of data files and of runs (see run.Run.universe).

MDAnalysis 2.4.2 (Debian 12) reads a data file of atom_style hybrid sphere bond given
ATOM_STYLE, but not its diameters, and reads dumps in float32, shifted to the box's lower corner,
without their extra columns (radius, c_nbonds). universe() adds what it leaves out: radii and
masses from the data file, and for a dump the box origin and each frame's intact bonds per
sphere (ts.data["nbonds"]); its topology is the one MDAnalysis's DATA parser makes, from
read_data's arrays. Lengths stay in metres (MDAnalysis's own unit labels do not apply).
"""

import re
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np

# MDAnalysis's names for the Atoms columns of atom_style hybrid sphere bond: id type x y z
# diameter density molecule (only id, type, x, y, z and resid are read; resid = molecule ID)
ATOM_STYLE = "id type x y z diameter density resid"


def mdanalysis():
    """The MDAnalysis module, imported without the DeprecationWarning its import prints on
    Python 3.11: its TPR parser imports xdrlib, and MDAnalysis makes its own modules'
    DeprecationWarnings loud, so xdrlib is imported first with the warning ignored (after that
    an import of xdrlib or MDAnalysis, here or by the caller, prints nothing)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        import xdrlib  # noqa: F401
    import MDAnalysis
    return MDAnalysis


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


# rows of each data-file section: the header count that gives it, the columns read and their
# type (a Bonds row's atom IDs as integers: 3 x 10^6 rows of 4 floats were 96 MB)
SECTIONS = {"Masses": ("atom types", (0,), float),
            "Pair Coeffs": ("atom types", (0,), float),
            "Bond Coeffs": ("bond types", (0,), float),
            "Atoms": ("atoms", range(8), float), "Velocities": ("atoms", range(4), float),
            "Bonds": ("bonds", (2, 3), np.int64),
            "Bond Reference Positions": ("atoms", range(4), float)}


def read_data(path, sections=None):
    """The atoms, bonds and reference positions (section 'Bond Reference Positions') of a data
    file in atom_style hybrid sphere bond, as bondgran and LAMMPS's write_data write them.
    Each section is read by numpy as the header's count of rows, so a 10^6-sphere file takes no
    more memory than its arrays. sections: the sections to read (default: all); the rows of
    the others are passed over unread, as if the file had none."""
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
             tables.items() if name in ("Bond Reference Positions", "Velocities")}
    bonds = tables.get("Bonds", np.zeros((0, 2), dtype=np.int64))
    step = re.search(r"timestep = (\d+)", title)
    return DataFile(step=int(step.group(1)) if step else 0,
                    box=(np.array(box[0]), np.array(box[1])), ids=ids,
                    positions=atoms[:, 2:5], diameters=atoms[:, 5], densities=atoms[:, 6],
                    bonds=bonds,
                    reference=by_id.get("Bond Reference Positions"),
                    types=atoms[:, 1].astype(np.int64), molecules=atoms[:, 7].astype(np.int64),
                    velocities=by_id.get("Velocities"))


class DumpFrame(NamedTuple):
    """One frame of a LAMMPS text dump (atom or local), in double precision."""
    step: int
    lo: np.ndarray          # box lower corner
    hi: np.ndarray          # box upper corner
    columns: dict           # column name -> (n,) values; atom dumps sorted by id

    def vectors(self, *names):
        """(n, k) array of the named columns, e.g. vectors("x", "y", "z")."""
        return np.column_stack([self.columns[name] for name in names])


def read_dump(path):
    """The frames of a LAMMPS dump 'custom' (ITEM: ATOMS ...) or 'local' (ITEM: ENTRIES ...)
    file, each with its columns by name; rows of atom dumps sorted by id. Read frame by frame:
    no more than the frames themselves in memory (a 10^6-sphere snapshot is 0.2 GB of text)."""
    frames = []
    with open(path) as f:
        while (frame := _read_frame(f, path)) is not None:
            frames.append(frame)
    return frames


def _read_frame(f, path, names=None):
    """The frame of a dump that starts at f's position (None at the file's end), with the
    columns `names` (default: all)."""
    line = f.readline()
    if not line:
        return None
    if line.strip() != "ITEM: TIMESTEP":
        raise ValueError(f"{path}: expected 'ITEM: TIMESTEP', got {line.strip()[:40]!r}")
    step = int(f.readline())
    f.readline()                                  # ITEM: NUMBER OF ATOMS / ENTRIES
    count = int(f.readline())
    f.readline()                                  # ITEM: BOX BOUNDS ...
    bounds = np.array([f.readline().split()[:2] for _ in range(3)], dtype=float)
    header = f.readline().split()[2:]
    names = header if names is None else list(names)
    values = np.loadtxt(f, max_rows=count, ndmin=2, usecols=[header.index(n) for n in names]) \
        if count else np.zeros((0, len(names)))
    if values.shape != (count, len(names)):
        raise ValueError(f"{path}: step {step} holds {values.shape[0]} rows of "
                         f"{values.shape[1]} values, not {count} of {len(names)}")
    if "id" in names:
        ids = values[:, names.index("id")]
        if np.any(ids[1:] < ids[:-1]):      # sorted already, as on 1 rank: no copy (0.1 GB)
            values = values[np.argsort(ids, kind="stable")]
    return DumpFrame(step, bounds[:, 0], bounds[:, 1],
                     {name: values[:, i] for i, name in enumerate(names)})


def frame_ranges(path, keep=None, check=True):
    """(step, start, end) byte ranges of the frames of a LAMMPS dump whose step passes
    keep(step) (default: all). check: read every row and stop at the first frame a kill cut
    short; without it the rows are only counted, and a frame that does not start with
    'ITEM: TIMESTEP' is an error. Read line by line: a snapshot dump of 10^6 spheres is ~1 GB
    of text."""
    frames = []
    with open(path, "rb") as handle:
        start = 0
        while True:
            head = [handle.readline() for _ in range(9)]
            if not head[0]:
                break
            if not head[0].startswith(b"ITEM: TIMESTEP") or not head[8].endswith(b"\n"):
                if check:
                    break
                raise ValueError(f"{path}: expected 'ITEM: TIMESTEP', got "
                                 f"{head[0].strip()[:40].decode(errors='replace')!r}")
            step, count = int(head[1]), int(head[3])
            if check:
                columns = len(head[8].split()) - 2          # ITEM: ATOMS|ENTRIES name ...
                rows = (handle.readline() for _ in range(count))
                if not all(row.endswith(b"\n") and len(row.split()) == columns for row in rows):
                    break
            else:
                for _ in range(count):
                    handle.readline()
            end = handle.tell()
            if keep is None or keep(step):
                frames.append((step, start, end))
            start = end
    return frames


class DumpFrames(Sequence):
    """The frames of a dump as read_dump reads them, each parsed each time it is asked for,
    and their steps: a 10^6-sphere run then holds the frame in use (0.1 GB) instead of all. A
    scan of the file's lines finds where each frame starts."""

    def __init__(self, path):
        self.path = Path(path)
        ranges = frame_ranges(self.path, check=False)
        self.steps = [step for step, _, _ in ranges]
        self._starts = [start for _, start, _ in ranges]

    def __len__(self):
        return len(self._starts)

    def __getitem__(self, index):
        return self.read(index)

    def read(self, index, names=None):
        """Frame `index` with the columns `names` (default: all; "id" sorts the rows)."""
        with open(self.path) as f:
            f.seek(self._starts[index])             # a byte offset: the text is ASCII
            return _read_frame(f, self.path, names)


# a dump trajectory at most this large (positions, velocities and forces in float32) is read
# into memory once: analyses then go over its frames without parsing the file again
IN_MEMORY_BYTES = 2 ** 28


def universe(path, dump=None, bond_frames=None, dt=None, frames=None, bonds=True):
    """An MDAnalysis Universe of a data file (atoms sorted by ID, positions, velocities, bonds;
    radii = diameter / 2 and masses = density x volume added); ts.data["step"] is the data
    file's step, ts.time = step x dt (the time step in s; without it, the step).
    bonds=False leaves the bonds out of the topology: MDAnalysis holds each as Python objects
    (0.5 GB for 3 x 10^6 bonds).

    dump: a snapshot dump of compress.in (inputs/compress.in) as the trajectory: positions in
    the run's coordinates (MDAnalysis shifts them by the box's lower corner: they are set from
    the dump's values instead), velocities, forces, ts.data["step"], ts.time and
    ts.data["nbonds"] (intact bonds per sphere); bond_frames ({step: (n, 2) atom-ID pairs of
    the intact bonds}, e.g. run.Run.bond_frames) adds ts.data["bonds"] at the steps it has.
    The topology's bonds stay those of the data file. frames: DumpFrames(dump) if the caller
    has it already. A trajectory of at most IN_MEMORY_BYTES becomes a MemoryReader of those
    frames, each parsed once; a larger one is read by MDAnalysis's dump reader, which parses a
    frame (0.5 s at 10^5 spheres) each time it is visited, and the positions are parsed again
    from the frame here.
    """
    # what the Universe takes: a dump's frames give the coordinates
    data = read_data(path, sections=None if dump is None else
                     ("Atoms", "Bonds") if bonds else ("Atoms",))
    lazy = False
    if dump is not None:
        frames = DumpFrames(dump) if frames is None else frames
        if not frames:
            raise ValueError(f"{dump}: no complete frame")
        lazy = 36 * len(data.ids) * len(frames) > IN_MEMORY_BYTES
        columns = _SnapshotColumns(frames, data.ids, dump, bond_frames or {}, dt or 1.0,
                                   in_memory=not lazy)
    u = _topology(data, bonds)
    if dump is None:
        from MDAnalysis.coordinates.memory import MemoryReader
        box = np.array([[*(data.box[1] - data.box[0]), 90.0, 90.0, 90.0]], dtype=np.float32)
        u.trajectory = MemoryReader(
            data.positions[None].astype(np.float32), dimensions=box, dt=1.0,
            velocities=None if data.velocities is None else
            data.velocities[None].astype(np.float32), filename=str(path))
        u.trajectory.add_transformations(_DataFileStep(data.step, dt or 1.0))
    elif lazy:
        u.load_new(str(dump), format="LAMMPSDUMP")
        u.trajectory.add_transformations(columns)
    else:
        # from the frames read here: MDAnalysis's dump reader would parse each frame again
        u.trajectory = columns.in_memory(dump)
    return u


def _topology(data, bonds):
    """A Universe without coordinates of a data file's atoms (read_data), with the attributes
    MDAnalysis's DATA parser gives them (ids, types, resids = molecule IDs, one segment; bonds),
    the radii and the masses. The parser holds each line of the file as a string (1.1 GB at its
    peak for 10^6 spheres), and its reader of the positions does again."""
    resids, resindex = np.unique(data.molecules, return_inverse=True)
    names, type_index = np.unique(data.types, return_inverse=True)
    u = mdanalysis().Universe.empty(len(data.ids), len(resids), atom_resindex=resindex)
    for name, values in (("ids", data.ids), ("resids", resids), ("resnums", resids),
                         ("types", np.array([str(t) for t in names], dtype=object)[type_index]),
                         ("segids", ["SYSTEM"]), ("radii", data.diameters / 2),
                         ("masses", data.densities * np.pi / 6 * data.diameters ** 3)):
        u.add_TopologyAttr(name, values)
    if bonds:
        u.add_TopologyAttr("bonds", np.searchsorted(data.ids, data.bonds).tolist())
    return u


class _DataFileStep:
    """Transformation: the data file's step as ts.data["step"] (as a dump frame has it) and
    its time."""

    def __init__(self, step, dt):
        self.step, self.dt = step, dt

    def __call__(self, ts):
        ts.data["step"] = self.step
        ts.data["time"] = self.step * self.dt
        return ts


class _SnapshotColumns:
    """Transformation of a snapshot dump's frames: the positions as the dump has them (rounded
    to float32 once), the intact bonds per sphere and the frame's intact bonds into ts.data.
    Each frame is parsed once here for its step, box and intact bonds per sphere and, if
    in_memory, its positions, velocities and forces in float32 (36 bytes a sphere): a
    10^6-sphere frame in double precision is 0.1 GB."""

    VECTORS = {"positions": ("x", "y", "z"), "velocities": ("vx", "vy", "vz"),
               "forces": ("fx", "fy", "fz")}

    def __init__(self, frames, ids, dump, bond_frames, dt, in_memory):
        self.frames, self.bond_frames, self.dt = frames, bond_frames, dt
        self.steps, self.boxes, self.nbonds, self.vectors = [], [], [], {}
        for i, frame in enumerate(frames):
            if not np.array_equal(frame.columns["id"].astype(np.int64), ids):
                raise ValueError(f"{dump}: step {frame.step} holds other atom IDs than the "
                                 "data file")
            self.steps.append(frame.step)
            self.boxes.append([*(frame.hi - frame.lo), 90.0, 90.0, 90.0])
            self.nbonds.append(frame.columns["c_nbonds"].astype(np.int64)
                               if "c_nbonds" in frame.columns else None)
            for key, names in self.VECTORS.items() if in_memory else ():
                if all(name in frame.columns for name in names):
                    if key not in self.vectors:
                        self.vectors[key] = np.empty((len(frames), len(ids), 3), np.float32)
                    self.vectors[key][i] = frame.vectors(*names)

    def __call__(self, ts):
        ts.positions = self.frames[ts.frame].vectors("x", "y", "z")
        return self.frame_data(ts)

    def frame_data(self, ts):
        """The frame's step, time, intact bonds per sphere and intact bonds into ts.data."""
        step = self.steps[ts.frame]
        ts.data["step"] = step
        ts.data["time"] = step * self.dt
        if self.nbonds[ts.frame] is not None:
            ts.data["nbonds"] = self.nbonds[ts.frame]
        if step in self.bond_frames:
            ts.data["bonds"] = self.bond_frames[step]
        return ts

    def in_memory(self, filename):
        """The frames kept (in_memory) as a MemoryReader that sets ts.data anew at every
        frame it visits (MDAnalysis's own keeps one ts.data for all frames)."""
        from MDAnalysis.coordinates.memory import MemoryReader
        frame_data = self.frame_data

        class FramesInMemory(MemoryReader):
            def _read_next_timestep(self, ts=None):
                return frame_data(super()._read_next_timestep(ts))

        return FramesInMemory(self.vectors["positions"], velocities=self.vectors.get(
            "velocities"), forces=self.vectors.get("forces"),
            dimensions=np.array(self.boxes, dtype=np.float32), dt=1.0, filename=str(filename))
