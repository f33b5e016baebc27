"""ensemble, loading-rate, size-effect, calibrate: the crush on an ensemble of packs, its
variants compared pack by pack, and the calibration of the model's parameters to targets."""

import time
from pathlib import Path

from .. import calibrate, crush, members, scene as scn, stages, statistics as st, studies
from ..results import write_json, write_rows, write_text
from .common import add_member_arguments, lammps_command, start_groups


def register(commands):
    _register_ensemble(commands)
    _register_studies(commands)
    _register_calibrate(commands)


def _register_ensemble(commands):
    ens = lammps_command(
        commands, "ensemble", help="K packs that differ only by seed, the crush scene on each: "
                                   "statistics and mean curves",
        description="Packs with seeds pack.seed .. pack.seed + K - 1, bonded and crushed with "
                    "the same parameters; the mean, standard deviation and 95 % intervals "
                    "(t distribution: of the mean, and for one more pack) of E, peak stress, "
                    "first break, fragments, intact bonds, kinetic/elastic energy; the mean "
                    "stress, intact-bond and fragment curves against strain with their bands. "
                    "Writes ensemble.json, members.csv, ensemble.png and each member's run "
                    "folders (LAMMPS logs, no screen output). With --np N the members are "
                    "shared out over N/R groups of R ranks.")
    add_member_arguments(ens)
    ens.add_argument("--out", type=Path, default=Path("results/ensemble"),
                     help="output folder (default results/ensemble)")
    ens.set_defaults(func=cmd_ensemble)



def cmd_ensemble(args):
    groups = start_groups(args)
    world = groups.world
    seeds = members.seeds(args.params, args.members)
    world.say(f"ensemble: {args.members} packs (seeds {seeds[0]}..{seeds[-1]}) on "
              f"{groups.count} group(s) of {args.ranks_per_member} rank(s)")
    began = time.perf_counter()
    results = crush.run_members(groups, args.params, seeds, {"crush": args.params}, args.out)
    if not world.root:
        return
    wall = time.perf_counter() - began
    report = crush.write_ensemble(args.out, args.params, results["crush"],
                            {"ranks": world.size, "groups": groups.count,
                             "ranks_per_member": args.ranks_per_member, "wall_time_s": wall})
    for name in crush.OBSERVABLES:
        s = report["statistics"][name]
        if s["ci"] is not None:
            world.say(f"{name}: {s['mean']:.4g} +- {s['std']:.2g} (95 % of the mean "
                      f"{s['ci'][0]:.4g} .. {s['ci'][1]:.4g}, n = {s['n']})")
    world.say(f"ensemble: {args.members} members in {wall:.1f} s; ensemble.json, members.csv "
              f"and ensemble.png in {args.out}")



def _register_studies(commands):
    rate = lammps_command(
        commands, "loading-rate", help="is the crush quasi-static? the platen acceleration "
                                       "a, a/2, a/4 on an ensemble",
        description="The crush scene on --members packs at the platen acceleration a, a/2 and "
                    "a/4, each run with steps / sqrt(factor) so that the platens reach the "
                    "same strain; each observable's ensemble mean and the mean curves against "
                    "those of a/4, in units of the pack-to-pack standard deviation, and the "
                    "kinetic / elastic energy ratio before and after the first break. Writes "
                    "loading_rate.json/.csv/.png.")
    add_member_arguments(rate)
    rate.add_argument("--out", type=Path, default=Path("results/loading_rate"),
                      help="output folder (default results/loading_rate)")
    rate.set_defaults(func=cmd_loading_rate)

    size = lammps_command(
        commands, "size-effect", help="E and peak stress of ensembles of 3.3k, 33k and 100k "
                                      "spheres",
        description="An ensemble of --members packs for each --sizes N: the cube side and the "
                    "bond target scaled with N^(1/3) and N (same porosity, bonds per sphere), "
                    "the platens at a L0/L for steps L/L0 (the same strain at the same platen "
                    "speed). Writes size_effect.json/.csv/.png.")
    add_member_arguments(size)
    size.add_argument("--sizes", type=int, nargs="+", default=list(studies.SIZES), metavar="N",
                      help=f"sphere counts (default {' '.join(map(str, studies.SIZES))})")
    size.add_argument("--out", type=Path, default=Path("results/size_effect"),
                      help="output folder (default results/size_effect)")
    size.set_defaults(func=cmd_size_effect)


def cmd_loading_rate(args):
    groups = start_groups(args)
    variants = studies.rate_variants(args.params)
    slowest = min(variants, key=lambda label: variants[label]["crush"]["accel"])
    comparison = crush.run_ladder(groups, args.params, args.members, variants, slowest, args.out,
                                  "loading_rate", "platen acceleration against the slowest",
                                  sweep=lambda p: p["crush"]["accel"])
    if comparison is None:
        return
    for label, v in comparison["variants"].items():
        e = v["observables"]
        worst = max((abs(x["error_sigma"]), name) for name, x in e.items()
                    if name in crush.OBSERVABLES and x["error_sigma"] is not None)
        loading, breaking = (e[f"kinetic_over_elastic_{part}"]["mean"]
                             for part in ("loading", "breaking"))
        groups.world.say(
            f"loading-rate {label}: kinetic/elastic {loading:.3g} before the first break, "
            + ("no break" if breaking is None else f"{breaking:.3g} after") + "; "
            f"largest change {worst[0]:.3g} sigma ({worst[1]}), stress curve "
            f"{v['curves']['stress_pa']['change_sigma']:.3g} sigma")
    groups.world.say(f"loading-rate: loading_rate.json/.csv/.png in {args.out}")


