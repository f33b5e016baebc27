"""calibrate, reach, compare: the stiffness and break limits for target properties, on the
quasi-static tests (E, UCS, tensile strength) or on the crush (E and its strength), with a check
run on a fresh pack; what the model can reach (UCS / tensile strength and Poisson's ratio over
bonds per sphere and limit ratios); and variants of a material side by side."""

import json
import time
from pathlib import Path

from .. import model, scene as scn
from ..analyses import statistics as st
from ..errors import SceneError
from ..figures import style as figstyle
from ..formats.files import write_json, write_rows, write_text
from ..formats.runinfo import output_folder
from ..labtests import ensembles, tension, uniaxial
from ..pipeline import ensemble, stages
from ..studies import calibration, compare, crush, reach
from .common import add_member_arguments, lammps_command, start_groups

# the tests the calibration to the quasi-static tests runs on each ensemble
TESTS = (uniaxial.TEST, tension.TEST)


def register(commands):
    _register_calibrate(commands)
    register_reach(commands)
    _register_compare(commands)


def _register_calibrate(commands):
    cal = lammps_command(
        commands, "calibrate", help="k, k_c, k_w and break limits for a target E, UCS and "
                                    "tensile strength (the quasi-static tests), or E and the "
                                    "crush's strength, with a check run",
        description="With --ucs and --tensile: finds the stiffness factor lambda (k, k_c, k_w; "
                    "the tests' rates x sqrt(lambda)) and the tension and compression limit "
                    "factors mu_t, mu_c whose uniaxial compression and direct tension tests, "
                    "on --members packs, give the target E (tangent at 50 % of the UCS test's "
                    "peak), UCS and tensile strength (a Broyden search in the limits on UCS/E "
                    "and T/E; with --nu in the parallel model also a factor on k_s / k_n for "
                    "the target Poisson's ratio, which the central model has no lever for and "
                    "only checks); says whether the target UCS/T lies within what the model "
                    "reaches (reach.json of './bondgran reach', if --reach names it), writes "
                    "calibrated.toml and calibration.json, and runs both tests on a fresh pack "
                    "as a check (doc/calibration.md). With --strength instead: the crush's "
                    "calibration, which finds the stiffness factor lambda (k, k_c, k_w; the "
                    "crush made "
                    "dynamically similar: accel x lambda, dt / sqrt(lambda)) and the limit "
                    "factor mu (both break limits) whose crush ensemble has the target E and "
                    "strength (the peak stress) or, with --first-break-strain, the target "
                    "strain at first break; writes the calibrated scene (calibrated.toml, for "
                    "--config) and calibration.json, then crushes one fresh pack (seed "
                    "pack.seed + K) with it and reports whether each target lies within the "
                    "ensemble's 95 % prediction interval for one more pack.")
    cal.add_argument("--E", type=float, required=True, metavar="PA",
                     help="target apparent Young's modulus [Pa] (StressStrain's default fit)")
    cal.add_argument("--ucs", type=float, metavar="PA",
                     help="target uniaxial compressive strength [Pa] (with --tensile: the "
                          "calibration to the quasi-static tests)")
    cal.add_argument("--tensile", type=float, metavar="PA",
                     help="target direct tensile strength [Pa]")
    cal.add_argument("--nu", type=float, metavar="NU",
                     help="target Poisson's ratio (tangent at 50 %% of the UCS test's peak; with "
                          "--ucs and --tensile): the parallel model searches k_s / k_n "
                          "(material.stiffness_ratio) for it; the central model has no lever "
                          "for it and reports whether its nu meets it")
    cal.add_argument("--reach", type=Path, metavar="JSON",
                     help="reach.json of './bondgran reach': say whether the target UCS / "
                          "tensile strength lies within what the model reached at the scene's "
                          "bonds per sphere")
    cal.add_argument("--strength", type=float, metavar="PA",
                     help="the crush's calibration: target peak nominal stress of the crush "
                          "[Pa]")
    cal.add_argument("--first-break-strain", type=float, metavar="Z",
                     help="target nominal strain at the first break: sets the limits instead "
                          "of --strength, whose value is then only checked")
    cal.add_argument("--iterations", type=int, default=6, metavar="N",
                     help="ensembles evaluated at most in the search for mu (default 6)")
    add_member_arguments(cal)
    cal.add_argument("--out", type=Path, default=Path("results/calibrate"),
                     help="output folder (default results/calibrate)")
    cal.set_defaults(func=cmd_calibrate)


