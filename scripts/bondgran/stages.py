"""The three stages of a scene run through the lammps Python module: pack, bond, compress
(on every rank of an engine.Runner; rank 0 alone writes files), and the commands that run them:
run (all stages, then the report), pack, bond, compress, resume."""

import json
import math
import os
import re
from pathlib import Path

import numpy as np

from . import packio, scene as scn
from .engine import PREAMBLE, Runner, add_np_argument
from .io import frame_ranges
from .packio import write_sphere_csv
from .results import output_folder, replacing, write_json, write_text
from .run import BOND_DUMP, BREAKS, INFO, SNAPSHOTS, SPHERES, STEPS, Run

BOND_JSON = "bond.json"      # the bond stage's summary, with the d0 it used
GAP_CLASS_RATIO = 1.5         # size classes of gap_curve: radii within this factor


def gather_spheres(lmp):
    """Positions (N,3) and radii (N,) of all atoms, ordered by atom ID, on every rank. The arrays
    are views of the ctypes buffers gather_atoms fills (owned by Python, valid after the lammps
    object closes): a copy would add 32 MB at 10^6 spheres to the peak of the crush stage,
    which gathers while its LAMMPS still holds everything."""
    n = int(lmp.get_natoms())
    x = np.ctypeslib.as_array(lmp.gather_atoms("x", 1, 3), shape=(n * 3,)).reshape(n, 3)
    r = np.ctypeslib.as_array(lmp.gather_atoms("radius", 1, 1), shape=(n,))
    return x, r


def porosity_in_cube(x, r, side):
    """1 - (sphere volume inside [0, side]^3) / side^3; caps cut by one face are subtracted."""
    volume = 4.0 / 3.0 * math.pi * r**3
    for axis in range(3):
        for depth in (r - x[:, axis], x[:, axis] + r - side):   # cap height outside each face
            h = np.clip(depth, 0.0, 2 * r)
            volume -= math.pi * h**2 * (3 * r - h) / 3.0
    return 1.0 - volume.sum() / side**3


def run_pack(runner, params, out):
    """Stage 1: pack.in -> out/pack.data; returns its summary (also out/pack.json)."""
    pk = params["pack"]
    output_folder(out)
    how = ("geometric (bondgran/pack)" if pk["method"] == "geometric" else
           f"squeeze {pk['t_squeeze']} s + relax {pk['t_relax']} s")
    runner.say(f"pack: {pk['N']} spheres, d in [{pk['dmin']}, {pk['dmax']}] m, "
               f"n(d) ~ d^-{pk['q']}, {how}")
    variables = {"method": pk["method"], "N": pk["N"], "seed": pk["seed"], "side": pk["side"],
                 "dmin": pk["dmin"], "dmax": pk["dmax"], "q": pk["q"],
                 "density": pk["density"], "out": out / "pack.data"}
    if pk["method"] == "geometric":
        variables["tolerance"] = pk["tolerance"]
    else:
        variables.update(kc=params["material"]["kc"], gamma=pk["gamma"], dt=pk["dt"],
                         t_squeeze=pk["t_squeeze"], t_relax=pk["t_relax"])
    lmp, wall = runner.script("pack.in", variables, out / "pack.log")
    x, r = gather_spheres(lmp)
    lmp.close()
    summary = {
        "spheres": len(r),
        "porosity_in_cube": porosity_in_cube(x, r, pk["side"]),
        "porosity_expected": scn.expected_porosity(pk),
        "diameter_min": 2 * r.min(), "diameter_max": 2 * r.max(),
        "diameter_mean": 2 * r.mean(), "mean_d3": float(np.mean((2 * r) ** 3)),
        "mean_d3_expected": scn.mean_d3(pk),
        "wall_time_s": wall, "ranks": runner.size,
    }
    if runner.root:
        write_json(out / "pack.json", summary)
        write_sphere_csv(out / "spheres.csv", x, r)
    runner.say(f"pack: {summary['spheres']} spheres, porosity in the cube "
               f"{summary['porosity_in_cube']:.4f} (expected {summary['porosity_expected']:.4f})"
               f" in {wall:.1f} s")
    return summary


def open_data(runner, data):
    """A lammps object that has read a pack or bonded data file (with its reference section)."""
    lmp = runner.lammps()
    lmp.commands_string(PREAMBLE + f"bondgran/read_data {data} nocoeff\n")
    return lmp


