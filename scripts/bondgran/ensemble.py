"""Ensembles of equally valid packs: K packs that differ only by pack.seed, the crush scene on
each, and the statistics of what a user reads off a crush test (observe): the pack-to-pack
mean, standard deviation and t-distribution 95 % intervals of E, the peak stress, the first
break, the fragments, ..., and the mean curves on a common strain grid with their bands.

The members run spread over MPI: MPI.COMM_WORLD is split into groups of --ranks-per-member
ranks, each group runs its own LAMMPS instances on its own communicator (an engine.Runner) and
takes the members round-robin; world rank 0 gathers the observations and writes the results.
The same command therefore spreads over the cores of one machine or the nodes of a cluster.
Variants of the crush (another dt, another platen acceleration) run on the same packs, so that
their differences are paired pack by pack (compare); accuracy.py and studies.py build on it.
"""

import math
import time
from copy import deepcopy
from pathlib import Path

import numpy as np

from . import scene as scn, stages
from .analysis import first_break
from .engine import Runner
from .results import output_folder, write_json, write_rows
from .run import Run

DEFAULT_MEMBERS = 8
LEVEL = 0.95
GRID_POINTS = 201
GATE_SIGMA = 0.1     # a variant matches the reference if every observable is this close (in std)

# what a user reads off a crush test: name -> meaning (unit)
OBSERVABLES = {
    "youngs_modulus_pa": "E, apparent Young's modulus of StressStrain's default fit [Pa]",
    "peak_stress_pa": "peak nominal stress [Pa]",
    "strain_at_first_break": "nominal strain at the first break",
    "stress_at_first_break_pa": "nominal stress at the first break [Pa]",
    "intact_fraction_final": "intact bonds / initial bonds at the end",
    "fragments_final": "fragments of >= 2 spheres at the end",
    "largest_fraction_final": "largest fragment / spheres at the end",
}
# how quasi-static the run is (not a material property, not in the dt gate)
ENERGY = {
    "kinetic_over_elastic_loading": "time mean of kinetic / elastic energy before the first "
                                    "break (the whole run if none)",
    "kinetic_over_elastic_breaking": "time mean of kinetic / elastic energy from the first "
                                     "break on",
}
# curves against nominal strain: name -> meaning
CURVES = {
    "stress_pa": "nominal stress [Pa]",
    "intact_fraction": "intact bonds / initial",
    "fragments": "fragments of >= 2 spheres",
}


def observe(run):
    """The observables (OBSERVABLES, ENERGY) and curves of one crush run (a run.Run), from
    StressStrain, Fragments and the steps table."""
    from .frame_analysis import Fragments, StressStrain
    ss = StressStrain(run).run().results
    fragments = Fragments(run).run().results
    table = run.steps
    steps = np.array(sorted(fragments.curve))
    sizes = [fragments.curve[step] for step in steps]
    last = sizes[-1]
    _, index = first_break(table)
    values = {
        "youngs_modulus_pa": ss.youngs_modulus_pa, "peak_stress_pa": ss.peak_stress_pa,
        "strain_at_first_break": ss.strain_at_first_break,
        "stress_at_first_break_pa": ss.stress_at_first_break_pa,
        "intact_fraction_final": float(ss.bonds_fraction[-1]),
        "fragments_final": int((last > 1).sum()),
        "largest_fraction_final": float(last[0] / last.sum()),
        "kinetic_over_elastic_loading": _energy_ratio(table, 1, len(table) if index is None
                                                      else index),
        "kinetic_over_elastic_breaking": None if index is None else
        _energy_ratio(table, index, len(table)),
    }
    curves = {"strain": ss.strain, "stress_pa": ss.stress, "intact_fraction": ss.bonds_fraction,
              "fragments_strain": ss.strain[np.searchsorted(table["step"], steps)],
              "fragments": np.array([(s > 1).sum() for s in sizes], dtype=float)}
    return {"values": values, "curves": curves, "wall_s": run.info["wall_time_s"]}


