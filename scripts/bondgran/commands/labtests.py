"""tension, brazilian, triaxial: the other laboratory tests users calibrate on, beside ucs:
direct tension (tensile strength, E in tension, where the sample broke), the Brazilian disc
(BTS, the crack pattern, the centre's stress against the elastic solution) and confined
compression at several confining stresses (peaks, E, nu, the Mohr-Coulomb envelope), on an
ensemble of packs with 95 % intervals, or on a pack of one's own."""

import json
import time
from pathlib import Path

from ..analyses import statistics as st
from ..figures import style as figstyle
from ..labtests import base as labtest, brazilian, ensembles, pace, tension, triaxial
from ..pipeline import ensemble
from .common import add_member_arguments, add_own_pack_arguments, lammps_command, \
    start_groups, start_own_pack


def register(commands):
    pull = lammps_command(
        commands, "tension", help="direct tension to past the peak: tensile strength, E in "
                                  "tension, where it broke, with 95 %% intervals over packs",
        description="The spheres within tension.grip x the height of each end are rigid grips "
                    "(no lateral motion, as glued end caps) that move apart at the strain rate "
                    "tension.rate after a smooth ramp; the gauge between them moves freely with "
                    "local damping (ucs.damping), until the stress has fallen below "
                    "tension.stop_fraction of its peak. Tensile strength = the peak pull / "
                    "cross-section; E and Poisson's ratio from the gauge's own best-fit strain "
                    "at 50 % of the peak; the failure plane is where the largest share of the "
                    "crossing bonds broke (flagged when it lies at a grip). Writes tension.json, "
                    "members.csv, tension.png and each test's folder. See doc/tension.md.")
    add_member_arguments(pull)
    add_own_pack_arguments(pull)
    pull.add_argument("--ucs", type=Path, metavar="UCS_JSON",
                      help="ucs.json of './bondgran ucs' on the same packs (the same pack.seed "
                           "and --members): UCS / tensile strength pack by pack, with its 95 %% "
                           "interval, in the report")
    pull.add_argument("--out", type=Path, default=Path("results/tension"),
                      help="output folder (default results/tension)")
    pull.set_defaults(func=cmd_tension)

    disc = lammps_command(
        commands, "brazilian", help="the Brazilian disc test: BTS, the crack pattern and the "
                                    "centre's stress against the elastic solution, with 95 %% "
                                    "intervals over discs",
        description="A disc of diameter brazilian.diameter and thickness "
                    "brazilian.thickness_ratio x D, packed by the project's packer in a "
                    "cylinder with the scene's size law and solid fraction, bonded by the gap "
                    "rule, stands on its rim between two flat platens that move in at the "
                    "strain rate brazilian.rate (ucs.* ramp and damping) until the load has "
                    "fallen below brazilian.stop_fraction of its peak. BTS = 2 F_peak / (pi D "
                    "t); the mean stress of the spheres in a central cylinder against the "
                    "elastic solution before the first break. Writes brazilian.json, "
                    "members.csv, brazilian.png and each test's folder. See doc/brazilian.md.")
    add_member_arguments(disc)
    add_own_pack_arguments(disc)
    disc.add_argument("--out", type=Path, default=Path("results/brazilian"),
                      help="output folder (default results/brazilian)")
    disc.set_defaults(func=cmd_brazilian)

    cell = lammps_command(
        commands, "triaxial", help="confined compression at several confining stresses: "
                                   "peaks, E, nu and the Mohr-Coulomb envelope with 95 %% "
                                   "intervals over packs",
        description="Six servo walls consolidate the sample to the confining stress sigma3; "
                    "then the axial platens move in at ucs.rate while the four lateral walls "
                    "go on holding sigma3 (servo: triaxial.relax, triaxial.servo_speed), until "
                    "the deviator has fallen below triaxial.stop_fraction of its peak or the "
                    "strain reaches triaxial.final_strain. Each test reports how closely the "
                    "lateral stress held sigma3; the peaks at the confinements give the "
                    "strength envelope sigma1 = sigma_c + m sigma3, i.e. the cohesion and "
                    "friction angle, for each pack and over packs. Writes triaxial.json, "
                    "members.csv, triaxial.png and each test's folder. See doc/triaxial.md.")
    add_member_arguments(cell)
    add_own_pack_arguments(cell)
    cell.add_argument("--sigma3", type=float, nargs="+", default=list(triaxial.CONFINEMENTS),
                      metavar="PA", help="confining stresses [Pa], at least two for the "
                                         "envelope (default "
                                         + " ".join(f"{s:g}" for s in triaxial.CONFINEMENTS)
                                         + ")")
    cell.add_argument("--out", type=Path, default=Path("results/triaxial"),
                      help="output folder (default results/triaxial)")
    cell.set_defaults(func=cmd_triaxial)


