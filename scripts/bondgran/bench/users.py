"""What the runs users make cost: 'run' end to end ('bench --parts endtoend'), with each optional
output switched off ('outputs'), the crush ('crush') and the uniaxial test ('ucs'). The crush
runs on size-effect's size-scaled schedule (studies.variants.size_params:
platens at a L0/L for steps L/L0, so that every size reaches the reference scene's strain at its
platen speed per side), end to end on 1 and 2 ranks, and its loop is set against the frozen step
of the same bonded pack (inputs/bench.in), ours and the built-ins', on 1 and 2 ranks, run right
after it."""

import json
import os
import shutil
import statistics
import subprocess
import time
from copy import deepcopy
from pathlib import Path

from . import frozen
from ..engine import INPUTS, MAXRSS, error_message, mpirun_prefix, peak_memory_mb, subprocess_env
from ..formats.files import write_json
from ..pipeline import compress
from ..scene import platen_travel
from ..studies import variants

# at least this many spheres: one repeat (a 10^6-sphere repeat takes ~25 min on 2 cores)
ONE_REPEAT = 1_000_000
MIN_FROZEN_STEPS = 120        # 12 list builds at least; 3e7 atom-steps otherwise (bench.steps_for)


def min_median(values):
    return {"min": min(values), "median": statistics.median(values), "all": list(values)}


def frozen_runs(data, natoms):
    """The frozen step of the bonded pack `data`: our styles and the built-ins (gran/hooke +
    harmonic, the same springs), 1 and 2 ranks, lists rebuilt every 10 steps."""
    steps = max(frozen.steps_for(natoms), MIN_FROZEN_STEPS)
    return {f"{styles}/np{n}": frozen.measured_run(*frozen.bench_config(
                "", data, styles, "bin", 10, steps, n)[1:3], nprocs=n)
            for styles in ("bondgran", "builtin") for n in (1, 2)}


def crush_table(params, sizes, repeats, out, say):
    """Per size: the end-to-end rows of the size-scaled crush on 1 and 2 ranks (end_to_end),
    and per repeat the crush loop and the frozen runs on the 1-rank run's bonded pack; returns
    {str(size): {"scene", "rows": {"np1", "np2"}, "loop": ...}} with min / median / all of each
    time, the paired ratios crush / frozen step (ns per atom-step, 1 rank) and the 2-rank
    speed-ups of the crush loop, of our frozen step and of the built-ins'."""
    found = {n: {"np1": [], "np2": [], "frozen": []} for n in sizes}
    for rep in range(repeats):
        for n in sizes:
            if n >= ONE_REPEAT and rep > 0:
                continue
            scene = variants.size_params(params, n)
            for nprocs in (1, 2):
                row = end_to_end(params, n, nprocs, out, scene=scene,
                                 keep_bonded=nprocs == 1)
                found[n][f"np{nprocs}"].append(row)
                say(f"bench: crush, {n} spheres, {nprocs} rank(s), #{rep + 1}: "
                    f"{row['crush_loop']['steps']} steps, loop "
                    f"{frozen.ns_per_atom_step(row['crush_loop']):.1f} ns/atom-step, total "
                    f"{row['total_s']:.1f} s, {row['bonds'] - row['bonds_final']} bonds broken, "
                    f"peak {max(row['maxrss_mb']):.0f} MB/rank")
            data = found[n]["np1"][-1]["bonded_data"]
            frozen_step = frozen_runs(data, found[n]["np1"][-1]["spheres"])
            os.remove(data)
            found[n]["frozen"].append(frozen_step)
            say(f"bench: frozen step of that pack, #{rep + 1}: " + ", ".join(
                f"{name} {frozen.ns_per_atom_step(r):.1f}" for name, r in frozen_step.items())
                + " ns/atom-step")
    return {str(n): summarise(variants.size_params(params, n), runs)
            for n, runs in found.items() if runs["np1"]}


