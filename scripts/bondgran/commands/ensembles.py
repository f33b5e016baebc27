"""ensemble, loading-rate, size-effect: the crush on an ensemble of packs and its variants
compared pack by pack (its calibration: commands/calibration.py)."""

import time
from pathlib import Path

from ..analyses import statistics as st
from ..figures import style as figstyle
from ..formats.files import write_json, write_rows
from ..pipeline import ensemble
from ..studies import crush, variants
from .common import add_member_arguments, lammps_command, start_groups


def register(commands):
    _register_ensemble(commands)
    _register_studies(commands)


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
    seeds = ensemble.seeds(args.params, args.members)
    world.say(f"ensemble: {args.members} packs (seeds {seeds[0]}..{seeds[-1]}) on "
              f"{groups.count} group(s) of {args.ranks_per_member} rank(s)")
    began = time.perf_counter()
    results = crush.run_members(groups, args.params, seeds, {"crush": args.params}, args.out)
    if not world.root:
        return
    wall = time.perf_counter() - began
    observations = results["crush"]
    report = crush.write_ensemble(args.out, args.params, observations,
                                  {"ranks": world.size, "groups": groups.count,
                                   "ranks_per_member": args.ranks_per_member,
                                   "wall_time_s": wall})
    from ..figures import studies as study_plots     # matplotlib: loaded only to draw
    study_plots.ensemble(st.summarise(observations), observations, crush.CURVES,
                         crush.OBSERVABLES, args.out / "ensemble.png")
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
    size.add_argument("--sizes", type=int, nargs="+", default=list(variants.SIZES), metavar="N",
                      help=f"sphere counts (default {' '.join(map(str, variants.SIZES))})")
    size.add_argument("--out", type=Path, default=Path("results/size_effect"),
                      help="output folder (default results/size_effect)")
    size.set_defaults(func=cmd_size_effect)


def cmd_loading_rate(args):
    groups = start_groups(args)
    rates = variants.rate_variants(args.params)
    slowest = min(rates, key=lambda label: rates[label]["crush"]["accel"])
    meaning = "platen acceleration against the slowest"
    comparison = crush.run_ladder(groups, args.params, args.members, rates, slowest, args.out,
                                  "loading_rate", meaning, sweep=lambda p: p["crush"]["accel"])
    if comparison is None:
        return
    from ..figures import studies as study_plots     # matplotlib: loaded only to draw
    study_plots.ladder(comparison, f"loading_rate: {meaning}", crush.CURVES, crush.OBSERVABLES,
                       args.out / "loading_rate.png")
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
    groups.world.say(f"loading-rate: loading_rate.json/.csv, {figstyle.name('loading_rate')} in "
                     f"{args.out}")


def cmd_size_effect(args):
    groups = start_groups(args)

    def say(label, p):
        groups.world.say(f"size-effect: {p['pack']['N']} spheres in a {p['pack']['side']:.4g} m "
                         f"cube, {p['crush']['steps']} steps at a = {p['crush']['accel']:.4g} "
                         "m/s^2")

    scenes = {f"N{n}": variants.size_params(args.params, n) for n in args.sizes}
    found = crush.run_ensembles(groups, scenes, args.members, args.out, say)
    if found is None:
        return
    from ..figures import studies as study_plots     # matplotlib: loaded only to draw
    rows = crush.size_rows(found)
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
    groups.world.say(f"size-effect: size_effect.json/.csv, {figstyle.name('size_effect')} in "
                     f"{args.out}")
