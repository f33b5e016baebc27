"""The crush test on an ensemble of equally valid packs: K packs that differ only by pack.seed,
the crush scene on each (spread over MPI groups, pipeline.ensemble.Groups), and what a user
reads off a crush (observe): E, the peak stress, the first break, the fragments, ... with their
statistics (analyses.statistics) and the mean curves on a common strain grid. Variants of the
crush (another dt, another platen acceleration, another size: studies.variants) run on the same
packs, so that their differences are paired pack by pack (run_ladder); the commands of ensemble,
loading-rate, size-effect, accuracy and calibrate build on it, and draw what it returns
(figures.studies)."""

import time

import numpy as np

from ..analyses import statistics as st
from ..analyses.tables import first_break
from ..formats.files import write_json, write_rows
from ..pipeline import compress, ensemble, stages
from ..pipeline.runfolder import RunFolder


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
    """The observables (OBSERVABLES, ENERGY) and curves of one crush run (a RunFolder), from
    StressStrain, Fragments and the steps table."""
    from ..analyses.frames import Fragments, StressStrain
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


def crush_members(groups, prepared, seeds, variants, out):
    """The crush scene of every variant {label: parameters} on each prepared member, in
    out/member_<i>/<label>/ (ensemble.test_members): {label: [observe() of each member]} on world
    rank 0, None elsewhere."""
    def crush(runner, params, data, d0, folder):
        compress.run_compress(runner, params, "crush", data, d0, folder)

    return ensemble.test_members(groups, prepared, seeds, variants, out, crush,
                                 lambda folder: observe(RunFolder(folder)), _describe)


def _describe(o):
    v = o["values"]
    first = ("no break" if v["strain_at_first_break"] is None else
             f"first break at strain {v['strain_at_first_break']:.3g}")
    return (f"E = {v['youngs_modulus_pa']:.4g} Pa, peak {v['peak_stress_pa']:.4g} Pa, {first}, "
            f"crush {o['wall_s']:.1f} s")


def run_members(groups, params, seeds, variants, out):
    """prepare_members, then crush_members: each member's pack and bonds once, then every
    variant's crush on them (variants change the crush or the material, not the pack)."""
    return crush_members(groups, stages.prepare_members(groups, params, seeds, out), seeds,
                         variants, out)


def member_rows(observations):
    """One CSV row per member: seed, group, times and every observable."""
    return [{"member": i, "seed": o["seed"], "group": o["group"], "setup_s": o["setup_s"],
             "crush_s": o["wall_s"], **o["values"]} for i, o in enumerate(observations)]


def write_ensemble(out, params, observations, extra):
    """ensemble.json (parameters, members, statistics, curve bands) and members.csv; returns the
    report."""
    summary = st.summarise(observations)
    bands = summary["curves"]
    report = {"parameters": params, **extra, "members": member_rows(observations),
              "statistics": summary["statistics"], "strain": summary["strain"],
              "curves": {name: {k: v for k, v in band.items() if k != "members"}
                         for name, band in bands.items()}}
    write_json(out / "ensemble.json", st.jsonable(report))
    write_rows(out / "members.csv", member_rows(observations))
    return report


def run_ladder(groups, params, members, variants, reference, out, name, meaning, sweep):
    """Variants of the crush ({label: parameters}) on the same `members` packs, each compared
    with the `reference` variant pack by pack (compare), and the recommended variant: the one
    with the largest sweep(parameters) (e.g. its dt) whose observables are all within
    st.GATE_SIGMA of the reference's. Writes out/<name>.json (parameters, comparison, members),
    out/<name>.csv (one row per variant) and out/<name>.png; returns the comparison on world
    rank 0 (None elsewhere)."""
    world = groups.world
    seeds = ensemble.seeds(params, members)
    world.say(f"{name}: {len(variants)} variants ({meaning}) on {members} packs, "
              f"{groups.count} group(s)")
    began = time.perf_counter()
    results = run_members(groups, params, seeds, variants, out)
    if not world.root:
        return None
    comparison = st.compare(results, reference, tuple(OBSERVABLES))
    comparison["wall_time_s"] = time.perf_counter() - began
    comparison["recommended"] = recommend(comparison, variants, sweep)
    rows = ladder_rows(comparison, variants)
    write_rows(out / f"{name}.csv", rows)
    write_json(out / f"{name}.json", st.jsonable({
        "parameters": params, "meaning": meaning, "ranks": world.size, "groups": groups.count,
        "variants": {label: {"crush": p["crush"], "material": p["material"]}
                     for label, p in variants.items()},
        **{k: v for k, v in comparison.items() if k != "bands"},
        "members": {label: member_rows(obs) for label, obs in results.items()}}))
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


def run_ensembles(groups, scenes, count, out, say=None):
    """An ensemble of `count` packs for each parameter set of scenes {label: parameters}, in
    out/<label>/; returns {label: (parameters, observations, wall time)} on world rank 0 (None
    elsewhere)."""
    found = {}
    for label, p in scenes.items():
        if say:
            say(label, p)
        start = time.perf_counter()
        results = run_members(groups, p, ensemble.seeds(p, count), {"crush": p}, out / label)
        if groups.world.root:
            found[label] = (p, results["crush"], time.perf_counter() - start)
    return found if groups.world.root else None


def size_rows(found):
    """One row per size (found: run_ensembles' {label: (parameters, observations, wall
    time)}): the pack, the loading, mean/std/95 % interval of the mean of E, the
    peak stress and the strain at first break."""
    rows = []
    for p, observations, wall in found.values():
        row = {"spheres": p["pack"]["N"], "side": p["pack"]["side"],
               "steps": p["crush"]["steps"], "accel": p["crush"]["accel"],
               "members": len(observations), "wall_s": wall}
        for name in ("youngs_modulus_pa", "peak_stress_pa", "strain_at_first_break",
                     "fragments_final"):
            s = st.statistics([o["values"][name] for o in observations])
            row.update({f"{name}_mean": s["mean"], f"{name}_std": s["std"],
                        f"{name}_ci_lo": s["ci"][0] if s["ci"] else None,
                        f"{name}_ci_hi": s["ci"][1] if s["ci"] else None})
        rows.append(row)
    return rows