def summarise(scene, runs):
    """One size's entry of crush_table from its runs (paired repeat by repeat)."""
    ns = frozen.ns_per_atom_step
    rows = {}
    for key in ("np1", "np2"):
        rs = runs[key]
        row = {k: rs[0][k] for k in ("spheres", "ranks", "porosity", "bonds", "bonds_final",
                                     "first_break_step")}
        for k in ("pack_s", "bond_s", "crush_s", "analyses_s", "total_s"):
            row[k] = min_median([r[k] for r in rs])
        row["steps"] = rs[0]["crush_loop"]["steps"]
        row["bonds_broken"] = row["bonds"] - row["bonds_final"]
        row["crush_ns"] = min_median([ns(r["crush_loop"]) for r in rs])
        row["crush_sections"] = rs[0]["crush_loop"]["sections"]
        row["maxrss_mb"] = max(max(r["maxrss_mb"]) for r in rs)
        row["bytes_per_sphere"] = row["maxrss_mb"] * 2 ** 20 / row["spheres"]
        row["repeats"] = len(rs)
        rows[key] = row
    one, two, frozen_rows = runs["np1"], runs["np2"], runs["frozen"]
    loop = {"frozen_ns": {name: min_median([ns(f[name]) for f in frozen_rows])
                          for name in frozen_rows[0]},
            "frozen_steps": frozen_rows[0]["bondgran/np1"]["steps"],
            "crush_over_frozen": min_median([ns(c["crush_loop"]) / ns(f["bondgran/np1"])
                                             for c, f in zip(one, frozen_rows)]),
            "speedup_crush": min_median([a["crush_loop"]["loop_s"] / b["crush_loop"]["loop_s"]
                                         for a, b in zip(one, two)]),
            "speedup_total": min_median([a["total_s"] / b["total_s"] for a, b in zip(one, two)])}
    for styles in ("bondgran", "builtin"):
        loop[f"speedup_frozen_{styles}"] = min_median(
            [f[f"{styles}/np1"]["loop_s"] / f[f"{styles}/np2"]["loop_s"] for f in frozen_rows])
    travel, speed = platen_travel(scene["crush"])
    return {"accel": scene["crush"]["accel"], "side": scene["pack"]["side"],
            "strain": 2 * travel / scene["pack"]["side"], "final_speed": speed, "rows": rows,
            "loop": loop}


def ucs_rows(params, sizes, nprocs, out, say, max_steps=0):
    """One uniaxial test end to end on a pack of each size (bench.scaled_pack: the reference
    material and strain rate), on nprocs ranks, each rank under /usr/bin/time, once: 'bondgran
    pack', then 'bondgran ucs --pack' on it (its bonds, the test, its report). The wall time of
    each, of the test alone (test.json), its steps and loop (LAMMPS's), the peak memory per rank,
    and E, nu, UCS and whether it ran quasi-static and past its peak. max_steps > 0 stops each
    test there (ucs.max_steps): its row times the test's first steps, not properties."""
    table = {}
    for n in sizes:
        scene = scaled_pack(params, n)
        scene["ucs"]["max_steps"] = max_steps
        folder = Path(out) / f"ucs_{n}_np{nprocs}"
        if folder.exists():
            shutil.rmtree(folder)
        folder.mkdir(parents=True)
        write_json(folder / "scene.json", scene)
        config = ["--config", str(folder / "scene.json")]
        packed, pack_s = bondgran_process(["pack", *config, "--out", str(folder / "pack")],
                                          nprocs)
        proc, ucs_s = bondgran_process(
            ["ucs", "--pack", str(folder / "pack" / "pack.data"), *config,
             "--out", str(folder / "run")], nprocs)
        member = json.loads((folder / "run" / "ucs.json").read_text())["members"][0]
        test_s = json.loads((folder / "run" / "test" / "test.json").read_text())["wall_time_s"]
        log = (folder / "run" / "test" / "ucs.log").read_text()
        # the test's run: the loop of most steps (the script's 'run 0's around it have none)
        loop, _, steps, atoms = max(frozen.LOOP.findall(log), key=lambda m: int(m[2]))
        loop_run = {"loop_s": float(loop), "steps": int(steps), "atoms": int(atoms)}
        peak = max(peak_memory_mb(packed) + peak_memory_mb(proc))
        row = {"spheres": int(atoms), "ranks": nprocs, "max_steps": max_steps,
               "pack_s": pack_s, "bond_and_report_s": ucs_s - test_s, "test_s": test_s,
               "total_s": pack_s + ucs_s, "steps": int(steps), "loop_s": float(loop),
               "loop_ns": frozen.ns_per_atom_step(loop_run), "maxrss_mb": peak,
               "bytes_per_sphere": peak * 2 ** 20 / int(atoms),
               **{k: member[k] for k in ("youngs_modulus_tangent_pa", "poisson_ratio_tangent",
                                         "ucs_pa", "quasi_static", "peak_is_real")}}
        table[f"{n}/np{nprocs}"] = row
        say(f"bench: ucs, {n} spheres, {nprocs} rank(s): {row['steps']} steps, total "
            f"{row['total_s']:.1f} s (pack {pack_s:.1f} s, test {test_s:.1f} s, "
            f"{row['loop_ns']:.1f} ns/atom-step), peak {peak:.0f} MB/rank")
        shutil.rmtree(folder / "run")
        shutil.rmtree(folder / "pack")
    return table


