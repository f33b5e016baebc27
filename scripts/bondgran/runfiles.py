"""The layout of a compress run folder (what inputs/compress.in and the driver write there, by
name; doc/outputs.md lists every file and column) and its checkpoints: the restart files, and
the outputs checked after a run and cut back to a restart step before a resume (LAMMPS's writers
of the steps table and the dumps do not report a full disk themselves, and a kill leaves cut
lines and frames). run.Run reads the folder."""

from pathlib import Path

import numpy as np

from . import breaklog, dumpfile, steptable
from .results import write_json

INFO = "run.json"
STEPS = "steps.dat"
BREAKS = "breaks.txt"
SPHERES = "spheres.csv"
SNAPSHOTS = "snap.lammpstrj"
BOND_DUMP = "bonds.dump"
# the columns of bonds.dump after the two atom IDs (compute bondgran/bond/local)
BOND_COLUMNS = ("rest_length", "length", "stretch", "force")


def write_info(folder, info):
    """run.json of a run folder (see Run.info)."""
    write_json(Path(folder) / INFO, info)


class OutputError(RuntimeError):
    """A run's output is incomplete or cannot be continued."""


# write_restart begins and ends a file with these bytes (lmprestart.h, MAGIC_STRING + NUL)
RESTART_MAGIC = b"LammpS RestartT\0"


def complete_restart(path):
    """A restart file LAMMPS finished writing: it begins and ends with the magic string (a kill
    or a full disk while it is written leaves the end missing)."""
    try:
        if path.stat().st_size < 2 * len(RESTART_MAGIC):
            return False
        with open(path, "rb") as handle:
            head = handle.read(len(RESTART_MAGIC))
            handle.seek(-len(RESTART_MAGIC), 2)
            return head == RESTART_MAGIC and handle.read() == RESTART_MAGIC
    except OSError:
        return False


def newest_restart(out):
    """(step, path, skipped): the newest complete restart.<step> in `out` (None, None if there
    is none) and the incomplete ones newer than it."""
    found = sorted(((int(p.suffix[1:]), p) for p in out.glob("restart.*")
                    if p.suffix[1:].isdigit()), reverse=True)
    skipped = []
    for step, path in found:
        if complete_restart(path):
            return step, path, skipped
        skipped.append(path)
    return None, None, skipped


def tidy_outputs(out, last_step):
    """Cuts the outputs of a compress run back to last_step (None: keeps every step) and drops
    what a kill or a resume left in them (cut lines and frames, repeated title lines), each
    file replaced whole. A resumed run prints its restart step's table row again at its set-up
    and does not log that step's breaks again (fix bondgran/bonds re-derives them). Returns
    {dump file name: the steps of its frames} of the dumps there are."""
    def upto(step):
        return last_step is None or step <= last_step

    def before(step):
        return last_step is None or step < last_step

    if (out / STEPS).exists():
        steptable.cut_back(out / STEPS, before)
    if (out / BREAKS).exists():
        breaklog.cut_back(out / BREAKS, upto)
    return {dump: dumpfile.keep_frames(out / dump, upto) for dump in (SNAPSHOTS, BOND_DUMP)
            if (out / dump).exists()}


def check_outputs(out, variables, frame_steps):
    """A finished compress run wrote every step's row, every break and every snapshot: LAMMPS's
    writers of the table and the dumps do not report a full disk themselves (the break log's
    writer does). frame_steps: {dump file name: steps of its complete frames}."""
    steps = int(variables["steps"])
    table = steptable.read(out / STEPS)
    if len(table) != steps + 1 or np.any(table["step"] != np.arange(steps + 1)):
        raise OutputError(f"{out / STEPS} holds {len(table)} of the {steps + 1} rows it should "
                          "(disk full?)")
    counted = int(table["broken_tension"][-1] + table["broken_compression"][-1])
    logged = len(breaklog.read(out / BREAKS)) if (out / BREAKS).exists() else counted
    if logged != counted:
        raise OutputError(f"{out / BREAKS} holds {logged} of the {counted} breaks the "
                          "run counted (disk full?)")
    if int(variables.get("snapshots", 1)):
        expected = snapshot_steps(variables)
        for dump in (SNAPSHOTS, BOND_DUMP):
            frames = frame_steps.get(dump, [])
            if frames != expected:
                raise OutputError(f"{out / dump} holds frames at steps {frames[:3]}... "
                                  f"({len(frames)}), not the {len(expected)} expected "
                                  "(disk full?)")


def snapshot_steps(variables):
    """The steps compress.in dumps at: dump1..dump4 and every dump_every steps."""
    steps, every = int(variables["steps"]), int(variables.get("dump_every", 0))
    chosen = {int(variables[f"dump{n}"]) for n in range(1, 5)}
    if every > 0:
        chosen |= set(range(every, steps + 1, every))
    return sorted(s for s in chosen if 0 < s <= steps)