def _energy_ratio(table, start, stop):
    """sum(kinetic) / sum(elastic) over rows start..stop-1 (elastic = potential energy of bonds,
    contacts and platens); None for an empty range."""
    if stop <= start:
        return None
    return float(table["kinetic"][start:stop].sum() / table["potential"][start:stop].sum())


def statistics(values, level=LEVEL):
    """Pack-to-pack statistics of one observable (None values, e.g. no break, are left out):
    n, mean, std (ddof 1), sem, the t-distribution interval of the mean (ci) and the
    prediction interval of one more pack (pi: mean +- t std sqrt(1 + 1/n)), at `level`."""
    from scipy import stats
    v = np.array([x for x in values if x is not None], dtype=float)
    n = len(v)
    out = {"n": n, "mean": float(v.mean()) if n else None, "std": None, "sem": None,
           "ci": None, "pi": None, "level": level}
    if n >= 2:
        std = float(v.std(ddof=1))
        t = float(stats.t.ppf(0.5 + level / 2, n - 1))
        half, predict = t * std / math.sqrt(n), t * std * math.sqrt(1 + 1 / n)
        out.update(std=std, sem=std / math.sqrt(n), t=t,
                   ci=[out["mean"] - half, out["mean"] + half],
                   pi=[out["mean"] - predict, out["mean"] + predict])
    return out


def strain_grid(observations, points=GRID_POINTS):
    """0 to the smallest final strain of the members: every member has a value everywhere."""
    top = min(float(o["curves"]["strain"][-1]) for o in observations)
    return np.linspace(0.0, top, points)


def curve_bands(observations, grid, level=LEVEL):
    """Each curve of the members interpolated onto `grid`: mean, std and the interval of the
    mean at each strain."""
    from scipy import stats
    n = len(observations)
    t = float(stats.t.ppf(0.5 + level / 2, n - 1)) if n >= 2 else math.nan
    bands = {}
    for name in CURVES:
        x = "fragments_strain" if name == "fragments" else "strain"
        rows = np.array([np.interp(grid, o["curves"][x], o["curves"][name])
                         for o in observations])
        mean = rows.mean(axis=0)
        std = rows.std(axis=0, ddof=1) if n >= 2 else np.zeros_like(mean)
        half = t * std / math.sqrt(n)
        bands[name] = {"mean": mean, "std": std, "ci_lo": mean - half, "ci_hi": mean + half,
                       "members": rows}
    return bands


def summarise(observations, level=LEVEL):
    """statistics of every observable and the curve bands of a list of observations."""
    grid = strain_grid(observations)
    return {"statistics": {name: statistics([o["values"][name] for o in observations], level)
                           for name in {**OBSERVABLES, **ENERGY}},
            "strain": grid, "curves": curve_bands(observations, grid, level)}


class Groups:
    """MPI.COMM_WORLD split into groups of `ranks_per_member` consecutive ranks, each with a
    Runner on its own communicator; member i runs on group i mod (number of groups)."""

    def __init__(self, ranks_per_member=1):
        self.world = Runner(screen=False)
        size = self.world.size
        if ranks_per_member < 1 or size % ranks_per_member:
            raise scn.SceneError(f"--ranks-per-member {ranks_per_member} must divide the "
                                 f"{size} MPI rank(s)")
        self.count = size // ranks_per_member
        self.index = self.world.rank // ranks_per_member
        comm = self.world.comm.Split(self.index, self.world.rank) if self.world.comm else None
        self.runner = Runner(screen=False, comm=comm)
        self.runner.t0 = self.world.t0

    def mine(self, members):
        return range(self.index, members, self.count)

    def gather(self, items):
        """{key: value} of each group's rank 0 merged on world rank 0 (None elsewhere)."""
        if self.world.comm is None:
            return items
        parts = self.world.comm.gather(items if self.runner.root else {}, root=0)
        return {k: v for part in parts for k, v in part.items()} if self.world.root else None


