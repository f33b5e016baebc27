"""The three stages of a scene run through the lammps Python module: pack, bond, compress (on
every rank of an engine.Runner; rank 0 alone writes files), and the resume of an interrupted
compress run. The commands that run them are in commands/scenes.py."""

import json
import os
import re
import time
from copy import deepcopy
from pathlib import Path

import numpy as np

from . import datafile, geometry as geo, packfiles, packs, runfiles, scene as scn, spherecsv
from .engine import PREAMBLE
from .results import output_folder, write_json, write_text

BOND_JSON = "bond.json"      # the bond stage's summary, with the d0 it used


def gather_spheres(lmp):
    """Positions (N,3) and radii (N,) of all atoms, ordered by atom ID, on every rank. The arrays
    are views of the ctypes buffers gather_atoms fills (owned by Python, valid after the lammps
    object closes): a copy would add 32 MB at 10^6 spheres to the peak of the crush stage,
    which gathers while its LAMMPS still holds everything."""
    n = int(lmp.get_natoms())
    x = np.ctypeslib.as_array(lmp.gather_atoms("x", 1, 3), shape=(n * 3,)).reshape(n, 3)
    r = np.ctypeslib.as_array(lmp.gather_atoms("radius", 1, 1), shape=(n,))
    return x, r


def run_pack(runner, params, out):
    """Stage 1: pack.in -> out/pack.data; returns its summary (also out/pack.json)."""
    pk = params["pack"]
    output_folder(out)
    how = ("geometric (bondgran/pack)" if pk["method"] == "geometric" else
           f"squeeze {pk['t_squeeze']} s + relax {pk['t_relax']} s")
    where = (f"a disc of diameter {pk['side']} m, thickness {pk['thickness']} m"
             if pk["thickness"] > 0 else f"a cube of side {pk['side']} m")
    runner.say(f"pack: {pk['N']} spheres, d in [{pk['dmin']}, {pk['dmax']}] m, "
               f"n(d) ~ d^-{pk['q']}, in {where}, {how}")
    variables = {"method": pk["method"], "N": pk["N"], "seed": pk["seed"], "side": pk["side"],
                 "thickness": pk["thickness"],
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
        # a disc's spheres all lie inside it: the porosity is their volume's share
        "porosity_in_cube": geo.porosity_in_cube(x, r, pk["side"]) if pk["thickness"] == 0
        else 1.0 - float(np.sum(4.0 / 3.0 * np.pi * r ** 3)) / scn.pack_volume(pk),
        "porosity_expected": scn.expected_porosity(pk),
        "diameter_min": 2 * r.min(), "diameter_max": 2 * r.max(),
        "diameter_mean": 2 * r.mean(), "mean_d3": float(np.mean((2 * r) ** 3)),
        "mean_d3_expected": scn.mean_d3(pk),
        "tolerance": pk["tolerance"] if pk["method"] == "geometric" else None,
        "wall_time_s": wall, "ranks": runner.size,
    }
    if runner.root:
        write_json(out / "pack.json", summary)
        spherecsv.write(out / "spheres.csv", x, r)
    runner.say(f"pack: {summary['spheres']} spheres, porosity "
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
        raise packs.PackFormatError(f"{data}: the pack has no spheres")
    return x, r


def run_bond(runner, params, pack_data, out):
    """Stage 2: bond.in -> out/bonded.data; returns its summary (also out/bond.json)."""
    bd = params["bond"]
    output_folder(out)
    x, r = pack_spheres(runner, pack_data)
    gaps = geo.gap_curve(x, r, gap_max=max(1e-3, 0 if bd["d0"] == "auto" else bd["d0"]))
    d0 = bd["d0"]
    if d0 == "auto":
        target = geo.target_bonds(bd, len(r))
        d0 = geo.choose_d0(gaps, target, bd["dp"])
        runner.say(f"bond: d0 = {d0:.3g} m gives the bond count nearest {target} "
                   f"({bd['bonds_per_sphere']} per sphere)")
    runner.say(f"bond: every pair with gap <= {d0:.3g} m or overlap <= {bd['dp']:.3g} m")
    # the pack's arrays (70 MB at 10^6 spheres) are not kept while LAMMPS makes the bonds
    spheres, gap_stats = len(r), geo.gap_statistics(gaps, d0, bd["dp"])
    del x, r, gaps
    variables = {"pack": pack_data, "d0": d0, "dp": bd["dp"], "out": out / "bonded.data"}
    lmp, wall = runner.script("bond.in", variables, out / "bond.log")
    nbonds = int(lmp.get_thermo("bonds"))
    lmp.close()
    summary = dict(geo.bond_counts(d0, bd["dp"], nbonds, spheres), **gap_stats,
                   target_bonds=geo.target_bonds(bd, spheres), wall_time_s=wall, ranks=runner.size)
    if runner.root:
        write_json(out / BOND_JSON, summary)
    runner.say(f"bond: {nbonds} bonds ({summary['mean_bonds_per_sphere']:.2f} per sphere) "
               f"in {wall:.1f} s")
    return summary


def file_bonds(runner, pack, source, params, out):
    """Instead of stage 2: the bonds a pack file gives (GenGeo's connections) written into
    out/bonded.data with reference positions = positions; returns the summary (also
    out/bond.json) with d0 = the longest bond gap (for the ghost cut-off) and the gap rule's
    curve for comparison."""
    output_folder(out)
    gaps = packs.bond_gaps(pack)
    d0 = packs.longest_bond_gap(pack)
    summary = dict(geo.bond_statistics(geo.gap_curve(pack.positions, pack.radii, max(1e-3, d0)), d0,
                                   float(max(0.0, -gaps.min())), len(pack.bonds),
                                   len(pack.ids)),
                   source="file", bond_gap_min=float(gaps.min()),
                   target_bonds=geo.target_bonds(params["bond"], len(pack.ids)), wall_time_s=0.0,
                   ranks=runner.size)
    if runner.root:
        packfiles.import_pack(pack, source, out / "bonded.data",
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
    ghost = ghost_cutoff(mat, geometry["dmax"], d0, sc["skin"])
    limits, tension, compression = scn.break_limits(mat)
    return {"data": data, "out": out, "k": mat["k"], "kc": mat["kc"], "kw": mat["kw"],
            "limits": limits, "tension": tension, "compression": compression,
            "accel": sc["accel"], "dt": sc["dt"], "steps": sc["steps"],
            "dump1": d1, "dump2": d2, "dump3": d3, "dump4": d4,
            "dump_every": params["run"]["dump_every"],
            "thermo": max(1, sc["steps"] // 20), "skin": sc["skin"],
            "ghost": f"{ghost:.6g}", "dt_safety": params["run"]["dt_safety"],
            "restart_every": params["run"]["restart_every"], "touch": "no",
            "z0": repr(float(geometry["lo"][2])), "z1": repr(float(geometry["hi"][2]))}


def ghost_cutoff(material, dmax, d0, skin):
    """The ghost cut-off a run needs: the longest bond that has not broken yet (rest length at
    most dmax + d0, stretched to its tension limit) and twice the skin."""
    kind, tension, _ = scn.break_limits(material)
    longest = dmax + d0
    reach = tension * longest if kind == "strain" else tension
    return longest + reach + 2 * skin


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
            "platen_travel_m": travel, "platen_final_speed": speed, "ranks": runner.size}
    if runner.root:
        runfiles.write_info(out, info)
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
        runfiles.check_outputs(out, variables, runfiles.tidy_outputs(out, last_step=None))
        spherecsv.write(out / runfiles.SPHERES, x, r)
        runfiles.write_info(out, info)
    runner.say(f"{info['scene']}: done in {wall:.1f} s on {runner.size} rank(s)")
    return info


def resume_compress(runner, out):
    """Continues an interrupted compress run in `out` from its newest complete restart file:
    the outputs are cut back to the restart step, then compress.in continues with the run's own
    -var values. Nothing is changed before a complete restart file is found; one the run was
    killed while writing is passed over for the one before."""
    if not (out / runfiles.INFO).exists():
        raise runfiles.OutputError(f"{out}: no {runfiles.INFO}: not a compress run folder, or "
                                   "killed before it started (run it again)")
    info = json.loads((out / runfiles.INFO).read_text())
    step, restart, skipped = runfiles.newest_restart(out)
    for path in skipped:
        runner.say(f"{info['scene']}: passing over {path.name}: it was not written to the end")
    if restart is None:
        raise runfiles.OutputError(f"{out}: no complete restart.<step> file to continue from "
                                   "(run with --restart-every N)")
    runner.say(f"{info['scene']}: resuming from {restart.name}")
    if runner.root:
        runfiles.tidy_outputs(out, step)
    runner.barrier()
    variables = dict(info["variables"], out=out, resume="yes", restart_file=restart)
    # read_restart does not restore the processor grid, and another grid sums the forces in
    # another order: the resumed run takes the original one from the first log
    grid = re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid",
                     (out / "compress.log").read_text())
    if grid and int(np.prod([int(g) for g in grid.groups()])) == runner.size:
        variables["procs"] = " ".join(grid.groups())
    return finish_compress(runner, out, info, variables, f"resume_{step}.log")


def recorded_ranks(out):
    """The rank count a compress run in `out` ran on: run.json's, or (a run killed before it
    finished) the processor grid of its first log; None if neither says."""
    info = Path(out) / runfiles.INFO
    if info.exists():
        ranks = json.loads(info.read_text()).get("ranks")
        if ranks:
            return int(ranks)
    log = Path(out) / "compress.log"
    grid = re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid", log.read_text()) \
        if log.exists() else None
    return int(np.prod([int(g) for g in grid.groups()])) if grid else None


def read_d0(bond_folder):
    """The gap d0 the bond stage used, from its bond.json."""
    return json.loads((Path(bond_folder) / BOND_JSON).read_text())["d0"]


def prepare_pack(runner, params, out, source=None, unit=None, bonds="gap"):
    """The pack data file to bond in out/pack/: made by stage 1 (source None), imported from a
    CSV or GenGeo .geo file (in `unit`), or a data file given; its summary; and with bonds
    "file" the imported Pack whose bonds replace the gap rule (else None)."""
    if source is None:
        return out / "pack" / "pack.data", run_pack(runner, params, out / "pack"), None
    output_folder(out / "pack")
    pack = None
    if source.suffix.lower() in (".csv", ".geo"):
        pack = packfiles.read_pack(source, unit, bonds)
        data = out / "pack" / "pack.data"
        if runner.root:
            packfiles.import_pack(pack, source, data, params["pack"]["density"])
        runner.barrier()
        runner.say(f"pack: {len(pack.ids)} spheres from {source}" + packs.describe(pack))
        source = data
    elif bonds == "file":
        raise packs.PackFormatError(f"{source}: --bonds file needs a .geo pack (a data "
                                     "file's bonds are used as they are by 'compress')")
    elif source.suffix.lower() not in (".data", ".lmp", ".gz", ""):
        raise packs.PackFormatError(f"{source}: not a pack format bondgran reads "
                                    f"('{source.suffix}'): a CSV id,x,y,z,r (.csv), a GenGeo "
                                    "geometry file (.geo, with --unit) or a LAMMPS data file "
                                    "(.data)")
    elif source.resolve() != (out / "pack" / "pack.data").resolve():
        # the run folder keeps its pack, as it does one it made; a file that is no data file is
        # named as the user gave it, not as its copy
        try:
            datafile.atom_count(source)
        except (ValueError, UnicodeDecodeError):
            raise packs.PackFormatError(f"{source}: no 'N atoms' header line: not a LAMMPS data "
                                        "file (packs are read from .csv, .geo and data files)") \
                from None
        if runner.root:
            write_text(out / "pack" / "pack.data", source.read_text())
        runner.barrier()
        source = out / "pack" / "pack.data"
    x, r = pack_spheres(runner, source)
    summary = {"spheres": len(r), "source": str(source),
               "porosity_in_cube": None, "diameter_min": 2 * r.min(),
               "diameter_max": 2 * r.max()}
    if runner.root:
        spherecsv.write(out / "pack" / runfiles.SPHERES, x, r)
    return source, summary, pack if bonds == "file" else None


def member_folder(out, i):
    """The folder of member i of an ensemble in `out`."""
    return Path(out) / f"member_{i:02d}"


def prepare_members(groups, params, seeds, out):
    """This group's members' packs and bonds: for seed i, the pack and bond stages of `params`
    with pack.seed = seeds[i] in out/member_<i>/pack and bond. Returns {i: (d0, set-up
    time)} of this group's members."""
    prepared = {}
    for i in groups.mine(len(seeds)):
        folder = member_folder(out, i)
        p = deepcopy(params)
        p["pack"]["seed"] = seeds[i]
        began = time.perf_counter()
        run_pack(groups.runner.quiet(), p, folder / "pack")
        bond = run_bond(groups.runner.quiet(), p, folder / "pack" / "pack.data",
                        folder / "bond")
        prepared[i] = (bond["d0"], time.perf_counter() - began)
    return prepared


def test_members(groups, prepared, seeds, variants, out, test, observe, describe):
    """Every variant {label: parameters} of a test on each prepared member (prepare_members),
    in out/member_<i>/<label>/: test(runner, parameters, bonded data, d0, folder) runs it,
    observe(folder) reads it (on a group's rank 0) and describe(observation) is its progress
    line. Returns on world rank 0 {label: [observation of each member, in seed order]} (None
    elsewhere); each observation also carries its seed, group and set-up time."""
    runner = groups.runner
    done = {}
    for i, (d0, setup) in prepared.items():
        folder = member_folder(out, i)
        for label, vp in variants.items():
            vp = deepcopy(vp)
            vp["pack"]["seed"] = seeds[i]
            test(runner.quiet(), vp, folder / "bond" / "bonded.data", d0, folder / label)
            if runner.root:
                o = observe(folder / label)
                o.update(seed=seeds[i], group=groups.index, setup_s=setup)
                done[(label, i)] = o
                runner.say(f"member {i} (seed {seeds[i]}) {label}: {describe(o)}")
    gathered = groups.gather(done)
    if gathered is None:
        return None
    return {label: [gathered[(label, i)] for i in range(len(seeds))] for label in variants}