def cmd_size_effect(args):
    groups = start_groups(args)

    def say(label, p):
        groups.world.say(f"size-effect: {p['pack']['N']} spheres in a {p['pack']['side']:.4g} m "
                         f"cube, {p['crush']['steps']} steps at a = {p['crush']['accel']:.4g} "
                         "m/s^2")

    scenes = {f"N{n}": studies.size_params(args.params, n) for n in args.sizes}
    found = crush.run_ensembles(groups, scenes, args.members, args.out, say)
    if found is None:
        return
    from .. import study_plots     # matplotlib: loaded only to draw
    rows = studies.size_rows(found)
    write_rows(args.out / "size_effect.csv", rows)
    write_json(args.out / "size_effect.json", st.jsonable({
        "parameters": args.params, "ranks": groups.world.size, "groups": groups.count,
        "sizes": rows,
        "members": {str(p["pack"]["N"]): {"parameters": p, "rows": crush.member_rows(obs)}
                    for p, obs, _ in found.values()}}))
    study_plots.size_effect({p["pack"]["N"]: st.summarise(obs) for p, obs, _ in found.values()},
                            args.out / "size_effect.png")
    for row in rows:
        groups.world.say(
            f"size-effect N = {row['spheres']}: E {row['youngs_modulus_pa_mean']:.4g} +- "
            f"{row['youngs_modulus_pa_std']:.2g} Pa, peak {row['peak_stress_pa_mean']:.4g} +- "
            f"{row['peak_stress_pa_std']:.2g} Pa, {row['wall_s']:.0f} s")
    groups.world.say(f"size-effect: size_effect.json/.csv/.png in {args.out}")

def _register_calibrate(commands):
    cal = lammps_command(
        commands, "calibrate", help="k, k_c, k_w and break limits for a target E and strength "
                                    "(or first-break strain), with a check run",
        description="Finds the stiffness factor lambda (k, k_c, k_w; the crush made "
                    "dynamically similar: accel x lambda, dt / sqrt(lambda)) and the limit "
                    "factor mu (both break limits) whose crush ensemble has the target E and "
                    "strength (the peak stress) or, with --first-break-strain, the target "
                    "strain at first break; writes the calibrated scene (calibrated.toml, for "
                    "--config) and calibration.json, then crushes one fresh pack (seed "
                    "pack.seed + K) with it and reports whether each target lies within the "
                    "ensemble's 95 % prediction interval for one more pack.")
    cal.add_argument("--E", type=float, required=True, metavar="PA",
                     help="target apparent Young's modulus [Pa] (StressStrain's default fit)")
    cal.add_argument("--strength", type=float, required=True, metavar="PA",
                     help="target peak nominal stress [Pa]")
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
    for name in ("E", "strength", "first_break_strain"):
        value = getattr(args, name)
        if value is not None and not value > 0:
            raise scn.SceneError(f"--{name.replace('_', '-')} {value}: must be > 0")
    groups = start_groups(args)
    world = groups.world
    targets = {"E": args.E, "strength": args.strength,
               "first_break_strain": args.first_break_strain}
    seeds = members.seeds(args.params, args.members)
    prepared = stages.prepare_members(groups, args.params, seeds, args.out)

    def crush_ensemble(label, params):
        results = crush.crush_members(groups, prepared, seeds, {label: params}, args.out)
        return groups.share(results)[label]

    search = calibrate.Search(crush_ensemble, args.params, targets)
    mu, observations, lam = calibrate.search_mu(search, args.iterations)
    calibrated = scn.merge(calibrate.scaled(args.params, lam, mu), {})
    stats = calibrate.scaled_statistics(observations, lam, crush.OBSERVABLES)
    world.say(f"calibrate: lambda = {lam:.5g}, mu = {mu:.5g}: k = {calibrated['material']['k']:.5g}"
              f" N/m^3, tension/compression limits {calibrated['material']['tension']:.4g} / "
              f"{calibrated['material']['compression']:.4g} m")
    fresh = [args.params["pack"]["seed"] + args.members]
    check = crush.run_members(groups, calibrated, fresh, {"check": calibrated},
                              args.out / "check")
    if not world.root:
        return
    values = check["check"][0]["values"]
    verdicts = calibrate.verdicts(targets, stats, values)
    for name, verdict in verdicts.items():
        s, got, value = stats[calibrate.TARGETS[name]], verdict["check_run"], verdict["target"]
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
                                for name in calibrate.TARGETS.values()}}
                   for m, obs in search.evaluated],
        "calibrated_statistics": stats, "check_seed": fresh[0],
        "check": {"values": values}, "verdicts": verdicts}))
    world.say(f"calibrate: calibrated.toml (use with --config) and calibration.json in {args.out}")
