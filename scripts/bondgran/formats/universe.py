"""MDAnalysis Universes of the project's files: a data file, or a data file with a run's
snapshot dump as its trajectory (pipeline.runfolder.RunFolder.universe).

MDAnalysis 2.4.2 (Debian 12) reads a data file of atom_style hybrid sphere bond given
ATOM_STYLE, but not its diameters, and reads dumps in float32, shifted to the box's lower corner,
without their extra columns (radius, c_nbonds). load() adds what it leaves out: radii and
masses from the data file, and for a dump the box origin and each frame's intact bonds per
sphere (ts.data["nbonds"]); its topology is the one MDAnalysis's DATA parser makes, from
datafile.read's arrays. Lengths stay in metres (MDAnalysis's own unit labels, Angstrom, do not
apply: a length of 0.002 is 2 mm).
"""

import warnings

import numpy as np

from . import datafile
from .dumpfile import DumpFrames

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


# a dump trajectory at most this large (positions, velocities and forces in float32) is read
# into memory once: analyses then go over its frames without parsing the file again
IN_MEMORY_BYTES = 2 ** 28


def load(path, dump=None, bond_frames=None, dt=None, frames=None, bonds=True):
    """An MDAnalysis Universe of a data file (atoms sorted by ID, positions, velocities, bonds;
    radii = diameter / 2 and masses = density x volume added); ts.data["step"] is the data
    file's step, ts.time = step x dt (the time step in s; without it, the step).
    bonds=False leaves the bonds out of the topology: MDAnalysis holds each as Python objects
    (0.5 GB for 3 x 10^6 bonds).

    dump: a snapshot dump of compress.in (inputs/compress.in) as the trajectory: positions in
    the run's coordinates (MDAnalysis shifts them by the box's lower corner: they are set from
    the dump's values instead), velocities, forces, ts.data["step"], ts.time and
    ts.data["nbonds"] (intact bonds per sphere); bond_frames ({step: (n, 2) atom-ID pairs of
    the intact bonds}, e.g. RunFolder.bond_frames) adds ts.data["bonds"] at the steps it has.
    The topology's bonds stay those of the data file. frames: DumpFrames(dump) if the caller
    has it already. A trajectory of at most IN_MEMORY_BYTES becomes a MemoryReader of those
    frames, each parsed once; a larger one is read by MDAnalysis's dump reader, which parses a
    frame (0.5 s at 10^5 spheres) each time it is visited, and the positions are parsed again
    from the frame here.
    """
    # what the Universe takes: a dump's frames give the coordinates
    data = datafile.read(path, sections=None if dump is None else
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