def member_seeds(params, members):
    """The packs of an ensemble: pack.seed, pack.seed + 1, ... (member 0 is the scene's own
    pack)."""
    return [params["pack"]["seed"] + i for i in range(members)]


def prepare_members(groups, params, seeds, out):
    """This group's members' packs and bonds: for seed i, the pack and bond stages of `params`
    with pack.seed = seeds[i] in out/member_<i>/pack and bond. Returns {i: (d0, set-up
    time)} of this group's members."""
    prepared = {}
    for i in groups.mine(len(seeds)):
        folder = out / f"member_{i:02d}"
        p = deepcopy(params)
        p["pack"]["seed"] = seeds[i]
        began = time.perf_counter()
        stages.run_pack(groups.runner.quiet(), p, folder / "pack")
        bond = stages.run_bond(groups.runner.quiet(), p, folder / "pack" / "pack.data",
                               folder / "bond")
        prepared[i] = (bond["d0"], time.perf_counter() - began)
    return prepared


def crush_members(groups, prepared, seeds, variants, out):
    """The crush scene of every variant {label: parameters} on each prepared member, in
    out/member_<i>/<label>/. Returns on world rank 0 {label: [observe() of each member, in seed
    order]} (None on the other ranks); each observation also carries its seed, group and
    set-up time."""
    runner = groups.runner
    done = {}
    for i, (d0, setup) in prepared.items():
        folder = out / f"member_{i:02d}"
        for label, vp in variants.items():
            vp = deepcopy(vp)
            vp["pack"]["seed"] = seeds[i]
            stages.run_compress(runner.quiet(), vp, "crush", folder / "bond" / "bonded.data", d0,
                                folder / label)
            if runner.root:
                o = observe(Run(folder / label))
                o.update(seed=seeds[i], group=groups.index, setup_s=setup)
                done[(label, i)] = o
                v = o["values"]
                first = ("no break" if v["strain_at_first_break"] is None else
                         f"first break at strain {v['strain_at_first_break']:.3g}")
                runner.say(f"member {i} (seed {seeds[i]}) {label}: E = "
                           f"{v['youngs_modulus_pa']:.4g} Pa, peak {v['peak_stress_pa']:.4g} "
                           f"Pa, {first}, crush {o['wall_s']:.1f} s")
    gathered = groups.gather(done)
    if gathered is None:
        return None
    return {label: [gathered[(label, i)] for i in range(len(seeds))] for label in variants}


def run_members(groups, params, seeds, variants, out):
    """prepare_members, then crush_members: each member's pack and bonds once, then every
    variant's crush on them (variants change the crush or the material, not the pack)."""
    return crush_members(groups, prepare_members(groups, params, seeds, out), seeds, variants,
                         out)