def cmd_calibrate(args):
    lab = args.ucs is not None or args.tensile is not None
    if lab == (args.strength is not None) or (lab and (args.ucs is None or args.tensile is None)):
        raise SceneError("calibrate needs --E with either --ucs and --tensile (the "
                         "quasi-static tests) or --strength (the crush)")
    if args.nu is not None and not lab:
        raise SceneError("calibrate: --nu is a target of the quasi-static tests: give it with "
                         "--ucs and --tensile")
    if lab:
        return cmd_calibrate_tests(args)
    for name in ("E", "strength", "first_break_strain"):
        value = getattr(args, name)
        if value is not None and not value > 0:
            raise SceneError(f"--{name.replace('_', '-')} {value}: must be > 0")
    groups = start_groups(args)
    world = groups.world
    targets = {"E": args.E, "strength": args.strength,
               "first_break_strain": args.first_break_strain}
    seeds = ensemble.seeds(args.params, args.members)
    prepared = stages.prepare_members(groups, args.params, seeds, args.out)

    def crush_ensemble(mu, params):
        label = f"limits_x{mu:.6g}"
        results = crush.crush_members(groups, prepared, seeds, {label: params}, args.out)
        return groups.share(results)[label]

    (mu, observations, lam), evaluated = calibration.crush_search(crush_ensemble, args.params,
                                                                  targets, args.iterations)
    calibrated = scn.merge(calibration.scaled(args.params, lam, mu, mu, loading="crush"), {})
    stats = calibration.scaled_statistics(observations, lam, crush.OBSERVABLES)
    world.say(f"calibrate: lambda = {lam:.5g}, mu = {mu:.5g}: k = {calibrated['material']['k']:.5g}"
              f" N/m^3, tension/compression limits {calibrated['material']['tension']:.4g} / "
              f"{calibrated['material']['compression']:.4g} m")
    fresh = [args.params["pack"]["seed"] + args.members]
    check = crush.run_members(groups, calibrated, fresh, {"check": calibrated},
                              args.out / "check")
    if not world.root:
        return
    values = check["check"][0]["values"]
    verdicts = calibration.crush_verdicts(targets, stats, values)
    for name, verdict in verdicts.items():
        s = stats[calibration.CRUSH_TARGETS[name]]
        got, value = verdict["check_run"], verdict["target"]
        world.say(f"calibrate: {name} target {value:.4g}, ensemble {s['mean']:.4g} +- "
                  f"{s['std']:.2g} (95 % for one more pack {s['pi'][0]:.4g} .. {s['pi'][1]:.4g}),"
                  f" check run on seed {fresh[0]}: "
                  + ("no value" if got is None else f"{got:.4g}")
                  + ("" if verdict["check_in_interval"] else "  OUTSIDE"))
    header = (f"bondgran calibrate --E {args.E} --strength {args.strength}"
              + (f" --first-break-strain {args.first_break_strain}"
                 if args.first_break_strain is not None else "")
              + f"\nlambda = {lam:.8g} (k, kc, kw, crush.accel; crush.dt / sqrt), "
                f"mu = {mu:.8g} (tension, compression)")
    write_text(args.out / "calibrated.toml", scn.to_toml(calibrated, header))
    write_json(args.out / "calibration.json", st.jsonable({
        "parameters": args.params, "calibrated_parameters": calibrated, "targets": targets,
        "lambda": lam, "mu": mu, "members": args.members,
        "search": [{"mu": m, **{name: st.statistics([o["values"][name] for o in obs])
                                for name in calibration.CRUSH_TARGETS.values()}}
                   for m, obs in evaluated],
        "calibrated_statistics": stats, "check_seed": fresh[0],
        "check": {"values": values}, "verdicts": verdicts}))
    world.say(f"calibrate: calibrated.toml (use with --config) and calibration.json in {args.out}")


def register_reach(commands):
    where = lammps_command(
        commands, "reach", help="what the model can reach: UCS / tensile strength and "
                                "Poisson's ratio over bonds per sphere and tension / "
                                "compression limit ratios",
        description="The uniaxial compression and direct tension tests on --members packs for "
                    "each --bonds-per-sphere target of the bond rule and each tension / "
                    "compression --limit-ratios (their geometric mean kept at the scene's): "
                    "UCS / T (pack by pack), Poisson's ratio, E and the strengths of every "
                    "cell, so that a user knows before calibrating whether a target ratio is "
                    "reachable. Writes reach.json, reach.csv and reach.png "
                    "(doc/calibration.md).")
    add_member_arguments(where, count=2)
    where.add_argument("--bonds-per-sphere", type=float, nargs="+", default=[5, 6, 7, 8, 9],
                       metavar="B", help="bond rule targets (default 5 6 7 8 9)")
    where.add_argument("--limit-ratios", type=float, nargs="+", default=[0.25, 0.5, 1, 2, 4],
                       metavar="R", help="tension / compression limit ratios (default 0.25 0.5 "
                                         "1 2 4)")
    where.add_argument("--out", type=Path, default=Path("results/reach"),
                       help="output folder (default results/reach)")
    where.set_defaults(func=cmd_reach)


