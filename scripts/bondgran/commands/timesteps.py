"""accuracy, stability: error against run time for ladders of time steps, and runs on both
sides of the critical time step."""

from .. import scene as scn
from ..analyses import statistics as st
from ..figures import style as figstyle
from ..formats.files import write_json, write_rows
from ..pipeline import ensemble, geometry as geo
from ..studies import accuracy, crush, dimer, stability, variants
from .common import (add_member_arguments, add_scene_arguments, add_source_arguments,
                     lammps_command, start_report)


def register(commands):
    _register_accuracy(commands)
    _register_stability(commands)


def _register_accuracy(commands):
    acc = lammps_command(
        commands, "accuracy", help="error against run time for ladders of time steps",
        description="Runs the bonded dimer (analytic solution) and the literal and crush "
                    "scenes (against a 32x finer reference) at dt, dt/2, dt/4, dt/8; then "
                    "the crush on --members packs at the same dts, each observable's ensemble "
                    "mean against the finest dt's in units of the pack-to-pack standard "
                    "deviation, and recommends the largest dt whose error is below 0.1 of it "
                    "for every observable. Writes CSV, JSON, accuracy.png and "
                    "ensemble_dt.png.")
    add_source_arguments(acc, "results/accuracy")
    acc.add_argument("--scenes", nargs="*", choices=scn.SCENES, default=list(scn.SCENES),
                     help="scene ladders to run (default both)")
    add_member_arguments(acc)
    acc.set_defaults(func=cmd_accuracy)


def cmd_accuracy(args):
    runner, out, data, d0 = start_report(args)
    report = {"parameters": args.params}
    if runner.root:
        runner.say("accuracy: bonded dimer against s0 cos(omega t)")
        rows = dimer.dimer_ladder(out)
        report["dimer"] = {"rows": rows,
                           "order_position": accuracy.orders(rows, "error_position_max")}
        write_rows(out / "dimer.csv", rows)
    for scene in args.scenes:
        runner.say(f"accuracy: {scene} scene ladder")
        rows = accuracy.scene_ladder(runner, args.params, scene, data, d0, out)
        if runner.root:
            report[scene] = {"rows": rows,
                             "order_position": accuracy.orders(rows, "error_position_rms"),
                             "order_F_top": accuracy.orders(rows, "error_F_top"),
                             "order_F_top_smooth": accuracy.orders(rows, "error_F_top_smooth")}
            write_rows(out / f"{scene}.csv", rows)
    if runner.root:
        from ..figures import studies as study_plots
        write_json(out / "accuracy.json", report)
        study_plots.accuracy(report, args.scenes, out / "accuracy.png")
        runner.say(f"accuracy: tables, accuracy.json and {figstyle.name('accuracy')} in {out}")
    if args.members == 0:
        return
    ensemble.check_count(args.members)
    steps = variants.dt_variants(args.params)
    meaning = "crush time step ladder against the finest"
    comparison = crush.run_ladder(ensemble.Groups(args.ranks_per_member), args.params,
                                  args.members, steps, list(steps)[-1], out, "ensemble_dt",
                                  meaning, sweep=lambda p: p["crush"]["dt"])
    if runner.root:
        from ..figures import studies as study_plots     # matplotlib: loaded only to draw
        study_plots.ladder(comparison, f"ensemble_dt: {meaning}", crush.CURVES,
                           crush.OBSERVABLES, out / "ensemble_dt.png")
        recommended, gate = comparison["recommended"], st.GATE_SIGMA
        for label, v in comparison["variants"].items():
            worst = max((abs(e["error_sigma"]), name) for name, e in v["observables"].items()
                        if name in crush.OBSERVABLES and e["error_sigma"] is not None)
            runner.say(f"accuracy: crush at {label}: largest error {worst[0]:.3g} sigma "
                       f"({worst[1]}), {v['wall_s_mean']:.2f} s a member")
        finest = list(comparison["variants"])[-1]
        runner.say("accuracy: recommended crush dt: " + (
            f"{recommended} (every observable within {gate} sigma of the finest dt)"
            if recommended != finest else
            f"{finest}, the finest: no coarser dt has every observable within {gate} sigma "
            "(the standard errors of the paired differences say whether more packs could "
            "show one)"))


def _register_stability(commands):
    stab = commands.add_parser("stability", help="runs on both sides of the critical time step",
                               description="The dimer at 0.9-1.1x its exact limit 2/omega and "
                                           "the reference pack at 0.5-4x the Gershgorin "
                                           "estimate, with the dt check off; writes CSV, JSON "
                                           "and stability.png.")
    add_scene_arguments(stab)
    add_source_arguments(stab, "results/stability")
    stab.set_defaults(func=cmd_stability)


def cmd_stability(args):
    from ..figures import studies as study_plots
    runner, out, data, d0 = start_report(args)
    dimer_rows, dimer_crit = stability.dimer_runs(out)
    geometry = geo.pack_geometry(runner, data)
    estimate = stability.pack_estimate(runner, args.params, data, d0, geometry, out)
    pack_rows = stability.pack_runs(args.params, data, d0, geometry, estimate, out)
    write_rows(out / "stability.csv", dimer_rows + pack_rows)
    write_json(out / "stability.json", {
        "dimer_dt_critical_exact": dimer_crit, "pack_dt_critical_estimate": estimate,
        "dimer": dimer_rows, "pack": pack_rows, "parameters": args.params})
    study_plots.stability(dimer_rows, pack_rows, out / "stability.png")
    for row in dimer_rows + pack_rows:
        runner.say(f"stability: {row['case']} at {row['dt_over_estimate']:g} x the estimate "
                   f"(dt = {row['dt']:.4g} s): {row['outcome']}")