def pack_spheres(runner, data):
    """Positions and radii of a pack or bonded data file, read by LAMMPS itself."""
    lmp = open_data(runner, data)
    x, r = gather_spheres(lmp)
    lmp.close()
    if len(r) == 0:
        raise packio.PackFormatError(f"{data}: the pack has no spheres")
    return x, r


def gap_curve(x, r, gap_max):
    """Sorted surface gaps r_ij - r_i - r_j of all pairs with gap <= gap_max, in double
    precision: packs made elsewhere (GenGeo) have gaps of nanometres, which float32 distances
    (MDAnalysis's) turn into overlaps of that size. Candidate pairs from scipy's k-d trees, one
    per size class (radii within a factor GAP_CLASS_RATIO), searched class pair by class pair
    with the cut-off of their largest radii: one cut-off of 2 r_max + gap_max for all pairs
    gives ~150 candidates per sphere in a small-dominated pack (6 kB per sphere of memory at
    10^6 spheres), the class pairs ~10."""
    from scipy.spatial import cKDTree
    if len(r) == 0:
        return np.empty(0)
    bins = max(1, math.ceil(math.log(r.max() / r.min()) / math.log(GAP_CLASS_RATIO)))
    label = np.minimum((np.log(r / r.min()) / math.log(GAP_CLASS_RATIO)).astype(int), bins - 1)
    classes = [np.flatnonzero(label == c) for c in range(bins)]
    classes = [(ids, cKDTree(x[ids]), r[ids].max()) for ids in classes if ids.size]
    found = []
    for a, (ids_a, tree_a, r_a) in enumerate(classes):
        for ids_b, tree_b, r_b in classes[a:]:
            cutoff = r_a + r_b + gap_max
            if ids_b is ids_a:
                pairs = tree_a.query_pairs(cutoff, output_type="ndarray")
                i, j = ids_a[pairs[:, 0]], ids_a[pairs[:, 1]]
            else:
                hits = tree_a.sparse_distance_matrix(tree_b, cutoff, output_type="ndarray")
                i, j = ids_a[hits["i"]], ids_b[hits["j"]]
            # the lower index first, as for one tree: the same gap to the last bit
            i, j = np.minimum(i, j), np.maximum(i, j)
            gap = np.linalg.norm(x[i] - x[j], axis=1) - r[i] - r[j]
            found.append(gap[gap <= gap_max])
    return np.sort(np.concatenate(found))


def target_bonds(bond_params, spheres):
    """The bond count d0 = auto aims at: bond.bonds_per_sphere x spheres / 2."""
    return max(1, round(bond_params["bonds_per_sphere"] * spheres / 2))


def choose_d0(gaps, target, dp):
    """d0, to 2 significant digits, whose bond count (gap in [-dp, d0]) is nearest the target.
    Deeper overlaps are left to the bond stage, which stops with the offending pair."""
    gaps = gaps[gaps >= -dp]
    if target >= gaps.size:
        return float(max(gaps[-1], 0.0)) if gaps.size else 0.0
    exact = 0.5 * (gaps[target - 1] + gaps[target])
    if exact <= 0:
        return 0.0
    scale = 10.0 ** (math.floor(math.log10(exact)) - 1)
    candidates = [scale * math.floor(exact / scale), scale * math.ceil(exact / scale)]
    counts = [int(np.searchsorted(gaps, c, side="right")) for c in candidates]
    return min(zip(candidates, counts), key=lambda cc: abs(cc[1] - target))[0]


def run_bond(runner, params, pack_data, out):
    """Stage 2: bond.in -> out/bonded.data; returns its summary (also out/bond.json)."""
    bd = params["bond"]
    output_folder(out)
    x, r = pack_spheres(runner, pack_data)
    gaps = gap_curve(x, r, gap_max=max(1e-3, 0 if bd["d0"] == "auto" else bd["d0"]))
    d0 = bd["d0"]
    if d0 == "auto":
        target = target_bonds(bd, len(r))
        d0 = choose_d0(gaps, target, bd["dp"])
        runner.say(f"bond: d0 = {d0:.3g} m gives the bond count nearest {target} "
                   f"({bd['bonds_per_sphere']} per sphere)")
    runner.say(f"bond: every pair with gap <= {d0:.3g} m or overlap <= {bd['dp']:.3g} m")
    # the pack's arrays (70 MB at 10^6 spheres) are not kept while LAMMPS makes the bonds
    spheres, gap_stats = len(r), gap_statistics(gaps, d0, bd["dp"])
    del x, r, gaps
    variables = {"pack": pack_data, "d0": d0, "dp": bd["dp"], "out": out / "bonded.data"}
    lmp, wall = runner.script("bond.in", variables, out / "bond.log")
    nbonds = int(lmp.get_thermo("bonds"))
    lmp.close()
    summary = dict(bond_counts(d0, bd["dp"], nbonds, spheres), **gap_stats,
                   target_bonds=target_bonds(bd, spheres), wall_time_s=wall, ranks=runner.size)
    if runner.root:
        write_json(out / BOND_JSON, summary)
    runner.say(f"bond: {nbonds} bonds ({summary['mean_bonds_per_sphere']:.2f} per sphere) "
               f"in {wall:.1f} s")
    return summary


