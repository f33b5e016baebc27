"""run, pack, bond, compress, resume: the reference scene end to end, and its stages one by one."""

from pathlib import Path

import time

from .. import scene as scn
from ..engine import Runner, relaunch_under_mpirun
from ..errors import OutputError
from ..formats.runinfo import output_folder
from ..labtests import checkpoints, uniaxial
from ..pipeline import compress, stages
from ..pipeline.runfolder import RunFolder
from ..studies import reference
from .common import (add_dump_every_argument, add_pack_arguments,
                     add_restart_every_argument, lammps_command, ranks_argument)


# the lab tests whose scripts continue from a restart file, by the name test.json gives them
RESUMABLE = {uniaxial.TEST.name: uniaxial.TEST}


def register(commands):
    run = lammps_command(commands, "run", help="the reference scene end to end, with figures",
                         description="Pack, bond, literal and crush scenes, figures, "
                                     "summary.json, all in --out.")
    run.add_argument("--out", type=Path, default=Path("results/reference"),
                     help="output folder (default results/reference)")
    run.add_argument("--pack", type=Path,
                     help="use this pack instead of making one: a CSV id,x,y,z,r (m), a GenGeo "
                          ".geo file (with --unit) or a data file in atom_style hybrid sphere "
                          "bond (see 'import --help')")
    add_pack_arguments(run, bonds=True)
    run.add_argument("--scenes", nargs="+", choices=scn.SCENES, default=list(scn.SCENES),
                     help="which compression scenes to run (default both)")
    add_restart_every_argument(run)
    add_dump_every_argument(run)
    run.set_defaults(func=cmd_run)

    pack = lammps_command(commands, "pack",
                          help="stage 1: a random polydisperse pack (inputs/pack.in)")
    pack.add_argument("--out", type=Path, default=Path("results/pack"), help="output folder")
    pack.set_defaults(func=cmd_pack)

    bond = lammps_command(commands, "bond", help="stage 2: bond a pack by the gap/overlap rule")
    bond.add_argument("pack", type=Path, help="pack: CSV id,x,y,z,r, GenGeo .geo (with --unit) "
                                              "or hybrid sphere bond data")
    add_pack_arguments(bond, bonds=False)
    bond.add_argument("--out", type=Path, default=Path("results/bond"), help="output folder")
    bond.set_defaults(func=cmd_bond)

    comp = lammps_command(commands, "compress",
                          help="stage 3: squeeze a bonded pack between platens")
    comp.add_argument("data", type=Path, help="bonded data file from the bond stage")
    comp.add_argument("--scene", choices=scn.SCENES, default="literal",
                      help="which scene's parameters (default literal)")
    comp.add_argument("--d0", type=float,
                      help="the bond stage's d0 [m], sets the ghost cut-off (default: from "
                           "bond.json next to the data file)")
    comp.add_argument("--out", type=Path, default=Path("results/compress"), help="output folder")
    add_restart_every_argument(comp)
    add_dump_every_argument(comp)
    comp.set_defaults(func=cmd_compress)

    res = commands.add_parser("resume", help="continue an interrupted compress run or "
                                             "uniaxial test from its last restart file",
                              description="Cuts the outputs back to the newest restart.<step> "
                                          "and continues with the run's own settings (a "
                                          "compress run's run.json, a uniaxial test's "
                                          "test_start.json: one run with --set "
                                          "ucs.restart_every=N), to the same result as an "
                                          "uninterrupted run.")
    res.add_argument("--np", type=ranks_argument, default=None, metavar="N",
                     help="MPI ranks (default: those the run ran on, which a bit-identical "
                          "continuation needs)")
    res.add_argument("run", type=Path, help="a compress run folder, e.g. "
                                            "results/reference/crush, or a test's folder, e.g. "
                                            "results/ucs/member_03/ucs")
    res.set_defaults(func=cmd_resume)