def cmd_reach(args):
    if min(args.bonds_per_sphere) <= 0 or min(args.limit_ratios) <= 0:
        raise SystemExit("reach: --bonds-per-sphere and --limit-ratios must be > 0")
    began = time.perf_counter()
    groups = start_groups(args)
    world = groups.world
    seeds = ensemble.seeds(args.params, args.members)
    world.say(f"reach: {len(args.bonds_per_sphere)} x {len(args.limit_ratios)} cells, "
              f"{args.members} packs each (seeds {seeds[0]}..{seeds[-1]}), uniaxial and tension "
              "tests")
    rows = reach.reach(
        lambda params, folder: stages.prepare_members(groups, params, seeds, folder),
        lambda prepared, params, label, folder: ensembles.run_tests(
            TESTS, groups, prepared, seeds, params, label, folder),
        args.params, args.bonds_per_sphere, args.limit_ratios, args.out, world.say)
    if not world.root:
        return
    write_rows(args.out / "reach.csv", rows)
    ratios = [r["ucs_over_tensile_mean"] for r in rows]
    write_json(args.out / "reach.json", st.jsonable({
        "parameters": args.params, "members": args.members, "ranks": world.size,
        "bonds_per_sphere": args.bonds_per_sphere, "limit_ratios": args.limit_ratios,
        "rows": rows, "ucs_over_tensile_range": [min(ratios), max(ratios)],
        "wall_time_s": time.perf_counter() - began}))
    from ..figures import studies as study_plots
    study_plots.reach(rows, args.bonds_per_sphere, args.limit_ratios, args.out / "reach.png")
    world.say(f"reach: UCS / tensile strength from {min(ratios):.3g} to {max(ratios):.3g} over "
              f"these cells; reach.json, reach.csv and {figstyle.name('reach')} in {args.out}")


def say_reach(world, reached, params, wanted, path):
    """Whether the target UCS / T lies within what the map reached at the scene's bonds per
    sphere (the map's nearest row: the calibration moves the limits only) and anywhere on it."""
    bps = params["bond"]["bonds_per_sphere"]
    nearest = min({r["bonds_per_sphere"] for r in reached["rows"]}, key=lambda b: abs(b - bps))
    row = [r["ucs_over_tensile_mean"] for r in reached["rows"] if r["bonds_per_sphere"] == nearest]
    low, high = min(row), max(row)
    anywhere = reached["ucs_over_tensile_range"]
    inside = low <= wanted <= high
    world.say(f"calibrate: target UCS / T = {wanted:.3g}; at {nearest:g} bonds per sphere (the "
              f"map's nearest to bond.bonds_per_sphere = {bps:g}) the model reached {low:.3g} "
              f".. {high:.3g}, anywhere on the map {anywhere[0]:.3g} .. {anywhere[1]:.3g} "
              f"({path}): " + ("within it" if inside else
                               "OUTSIDE it: the search moves the limits only and will come as "
                               "close as they allow" + (", not to the target; another "
                                                        "bond.bonds_per_sphere reaches it"
                                                        if anywhere[0] <= wanted <= anywhere[1]
                                                        else ", not to the target")))
    return inside


