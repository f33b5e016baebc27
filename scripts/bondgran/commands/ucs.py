"""ucs, ucs-rates: the uniaxial (unconfined) compression test on an ensemble of packs, or on a
pack of one's own, with E, Poisson's ratio and UCS and their 95 % intervals; and its rate
ladder, which says at what strain rate the test is quasi-static."""

import time
from pathlib import Path

from ..figures import style as figstyle
from ..labtests import base as labtest, ensembles, pace, uniaxial
from ..pipeline import ensemble
from ..studies import rates
from .common import add_member_arguments, add_own_pack_arguments, lammps_command, \
    start_groups, start_own_pack


def register(commands):
    test = lammps_command(
        commands, "ucs", help="uniaxial compression to past the peak: E, Poisson's ratio, UCS "
                              "with their 95 %% intervals over packs",
        description="The unconfined compression test users calibrate on: the platens move at "
                    "the strain rate ucs.rate (after a smooth ramp) with local damping "
                    "ucs.damping, until the stress has fallen below ucs.stop_fraction of its "
                    "peak or the strain reaches ucs.final_strain. E and Poisson's ratio are "
                    "read as tangents (and secants) at 50 % of the peak from the sample's own "
                    "best-fit strain, UCS is the peak; each test reports whether it was "
                    "quasi-static (unbalanced-force ratio and kinetic / elastic energy on the "
                    "loading branch). On --members packs (seeds pack.seed ...) with the mean, "
                    "standard deviation and 95 % intervals, or on one pack of your own (--pack). "
                    "Writes ucs.json, members.csv, ucs.png and each test's folder. See "
                    "doc/ucs.md.")
    add_member_arguments(test)
    add_own_pack_arguments(test)
    test.add_argument("--out", type=Path, default=Path("results/ucs"),
                      help="output folder (default results/ucs)")
    test.set_defaults(func=cmd_ucs)

    rates = lammps_command(
        commands, "ucs-rates", help="the uniaxial test at several strain rates and dampings: "
                                    "where is it quasi-static?",
        description="The test on --members packs at ucs.rate x each --factors (with ucs.rate "
                    "= auto, the default: at ucs.transits / each factor), with each --dampings "
                    "coefficient; each observable's mean (E, nu, UCS, the strain at the peak) "
                    "against the slowest rate's of the same damping, paired pack by pack, in "
                    "units of its pack-to-pack standard deviation. Writes ucs_rates.json and "
                    "ucs_rates.csv.")
    add_member_arguments(rates)
    rates.add_argument("--factors", type=float, nargs="+", default=[4, 2, 1, 0.5, 0.25],
                       help="rate factors (default 4 2 1 0.5 0.25)")
    rates.add_argument("--dampings", type=float, nargs="+", default=[0.7, 0.0],
                       help="local damping coefficients (default 0.7 0)")
    rates.add_argument("--out", type=Path, default=Path("results/ucs_rates"),
                       help="output folder (default results/ucs_rates)")
    rates.set_defaults(func=cmd_ucs_rates)


def cmd_ucs(args):
    began = time.perf_counter()
    if args.pack is not None:
        world, out = start_own_pack(args)
        data, d0 = ensembles.bond_pack(world, args.params, args.pack, args.unit, out)
        observations = ensembles.test_pack(uniaxial.TEST, world, args.params, data, d0,
                                           out / "test")
        observations = observations if world.root else None
        extra = {"pack": str(args.pack), "ranks": world.size}
    else:
        groups = start_groups(args)
        world = groups.world
        seeds = ensemble.seeds(args.params, args.members)
        u = args.params["ucs"]
        world.say(f"ucs: {args.members} packs (seeds {seeds[0]}..{seeds[-1]}), "
                  f"{pace.describe(args.params, 'ucs')}, damping {u['damping']:g}, on "
                  f"{groups.count} group(s)")
        results = ensembles.run_members(uniaxial.TEST, groups, args.params, seeds,
                                        {"ucs": args.params}, args.out)
        observations = results["ucs"] if results else None
        extra = {"ranks": world.size, "groups": groups.count,
                 "ranks_per_member": args.ranks_per_member}
    if observations is None:
        return
    extra["wall_time_s"] = time.perf_counter() - began
    report = uniaxial.write_report(args.out, args.params, observations, extra)
    from ..figures import studies as study_plots     # matplotlib: loaded only to draw
    study_plots.loading(observations, report, "ucs_pa", "UCS", "compressive",
                        args.out / "ucs.png")
    labtest.say_properties(world, uniaxial.TEST, report)
    world.say("ucs: " + ("every test quasi-static" if report["all_quasi_static"] else
                         "NOT every test was quasi-static (see members.csv: "
                         "unbalanced_loading_p95): slow the loading (ucs.rate) or damp it "
                         "(ucs.damping)")
              + ("" if report["all_real_peaks"] else "; NOT every test reached a peak before "
                 "ucs.final_strain (UCS is then the last stress, not a strength)"))
    world.say(f"ucs: ucs.json, members.csv and {figstyle.name('ucs')} in {args.out}")


def cmd_ucs_rates(args):
    groups = start_groups(args)
    began = time.perf_counter()
    variants = rates.rate_variants(args.params, args.factors, args.dampings)
    results = ensembles.run_members(uniaxial.TEST, groups, args.params,
                                    ensemble.seeds(args.params, args.members), variants,
                                    args.out)
    if results is None:
        return
    comparisons = rates.ladder(uniaxial.TEST, results, args.params, args.factors, args.dampings,
                               args.out, {"members": args.members, "ranks": groups.world.size,
                                          "wall_time_s": time.perf_counter() - began})
    for alpha, comparison in comparisons.items():
        for label, v in comparison["variants"].items():
            e = v["observables"]
            groups.world.say(
                f"ucs-rates {label}: " + ", ".join(
                    f"{name} {e[name]['mean']:.4g} ({e[name]['error_sigma']:+.2f} sigma)"
                    for name in ("youngs_modulus_tangent_pa", "poisson_ratio_tangent", "ucs_pa")
                    if e[name]["error_sigma"] is not None))
    groups.world.say(f"ucs-rates: ucs_rates.json and ucs_rates.csv in {args.out}")
