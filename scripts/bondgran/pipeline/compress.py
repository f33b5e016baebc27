"""Stage 3 of a scene, the loading of a bonded pack between two platens (inputs/compress.in, its
-var values built on model.variables), and its checkpoints: run.json written first with every
-var value, the restart files, the outputs checked after a run (LAMMPS's writers of the steps
table and the dumps do not report a full disk themselves) and cut back to a restart step before
a resume (a kill leaves cut lines and frames), the resume itself. pipeline.runfolder reads the
folder; formats.runinfo names its files."""

import json
import os
import re
from pathlib import Path

import numpy as np

from . import geometry as geo
from .. import model, scene as scn
from ..errors import OutputError, SceneError
from ..formats import breaklog, dumpfile, runinfo, spherecsv, steptable
from ..formats.runinfo import BOND_DUMP, BREAKS, INFO, SNAPSHOTS, SPHERES, STEPS, output_folder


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


def restart_to_resume(runner, out, label, how):
    """(step, path) of the newest complete restart file in `out`, the ones a kill cut short
    passed over with a word (label: whose run); OutputError (with `how` to make them) if there
    is none."""
    step, restart, skipped = newest_restart(out)
    for path in skipped:
        runner.say(f"{label}: passing over {path.name}: it was not written to the end")
    if restart is None:
        raise OutputError(f"{out}: no complete restart.<step> file to continue from ({how})")
    runner.say(f"{label}: resuming from {restart.name}")
    return step, restart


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
    # the kinds the table counts (its steps.dat has no shear column: the parallel model's shear
    # breaks are in the log alone)
    counted = int(table["broken_tension"][-1] + table["broken_compression"][-1])
    if (out / BREAKS).exists():
        log = breaklog.read(out / BREAKS)
        logged = len(log.of_kind("tension")) + len(log.of_kind("compression"))
    else:
        logged = counted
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


def compress_variables(params, scene, data, out, d0, geometry):
    """The -var values of compress.in for one scene of the pack in `data`: the material and what
    every script of a bonded sample takes (model.variables, with the scene's skin), then the
    scene's loading, snapshots and checkpoints. d0 is the bond stage's gap, geometry =
    geometry.pack_geometry(data) (the platens start at its lowest and highest sphere surface)."""
    sc = params[scene]
    travel, _ = scn.platen_travel(sc)
    height = geometry["hi"][2] - geometry["lo"][2]
    if 2 * travel >= height:
        raise SceneError(f"{scene}: the platens would meet: each travels {travel:.4g} m, the "
                         f"pack is {height:.4g} m tall; lower {scene}.steps or {scene}.accel")
    d1, d2, d3, d4 = scn.dump_steps(sc["steps"])
    return {**model.variables(params, data, out, d0, geometry, sc["skin"]),
            "accel": sc["accel"], "dt": sc["dt"], "steps": sc["steps"],
            "dump1": d1, "dump2": d2, "dump3": d3, "dump4": d4,
            "dump_every": params["run"]["dump_every"],
            "thermo": max(1, sc["steps"] // 20),
            "restart_every": params["run"]["restart_every"], "touch": "no",
            "z0": repr(float(geometry["lo"][2])), "z1": repr(float(geometry["hi"][2]))}


def run_compress(runner, params, scene, data, d0, out):
    """Stage 3: compress.in for one scene -> out/ (steps.dat, breaks.txt, dumps, run.json).
    run.json is written first with every -var value, so that 'resume' can continue the run."""
    sc = params[scene]
    output_folder(out)
    travel, speed = scn.platen_travel(sc)
    runner.say(f"{scene}: {sc['steps']} steps of {sc['dt']} s, platens accelerate at "
               f"{sc['accel']} m/s^2 -> {travel * 1e3:.4g} mm each, final speed {speed:.3g} m/s")
    geometry = geo.pack_geometry(runner, data)
    variables = compress_variables(params, scene, data, out, d0, geometry)
    info = {"scene": scene, "parameters": params, **runinfo.var_fields(variables),
            "data_file": os.path.relpath(Path(data).resolve(), out.resolve()),
            "pack_lo": geometry["lo"], "pack_hi": geometry["hi"],
            "platen_travel_m": travel, "platen_final_speed": speed, "ranks": runner.size}
    if runner.root:
        runinfo.write(out / INFO, info)
    runner.barrier()
    return finish_compress(runner, out, info, variables, "compress.log")


def finish_compress(runner, out, info, variables, log):
    """Runs compress.in with `variables`, checks what it wrote, then completes run.json and
    spheres.csv."""
    lmp, wall = runner.script("compress.in", variables, out / log)
    box = lmp.extract_box()
    # the run is over: the contact style's list and search arrays (135 MB at 10^6 spheres) go
    # before the gather, which holds the positions twice for a moment and would add that to the
    # stage's peak memory
    lmp.command("pair_style none")
    x, r = geo.gather_spheres(lmp)
    lmp.close()
    info.update({"wall_time_s": info.get("wall_time_s", 0.0) + wall, "ranks": runner.size,
                 "box_lo": list(box[0]), "box_hi": list(box[1])})
    if runner.root:
        check_outputs(out, variables, tidy_outputs(out, last_step=None))
        spherecsv.write(out / SPHERES, x, r)
        runinfo.write(out / INFO, info)
    runner.say(f"{info['scene']}: done in {wall:.1f} s on {runner.size} rank(s)")
    return info


def resume_compress(runner, out):
    """Continues an interrupted compress run in `out` from its newest complete restart file:
    the outputs are cut back to the restart step, then compress.in continues with the run's own
    -var values. Nothing is changed before a complete restart file is found; one the run was
    killed while writing is passed over for the one before."""
    if not (out / INFO).exists():
        raise OutputError(f"{out}: no {INFO}: not a compress run folder, or "
                          "killed before it started (run it again)")
    info = runinfo.read(out / INFO)
    step, restart = restart_to_resume(runner, out, info["scene"], "run with --restart-every N")
    if runner.root:
        tidy_outputs(out, step)
    runner.barrier()
    variables = dict(info["variables"], out=out, resume="yes", restart_file=restart)
    # read_restart does not restore the processor grid, and another grid sums the forces in
    # another order: the resumed run takes the original one from the first log
    grid = logged_grid(out / "compress.log")
    if grid and int(np.prod(grid)) == runner.size:
        variables["procs"] = " ".join(map(str, grid))
    return finish_compress(runner, out, info, variables, f"resume_{step}.log")


def recorded_ranks(out):
    """The rank count a compress run in `out` ran on: run.json's, or (a run killed before it
    finished) the processor grid of its first log; None if neither says."""
    info = Path(out) / INFO
    if info.exists():
        ranks = json.loads(info.read_text()).get("ranks")
        if ranks:
            return int(ranks)
    grid = logged_grid(Path(out) / "compress.log")
    return int(np.prod(grid)) if grid else None


def logged_grid(log):
    """The MPI processor grid (P, Q, R) a LAMMPS log reports, None if it has none (or no log)."""
    found = re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid", log.read_text()) \
        if log.exists() else None
    return tuple(int(g) for g in found.groups()) if found else None
