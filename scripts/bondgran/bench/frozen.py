"""The frozen step: inputs/bench.in's steps of a bonded pack that does not move, with our styles
and LAMMPS's own on the same work (the styles, the list builds, sizes and rank counts), and the
measurement every benchmark shares: each number measured in this run, configurations
interleaved and repeated (the machine is shared and noisy), reported as minima and medians,
ratios paired repeat by repeat. bench.users times users' runs; bench.record writes the tables."""

import math
import re
import statistics
import time

import numpy as np

from .record import NEVER, RANK_CONFIGS, STANDARD
from ..engine import INPUTS, REFERENCE_FIX, peak_memory_mb, run_subprocesses
from ..formats import datafile
from ..pipeline import geometry as geo

SECTIONS = ("Pair", "Bond", "Neigh", "Comm", "Output", "Modify", "Other")
LOOP = re.compile(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def measured_run(script, variables, nprocs=1, at_once=1, timeout=3600):
    """Runs lmp_bondgran, each rank under /usr/bin/time; returns the loop time, LAMMPS's
    section breakdown, peak RSS of each rank and the wall time of the whole process. With
    at_once > 1, that many independent runs start together and the slowest is returned (as a
    run on several ranks waits for its slowest rank), with every run's loop time."""
    start = time.perf_counter()
    procs = run_subprocesses(script, variables, at_once, nprocs, timeout=timeout,
                             peak_memory=True)
    wall = time.perf_counter() - start
    runs = []
    for proc in procs:
        loop, ranks, steps, atoms = LOOP.findall(proc.stdout)[-1]
        sections = loop_sections(proc.stdout)
        runs.append({"loop_s": float(loop), "ranks": int(ranks), "steps": int(steps),
                     "atoms": int(atoms), "sections": sections,
                     "maxrss_mb": peak_memory_mb(proc), "process_s": wall})
    slowest = max(runs, key=lambda r: r["loop_s"])
    if at_once > 1:
        slowest["loop_s_each"] = [r["loop_s"] for r in runs]
    return slowest


def ns_per_atom_step(run):
    """Wall-clock nanoseconds per atom and step of the run's loop."""
    return 1e9 * run["loop_s"] / (run["atoms"] * run["steps"])


def replicate_pack(runner, data, copies, density, out):
    """nx x ny x nz copies of the bonded pack, side by side: positions, radii, bonds and
    reference positions shifted per copy. Written from Python, since LAMMPS's replicate refuses
    the property/atom fix that holds the reference positions."""
    lmp = geo.open_data(runner, data)
    x, r = geo.gather_spheres(lmp)
    ref = np.ctypeslib.as_array(lmp.gather(f"d2_{REFERENCE_FIX}", 1, 3),
                                shape=(len(r) * 3,)).reshape(-1, 3)
    nb, bonds = lmp.gather_bonds()
    bonds = np.ctypeslib.as_array(bonds, shape=(nb * 3,)).reshape(nb, 3)[:, 1:].copy()
    lmp.close()
    if not runner.root:
        return None
    size = (x + r[:, None]).max(axis=0) - (x - r[:, None]).min(axis=0)
    n = len(r)
    shifts = np.array([(i * size[0], j * size[1], k * size[2]) for i in range(copies[0])
                       for j in range(copies[1]) for k in range(copies[2])])
    X = (x[None, :, :] + shifts[:, None, :]).reshape(-1, 3)
    REF = (ref[None, :, :] + shifts[:, None, :]).reshape(-1, 3)
    R = np.tile(r, len(shifts))
    B = (bonds[None, :, :] + n * np.arange(len(shifts))[:, None, None]).reshape(-1, 2)
    datafile.write(out, f"LAMMPS data file: {'x'.join(map(str, copies))} copies of {data}, "
                   "bondgran bench", (X.min(axis=0) - 0.02, X.max(axis=0) + 0.02),
                   np.arange(1, len(R) + 1), X, R, density, bonds=B, reference=REF)
    return out


def interleaved(configs, repeats, say):
    """Runs each (name, script, variables, nprocs, at_once) `repeats` times, round robin (see
    measured_run); returns {name: [run, ...]}."""
    runs = {name: [] for name, *_ in configs}
    for rep in range(repeats):
        for name, script, variables, nprocs, at_once in configs:
            runs[name].append(measured_run(script, variables, nprocs, at_once))
            say(f"bench: {name} #{rep + 1}: {ns_per_atom_step(runs[name][-1]):.1f} ns/atom-step")
    return runs


def summary(runs):
    """The runs of one configuration: the run of median loop time, with the median of every
    section, and the minimum and all loop times."""
    loops = [r["loop_s"] for r in runs]
    mid = sorted(runs, key=lambda r: r["loop_s"])[len(runs) // 2]
    out = dict(mid)
    out["loop_s"] = statistics.median(loops)
    out["loop_s_min"] = min(loops)
    out["loop_s_all"] = loops
    out["sections"] = {s: statistics.median(r["sections"].get(s, 0.0) for r in runs)
                       for s in SECTIONS}
    out["ns_per_atom_step"] = ns_per_atom_step(out)
    out["ns_per_atom_step_min"] = ns_per_atom_step(dict(out, loop_s=out["loop_s_min"]))
    out["maxrss_mb_max"] = max(max(r["maxrss_mb"], default=0.0) for r in runs)
    return out


def paired_ratio(runs, a, b, key="loop_s"):
    """Loop time of configuration a over b, repeat by repeat (run one after the other, so that
    the machine's drift cancels): {"min", "median", "all"}."""
    ratios = [ra[key] / rb[key] for ra, rb in zip(runs[a], runs[b])]
    return {"min": min(ratios), "median": statistics.median(ratios), "all": ratios}


NEIGHBOUR_SETTINGS = {STANDARD: ("bin", 10), "multi, rebuild every 10 steps": ("multi", 10),
                      NEVER: ("bin", 0)}


def bench_config(name, data, styles, neigh_style, rebuild_every, steps, nprocs=1, at_once=1):
    """One configuration of inputs/bench.in for interleaved()."""
    return (name, INPUTS / "bench.in",
            {"data": data, "styles": styles, "neigh_style": neigh_style,
             "rebuild_every": rebuild_every, "steps": steps}, nprocs, at_once)


def style_comparison(data, repeats, say, steps=1000):
    """bondgran vs built-in styles on the same pack, each neighbour setting shared by both, on
    1 rank, and on 2 ranks with the standard setting (bin, every 10 steps). Returns the
    summaries, the paired ratios bondgran/built-in, the 2-rank speed-ups, the contact
    detection cost (loop time rebuilding every 10 steps less never) and the pair-list builds
    alone (list_build)."""
    settings = [(label, ns, every, 1) for label, (ns, every) in NEIGHBOUR_SETTINGS.items()]
    settings.append((STANDARD + ", 2 ranks", "bin", 10, 2))
    configs = [bench_config(f"{styles}/{label}", data, styles, ns, every, steps, nprocs)
               for label, ns, every, nprocs in settings for styles in ("bondgran", "builtin")]
    runs = interleaved(configs, repeats, say)
    table = {name: summary(r) for name, r in runs.items()}
    ratios = {label: paired_ratio(runs, f"bondgran/{label}", f"builtin/{label}")
              for label, *_ in settings}
    speedup = {styles: paired_ratio(runs, f"{styles}/{STANDARD}", f"{styles}/{STANDARD}, 2 ranks")
               for styles in ("bondgran", "builtin")}
    detection = {}
    for styles in ("bondgran", "builtin"):
        rebuilt = table[f"{styles}/{STANDARD}"]["loop_s"]
        never = table[f"{styles}/{NEVER}"]["loop_s"]
        detection[styles] = {"seconds": rebuilt - never, "share": (rebuilt - never) / rebuilt}
    detection["cheaper"] = detection["builtin"]["seconds"] / detection["bondgran"]["seconds"]
    return {"runs": table, "ratio": ratios, "speedup_2_ranks": speedup, "detection": detection,
            "list_build": list_builds(runs, steps)}


def list_builds(runs, steps):
    """The pair-list builds alone, repeat by repeat (the configurations ran one after the other):
    ours is the contact list pair bondgran/contact builds in "Pair" (rebuilding every 10 steps
    less never); LAMMPS's size-binned build is the built-ins' "Neigh" less ours, which holds
    the same bond list (the same bonds) and LAMMPS's reneighbouring bookkeeping, and no pair
    list. Seconds a build, medians; ratio LAMMPS / ours, min / median; ours as a share of our
    step (the standard setting's loop time)."""
    builds = steps // NEIGHBOUR_SETTINGS[STANDARD][1]
    section = lambda name, key: [r["sections"].get(key, 0.0) for r in runs[name]]
    ours = [a - b for a, b in zip(section(f"bondgran/{STANDARD}", "Pair"),
                                  section(f"bondgran/{NEVER}", "Pair"))]
    lammps = [a - b for a, b in zip(section(f"builtin/{STANDARD}", "Neigh"),
                                    section(f"bondgran/{STANDARD}", "Neigh"))]
    # noise can leave no build time at all in a repeat: its ratio is then infinite
    ratios = [b / a if a > 0 else math.inf for a, b in zip(ours, lammps)]
    loops = [r["loop_s"] for r in runs[f"bondgran/{STANDARD}"]]
    return {"builds": builds, "bondgran_s": statistics.median(ours) / builds,
            "lammps_s": statistics.median(lammps) / builds,
            "cheaper": {"min": min(ratios), "median": statistics.median(ratios), "all": ratios},
            "share": statistics.median(a / b for a, b in zip(ours, loops)),
            "neigh_share": statistics.median(
                a / b for a, b in zip(section(f"bondgran/{STANDARD}", "Neigh"), loops))}


def list_build_scaling(datas, repeats, say, steps):
    """The pair-list builds alone (list_builds) at each size, 1 rank: the three configurations
    they need, interleaved."""
    result = {}
    for label, data in datas.items():
        configs = [bench_config(f"{styles}/{name}", data, styles, *NEIGHBOUR_SETTINGS[name],
                                steps[label])
                   for styles, name in (("bondgran", STANDARD), ("builtin", STANDARD),
                                        ("bondgran", NEVER))]
        result[label] = list_builds(interleaved(configs, repeats, say), steps[label])
    return result


def size_scaling(datas, repeats, say, steps, neigh_style="bin"):
    """Our styles at each size on 1 and 2 ranks: ns/atom-step, speed-up, peak memory."""
    configs = [bench_config(f"{label}/np{n}", data, "bondgran", neigh_style, 10, steps[label], n)
               for label, data in datas.items() for n in (1, 2)]
    runs = interleaved(configs, repeats, say)
    table = {name: summary(r) for name, r in runs.items()}
    speedup = {label: paired_ratio(runs, f"{label}/np1", f"{label}/np2") for label in datas}
    return table, speedup


def rank_scaling(full, half, repeats, say, steps):
    """Where the 2-rank time goes, for each set of styles: the pack on 1 and on 2 ranks, and a pack
    of half its size (the same spheres per copy, half the copies) alone on 1 rank and twice at
    once, as two independent 1-rank runs (the slower of the two counts). 1 rank over the two
    halves at once is what 2 ranks could reach on this machine with no decomposition cost
    (the ceiling); 2 ranks over the two halves at once is that cost (ghosts, communication, and
    the waits at each step for the other rank); the two halves at once over one alone is what
    the cores cost each other (shared caches and memory, other load); 1 rank over the half
    alone is how the work grows with the pack. The copies share no bonds, so half of them is
    half the work, split along another axis than the 2-rank run's; the slower of two runs is
    the larger of two noisy times, which makes the ceiling and the decomposition cost read
    low rather than high. Paired repeat by repeat; lists rebuilt every 10 steps."""
    ns, every = NEIGHBOUR_SETTINGS[STANDARD]
    setups = dict(zip(RANK_CONFIGS, ((full, 1, 1), (full, 2, 1), (half, 1, 1), (half, 1, 2))))
    configs = [bench_config(f"{styles}/{name}", data, styles, ns, every, steps, nprocs, at_once)
               for styles in ("bondgran", "builtin")
               for name, (data, nprocs, at_once) in setups.items()]
    runs = interleaved(configs, repeats, say)
    result = {}
    for styles in ("bondgran", "builtin"):
        ratio = lambda a, b: paired_ratio(runs, f"{styles}/{a}", f"{styles}/{b}")
        result[styles] = {
            "runs": {name: summary(runs[f"{styles}/{name}"]) for name in RANK_CONFIGS},
            "speedup": ratio("1 rank", "2 ranks"),
            "ceiling": ratio("1 rank", "two halves at once"),
            "decomposition": ratio("2 ranks", "two halves at once"),
            "cores": ratio("two halves at once", "half, 1 rank"),
            "halving": ratio("1 rank", "half, 1 rank")}
    return result


def copy_counts(spec):
    """NXxNYxNZ as three counts of at least 1."""
    try:
        counts = [int(v) for v in spec.lower().split("x")]
    except ValueError:
        counts = []
    if len(counts) != 3 or min(counts) < 1:
        raise ValueError(f"--copies {spec}: give NXxNYxNZ, three whole numbers of at least 1 "
                         "(e.g. 5x3x2)")
    return counts


def half_copies(spec):
    """The replication of half as many copies (NXxNYxNZ with its last even count halved)."""
    counts = copy_counts(spec)
    even = [k for k, n in enumerate(counts) if n % 2 == 0]
    if not even:
        raise ValueError(f"the ranks part halves the copies {spec} of its pack; give "
                         "--copies a replication with an even count first (e.g. 5x3x2)")
    counts[even[-1]] //= 2
    return "x".join(map(str, counts))


def loop_sections(log):
    """LAMMPS's timing breakdown of the last loop in a log: {section: seconds (avg)}."""
    sections = {}
    for line in log.split("Loop time of")[-1].splitlines():
        name = line.split("|")[0].strip()
        if name in SECTIONS and line.count("|") >= 4:
            sections[name] = float(line.split("|")[2])
    return sections


def steps_for(natoms, atom_steps=3e7):
    """Steps (a multiple of 10, at least 50) for a run of about `atom_steps` atom-steps."""
    return max(50, int(math.ceil(atom_steps / natoms / 10.0)) * 10)
