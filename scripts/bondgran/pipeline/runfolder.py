"""A compress run folder: RunFolder, the one reader of what inputs/compress.in and the driver
write there (formats.runinfo names the files), which analyses, plots and reports take
(doc/outputs.md lists every file and column).

inputs/compress.in writes steps.dat, breaks.txt, snap.lammpstrj and bonds.dump into the folder,
and its own record script_vars.txt at the end; the driver adds run.json (scene, parameters, -var
values, pack bounds, box; pipeline.compress) and spheres.csv (final positions and radii). A
folder made by compress.in alone is read from its record and the data file it names. Each file is read once, when first used, with numpy
(the dumps at full precision, the snapshot dump a frame at a time: dumpfile.DumpFrames);
RunFolder.universe() opens the run in MDAnalysis.
"""

from functools import cached_property
from pathlib import Path

import numpy as np

from . import geometry as geo
from ..errors import AnalysisError
from ..formats import breaklog, datafile, dumpfile, runinfo, spherecsv, steptable
from ..formats.runinfo import (BOND_COLUMNS, BOND_DUMP, BREAKS, INFO, SCRIPT_VARS, SNAPSHOTS,
                               SPHERES, STEPS)


class RunFolder:
    """The outputs of one compress run folder."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self._universes = {}

    def __repr__(self):
        return f"RunFolder({str(self.folder)!r})"

    @property
    def name(self):
        return self.folder.name

    @cached_property
    def info(self):
        """run.json: scene, parameters, variables and var_values (the -var values as strings
        and as numbers: runinfo.read), pack_lo/pack_hi (the pack's bounds before the run),
        platen travel and final speed, wall time, ranks, box. A folder made by compress.in
        alone: its record's -var values, the data file and the pack's bounds from it, no
        parameters (script_info)."""
        if (self.folder / INFO).exists():
            return runinfo.read(self.folder / INFO)
        if (self.folder / SCRIPT_VARS).exists():
            return script_info(self.folder / SCRIPT_VARS)
        raise AnalysisError(f"{self.folder} holds no finished compress run: neither {INFO} "
                            f"(written by ./bondgran) nor {SCRIPT_VARS} (by inputs/compress.in "
                            "once the run has ended)")

    @property
    def dt(self):
        """The run's time step [s]."""
        return self.info["var_values"]["dt"]

    @property
    def scene(self):
        return self.info["scene"]

    @property
    def parameters(self):
        """The validated scene parameters of the run (None for a run without them)."""
        return self.info.get("parameters")

    @cached_property
    def steps(self):
        """The per-step table as a structured array (column names from its title line)."""
        return steptable.read(self.folder / STEPS)

    @cached_property
    def breaks(self):
        """The break log (breaklog.BreakLog: rows, column names and kind codes)."""
        return breaklog.read(self.folder / BREAKS)

    @cached_property
    def radii(self):
        """Radius of each atom, indexed by atom ID - 1 (from spheres.csv, or for a folder
        without it, from the data file the run started from)."""
        if (self.folder / SPHERES).exists():
            ids, _, r = spherecsv.read_spheres(self.folder / SPHERES)
        else:
            data = datafile.read(self.data_file)
            ids, r = data.ids, 0.5 * data.diameters
        radii = np.empty(int(ids.max()))
        radii[ids - 1] = r
        return radii

    @property
    def data_file(self):
        """The data file the run started from: run.json's data_file (relative to the run
        folder), or for a run written before that key, its -var data as given."""
        if "data_file" in self.info:
            return self.folder / self.info["data_file"]
        return Path(self.info["variables"]["data"])

    @cached_property
    def dump_frames(self):
        """The frames of the snapshot dump (dumpfile.DumpFrame: step, box, columns id type x y
        z radius vx vy vz fx fy fz c_nbonds in double precision, sorted by id), each parsed
        when used (dumpfile.DumpFrames; .steps without parsing)."""
        return dumpfile.DumpFrames(self.folder / SNAPSHOTS)

    def snapshots(self, steps=None):
        """[(step, positions)] of the frames at `steps` (default: all): positions (N, 3) in m,
        ordered by atom ID."""
        frames = self.dump_frames
        return [(step, frames.read(i, ("id", "x", "y", "z")).vectors("x", "y", "z"))
                for i, step in enumerate(frames.steps) if steps is None or step in steps]

    @cached_property
    def bond_states(self):
        """{step: (n, 6) rows atom1 atom2 rest_length length stretch force of the intact bonds}
        from the local dump bonds.dump (compute bondgran/bond/local)."""
        width = 2 + len(BOND_COLUMNS)
        return {frame.step: np.column_stack(list(frame.columns.values())).reshape(-1, width)
                for frame in dumpfile.read(self.folder / BOND_DUMP)}

    @cached_property
    def bond_frames(self):
        """{step: (n, 2) atom-ID pairs of the intact bonds}, from bond_states."""
        return {step: rows[:, :2].astype(np.int64) for step, rows in self.bond_states.items()}

    def universe(self, bonds=True):
        """The run as an MDAnalysis Universe (universe.load): topology from the data file it
        started from (atoms, radii, masses and, with bonds, its bonds), trajectory = the
        snapshot dump, each frame with ts.time [s], ts.data["step"], ["nbonds"] (intact bonds
        per sphere) and, with bonds, ["bonds"] (the intact bonds, from bonds.dump). The
        analyses leave the bonds out (3 x 10^6 for 10^6 spheres, each way): they take them
        from the data file and the break log. Made once per value of bonds; every call
        returns the same Universe."""
        from ..formats import universe
        if bonds not in self._universes:
            frames = self.bond_frames if bonds and (self.folder / BOND_DUMP).exists() else None
            self._universes[bonds] = universe.load(
                self.data_file, self.folder / SNAPSHOTS, frames,
                dt=self.dt, frames=self.dump_frames, bonds=bonds)
        return self._universes[bonds]


def script_info(path):
    """What run.json holds that the readers take, from compress.in's own record (SCRIPT_VARS):
    the -var values, the data file, and the pack's bounds before the run from the data file
    (as pipeline.compress computes them); no parameters (None: the run had no scene)."""
    variables, data_file = runinfo.read_script_record(path)
    data = datafile.read(data_file)
    lo, hi = geo.extent(data.positions, 0.5 * data.diameters)
    return {"scene": variables["scene"], **runinfo.var_fields(variables),
            "data_file": str(data_file), "pack_lo": lo, "pack_hi": hi, "parameters": None}