def compare(results, reference, gate=tuple(OBSERVABLES)):
    """Each variant's ensemble means against the reference variant's, pack by pack: for every
    observable the mean difference in units of the reference's pack-to-pack standard
    deviation (error_sigma), its standard error (the scatter of the paired differences / sqrt
    n, in sigma) and whether |error_sigma| < GATE_SIGMA for every observable in `gate`; for every
    curve the rms over the strain grid of the mean difference over the rms of the reference
    std (curve_change_sigma)."""
    ref = results[reference]
    ref_stats = {name: statistics([o["values"][name] for o in ref]) for name in
                 {**OBSERVABLES, **ENERGY}}
    grid = strain_grid([o for obs in results.values() for o in obs])
    ref_bands = curve_bands(ref, grid)
    rows = {}
    for label, obs in results.items():
        row = {"observables": {}, "curves": {}}
        for name in {**OBSERVABLES, **ENERGY}:
            pairs = [(o["values"][name], r["values"][name]) for o, r in zip(obs, ref)
                     if o["values"][name] is not None and r["values"][name] is not None]
            sigma = ref_stats[name]["std"]
            mean = statistics([o["values"][name] for o in obs])["mean"]
            entry = {"mean": mean, "reference_mean": ref_stats[name]["mean"],
                     "sigma": sigma, "error_sigma": None, "error_se_sigma": None}
            diff = np.array([a - b for a, b in pairs])
            if pairs and sigma:
                entry["error_sigma"] = float(diff.mean() / sigma)
                if len(diff) >= 2:
                    entry["error_se_sigma"] = float(diff.std(ddof=1) / math.sqrt(len(diff))
                                                    / sigma)
            elif pairs and sigma == 0:      # every pack gives the same value, e.g. 1 fragment
                entry["error_sigma"] = 0.0 if not diff.any() else math.inf
            row["observables"][name] = entry
        bands = curve_bands(obs, grid)
        for name in CURVES:
            scale = float(np.sqrt(np.mean(ref_bands[name]["std"] ** 2)))
            change = float(np.sqrt(np.mean((bands[name]["mean"] - ref_bands[name]["mean"])
                                           ** 2)))
            row["curves"][name] = {"rms_change": change, "reference_rms_std": scale,
                                   "change_sigma": change / scale if scale else None}
        errors = [row["observables"][name]["error_sigma"] for name in gate]
        row["within_gate"] = all(e is not None and abs(e) < GATE_SIGMA for e in errors)
        row["wall_s_mean"] = float(np.mean([o["wall_s"] for o in obs]))
        rows[label] = row
    return {"reference": reference, "strain": grid, "variants": rows,
            "bands": {label: curve_bands(obs, grid) for label, obs in results.items()}}


