"""The uniaxial test's rate ladder (ucs-rates): the test at several strain rates and dampings on
the same packs, each rate against the slowest of its damping pack by pack in units of the
pack-to-pack std (analyses.statistics.compare): where the test is quasi-static. The command
runs the variants (labtests.ensembles.run_members); this module makes them and reads what they
gave."""

from copy import deepcopy
from pathlib import Path

import numpy as np

from .. import model
from ..analyses import statistics as st
from ..formats.files import write_json, write_rows
from ..labtests import base

# what the ladder compares each rate on
GATE = ("youngs_modulus_tangent_pa", "poisson_ratio_tangent", "ucs_pa", "strain_at_peak")


def label(factor, damping):
    return f"rate_x{factor:g}_damping{damping:g}"


def rate_variants(params, factors, dampings):
    """The test at rate x f for each f and each damping coefficient: {label: parameters}
    (with rate = auto, ucs.transits / f)."""
    variants = {}
    for alpha in dampings:
        for f in factors:
            p = deepcopy(params)
            if params["ucs"]["rate"] == "auto":
                p["ucs"]["transits"] = model.transits(params) / f
            else:
                p["ucs"]["rate"] = params["ucs"]["rate"] * f
            p["ucs"]["damping"] = alpha
            variants[label(f, alpha)] = p
    return variants


def ladder(test, results, params, factors, dampings, out, extra):
    """For each damping, each rate of `results` ({label: [observation of each member]} of
    rate_variants' variants of `test`, the uniaxial labtests.base.LabTest) against the slowest
    of that damping (statistics.compare) and each rate's steps. Writes out/ucs_rates.json and
    .csv (extra: the members, ranks, wall time); returns {damping: comparison}."""
    comparisons, rows = {}, []
    slowest = min(factors)
    for alpha in dampings:
        labels = [label(f, alpha) for f in factors]
        found = {name: [_numbers(test, o) for o in results[name]] for name in labels}
        comparison = st.compare(found, label(slowest, alpha), GATE)
        comparisons[alpha] = comparison
        for name, f in zip(labels, factors):
            v = comparison["variants"][name]
            row = {"damping": alpha, "rate_factor": f,
                   "rate": (f"auto, {model.transits(params) / f:g} transits"
                            if params["ucs"]["rate"] == "auto" else params["ucs"]["rate"] * f),
                   "steps_mean": float(np.mean([o["values"]["steps"] for o in results[name]])),
                   "test_s_mean": v["wall_s_mean"], "within_gate": v["within_gate"]}
            for observable, e in v["observables"].items():
                row[f"{observable}_mean"] = e["mean"]
                row[f"{observable}_error_sigma"] = e["error_sigma"]
                row[f"{observable}_error_se_sigma"] = e["error_se_sigma"]
            row["all_quasi_static"] = all(o["values"]["quasi_static"] for o in results[name])
            rows.append(row)
    write_rows(Path(out) / "ucs_rates.csv", rows)
    write_json(Path(out) / "ucs_rates.json", st.jsonable({
        "parameters": params, "factors": list(factors), "dampings": list(dampings), **extra,
        "rows": rows,
        "per_member": {name: base.member_rows(obs) for name, obs in results.items()}}))
    return comparisons


def _numbers(test, observation):
    """An observation with its numeric observables only (the statistics' compare takes
    numbers), without curves: the rates compare numbers."""
    values = {name: observation["values"][name] for name in test.observables}
    for statistic in ("unbalanced_loading_median", "unbalanced_loading_p95"):
        values[statistic] = observation["values"][statistic]
    return {"values": values, "curves": {"strain": np.array([0.0, 1.0])},
            "wall_s": observation["wall_s"]}
