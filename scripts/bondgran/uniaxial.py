"""The uniaxial (unconfined) compression test of a bonded sample: inputs/ucs.in on one pack
(run_test), read back and analysed (observe; the reading itself is uniaxial_analysis.py), on an
ensemble of packs (run_members, the members' packs and bonds made by stages.prepare_members),
and its variants compared pack by pack (ladder: the rate ladder of the README).

A test folder holds ucs.dat (a row every few steps), breaks.txt, the final snap.lammpstrj and
bonds.dump, ucs.log and test.json (the parameters, the -var values, the sample's bounds and
cross-section, the wall time, the ranks)."""

import time
from copy import deepcopy
from pathlib import Path

import numpy as np

from . import affine, datafile, labtest, members as mb, statistics as st
from . import uniaxial_analysis as ua
from .engine import INPUTS
from .results import write_json, write_rows

TABLE = "ucs.dat"
SCRIPT = INPUTS / "ucs.in"

# what a user reads off the test: name -> meaning (unit)
OBSERVABLES = {
    "youngs_modulus_tangent_pa": "E, tangent at 50 % of the peak (sample strain) [Pa]",
    "youngs_modulus_secant_pa": "E, secant at 50 % of the peak [Pa]",
    "poisson_ratio_tangent": "Poisson's ratio, tangent at 50 % of the peak",
    "poisson_ratio_secant": "Poisson's ratio, secant at 50 % of the peak",
    "ucs_pa": "UCS, the peak stress [Pa]",
    "strain_at_peak": "axial strain of the sample at the peak",
    "youngs_modulus_platens_pa": "E, tangent at 50 % of the peak, platen strain [Pa]",
    "youngs_modulus_initial_pa": "E, tangent at 2-10 % of the peak [Pa]",
    "poisson_ratio_initial": "Poisson's ratio, tangent at 2-10 % of the peak",
    "youngs_modulus_affine_pa": "E_aff, the affine (Voigt) bound of the bond network [Pa]",
    "poisson_ratio_affine": "nu_aff of the affine bound",
    "platen_strain_at_first_break": "platen strain at the first break",
    "broken_tension_at_peak": "bonds broken in tension at the peak",
    "broken_compression_at_peak": "bonds broken in compression at the peak",
}
# how quasi-static the test ran (not material properties)
DIAGNOSTICS = {
    **labtest.QUASI_STATIC,
    "peak_is_real": "the test went on past the peak to below ucs.stop_fraction of it",
}


def test_variables(params, data, out, d0, geometry):
    """The -var values of ucs.in for the sample in `data` (geometry: stages.pack_geometry)."""
    own = params["ucs"]
    return {**labtest.loading_variables(params, data, out, d0, geometry),
            "kw": params["material"]["kw"], "rate": repr(params["ucs"]["rate"]),
            "final_strain": own["final_strain"], "stop_fraction": own["stop_fraction"],
            "rows": own["rows"], "max_steps": own["max_steps"]}


def read_test(folder):
    """(info, table) of a test folder."""
    return labtest.read_test(folder, TABLE)


def observe(folder):
    """The numbers (uniaxial_analysis.analyse) and curves of one test folder, as the ensemble
    statistics take them: {"values", "curves", "wall_s"}; curves against the sample's axial
    strain up to the peak's row and a little past it."""
    info, table = read_test(folder)
    u = info["parameters"]["ucs"]
    values = ua.analyse(table, info["area_m2"], u["stop_fraction"], u["final_strain"])
    e_aff, nu_aff = affine.of_bonded_data(datafile.read(info["data_file"]),
                                          info["parameters"]["material"]["k"])
    values.update(youngs_modulus_affine_pa=e_aff, poisson_ratio_affine=nu_aff)
    stress, platen, axial, lateral = ua.curves(table, info["area_m2"])
    rising = np.maximum.accumulate(axial)      # the statistics' grid needs a rising strain
    return {"values": values,
            "curves": {"strain": rising, "stress_pa": stress, "lateral": lateral,
                       "intact_fraction": table["bonds"] / table["bonds"][0]},
            "platen_strain": platen,
            "unbalanced": table["unbalanced"], "wall_s": info["wall_time_s"], "dt": info["dt"]}


def _describe(o):
    v = o["values"]
    return (f"UCS {v['ucs_pa']:.4g} Pa at strain {v['strain_at_peak']:.3g}"
            + ("" if v["peak_is_real"] else " (no peak: stopped at final_strain)")
            + f", E {v['youngs_modulus_tangent_pa']:.4g} Pa, nu {v['poisson_ratio_tangent']:.3g}, "
            f"unbalanced {v['unbalanced_loading_median']:.2g}, {v['steps']} steps in "
            f"{o['wall_s']:.1f} s")