def jsonable(value):
    """numpy arrays and numbers inside dicts/lists as lists and floats, for write_json."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


def member_rows(observations):
    """One CSV row per member: seed, group, times and every observable."""
    return [{"member": i, "seed": o["seed"], "group": o["group"], "setup_s": o["setup_s"],
             "crush_s": o["wall_s"], **o["values"]} for i, o in enumerate(observations)]


def write_ensemble(out, params, observations, extra):
    """ensemble.json (parameters, members, statistics, curve bands), members.csv and
    ensemble.png; returns the summary."""
    from . import plots     # matplotlib: loaded only to draw (see report.py)
    summary = summarise(observations)
    bands = summary["curves"]
    report = {"parameters": params, **extra, "members": member_rows(observations),
              "statistics": summary["statistics"], "strain": summary["strain"],
              "curves": {name: {k: v for k, v in band.items() if k != "members"}
                         for name, band in bands.items()}}
    write_json(out / "ensemble.json", jsonable(report))
    write_rows(out / "members.csv", member_rows(observations))
    plots.ensemble(summary, observations, CURVES, OBSERVABLES, out / "ensemble.png")
    return report


def add_member_arguments(parser, members=DEFAULT_MEMBERS):
    """--members K and --ranks-per-member R of the commands that run ensembles."""
    parser.add_argument("--members", type=int, default=members, metavar="K",
                        help=f"packs in the ensemble, seeds pack.seed .. pack.seed + K - 1 "
                             f"(default {members})")
    parser.add_argument("--ranks-per-member", type=int, default=1, metavar="R",
                        help="MPI ranks of each member's LAMMPS runs; the --np ranks make "
                             "np/R groups that share out the members (default 1)")


def check_members(members):
    if members < 2:
        raise scn.SceneError(f"--members {members}: an ensemble needs at least 2 packs for a "
                             "standard deviation")


def register(commands):
    ens = stages.lammps_command(
        commands, "ensemble", help="K packs that differ only by seed, the crush scene on each: "
                                   "statistics and mean curves",
        description="Packs with seeds pack.seed .. pack.seed + K - 1, bonded and crushed with "
                    "the same parameters; the mean, standard deviation and 95 %% intervals "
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


def start(args):
    """What the ensemble commands start from: --members checked, the Groups of
    --ranks-per-member ranks, the --out folder made."""
    check_members(args.members)
    groups = Groups(args.ranks_per_member)
    if groups.world.root:
        output_folder(args.out)
    groups.world.barrier()
    return groups


def cmd_ensemble(args):
    groups = start(args)
    world = groups.world
    seeds = member_seeds(args.params, args.members)
    world.say(f"ensemble: {args.members} packs (seeds {seeds[0]}..{seeds[-1]}) on "
              f"{groups.count} group(s) of {args.ranks_per_member} rank(s)")
    began = time.perf_counter()
    results = run_members(groups, args.params, seeds, {"crush": args.params}, args.out)
    if not world.root:
        return
    wall = time.perf_counter() - began
    report = write_ensemble(args.out, args.params, results["crush"],
                            {"ranks": world.size, "groups": groups.count,
                             "ranks_per_member": args.ranks_per_member, "wall_time_s": wall})
    for name in OBSERVABLES:
        s = report["statistics"][name]
        if s["ci"] is not None:
            world.say(f"{name}: {s['mean']:.4g} +- {s['std']:.2g} (95 % of the mean "
                      f"{s['ci'][0]:.4g} .. {s['ci'][1]:.4g}, n = {s['n']})")
    world.say(f"ensemble: {args.members} members in {wall:.1f} s; ensemble.json, members.csv "
              f"and ensemble.png in {args.out}")


def run_ladder(groups, params, members, variants, reference, out, name, meaning, sweep):
    """Variants of the crush ({label: parameters}) on the same `members` packs, each compared
    with the `reference` variant pack by pack (compare), and the recommended variant: the one
    with the largest sweep(parameters) (e.g. its dt) whose observables are all within
    GATE_SIGMA of the reference's. Writes out/<name>.json (parameters, comparison, members),
    out/<name>.csv (one row per variant) and out/<name>.png; returns the comparison on world
    rank 0 (None elsewhere)."""
    world = groups.world
    seeds = member_seeds(params, members)
    world.say(f"{name}: {len(variants)} variants ({meaning}) on {members} packs, "
              f"{groups.count} group(s)")
    began = time.perf_counter()
    results = run_members(groups, params, seeds, variants, out)
    if not world.root:
        return None
    comparison = compare(results, reference)
    comparison["wall_time_s"] = time.perf_counter() - began
    comparison["recommended"] = recommend(comparison, variants, sweep)
    rows = ladder_rows(comparison, variants)
    write_rows(out / f"{name}.csv", rows)
    write_json(out / f"{name}.json", jsonable({
        "parameters": params, "meaning": meaning, "ranks": world.size, "groups": groups.count,
        "variants": {label: {"crush": p["crush"], "material": p["material"]}
                     for label, p in variants.items()},
        **{k: v for k, v in comparison.items() if k != "bands"},
        "members": {label: member_rows(obs) for label, obs in results.items()}}))
    from . import plots     # matplotlib: loaded only to draw (see report.py)
    plots.ladder(comparison, f"{name}: {meaning}", CURVES, OBSERVABLES, out / f"{name}.png")
    return comparison


def recommend(comparison, variants, sweep):
    """The label of the variant with the largest sweep(parameters) among those within the gate
    (None if none is)."""
    passing = [label for label, v in comparison["variants"].items() if v["within_gate"]]
    return max(passing, key=lambda label: sweep(variants[label]), default=None)


def ladder_rows(comparison, variants):
    """One CSV/README row per variant: its crush dt, steps and acceleration, the mean wall time
    of a member's crush, each observable's error in sigma and the curves' change."""
    rows = []
    for label, v in comparison["variants"].items():
        crush = variants[label]["crush"]
        row = {"variant": label, "dt": crush["dt"], "steps": crush["steps"],
               "accel": crush["accel"], "wall_s": v["wall_s_mean"]}
        for obs, e in v["observables"].items():
            row[f"{obs}_mean"] = e["mean"]
            row[f"{obs}_error_sigma"] = e["error_sigma"]
            row[f"{obs}_error_se_sigma"] = e["error_se_sigma"]
        for curve, c in v["curves"].items():
            row[f"{curve}_curve_change_sigma"] = c["change_sigma"]
        row["within_gate"] = v["within_gate"]
        rows.append(row)
    return rows