def bond_statistics(gaps, d0, dp, nbonds, spheres):
    """bond.json's numbers: the bonds, the pack's overlaps and the gap rule's bond count
    against d0 (gaps = gap_curve of the pack)."""
    return dict(bond_counts(d0, dp, nbonds, spheres), **gap_statistics(gaps, d0, dp))


def bond_counts(d0, dp, nbonds, spheres):
    """bond.json's numbers of the bonds made."""
    return {"d0": d0, "dp": dp, "bonds": nbonds, "mean_bonds_per_sphere": 2.0 * nbonds / spheres}


def gap_statistics(gaps, d0, dp):
    """bond.json's numbers of the pack: its overlaps and the gap rule's bond count against d0
    (gaps = gap_curve of the pack)."""
    grid = np.array(sorted({*np.round(np.linspace(0, 1e-3, 41), 12), d0}))
    return {
        "max_overlap": float(max(0.0, -gaps[0])) if gaps.size else 0.0,
        "contacts_overlapping": int(np.sum(gaps < 0)),
        "bonds_vs_d0": {"d0": grid.tolist(),
                        "bonds": [int(np.sum((gaps <= g) & (gaps >= -dp))) for g in grid]},
    }


def file_bonds(runner, pack, source, params, out):
    """Instead of stage 2: the bonds a pack file gives (GenGeo's connections) written into
    out/bonded.data with reference positions = positions; returns the summary (also
    out/bond.json) with d0 = the longest bond gap (for the ghost cut-off) and the gap rule's
    curve for comparison."""
    output_folder(out)
    gaps = packio.bond_gaps(pack)
    d0 = packio.longest_bond_gap(pack)
    summary = dict(bond_statistics(gap_curve(pack.positions, pack.radii, max(1e-3, d0)), d0,
                                   float(max(0.0, -gaps.min())), len(pack.bonds),
                                   len(pack.ids)),
                   source="file", bond_gap_min=float(gaps.min()),
                   target_bonds=target_bonds(params["bond"], len(pack.ids)), wall_time_s=0.0,
                   ranks=runner.size)
    if runner.root:
        packio.import_pack(pack, source, out / "bonded.data",
                           params["pack"]["density"], bonds="file")
        write_json(out / BOND_JSON, summary)
    runner.barrier()
    runner.say(f"bond: {len(pack.bonds)} bonds from the pack file (gaps "
               f"{gaps.min():.3g} to {gaps.max():.3g} m), no gap rule")
    return summary


def pack_geometry(runner, data):
    """Box around the spheres' surfaces (lower, upper corner) and the largest diameter of a
    pack or bonded data file."""
    x, r = pack_spheres(runner, data)
    return {"lo": (x - r[:, None]).min(axis=0).tolist(),
            "hi": (x + r[:, None]).max(axis=0).tolist(), "dmax": float(2 * r.max())}


