"""Calibration to the laboratory tests, and what the model can reach.

The scaling the search rests on (tested): multiplying k, k_c, k_w by lambda and the tests' strain
rates by sqrt(lambda) makes every quasi-static test dynamically similar (the time step, a
fraction of the critical one, shrinks by sqrt(lambda); the positions at each step are the same),
so every stress scales by lambda and no strain or ratio changes. The break limits set the
dimensionless ratios UCS / E and T / E (T: the direct tension test's strength): the tension
limit x mu_t and the compression limit x mu_c are found on an ensemble of packs by a Broyden
search in (log mu_t, log mu_c) on (log(UCS/E), log(T/E)), started from the guess that each
ratio follows its own limit; lambda then gives E exactly.

What the model can reach: the ratio UCS / T and Poisson's ratio over the bonds per sphere
(the bond rule's gap) and the tension / compression limit ratio (their geometric mean kept),
on the same packs; the calibration says so when a target's UCS / T lies outside what the map
reached."""

import math
from copy import deepcopy

import numpy as np

from . import labtest, stages, statistics as st, tension, uniaxial

TESTS = (uniaxial.TEST, tension.TEST)
# target name -> (test report, observable)
TARGETS = {"E": ("ucs", "youngs_modulus_tangent_pa"), "ucs": ("ucs", "ucs_pa"),
           "tensile": ("tension", "tensile_strength_pa")}
STRESSES = {"youngs_modulus_tangent_pa", "ucs_pa", "tensile_strength_pa",
            "youngs_modulus_secant_pa"}
MU_RANGE = (0.05, 20.0)
# a trust region: no limit changes by more than this factor in one step (near a target UCS / T
# the model barely moves, the Jacobian is nearly singular and a full step flies off)
STEP_FACTOR = 2.0
# a target is met within a quarter of the pack-to-pack std (with 4 packs the ensemble mean's own
# standard error is half of it: a tighter gate would chase the packs' noise)
GATE = 0.25


def limit_keys(material):
    """The material's active break-limit keys: lengths, or strains when they are given."""
    if material["tension_strain"] != "off":
        return "tension_strain", "compression_strain"
    return "tension", "compression"


def scaled(params, lam=1.0, mu_t=1.0, mu_c=1.0):
    """The scene with k, k_c, k_w x lam and the tests' strain rates x sqrt(lam) (dynamically
    similar), the tension limit x mu_t and the compression limit x mu_c."""
    p = deepcopy(params)
    for key in ("k", "kc", "kw"):
        p["material"][key] *= lam
    for section in ("ucs", "tension", "brazilian"):
        p[section]["rate"] *= math.sqrt(lam)
    t, c = limit_keys(p["material"])
    p["material"][t] *= mu_t
    p["material"][c] *= mu_c
    return p


def run_tests(groups, prepared, seeds, params, label, out):
    """The uniaxial and tension tests of `params` on the prepared members, in
    out/member_<i>/<label>_<test>/: {test report: [observation of each member]} on every
    rank."""
    found = {}
    for test in TESTS:
        def run(runner, p, data, d0, folder, test=test):
            return labtest.run_test(test, runner, p, data, d0, folder)

        results = stages.test_members(groups, prepared, seeds, {f"{label}_{test.report}": params},
                                      out, run, test.observe, test.describe)
        found[test.report] = None if results is None else results[f"{label}_{test.report}"]
    return groups.share(found)


def summary(found):
    """The statistics of E, nu, UCS and T over the members, and of UCS / T pack by pack (the
    two tests run on the same packs)."""
    ucs, pull = found["ucs"], found["tension"]
    ratio = [u["values"]["ucs_pa"] / t["values"]["tensile_strength_pa"]
             for u, t in zip(ucs, pull)]
    return {"youngs_modulus_tangent_pa": st.statistics(
                [o["values"]["youngs_modulus_tangent_pa"] for o in ucs]),
            "poisson_ratio_tangent": st.statistics(
                [o["values"]["poisson_ratio_tangent"] for o in ucs]),
            "ucs_pa": st.statistics([o["values"]["ucs_pa"] for o in ucs]),
            "tensile_strength_pa": st.statistics(
                [o["values"]["tensile_strength_pa"] for o in pull]),
            "youngs_modulus_tension_pa": st.statistics(
                [o["values"]["youngs_modulus_tangent_pa"] for o in pull]),
            "ucs_over_tensile": st.statistics(ratio),
            "all_quasi_static": all(o["values"]["quasi_static"] for o in ucs + pull),
            "all_real_peaks": all(o["values"]["peak_is_real"] for o in ucs + pull)}