def scaled_pack(params, n):
    """The parameters for a pack of n spheres in a cube scaled to keep the porosity:
    side = side_ref * (n / N_ref)^(1/3); the scenes are unchanged."""
    p = deepcopy(params)
    p["pack"]["N"] = n
    p["pack"]["side"] = params["pack"]["side"] * (n / params["pack"]["N"]) ** (1.0 / 3.0)
    return p


def end_to_end(params, n, nprocs, out, scene=None, keep_bonded=False):
    """'bondgran run --scenes crush' for a pack of n spheres (scaled_pack, or the parameters
    `scene`) on nprocs ranks, each rank under /usr/bin/time: the wall time of each stage (pack,
    bond, crush, analyses and figures), of the whole process, the peak resident memory of each
    rank, the bonds and the crush loop (LAMMPS's loop time and sections). The run folder is
    removed (10^6 spheres leave 2 GB of dumps); keep_bonded keeps its bonded pack as
    `bonded.data` beside it (the row's "bonded_data")."""
    folder = Path(out) / f"endtoend_{n}_np{nprocs}"
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    write_json(folder / "scene.json", scene or scaled_pack(params, n))
    proc, wall = bondgran_process(["run", "--scenes", "crush", "--config",
                                   str(folder / "scene.json"), "--out", str(folder / "run")],
                                  nprocs)
    result = json.loads((folder / "run" / "summary.json").read_text())
    crush = result["scenes"]["crush"]
    log = (folder / "run" / "crush" / "compress.log").read_text()
    loop, _, steps, atoms = frozen.LOOP.findall(log)[-1]
    row = {"spheres": result["pack"]["spheres"], "ranks": nprocs,
           "porosity": result["pack"]["porosity_in_cube"], "bonds": result["bond"]["bonds"],
           "pack_s": result["pack"]["wall_time_s"], "bond_s": result["bond"]["wall_time_s"],
           "crush_s": crush["wall_time_s"], "analyses_s": result["report_wall_time_s"],
           "total_s": wall, "maxrss_mb": peak_memory_mb(proc),
           "bonds_final": crush["bonds_final"], "first_break_step": crush["first_break_step"],
           "crush_loop": {"loop_s": float(loop), "steps": int(steps), "atoms": int(atoms),
                          "sections": frozen.loop_sections(log)}}
    if keep_bonded:
        row["bonded_data"] = str(folder / "bonded.data")
        shutil.move(str(folder / "run" / "bond" / "bonded.data"), row["bonded_data"])
    shutil.rmtree(folder / "run")
    return row