def compress_variables(params, scene, data, out, d0, geometry):
    """The -var values of compress.in for one scene of the pack in `data`: d0 is the bond
    stage's gap, geometry = pack_geometry(data) (the platens start at its lowest and highest
    sphere surface)."""
    sc, mat = params[scene], params["material"]
    travel, _ = scn.platen_travel(sc)
    height = geometry["hi"][2] - geometry["lo"][2]
    if 2 * travel >= height:
        raise scn.SceneError(f"{scene}: the platens would meet: each travels {travel:.4g} m, the "
                             f"pack is {height:.4g} m tall; lower {scene}.steps or {scene}.accel")
    d1, d2, d3, d4 = scn.dump_steps(sc["steps"])
    # the ghost shell must hold the partner of any bond not broken yet: the longest rest
    # length is at most dmax + d0 (the C++ style checks it as well)
    ghost = geometry["dmax"] + d0 + mat["tension"] + 2 * sc["skin"]
    return {"data": data, "out": out, "k": mat["k"], "kc": mat["kc"], "kw": mat["kw"],
            "tension": mat["tension"], "compression": mat["compression"],
            "accel": sc["accel"], "dt": sc["dt"], "steps": sc["steps"],
            "dump1": d1, "dump2": d2, "dump3": d3, "dump4": d4,
            "dump_every": params["run"]["dump_every"],
            "thermo": max(1, sc["steps"] // 20), "skin": sc["skin"],
            "ghost": f"{ghost:.6g}", "dt_safety": params["run"]["dt_safety"],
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
    geometry = pack_geometry(runner, data)
    variables = compress_variables(params, scene, data, out, d0, geometry)
    info = {"scene": scene, "parameters": params, "variables":
            {k: str(v) for k, v in variables.items()},
            "data_file": os.path.relpath(Path(data).resolve(), out.resolve()),
            "pack_lo": geometry["lo"], "pack_hi": geometry["hi"],
            "platen_travel_m": travel, "platen_final_speed": speed}
    if runner.root:
        write_json(out / INFO, info)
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
    x, r = gather_spheres(lmp)
    lmp.close()
    info.update({"wall_time_s": info.get("wall_time_s", 0.0) + wall, "ranks": runner.size,
                 "box_lo": list(box[0]), "box_hi": list(box[1])})
    if runner.root:
        check_outputs(out, variables, _tidy_outputs(out, last_step=None))
        write_sphere_csv(out / SPHERES, x, r)
        write_json(out / INFO, info)
    runner.say(f"{info['scene']}: done in {wall:.1f} s on {runner.size} rank(s)")
    return info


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


def _rows(path, fields, keep):
    """The lines of a table written by LAMMPS (the per-step table, the break log), tidied: the
    comment and header lines before the first row, then the complete rows (`fields` words, a
    newline) whose step passes keep(step). A title comment a resumed run added and a line a
    kill cut short are dropped."""
    head, rows = [], []
    for line in path.read_text().splitlines(keepends=True):
        words = line.split()
        if not rows and (not words or not words[0].isdigit()):
            head.append(line)
        elif (line.endswith("\n") and len(words) == fields and words[0].isdigit()
              and keep(int(words[0]))):
            rows.append(line)
    return head, rows


def _keep_frames(path, keep):
    """Cuts a dump down to its complete frames that pass keep(step), replacing it whole (it is
    left alone when that is all of it); returns the steps of the frames kept."""
    frames = frame_ranges(path, keep)
    steps = [step for step, _, _ in frames]
    contiguous = all(a[2] == b[1] for a, b in zip(frames, frames[1:]))
    if contiguous and (frames[0][1] if frames else 0) == 0 and \
            (frames[-1][2] if frames else 0) == path.stat().st_size:
        return steps
    with open(path, "rb") as source, replacing(path, "wb") as handle:
        for _, start, end in frames:
            source.seek(start)
            while start < end:
                chunk = source.read(min(end - start, 1 << 24))
                handle.write(chunk)
                start += len(chunk)
    return steps


def _tidy_outputs(out, last_step):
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
        names = (out / STEPS).read_text().split("\n", 1)[0].split()
        head, rows = _rows(out / STEPS, len(names), before)
        write_text(out / STEPS, "".join(head + rows))
    if (out / BREAKS).exists():
        head, rows = _rows(out / BREAKS, 9, upto)
        write_text(out / BREAKS, "".join(head + rows))
    return {dump: _keep_frames(out / dump, upto) for dump in (SNAPSHOTS, BOND_DUMP)
            if (out / dump).exists()}


def check_outputs(out, variables, frame_steps):
    """A finished compress run wrote every step's row, every break and every snapshot: LAMMPS's
    writers of the table and the dumps do not report a full disk themselves (the break log's
    writer does). frame_steps: {dump file name: steps of its complete frames}."""
    run = Run(out)
    steps = int(variables["steps"])
    table = run.steps
    if len(table) != steps + 1 or np.any(table["step"] != np.arange(steps + 1)):
        raise OutputError(f"{out / STEPS} holds {len(table)} of the {steps + 1} rows it should "
                          "(disk full?)")
    counted = int(table["broken_tension"][-1] + table["broken_compression"][-1])
    if (out / BREAKS).exists() and len(run.breaks) != counted:
        raise OutputError(f"{out / BREAKS} holds {len(run.breaks)} of the {counted} breaks the "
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


def resume_compress(runner, out):
    """Continues an interrupted compress run in `out` from its newest complete restart file:
    the outputs are cut back to the restart step, then compress.in continues with the run's own
    -var values. Nothing is changed before a complete restart file is found; one the run was
    killed while writing is passed over for the one before."""
    if not (out / INFO).exists():
        raise OutputError(f"{out}: no {INFO}: not a compress run folder, or killed before it "
                          "started (run it again)")
    info = Run(out).info
    step, restart, skipped = newest_restart(out)
    for path in skipped:
        runner.say(f"{info['scene']}: passing over {path.name}: it was not written to the end")
    if restart is None:
        raise OutputError(f"{out}: no complete restart.<step> file to continue from (run with "
                          "--restart-every N)")
    runner.say(f"{info['scene']}: resuming from {restart.name}")
    if runner.root:
        _tidy_outputs(out, step)
    runner.barrier()
    variables = dict(info["variables"], out=out, resume="yes", restart_file=restart)
    # read_restart does not restore the processor grid, and another grid sums the forces in
    # another order: the resumed run takes the original one from the first log
    grid = re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid",
                     (out / "compress.log").read_text())
    if grid and int(np.prod([int(g) for g in grid.groups()])) == runner.size:
        variables["procs"] = " ".join(grid.groups())
    return finish_compress(runner, out, info, variables, f"resume_{step}.log")


def read_d0(bond_folder):
    """The gap d0 the bond stage used, from its bond.json."""
    return json.loads((Path(bond_folder) / BOND_JSON).read_text())["d0"]


def add_source_arguments(parser, out):
    """--from (a 'run' folder whose bonded pack is used) and --out of the report commands."""
    parser.add_argument("--from", dest="source", type=Path, default=Path("results/reference"),
                        help="a 'run' folder whose bonded pack is used (default "
                             "results/reference)")
    parser.add_argument("--out", type=Path, default=Path(out), help=f"output folder ({out})")


def start_report(args):
    """What the report commands start from: a Runner, their --out folder (made) and the
    bonded pack of their --from folder (data file, d0)."""
    data = args.source / "bond" / "bonded.data"
    if not data.exists():
        raise FileNotFoundError(f"{data} not found; run 'bondgran run --out {args.source}' "
                                "first")
    output_folder(args.out)
    return Runner(screen=not args.quiet), args.out, data, read_d0(args.source / "bond")


def lammps_command(commands, name, **kwargs):
    """A sub-command that runs LAMMPS on scene parameters: --config, --set, --np."""
    parser = commands.add_parser(name, **kwargs)
    scn.add_arguments(parser)
    add_np_argument(parser)
    return parser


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
    packio.add_pack_arguments(run, bonds=True)
    run.add_argument("--scenes", nargs="+", choices=scn.SCENES, default=list(scn.SCENES),
                     help="which compression scenes to run (default both)")
    _restart_every_argument(run)
    _dump_every_argument(run)
    run.set_defaults(func=cmd_run)

    pack = lammps_command(commands, "pack",
                          help="stage 1: a random polydisperse pack (inputs/pack.in)")
    pack.add_argument("--out", type=Path, default=Path("results/pack"), help="output folder")
    pack.set_defaults(func=cmd_pack)

    bond = lammps_command(commands, "bond", help="stage 2: bond a pack by the gap/overlap rule")
    bond.add_argument("pack", type=Path, help="pack: CSV id,x,y,z,r, GenGeo .geo (with --unit) "
                                              "or hybrid sphere bond data")
    packio.add_pack_arguments(bond, bonds=False)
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
    _restart_every_argument(comp)
    _dump_every_argument(comp)
    comp.set_defaults(func=cmd_compress)

    res = commands.add_parser("resume", help="continue an interrupted compress run from its "
                                             "last restart file",
                              description="Cuts the run's outputs back to the newest "
                                          "restart.<step> and continues with the run's own "
                                          "settings (run.json), to the same result as an "
                                          "uninterrupted run.")
    add_np_argument(res)
    res.add_argument("run", type=Path, help="a compress run folder, e.g. results/reference/crush")
    res.set_defaults(func=cmd_resume)


def _restart_every_argument(parser):
    # the command line loads it into the parameters as run.restart_every
    parser.add_argument("--restart-every", type=int, metavar="N",
                        help="write restart files every N steps (same as --set "
                             "run.restart_every=N)")


def _dump_every_argument(parser):
    # the command line loads it into the parameters as run.dump_every
    parser.add_argument("--dump-every", type=int, metavar="N",
                        help="snapshots (snap.lammpstrj, bonds.dump) every N steps as well, "
                             "for movies (same as --set run.dump_every=N)")


def _pack_data(runner, args, out):
    """The pack data file to bond: made by stage 1, imported from a CSV or GenGeo .geo file,
    or given; its summary; and with --bonds file the imported Pack whose bonds replace the
    gap rule (else None)."""
    source = getattr(args, "pack", None)
    if source is None:
        return out / "pack" / "pack.data", run_pack(runner, args.params, out / "pack"), None
    output_folder(out / "pack")
    bonds = getattr(args, "bonds", "gap")
    pack = None
    if source.suffix.lower() in (".csv", ".geo"):
        pack = packio.read_pack(source, args.unit, bonds)
        data = out / "pack" / "pack.data"
        if runner.root:
            packio.import_pack(pack, source, data, args.params["pack"]["density"])
        runner.barrier()
        runner.say(f"pack: {len(pack.ids)} spheres from {source}" + packio.describe(pack))
        source = data
    elif bonds == "file":
        raise packio.PackFormatError(f"{source}: --bonds file needs a .geo pack (a data "
                                     "file's bonds are used as they are by 'compress')")
    elif source.resolve() != (out / "pack" / "pack.data").resolve():
        # the run folder keeps its pack, as it does one it made
        if runner.root:
            write_text(out / "pack" / "pack.data", source.read_text())
        runner.barrier()
        source = out / "pack" / "pack.data"
    x, r = pack_spheres(runner, source)
    summary = {"spheres": len(r), "source": str(source),
               "porosity_in_cube": None, "diameter_min": 2 * r.min(),
               "diameter_max": 2 * r.max()}
    if runner.root:
        write_sphere_csv(out / "pack" / SPHERES, x, r)
    return source, summary, pack if bonds == "file" else None


def cmd_run(args):
    from . import report
    runner = Runner(screen=not args.quiet)
    out = output_folder(args.out)
    pack_data, pack_summary, file_pack = _pack_data(runner, args, out)
    if file_pack is None:
        bond_summary = run_bond(runner, args.params, pack_data, out / "bond")
    else:
        bond_summary = file_bonds(runner, file_pack, args.pack, args.params, out / "bond")
    data = out / "bond" / "bonded.data"
    for scene in args.scenes:
        run_compress(runner, args.params, scene, data, bond_summary["d0"], out / scene)
    if runner.root:
        summary = report.make(out, args.params, pack_summary, bond_summary,
                              {scene: Run(out / scene) for scene in args.scenes})
        for name, s in summary["scenes"].items():
            first = ("no bond broke" if s["first_break_step"] is None else
                     f"first break at step {s['first_break_step']}")
            runner.say(f"{name}: bonds {s['bonds_initial']} -> {s['bonds_final']}, {first}, "
                       f"F1/F2 max {s['F_top_max']:.3g} / {s['F_bottom_max']:.3g} N, "
                       f"{s['wall_time_s']:.1f} s")
        runner.say(f"figures and summary.json in {out}")


def cmd_pack(args):
    run_pack(Runner(screen=not args.quiet), args.params, args.out)


def cmd_bond(args):
    runner = Runner(screen=not args.quiet)
    data, _, _ = _pack_data(runner, args, args.out)
    run_bond(runner, args.params, data, args.out)


def cmd_compress(args):
    d0 = args.d0
    if d0 is None:
        bond_json = args.data.parent / BOND_JSON
        if not bond_json.exists():
            raise FileNotFoundError(f"--d0 not given and no {bond_json} to read it from")
        d0 = read_d0(args.data.parent)
    run_compress(Runner(screen=not args.quiet), args.params, args.scene, args.data, d0,
                 args.out)


def cmd_resume(args):
    resume_compress(Runner(screen=not args.quiet), args.run)
