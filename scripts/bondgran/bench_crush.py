"""What the runs users make cost: the crush ('bench --parts crush') and the uniaxial test
('bench --parts ucs'). The crush runs on size-effect's size-scaled schedule (studies.size_params:
platens at a L0/L for steps L/L0, so that every size reaches the reference scene's strain at its
platen speed per side), end to end on 1 and 2 ranks, and its loop is set against the frozen step
of the same bonded pack (inputs/bench.in), ours and the built-ins', on 1 and 2 ranks, run right
after it."""

import json
import os
import shutil
import statistics
from pathlib import Path

from . import bench, studies
from .engine import peak_memory_mb
from .results import write_json
from .scene import platen_travel

# at least this many spheres: one repeat (a 10^6-sphere repeat takes ~25 min on 2 cores)
ONE_REPEAT = 1_000_000
MIN_FROZEN_STEPS = 120        # 12 list builds at least; 3e7 atom-steps otherwise (bench.steps_for)


def min_median(values):
    return {"min": min(values), "median": statistics.median(values), "all": list(values)}


def frozen_runs(data, natoms):
    """The frozen step of the bonded pack `data`: our styles and the built-ins (gran/hooke +
    harmonic, the same springs), 1 and 2 ranks, lists rebuilt every 10 steps."""
    steps = max(bench.steps_for(natoms), MIN_FROZEN_STEPS)
    return {f"{styles}/np{n}": bench.measured_run(*bench.bench_config(
                "", data, styles, "bin", 10, steps, n)[1:3], nprocs=n)
            for styles in ("bondgran", "builtin") for n in (1, 2)}


def crush_table(params, sizes, repeats, out, say):
    """Per size: the end-to-end rows of the size-scaled crush on 1 and 2 ranks (bench.end_to_end),
    and per repeat the crush loop and the frozen runs on the 1-rank run's bonded pack; returns
    {str(size): {"scene", "rows": {"np1", "np2"}, "loop": ...}} with min / median / all of each
    time, the paired ratios crush / frozen step (ns per atom-step, 1 rank) and the 2-rank
    speed-ups of the crush loop, of our frozen step and of the built-ins'."""
    found = {n: {"np1": [], "np2": [], "frozen": []} for n in sizes}
    for rep in range(repeats):
        for n in sizes:
            if n >= ONE_REPEAT and rep > 0:
                continue
            scene = studies.size_params(params, n)
            for nprocs in (1, 2):
                row = bench.end_to_end(params, n, nprocs, out, scene=scene,
                                       keep_bonded=nprocs == 1)
                found[n][f"np{nprocs}"].append(row)
                say(f"bench: crush, {n} spheres, {nprocs} rank(s), #{rep + 1}: "
                    f"{row['crush_loop']['steps']} steps, loop "
                    f"{bench.ns_per_atom_step(row['crush_loop']):.1f} ns/atom-step, total "
                    f"{row['total_s']:.1f} s, {row['bonds'] - row['bonds_final']} bonds broken, "
                    f"peak {max(row['maxrss_mb']):.0f} MB/rank")
            data = found[n]["np1"][-1]["bonded_data"]
            frozen = frozen_runs(data, found[n]["np1"][-1]["spheres"])
            os.remove(data)
            found[n]["frozen"].append(frozen)
            say(f"bench: frozen step of that pack, #{rep + 1}: " + ", ".join(
                f"{name} {bench.ns_per_atom_step(r):.1f}" for name, r in frozen.items())
                + " ns/atom-step")
    return {str(n): summarise(studies.size_params(params, n), runs)
            for n, runs in found.items() if runs["np1"]}


def summarise(scene, runs):
    """One size's entry of crush_table from its runs (paired repeat by repeat)."""
    ns = bench.ns_per_atom_step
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
    one, two, frozen = runs["np1"], runs["np2"], runs["frozen"]
    loop = {"frozen_ns": {name: min_median([ns(f[name]) for f in frozen])
                          for name in frozen[0]},
            "frozen_steps": frozen[0]["bondgran/np1"]["steps"],
            "crush_over_frozen": min_median([ns(c["crush_loop"]) / ns(f["bondgran/np1"])
                                             for c, f in zip(one, frozen)]),
            "speedup_crush": min_median([a["crush_loop"]["loop_s"] / b["crush_loop"]["loop_s"]
                                         for a, b in zip(one, two)]),
            "speedup_total": min_median([a["total_s"] / b["total_s"] for a, b in zip(one, two)])}
    for styles in ("bondgran", "builtin"):
        loop[f"speedup_frozen_{styles}"] = min_median(
            [f[f"{styles}/np1"]["loop_s"] / f[f"{styles}/np2"]["loop_s"] for f in frozen])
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
        scene = bench.scaled_pack(params, n)
        scene["ucs"]["max_steps"] = max_steps
        folder = Path(out) / f"ucs_{n}_np{nprocs}"
        if folder.exists():
            shutil.rmtree(folder)
        folder.mkdir(parents=True)
        write_json(folder / "scene.json", scene)
        config = ["--config", str(folder / "scene.json")]
        packed, pack_s = bench.bondgran_process(["pack", *config, "--out", str(folder / "pack")],
                                                nprocs)
        proc, ucs_s = bench.bondgran_process(
            ["ucs", "--pack", str(folder / "pack" / "pack.data"), *config,
             "--out", str(folder / "run")], nprocs)
        member = json.loads((folder / "run" / "ucs.json").read_text())["members"][0]
        test_s = json.loads((folder / "run" / "test" / "test.json").read_text())["wall_time_s"]
        log = (folder / "run" / "test" / "ucs.log").read_text()
        # the test's run: the loop of most steps (the script's 'run 0's around it have none)
        loop, _, steps, atoms = max(bench.LOOP.findall(log), key=lambda m: int(m[2]))
        loop_run = {"loop_s": float(loop), "steps": int(steps), "atoms": int(atoms)}
        peak = max(peak_memory_mb(packed) + peak_memory_mb(proc))
        row = {"spheres": int(atoms), "ranks": nprocs, "max_steps": max_steps,
               "pack_s": pack_s, "bond_and_report_s": ucs_s - test_s, "test_s": test_s,
               "total_s": pack_s + ucs_s, "steps": int(steps), "loop_s": float(loop),
               "loop_ns": bench.ns_per_atom_step(loop_run), "maxrss_mb": peak,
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