def mismatch(stats, targets):
    """(log((UCS/E) / target's), log((T/E) / target's)) of an ensemble."""
    e = stats["youngs_modulus_tangent_pa"]["mean"]
    return np.array([math.log(stats["ucs_pa"]["mean"] / e / (targets["ucs"] / targets["E"])),
                     math.log(stats["tensile_strength_pa"]["mean"] / e
                              / (targets["tensile"] / targets["E"]))])


def within(stats, targets, lam, gate=GATE):
    """Whether UCS and T, stresses x lam, are within `gate` pack-to-pack std of their targets
    (E is met exactly by lam)."""
    return all(abs(stats[name]["mean"] - targets[key] / lam)
               < gate * stats[name]["std"] for key, name in (("ucs", "ucs_pa"),
                                                           ("tensile", "tensile_strength_pa")))


def search(evaluate, targets, iterations):
    """Broyden's method in x = (log mu_t, log mu_c) on the mismatch, from x = 0 with the
    Jacobian guess [[0, 1], [1, 0]] (UCS follows the compression limit, T the tension limit),
    each step shortened to change no limit by more than STEP_FACTOR, until both targets are
    within the gate; evaluate(mu_t, mu_c) returns the summary of that
    ensemble. Returns the evaluations [(mu_t, mu_c, summary, lambda)] and the best's index."""
    x = np.zeros(2)
    jacobian = np.array([[0.0, 1.0], [1.0, 0.0]])
    done, previous = [], None
    low, high = math.log(MU_RANGE[0]), math.log(MU_RANGE[1])
    for _ in range(iterations):
        stats = evaluate(math.exp(x[0]), math.exp(x[1]))
        lam = targets["E"] / stats["youngs_modulus_tangent_pa"]["mean"]
        f = mismatch(stats, targets)
        done.append((math.exp(x[0]), math.exp(x[1]), stats, lam))
        if within(stats, targets, lam):
            break
        if previous is not None:
            dx, df = x - previous[0], f - previous[1]
            if dx @ dx > 0:
                jacobian += np.outer(df - jacobian @ dx, dx) / (dx @ dx)
        previous = (x.copy(), f)
        try:
            step = np.linalg.solve(jacobian, -f)
        except np.linalg.LinAlgError:
            step = -f[::-1]
        reach = math.log(STEP_FACTOR)
        step *= min(1.0, reach / max(float(np.abs(step).max()), 1e-300))
        x = np.clip(x + step, low, high)
    best = min(range(len(done)), key=lambda k: float(np.abs(mismatch(done[k][2], targets)).sum()))
    return done, best


def reach(groups, params, seeds, bonds_per_sphere, ratios, out, say):
    """UCS / T, nu, E and the strengths on the members for each bonds-per-sphere target and each
    tension / compression limit ratio (the limits' geometric mean kept): one row per cell."""
    t, c = limit_keys(params["material"])
    mean = math.sqrt(params["material"][t] * params["material"][c])
    rows = []
    for bps in bonds_per_sphere:
        p = deepcopy(params)
        p["bond"]["d0"], p["bond"]["bonds_per_sphere"] = "auto", bps
        prepared = stages.prepare_members(groups, p, seeds, out / f"bps_{bps:g}")
        for ratio in ratios:
            q = deepcopy(p)
            q["material"][t], q["material"][c] = mean * math.sqrt(ratio), mean / math.sqrt(ratio)
            found = run_tests(groups, prepared, seeds, q, f"ratio_{ratio:g}",
                              out / f"bps_{bps:g}")
            s = summary(found)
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
