"""bench: the benchmarks, every number measured in this run (configurations interleaved and
repeated, minima and medians, ratios paired); writes results/bench/bench.json and bench.md, and
its tables into doc/performance.md."""

import json
import os
import subprocess
from datetime import date
from pathlib import Path

from ..bench import frozen, record, users
from ..engine import ROOT
from ..formats import datafile
from ..formats.files import write_json, write_text
from ..pipeline import geometry as geo
from .common import add_scene_arguments, add_source_arguments, start_report


PARTS = ("styles", "builds", "sizes", "ranks", "endtoend", "crush", "ucs", "outputs")


def register(commands):
    parser = commands.add_parser("bench", help="benchmarks: styles vs built-ins, sizes x "
                                               "ranks, end to end, cost of each output",
                                description="Every number is measured in this run; "
                                            "configurations are interleaved and repeated, "
                                            "minima and medians are reported, ratios paired "
                                            "repeat by repeat. Writes bench.json and bench.md "
                                            "in --out and the tables into --record; parts not "
                                            "run keep their last results (end-to-end rows per "
                                            "size).")
    add_scene_arguments(parser)
    add_source_arguments(parser, "results/bench")
    parser.add_argument("--repeats", type=int, default=6,
                       help="runs per configuration (default 6)")
    parser.add_argument("--parts", nargs="+", default=["styles", "sizes", "outputs"],
                       choices=PARTS, help="what to measure (default: styles sizes outputs; "
                                           "builds: the pair-list builds alone, ours against "
                                           "LAMMPS's, at every size, ~10 min with 10^6 "
                                           "spheres; ranks: where the 2-rank time goes, "
                                           "the first --copies pack on 1 and 2 ranks against "
                                           "its half alone and twice at once, ~5 min; "
                                           "endtoend: ~15 min per repeat of a "
                                           "10^6-sphere size, 1 and 2 ranks; crush: the "
                                           "size-scaled crush end to end and its loop "
                                           "against the frozen step, ~2 min per repeat at "
                                           "10^5 spheres, ~25 min at 10^6; ucs: one "
                                           "uniaxial test end to end, ~10 min at 10^5 "
                                           "spheres on 2 ranks)")
    parser.add_argument("--copies", nargs="+", default=["5x3x2", "10x10x3"], metavar="NXxNYxNZ",
                       help="replications of the reference pack for the large sizes "
                            "(default 5x3x2 = 100k and 10x10x3 = 1M spheres)")
    parser.add_argument("--endtoend-sizes", nargs="+", type=int, default=[3334, 33340, 100020],
                       metavar="N", help="pack sizes of the end-to-end part, each on 1 and 2 "
                                         "ranks (default 3334 33340 100020; add 1000200)")
    parser.add_argument("--endtoend-repeats", type=int, default=3, metavar="K",
                       help="end-to-end runs per size and rank count (default 3)")
    parser.add_argument("--crush-sizes", nargs="+", type=int, default=[3334, 100020],
                        metavar="N", help="pack sizes of the crush part, each crushed on the "
                                          "size-scaled schedule (platens at a L0/L for steps "
                                          "L/L0) on 1 and 2 ranks (default 3334 100020; add "
                                          "1000200)")
    parser.add_argument("--crush-repeats", type=int, default=6, metavar="K",
                        help="repeats of the crush part per size (default 6; sizes of 10^6 "
                             "spheres and more run once)")
    parser.add_argument("--ucs-sizes", nargs="+", type=int, default=[100020], metavar="N",
                        help="pack sizes of the ucs part: one 'ucs --members 1' each, the "
                             "reference material and strain rate (default 100020)")
    parser.add_argument("--ucs-ranks", type=int, default=2, metavar="R",
                        help="ranks of the ucs part (default 2)")
    parser.add_argument("--ucs-max-steps", type=int, default=0, metavar="S",
                        help="stop each test of the ucs part after S steps (ucs.max_steps), "
                             "to time a test too long to run whole; its row says so "
                             "(default 0: whole tests)")
    parser.add_argument("--record", type=Path, default=ROOT / "doc" / "performance.md",
                        help="the benchmark record whose tables this run replaces (default "
                             "doc/performance.md of the checkout; 'none' to leave it)")
    parser.set_defaults(func=cmd_bench)


