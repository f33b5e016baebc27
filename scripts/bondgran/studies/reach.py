"""What the model can reach: the ratio UCS / T and Poisson's ratio (and E and the strengths)
over the bonds per sphere of the bond rule and the tension / compression limit ratio (their
geometric mean kept), on the same packs, so that a user knows before calibrating whether a
target ratio is reachable (studies.calibration says so when a target lies outside the map)."""

import math
from copy import deepcopy

from .calibration import tests_summary
from .. import model


def reach(prepare, run_tests, params, bonds_per_sphere, ratios, out, say):
    """One row per cell (bonds per sphere, limit ratio) of the uniaxial and tension tests' means
    and stds: prepare(parameters, folder) makes the members' packs and bonds for a bond rule,
    run_tests(prepared, parameters, label, folder) runs both tests on them and returns
    {test report: observations} (labtests.ensembles.run_tests)."""
    t, c = model.limit_keys(params["material"])
    mean = math.sqrt(params["material"][t] * params["material"][c])
    rows = []
    for bps in bonds_per_sphere:
        p = deepcopy(params)
        p["bond"]["d0"], p["bond"]["bonds_per_sphere"] = "auto", bps
        folder = out / f"bps_{bps:g}"
        prepared = prepare(p, folder)
        for ratio in ratios:
            q = deepcopy(p)
            q["material"][t], q["material"][c] = mean * math.sqrt(ratio), mean / math.sqrt(ratio)
            s = tests_summary(run_tests(prepared, q, f"ratio_{ratio:g}", folder))
            row = {"bonds_per_sphere": bps, "limit_ratio": ratio,
                   "tension_limit": q["material"][t], "compression_limit": q["material"][c],
                   **{f"{name}_{k}": s[name][k] for name in (
                       "ucs_over_tensile", "poisson_ratio_tangent", "youngs_modulus_tangent_pa",
                       "ucs_pa", "tensile_strength_pa") for k in ("mean", "std")},
                   "all_quasi_static": s["all_quasi_static"],
                   "all_real_peaks": s["all_real_peaks"]}
            rows.append(row)
            say(f"reach: {bps:g} bonds per sphere, tension/compression limits {ratio:g}: "
                f"UCS/T {row['ucs_over_tensile_mean']:.3g}, nu "
                f"{row['poisson_ratio_tangent_mean']:.3g}")
    return rows