def _plot(observations, props, path):
    from . import study_plots     # matplotlib: loaded only to draw
    study_plots.loading(observations, props, "ucs_pa", "UCS", "compressive", path)


TEST = labtest.LabTest(
    name="uniaxial compression", report="ucs", script=SCRIPT.name, table=TABLE,
    variables=test_variables, observe=observe, describe=_describe, observables=OBSERVABLES,
    diagnostics=DIAGNOSTICS, plot=_plot)


def run_test(runner, params, data, d0, out):
    """inputs/ucs.in on the bonded sample `data` (its bond stage's gap d0) into out/; returns
    the test's info (also out/test.json)."""
    return labtest.run_test(TEST, runner, params, data, d0, out)


def run_members(groups, params, seeds, variants, out):
    """Each member's pack and bonds once, then the test of every variant {label: parameters}
    on it (labtest.run_members)."""
    return labtest.run_members(TEST, groups, params, seeds, variants, out)


def write_report(out, params, observations, extra):
    """ucs.json, members.csv and ucs.png (labtest.write_report); returns the report."""
    return labtest.write_report(TEST, out, params, observations, extra, "strain_at_peak")


def rate_variants(params, factors, dampings):
    """The test at rate x f for each f and each damping coefficient: {label: parameters}."""
    variants = {}
    for alpha in dampings:
        for f in factors:
            p = deepcopy(params)
            p["ucs"]["rate"] = params["ucs"]["rate"] * f
            p["ucs"]["damping"] = alpha
            variants[f"rate_x{f:g}_damping{alpha:g}"] = p
    return variants


def ladder(groups, params, count, factors, dampings, out):
    """The test at each rate factor and damping on the same `count` packs; for each damping,
    each rate against the slowest of that damping in units of its pack-to-pack std (paired,
    statistics.compare), and each rate's steps. Writes out/ucs_rates.json and .csv; returns the
    comparison {damping: comparison} on world rank 0 (None elsewhere)."""
    variants = rate_variants(params, factors, dampings)
    seeds = mb.seeds(params, count)
    began = time.perf_counter()
    results = run_members(groups, params, seeds, variants, out)
    if results is None:
        return None
    gate = ("youngs_modulus_tangent_pa", "poisson_ratio_tangent", "ucs_pa")
    comparisons, rows = {}, []
    slowest = min(factors)
    for alpha in dampings:
        labels = [f"rate_x{f:g}_damping{alpha:g}" for f in factors]
        reference = f"rate_x{slowest:g}_damping{alpha:g}"
        found = {label: [_numbers(o) for o in results[label]] for label in labels}
        comparison = st.compare(found, reference, gate)
        comparisons[alpha] = comparison
        for label, f in zip(labels, factors):
            v = comparison["variants"][label]
            row = {"damping": alpha, "rate": params["ucs"]["rate"] * f,
                   "steps_mean": float(np.mean([o["values"]["steps"] for o in results[label]])),
                   "test_s_mean": v["wall_s_mean"], "within_gate": v["within_gate"]}
            for name, e in v["observables"].items():
                row[f"{name}_mean"] = e["mean"]
                row[f"{name}_error_sigma"] = e["error_sigma"]
                row[f"{name}_error_se_sigma"] = e["error_se_sigma"]
            row["all_quasi_static"] = all(o["values"]["quasi_static"] for o in results[label])
            rows.append(row)
    write_rows(Path(out) / "ucs_rates.csv", rows)
    write_json(Path(out) / "ucs_rates.json", st.jsonable({
        "parameters": params, "factors": list(factors), "dampings": list(dampings),
        "members": count, "ranks": groups.world.size, "rows": rows,
        "wall_time_s": time.perf_counter() - began,
        "per_member": {label: labtest.member_rows(obs) for label, obs in results.items()}}))
    return comparisons


def _numbers(observation):
    """An observation with its numeric observables only (the statistics' compare takes
    numbers), without curves: the rates compare numbers."""
    values = {name: observation["values"][name] for name in OBSERVABLES}
    values["unbalanced_loading_median"] = observation["values"]["unbalanced_loading_median"]
    return {"values": values, "curves": {"strain": np.array([0.0, 1.0])},
            "wall_s": observation["wall_s"]}