def bondgran_process(args, nprocs):
    """'python3 -m bondgran --quiet ARGS' on nprocs ranks, each rank under /usr/bin/time (for
    peak_memory_mb): (the finished process, its wall time); stops with its error if it failed."""
    cmd = (mpirun_prefix(nprocs) if nprocs > 1 else []) + [
        "/usr/bin/time", "-f", f"{MAXRSS} %M", "/usr/bin/python3", "-m", "bondgran", "--quiet",
        *args]
    env = subprocess_env()
    env["PYTHONPATH"] = str(Path(__file__).resolve().parents[1])     # this package
    start = time.perf_counter()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}):\n"
                           f"{error_message(proc.stdout + proc.stderr)}")
    return proc, wall


def end_to_end_table(params, sizes, repeats, out, say):
    """end_to_end for every size on 1 and 2 ranks, interleaved, `repeats` times; per size and
    rank count the minimum and median of each time, the largest peak memory of a rank, and
    the 2-rank speed-up of the total (paired)."""
    rows = {}
    for rep in range(repeats):
        for n in sizes:
            for nprocs in (1, 2):
                row = end_to_end(params, n, nprocs, out)
                rows.setdefault(f"{n}/np{nprocs}", []).append(row)
                say(f"bench: end to end, {n} spheres, {nprocs} rank(s), #{rep + 1}: pack "
                    f"{row['pack_s']:.1f} s, bond {row['bond_s']:.1f} s, crush "
                    f"{row['crush_s']:.1f} s, analyses {row['analyses_s']:.1f} s, total "
                    f"{row['total_s']:.1f} s, peak {max(row['maxrss_mb']):.0f} MB/rank")
    table = {}
    for key, runs in rows.items():
        entry = {k: runs[0][k] for k in ("spheres", "ranks", "porosity", "bonds",
                                         "bonds_final", "first_break_step")}
        for k in ("pack_s", "bond_s", "crush_s", "analyses_s", "total_s"):
            values = [r[k] for r in runs]
            entry[k] = {"min": min(values), "median": statistics.median(values)}
        entry["maxrss_mb"] = max(max(r["maxrss_mb"]) for r in runs)
        entry["bytes_per_sphere"] = entry["maxrss_mb"] * 2 ** 20 / entry["spheres"]
        entry["repeats"] = len(runs)
        table[key] = entry
    for n in sizes:
        one, two = rows[f"{n}/np1"], rows[f"{n}/np2"]
        ratios = [a["total_s"] / b["total_s"] for a, b in zip(one, two)]
        table[f"{n}/np2"]["speedup_total"] = {"min": min(ratios),
                                              "median": statistics.median(ratios)}
    return table


def output_costs(params, data, d0, geometry, out, repeats, say):
    """The crush scene with each optional output switched off in turn (same physics)."""
    variants = {"all outputs": {}, "no energy columns": {"energy": 0},
                "no snapshots": {"snapshots": 0}, "no break log": {"breaklog": 0},
                "table only": {"energy": 0, "snapshots": 0, "breaklog": 0}}
    configs = []
    for name, switches in variants.items():
        folder = Path(out) / ("outputs_" + name.replace(" ", "_"))
        folder.mkdir(parents=True, exist_ok=True)
        variables = compress.compress_variables(params, "crush", data, folder, d0, geometry)
        variables.update(switches)
        configs.append((name, INPUTS / "compress.in", variables, 1, 1))
    runs = frozen.interleaved(configs, repeats, say)
    table = {name: frozen.summary(r) for name, r in runs.items()}
    return {name: {"loop_s": t["loop_s"], "loop_s_min": t["loop_s_min"],
                   "relative": frozen.paired_ratio(runs, name, "all outputs"),
                   "output_s": t["sections"]["Output"], "modify_s": t["sections"]["Modify"]}
            for name, t in table.items()}