def cmd_calibrate_tests(args):
    """calibrate --E --ucs --tensile: the limits and stiffness for the targets on the
    quasi-static tests, a check on a fresh pack."""
    targets = {"E": args.E, "ucs": args.ucs, "tensile": args.tensile}
    for name, value in targets.items():
        if not value > 0:
            raise SceneError(f"calibrate: --{name} {value}: must be > 0")
    if args.nu is not None:
        if not -1.0 < args.nu < 0.5:
            raise SceneError(f"calibrate: --nu {args.nu}: an isotropic solid's Poisson's ratio "
                             "lies within (-1, 0.5)")
        targets.update(nu=args.nu, search_nu=args.params["material"]["model"] == "parallel")
    groups = start_groups(args)
    world = groups.world
    if args.reach is not None:
        say_reach(world, json.loads(Path(args.reach).read_text()), args.params,
                  args.ucs / args.tensile, args.reach)
    seeds = ensemble.seeds(args.params, args.members)
    world.say(f"calibrate: up to {args.iterations} ensembles of {args.members} packs (a uniaxial "
              "and a tension test each), then a check on a fresh pack; each ensemble's line "
              "reads it at the scene's stiffness, before the factor lambda that meets the E "
              "target scales every stress at the end")
    prepared = stages.prepare_members(groups, args.params, seeds, args.out)

    def evaluate(mu_t, mu_c, mu_s=1.0):
        label = f"limits_t{mu_t:.4g}_c{mu_c:.4g}" + (f"_s{mu_s:.4g}" if mu_s != 1.0 else "")
        stats = calibration.tests_summary(ensembles.run_tests(
            TESTS, groups, prepared, seeds,
            calibration.scaled(args.params, mu_t=mu_t, mu_c=mu_c, mu_s=mu_s), label, args.out))
        world.say(f"calibrate: mu_t {mu_t:.4g}, mu_c {mu_c:.4g}"
                  + (f", mu_s {mu_s:.4g}" if calibration.searches_nu(targets) else "") + ": E "
                  f"{stats['youngs_modulus_tangent_pa']['mean']:.4g} Pa, nu "
                  f"{stats['poisson_ratio_tangent']['mean']:.3g}, UCS "
                  f"{stats['ucs_pa']['mean']:.4g} Pa, T {stats['tensile_strength_pa']['mean']:.4g}"
                  f" Pa, UCS/T {stats['ucs_over_tensile']['mean']:.3g}")
        return stats

    done, best = calibration.tests_search(evaluate, targets, args.iterations)
    (mu_t, mu_c, mu_s), stats, lam = done[best]
    calibrated = scn.merge(calibration.scaled(args.params, lam, mu_t, mu_c, mu_s=mu_s), {})
    t_key, c_key = model.limit_keys(calibrated["material"])
    world.say(f"calibrate: lambda = {lam:.5g}, mu_t = {mu_t:.5g}, mu_c = {mu_c:.5g}"
              + (f", mu_s = {mu_s:.5g}" if calibration.searches_nu(targets) else "") + ": k = "
              f"{calibrated['material']['k']:.5g} N/m^3, {t_key} "
              f"{calibrated['material'][t_key]:.4g} {scn.si_unit('material', t_key)}, {c_key} "
              f"{calibrated['material'][c_key]:.4g} {scn.si_unit('material', c_key)}"
              + (f", stiffness_ratio {calibrated['material']['stiffness_ratio']:.4g}"
                 if calibration.searches_nu(targets) else ""))
    ratio = calibration.ratio_reached(done, targets)
    if not ratio["reached"]:
        world.say(f"calibrate: the target UCS / T = {ratio['target']:.3g} is NOT reached: the "
                  f"closest of the {len(done)} ensembles gives {ratio['closest']:.3g} +- "
                  f"{ratio['closest_std']:.2g}, so E, UCS and T cannot all be met by this model "
                  "at these settings (bonds per sphere, break law; './bondgran reach' maps what "
                  "it reaches, doc/calibration.md)")
    fresh = [args.params["pack"]["seed"] + args.members]
    check_prepared = stages.prepare_members(groups, calibrated, fresh, args.out / "check")
    check = calibration.tests_summary(ensembles.run_tests(
        TESTS, groups, check_prepared, fresh, calibrated, "check", args.out / "check"))
    if not world.root:
        return
    world.say(f"calibrate: the chosen ensemble: {calibration.tests_verdict(stats)}; the check "
              f"run: {calibration.tests_verdict(check)}")
    verdicts = {}
    for name, (_, observable) in calibration.TEST_TARGETS.items():
        if targets.get(name) is None:
            continue
        factor = 1.0 if name == "nu" else lam        # a ratio does not scale with lambda
        s = stats[observable]
        mean, std = s["mean"] * factor, s["std"] * factor
        pi = [v * factor for v in s["pi"]]
        got = check[observable]["mean"]
        verdicts[name] = calibration.verdict(targets[name], mean, std, pi, got)
        unit = "" if name == "nu" else " Pa"
        world.say(f"calibrate: {name} target {targets[name]:.4g}{unit}: "
                  + ("MET" if verdicts[name]["target_in_interval"] else "NOT MET")
                  + f", ensemble {mean:.4g} +- {std:.2g}{unit} (95 % for one more pack "
                  f"{pi[0]:.4g} .. {pi[1]:.4g}), check run on seed {fresh[0]}: {got:.4g}{unit}"
                  + ("" if verdicts[name]["check_in_interval"] else "  OUTSIDE")
                  + ("" if name != "nu" or targets["search_nu"] else
                     " (not calibrated: the central model has no lever for nu; the parallel "
                     "model's k_s / k_n is one)"))
    header = (f"bondgran calibrate --E {args.E} --ucs {args.ucs} --tensile {args.tensile}"
              + (f" --nu {args.nu}" if args.nu is not None else "")
              + (f" --config {args.config}" if args.config else "")
              + f" --members {args.members}\n"
              f"lambda = {lam:.8g} (k, kc, kw; the tests' rates x sqrt), mu_t = {mu_t:.8g}, "
              f"mu_c = {mu_c:.8g}" + (f", mu_s = {mu_s:.8g} (k_s / k_n)" if mu_s != 1.0 else ""))
    write_text(args.out / "calibrated.toml", scn.to_toml(calibrated, header))
    write_json(args.out / "calibration.json", st.jsonable({
        "parameters": args.params, "calibrated_parameters": calibrated, "targets": targets,
        "lambda": lam, "mu_tension": mu_t, "mu_compression": mu_c, "mu_shear_stiffness": mu_s,
        "members": args.members,
        "search": [{"mu_tension": a, "mu_compression": b, "mu_shear_stiffness": c, "lambda": l,
                    **s} for (a, b, c), s, l in done],
        "check_seed": fresh[0], "check": check, "verdicts": verdicts,
        "ucs_over_tensile": ratio}))
    world.say(f"calibrate: calibrated.toml (use with --config) and calibration.json in {args.out}")