def _own_pack(args, test):
    """The test of --pack (bonded by the gap rule) in --out/test: (runner, [its observation] on
    rank 0, else None), and the report's extra keys."""
    runner, out = start_own_pack(args)
    data, d0 = ensembles.bond_pack(runner, args.params, args.pack, args.unit, out)
    observations = ensembles.test_pack(test, runner, args.params, data, d0, out / "test")
    return runner, observations if runner.root else None, \
        {"pack": str(args.pack), "ranks": runner.size}


def _ensemble_extra(groups, args):
    return {"ranks": groups.world.size, "groups": groups.count,
            "ranks_per_member": args.ranks_per_member}


def cmd_tension(args):
    began = time.perf_counter()
    if args.pack is not None:
        world, observations, extra = _own_pack(args, tension.TEST)
    else:
        groups = start_groups(args)
        world = groups.world
        seeds = ensemble.seeds(args.params, args.members)
        world.say(f"tension: {args.members} packs (seeds {seeds[0]}..{seeds[-1]}), "
                  f"{pace.describe(args.params, 'tension')}, grips of "
                  f"{args.params['tension']['grip']:g} x the height, on {groups.count} "
                  "group(s)")
        results = ensembles.run_members(tension.TEST, groups, args.params, seeds,
                                        {"tension": args.params}, args.out)
        observations = results["tension"] if results else None
        extra = _ensemble_extra(groups, args)
    if observations is None:
        return
    extra["wall_time_s"] = time.perf_counter() - began
    if args.ucs is not None:
        extra["ucs_over_tensile"] = ucs_over_tensile(args.ucs, observations)
    report = labtest.write_report(tension.TEST, args.out, args.params, observations, extra,
                                  "strain_at_peak")
    from ..figures import studies as study_plots     # matplotlib: loaded only to draw
    study_plots.loading(observations, report, "tensile_strength_pa", "tensile strength",
                        "tensile", args.out / "tension.png")
    labtest.say_properties(world, tension.TEST, report)
    if args.ucs is not None:
        r = report["ucs_over_tensile"]
        world.say(f"tension: UCS / tensile strength, pack by pack ({r['n']} packs of {args.ucs}):"
                  f" {r['mean']:.3g} +- {r['std']:.2g} (95 % of the mean {r['ci'][0]:.3g} .. "
                  f"{r['ci'][1]:.3g})")
    at_grip = sum(not o["values"]["broke_in_gauge"] for o in observations)
    world.say("tension: " + ("every test quasi-static" if report["all_quasi_static"] else
                             "NOT every test was quasi-static (members.csv: "
                             "unbalanced_loading_p95): slow the loading (tension.rate)")
              + ("" if report["all_real_peaks"] else "; NOT every test reached a peak before "
                 "tension.final_strain")
              + (f"; {at_grip} of {len(observations)} broke at a grip (their strength is the "
                 "sample's with its grips: a lower bound)" if at_grip else
                 "; every sample broke in its gauge"))
    world.say(f"tension: tension.json, members.csv and {figstyle.name('tension')} in "
              f"{args.out}")