def cmd_run(args):
    runner = Runner(screen=not args.quiet)
    stale = [scene for scene in scn.SCENES if scene not in args.scenes
             and (args.out / scene).exists() and (args.out / "summary.json").exists()]
    if stale:
        raise OutputError(f"{args.out} holds an earlier run's {', '.join(stale)}, which this run "
                          f"(--scenes {' '.join(args.scenes)}) would leave beside its own "
                          "results as if they belonged together: give another --out, or remove "
                          "the folder first")
    out = output_folder(args.out)
    pack_data, pack_summary, file_pack = stages.prepare_pack(runner, args.params, out, args.pack,
                                                             args.unit, args.bonds)
    if file_pack is None:
        bond_summary = stages.run_bond(runner, args.params, pack_data, out / "bond")
    else:
        bond_summary = stages.file_bonds(runner, file_pack, args.pack, args.params, out / "bond")
    data = out / "bond" / "bonded.data"
    for scene in args.scenes:
        compress.run_compress(runner, args.params, scene, data, bond_summary["d0"], out / scene)
    if runner.root:
        from ..figures import reference as reference_figures    # matplotlib: only to draw
        began = time.perf_counter()
        runs = {scene: RunFolder(out / scene) for scene in args.scenes}
        analysed = reference.analyse(out, runs)
        figures = reference_figures.draw(out, args.params, bond_summary, runs, analysed)
        summary = reference.write_summary(out, args.params, pack_summary, bond_summary, runs,
                                          analysed, figures, began)
        for name, s in summary["scenes"].items():
            first = ("no bond broke" if s["first_break_step"] is None else
                     f"first break at step {s['first_break_step']}")
            runner.say(f"{name}: bonds {s['bonds_initial']} -> {s['bonds_final']}, {first}, "
                       f"F1/F2 max {s['F_top_max']:.3g} / {s['F_bottom_max']:.3g} N, "
                       f"{s['wall_time_s']:.1f} s")
        runner.say("the scenes are dynamic (platens accelerating through the sample), not "
                   "quasi-static tests: their E and peak move with the acceleration "
                   "(doc/studies.md); material properties come from ucs, tension, brazilian "
                   "and triaxial")
        runner.say(f"figures and summary.json in {out}")


def cmd_pack(args):
    stages.run_pack(Runner(screen=not args.quiet), args.params, args.out)


def cmd_bond(args):
    runner = Runner(screen=not args.quiet)
    data, _, _ = stages.prepare_pack(runner, args.params, args.out, args.pack, args.unit)
    stages.run_bond(runner, args.params, data, args.out)


def cmd_compress(args):
    d0 = args.d0
    if d0 is None:
        bond_json = args.data.parent / stages.BOND_JSON
        if not bond_json.exists():
            raise FileNotFoundError(f"--d0 not given and no {bond_json} to read it from")
        d0 = stages.read_d0(args.data.parent)
    compress.run_compress(Runner(screen=not args.quiet), args.params, args.scene, args.data, d0,
                          args.out)


def cmd_resume(args):
    """Resumes on the rank count the run ran on (a bit-identical continuation needs it): without
    --np, a run begun on N > 1 ranks is re-launched under mpirun -np N; with another --np it
    resumes there and says that the result will differ in the last digits."""
    runner = Runner(screen=not args.quiet)
    test = checkpoints.is_test_folder(args.run)
    ranks = checkpoints.recorded_ranks(args.run) if test else compress.recorded_ranks(args.run)
    if args.np is None and ranks and ranks > 1 and runner.size == 1:
        runner.say(f"resume: {args.run} ran on {ranks} ranks: resuming under mpirun -np {ranks}")
        relaunch_under_mpirun(ranks)
    if ranks and ranks != runner.size:
        runner.say(f"resume: WARNING: {args.run} ran on {ranks} rank(s), this resume on "
                   f"{runner.size}: the forces are summed in another order, so the result will "
                   "not be bit-identical to the uninterrupted run (resume with --np "
                   f"{ranks} for that)")
    if not test:
        compress.resume_compress(runner, args.run)
        return
    info = checkpoints.resume_test(runner, args.run, RESUMABLE)
    if runner.root:
        test = RESUMABLE[info["test"]]
        runner.say(f"{test.report}: {test.describe(test.observe(args.run))}")