def _register_compare(commands):
    cmp = commands.add_parser(
        "compare", help="variants of a material side by side: UCS / T, nu, the strain at the "
                        "peak, UCS and T from their ucs and tension folders",
        description="Each FOLDER holds a variant's uniaxial test (ucs.json, in it or in its ucs/ "
                    "folder) and its direct tension test run with --ucs on the same packs "
                    "(tension.json, in it or in tension/), e.g. './bondgran ucs --members 3 "
                    "--set bond.grain_size=0.01 --out V/ucs' then './bondgran tension --members "
                    "3 --set bond.grain_size=0.01 --ucs V/ucs/ucs.json --out V/tension'. One row "
                    "per folder, labelled by the parameters in which it differs from the first "
                    "folder's: UCS / T pack by pack, Poisson's ratio, E, UCS, T and the strain "
                    "at the peak with their 95 % intervals, and whether every test was "
                    "quasi-static and valid. Writes compare.csv, compare.json and compare.png "
                    "(the figure of doc/model.md's map of what sets UCS / T).")
    cmp.add_argument("folders", type=Path, nargs="+", metavar="FOLDER",
                     help="variant folders; the first is the reference")
    cmp.add_argument("--labels", nargs="+", metavar="LABEL",
                     help="one label per folder instead of their differing parameters")
    cmp.add_argument("--out", type=Path, default=Path("results/compare"),
                     help="output folder (default results/compare)")
    cmp.set_defaults(func=cmd_compare)


def cmd_compare(args):
    try:
        rows = compare.compare(args.folders, args.labels)
    except compare.CompareError as exc:
        raise SystemExit(f"compare: {exc}") from None
    output_folder(args.out)
    write_rows(args.out / "compare.csv", rows)
    write_json(args.out / "compare.json", {"rows": rows})
    from ..figures import studies as study_plots
    study_plots.compare(rows, args.out / "compare.png")
    for r in rows:
        interval = "" if r["ucs_over_tensile_lo"] is None else \
            f" ({r['ucs_over_tensile_lo']:.3g} .. {r['ucs_over_tensile_hi']:.3g})"
        flags = "" if r["quasi_static"] and r["valid"] else " [" + ", ".join(
            w for w, ok in (("NOT every test quasi-static", r["quasi_static"]),
                            ("NOT every reading valid", r["valid"])) if not ok) + "]"
        print(f"compare: {r['label']}: UCS / T {r['ucs_over_tensile_mean']:.3g}{interval}, nu "
              f"{r['poisson_ratio_tangent_mean']:.3g}, strain at the peak "
              f"{r['strain_at_peak_mean']:.3g}{flags}")
    print(f"compare: compare.csv, compare.json and {figstyle.name('compare')} in {args.out}")