def cmd_triaxial(args):
    began = time.perf_counter()
    confinements = sorted(set(args.sigma3))
    if len(confinements) < 2 or min(confinements) <= 0:
        raise SystemExit("triaxial: --sigma3 needs at least two different confining stresses, "
                         f"each > 0 (got {' '.join(f'{s:g}' for s in args.sigma3)})")
    variants, sigma3 = triaxial.variants(args.params, confinements)
    if args.pack is not None:
        world, out = start_own_pack(args)
        data, d0 = ensembles.bond_pack(world, args.params, args.pack, args.unit, out)
        found = {name: ensembles.test_pack(triaxial.TEST, world, args.params, data, d0,
                                           out / name, sigma3[name]) for name in variants}
        extra = {"pack": str(args.pack), "ranks": world.size}
        results = triaxial.by_confinement(found, confinements) if world.root else None
    else:
        groups = start_groups(args)
        world = groups.world
        seeds = ensemble.seeds(args.params, args.members)
        world.say(f"triaxial: {args.members} packs (seeds {seeds[0]}..{seeds[-1]}) at sigma3 = "
                  + ", ".join(f"{s:g}" for s in confinements) + " Pa, axial "
                  f"{pace.describe(args.params, 'triaxial')}, on {groups.count} group(s)")
        found = ensembles.run_members(triaxial.TEST, groups, args.params, seeds, variants,
                                      args.out, sigma3)
        results = None if found is None else triaxial.by_confinement(found, confinements)
        extra = _ensemble_extra(groups, args)
    if results is None:
        return
    extra["wall_time_s"] = time.perf_counter() - began
    report = triaxial.write_report(args.out, args.params, results, extra)
    from ..figures import studies as study_plots     # matplotlib: loaded only to draw
    study_plots.triaxial(results, triaxial.properties(results), report["envelope_pooled"],
                         args.out / "triaxial.png")
    for s in confinements:
        stats = report["by_confinement"][f"{s:g}"]["statistics"]
        world.say(f"triaxial: sigma3 {s:g} Pa: " + ", ".join(
            f"{meaning.split(' [')[0]} {stats[name]['mean']:.4g}"
            + (f" ({stats[name]['ci'][0]:.4g} .. {stats[name]['ci'][1]:.4g})"
               if stats[name]["ci"] else "")
            for name, meaning in triaxial.OBSERVABLES.items()
            if name in ("sigma1_peak_pa", "youngs_modulus_tangent_pa", "poisson_ratio_tangent")))
    for name, meaning in triaxial.ENVELOPE.items():
        s = report["envelope"][name]
        if s["mean"] is None:
            world.say(f"triaxial: {meaning}: none (the peaks grow slower than sigma3)")
            continue
        world.say(f"triaxial: {meaning}: {s['mean']:.4g}"
                  + (f" (95 % of the mean {s['ci'][0]:.4g} .. {s['ci'][1]:.4g})" if s["ci"]
                     else ""))
    world.say("triaxial: " + ("the lateral stress held sigma3 within 2 % up to every peak"
                              if report["all_lateral_held"] else
                              "the lateral stress missed sigma3 by more than 2 % before a "
                              "peak (members.csv: lateral_miss_to_peak): raise "
                              "triaxial.servo_speed or slow the loading (ucs.rate)")
              + ("; every test quasi-static" if report["all_quasi_static"] else
                 "; NOT every test was quasi-static"))
    for problem in labtest.invalid_readings(report):
        world.say(f"triaxial: NOT valid: {problem}")
    world.say(f"triaxial: triaxial.json, members.csv and {figstyle.name('triaxial')} in "
              f"{args.out}")


def cmd_brazilian(args):
    began = time.perf_counter()
    if args.pack is not None:
        world, observations, extra = _own_pack(args, brazilian.TEST)
    else:
        params = brazilian.disc_params(args.params)
        groups = start_groups(args)
        world = groups.world
        seeds = ensemble.seeds(params, args.members)
        pk = params["pack"]
        world.say(f"brazilian: {args.members} discs (seeds {seeds[0]}..{seeds[-1]}) of diameter "
                  f"{pk['side']:g} m and thickness {pk['thickness']:g} m, {pk['N']} spheres "
                  f"each, {pace.describe(params, 'brazilian')}, on {groups.count} "
                  "group(s)")
        results = ensembles.run_members(brazilian.TEST, groups, params, seeds,
                                        {"brazilian": params}, args.out)
        observations = results["brazilian"] if results else None
        extra = _ensemble_extra(groups, args)
        args.params = params
    if observations is None:
        return
    extra["wall_time_s"] = time.perf_counter() - began
    report = labtest.write_report(brazilian.TEST, args.out, args.params, observations, extra,
                                  "platen_strain_at_peak")
    from ..figures import studies as study_plots     # matplotlib: loaded only to draw
    study_plots.brazilian(observations, report, args.out / "brazilian.png")
    labtest.say_properties(world, brazilian.TEST, report)
    world.say("brazilian: " + ("every test quasi-static" if report["all_quasi_static"] else
                               "NOT every test was quasi-static (members.csv: "
                               "unbalanced_loading_p95): slow the loading (brazilian.rate)")
              + ("" if report["all_real_peaks"] else "; NOT every test reached a peak before "
                 "brazilian.final_strain")
              + ("; every disc split from its centre" if report["all_split_from_centre"] else
                 f"; {sum(not o['values']['split_from_centre'] for o in observations)} of "
                 f"{len(observations)} discs began to crack away from the centre (under the "
                 "platens): BTS = 2F/(pi D t) assumes a central split, so it is then not the "
                 "material's splitting tensile strength"))
    world.say(f"brazilian: brazilian.json, members.csv and {figstyle.name('brazilian')} in "
              f"{args.out}")


def ucs_over_tensile(ucs_report, observations):
    """UCS / tensile strength of each pack both tests ran on (matched by seed), and their
    statistics."""
    ucs = {m["seed"]: m["ucs_pa"] for m in json.loads(Path(ucs_report).read_text())["members"]}
    ratios = [ucs[o["seed"]] / o["values"]["tensile_strength_pa"] for o in observations
              if o["seed"] in ucs]
    if len(ratios) < 2:
        raise SystemExit(f"tension --ucs {ucs_report}: {len(ratios)} of its packs are this "
                         "ensemble's (the same pack.seed and --members give the same packs)")
    return st.statistics(ratios)