def cmd_bench(args):
    if min(args.repeats, args.endtoend_repeats, args.crush_repeats, args.ucs_ranks) < 1:
        raise ValueError("--repeats, --endtoend-repeats, --crush-repeats and --ucs-ranks must "
                         "be at least 1")
    if args.ucs_max_steps < 0:
        raise ValueError(f"--ucs-max-steps {args.ucs_max_steps}: give 0 (whole tests) or more")
    for spec in args.copies:
        frozen.copy_counts(spec)
    half_spec = frozen.half_copies(args.copies[0]) if "ranks" in args.parts else None
    runner, out, data, d0 = start_report(args)
    say = runner.say
    previous = out / "bench.json"
    # parts not run now keep their last results
    result = json.loads(previous.read_text()) if previous.exists() else {}
    result["parameters"] = args.params

    def copies_pack(spec):
        path = out / f"pack_{spec}.data"
        if not path.exists():
            say(f"bench: writing {spec} copies of the reference pack")
            frozen.replicate_pack(runner, data, frozen.copy_counts(spec),
                                 args.params["pack"]["density"], path)
        return path

    datas = {"3.3k": data}
    datas.update((spec, copies_pack(spec)) for spec in args.copies)
    natoms = {label: datafile.atom_count(path) for label, path in datas.items()}
    if "styles" in args.parts:
        for label in list(datas)[:2]:
            result[f"styles_{label}"] = dict(
                frozen.style_comparison(datas[label], args.repeats, say,
                                        steps=frozen.steps_for(natoms[label])),
                repeats=args.repeats)
    if "builds" in args.parts:
        result["builds"] = frozen.list_build_scaling(
            datas, args.repeats, say, {label: frozen.steps_for(n) for label, n in natoms.items()})
        result["builds_atoms"], result["builds_repeats"] = natoms, args.repeats
    if "sizes" in args.parts:
        steps = {label: frozen.steps_for(n) for label, n in natoms.items()}
        table, speedup = frozen.size_scaling(datas, args.repeats, say, steps)
        result["sizes"] = {"runs": table, "speedup_2_ranks": speedup, "atoms": natoms,
                           "repeats": args.repeats}
    if "ranks" in args.parts:
        spec = args.copies[0]
        result["ranks"] = dict(
            frozen.rank_scaling(datas[spec], copies_pack(half_spec), args.repeats, say,
                                frozen.steps_for(natoms[spec])),
            repeats=args.repeats, atoms=natoms[spec], copies=spec)
    if "endtoend" in args.parts:
        result.setdefault("endtoend", {}).update(
            users.end_to_end_table(args.params, args.endtoend_sizes, args.endtoend_repeats, out,
                                   say))
    if "crush" in args.parts:
        result.setdefault("crush", {}).update(
            users.crush_table(args.params, args.crush_sizes, args.crush_repeats, out, say))
    if "ucs" in args.parts:
        result.setdefault("ucs", {}).update(
            users.ucs_rows(args.params, args.ucs_sizes, args.ucs_ranks, out, say,
                           args.ucs_max_steps))
    if "outputs" in args.parts:
        result["outputs"] = users.output_costs(args.params, data, d0,
                                               geo.pack_geometry(runner, data), out,
                                               args.repeats, say)
    write_json(out / "bench.json", result)
    tables = record.markdown(result)
    write_text(out / "bench.md", tables)
    say(f"bench: bench.json and bench.md in {out}")
    if str(args.record) != "none":
        record.update_record(args.record, tables, _when(args.parts))
        say(f"bench: the tables of {', '.join(args.parts)} in {args.record}")
    print(tables)


def _when(parts):
    """The heading of a run's tables: its date, commit and machine."""
    try:
        commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                                capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = "not a git checkout"
    return (f"Measured {date.today().isoformat()} on commit {commit}, {os.cpu_count()} cores "
            f"(parts run now: {', '.join(parts)}; the others keep their last results).")
