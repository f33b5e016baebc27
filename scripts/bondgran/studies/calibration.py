"""Calibration: the stiffnesses k, k_c, k_w and the break limits that give target properties,
either on the crush (E and its strength, the peak stress, or its strain at the first break: one
factor mu on both limits) or on the quasi-static tests (E, UCS and the direct tensile strength
T: a factor mu_t on the tension limit and mu_c on the compression limit), with a check run on a
fresh pack; with a target nu as well, in the parallel model, a factor mu_s on its k_s / k_n,
the lever of nu). One core for both: the scaling, the gate and the search; the caller runs the
ensembles (the search's evaluate) and reports.

The scaling (tested): multiplying k, k_c, k_w by lambda with the loading made dynamically
similar (the crush: platen acceleration x lambda, dt / sqrt(lambda); the quasi-static tests:
strain rates x sqrt(lambda), their time step a fraction of the critical one) gives the same
positions at each step, so every stress scales by exactly lambda and no strain or ratio
changes: lambda gives the E target exactly. The break limits set the dimensionless ratios
(strength / E or the first-break strain; UCS / E and T / E), which depend on the limits in ways
only an ensemble of packs tells (the intact pack stiffens with strain, the fit and the peak move
with the breaking): Broyden's method in the logs of the limit factors (in one dimension the
secant method), started from the guess that each ratio follows its own limit, until the targets
are within a gate of the pack-to-pack scatter."""

import math
from copy import deepcopy

import numpy as np

from .. import model
from ..analyses import statistics as st

# the crush's targets: name -> observable (studies.crush.OBSERVABLES), its stresses, the range
# of its limit factor
CRUSH_TARGETS = {"E": "youngs_modulus_pa", "strength": "peak_stress_pa",
                 "first_break_strain": "strain_at_first_break"}
CRUSH_STRESSES = ("youngs_modulus_pa", "peak_stress_pa", "stress_at_first_break_pa")
CRUSH_MU_RANGE = (0.2, 5.0)
# the quasi-static tests' targets: name -> (test report, observable); the range of mu_t, mu_c
TEST_TARGETS = {"E": ("ucs", "youngs_modulus_tangent_pa"), "ucs": ("ucs", "ucs_pa"),
                "tensile": ("tension", "tensile_strength_pa"),
                "nu": ("ucs", "poisson_ratio_tangent")}
# d log(nu) / d log(k_s / k_n), the search's first guess: a stiffer shear spring makes the
# lateral strain smaller (the parallel model's defaults, 2 packs paired: k_s / k_n 0.4 -> 0.2
# raised nu from 0.1515 to 0.2145, a slope of -0.50)
NU_SLOPE = -0.5
TEST_MU_RANGE = (0.05, 20.0)
# a trust region of the tests' search: no limit changes by more than this factor in one step
# (near a target UCS / T the model barely moves, the Jacobian is nearly singular and a full
# step flies off)
STEP_FACTOR = 2.0
# the tests' targets are met within a quarter of the pack-to-pack std (with 4 packs the ensemble
# mean's own standard error is half of it: a tighter gate would chase the packs' noise); the
# crush's within st.GATE_SIGMA
TEST_GATE = 0.25


def scaled(params, lam=1.0, mu_t=1.0, mu_c=1.0, loading="tests", mu_s=1.0):
    """The scene with k, k_c, k_w x lam, its loading dynamically similar (loading "crush": the
    crush's acceleration x lam and dt / sqrt(lam); "tests": the quasi-static tests' strain
    rates x sqrt(lam) where they are numbers, auto follows by itself), the parallel bond's
    strengths x lam (its break strains kept), then the tension limit x mu_t and the
    compression limit x mu_c (model.limit_keys: the active ones; the parallel bond's tensile
    strength and cohesion) and the parallel model's k_s / k_n x mu_s."""
    p = deepcopy(params)
    mat = p["material"]
    for key in ("k", "kc", "kw"):
        mat[key] *= lam
    if mat["model"] == "parallel":
        for key in ("tensile_strength", "cohesion", "compressive_strength"):
            if mat[key] != "off":
                mat[key] *= lam
    if loading == "crush":
        p["crush"]["accel"] *= lam
        p["crush"]["dt"] /= math.sqrt(lam)
    else:
        for section in ("ucs", "tension", "brazilian"):
            if p[section]["rate"] != "auto":
                p[section]["rate"] *= math.sqrt(lam)
    t, c = model.limit_keys(p["material"])
    p["material"][t] *= mu_t
    p["material"][c] *= mu_c
    if mu_s != 1.0:
        if mat["model"] != "parallel":
            raise ValueError("k_s / k_n is a lever of the parallel model only")
        mat["stiffness_ratio"] *= mu_s
    return p


def within(stats, wanted, lam, gate):
    """Whether each wanted (observable, target, is a stress) has its ensemble mean (stats:
    {observable: statistics}), stresses x lam, within `gate` of its pack-to-pack std."""
    for name, target, stress in wanted:
        factor = lam if stress else 1.0
        if not abs(stats[name]["mean"] * factor - target) < gate * stats[name]["std"] * factor:
            return False
    return True


def search(evaluate, mismatch, met, jacobian, bounds, iterations, step_factor=None,
           structure=None):
    """Broyden's method in x = the logs of the limit factors, from x = 0 (every factor 1) with
    the Jacobian guess `jacobian` of mismatch(evaluation) in x, each factor kept within `bounds`
    and, with step_factor, each factor's step cut to change it by no more than that, until
    met(evaluation) or `iterations` evaluations: evaluate(*factors) runs the ensemble.
    structure (0/1, the Jacobian's shape): the entries the method learns, each row updated on
    its own (Schubert's sparse Broyden update); the others keep their first guess. nu's row
    keeps its measured slope: learned, it took its slope from steps that moved k_s / k_n a
    little while the limits moved nu too, and sent k_s / k_n off (on concrete, nu 0.205 ->
    0.301 in two steps, measured). Returns the
    evaluations [(factors, evaluation)] in the order run and the index of the one whose
    mismatch is the smallest (the sum of its magnitudes)."""
    jacobian = np.array(jacobian, dtype=float)
    structure = np.ones_like(jacobian) if structure is None else np.array(structure, dtype=float)
    x = np.zeros(len(jacobian))
    low, high = math.log(bounds[0]), math.log(bounds[1])
    done, previous = [], None
    for _ in range(iterations):
        factors = tuple(math.exp(v) for v in x)
        evaluation = evaluate(*factors)
        done.append((factors, evaluation))
        if met(evaluation):
            break
        f = mismatch(evaluation)
        if previous is not None:
            dx, df = x - previous[0], f - previous[1]
            for row in range(len(jacobian)):
                moved = structure[row] * dx
                if moved @ moved > 0:
                    jacobian[row] += (df[row] - jacobian[row] @ dx) * moved / (moved @ moved)
        previous = (x.copy(), f)
        step = np.linalg.lstsq(jacobian, -f, rcond=None)[0]     # a singular one: least squares
        if step_factor is not None:
            # each factor's change bounded by itself: a target the model cannot reach (UCS / T)
            # asks for large steps in its factor that must not stall the others' (nu's)
            step = np.clip(step, -math.log(step_factor), math.log(step_factor))
        x = np.clip(x + step, low, high)
    best = min(range(len(done)), key=lambda k: float(np.abs(mismatch(done[k][1])).sum()))
    return done, best


def verdict(target, mean, std, interval, got):
    """A calibrated ensemble's mean, std and 95 % interval for one more pack against the target,
    and the check run's value (got, a fresh pack's): whether each lies in that interval."""
    return {"target": target, "ensemble_mean": mean, "ensemble_std": std,
            "prediction_interval": interval, "check_run": got,
            "target_in_interval": interval[0] <= target <= interval[1],
            "check_in_interval": got is not None and interval[0] <= got <= interval[1]}


# the crush

def crush_lam(observations, targets):
    """The stiffness factor that gives the E target exactly (stresses scale with it)."""
    return targets["E"] / st.statistics(
        [o["values"]["youngs_modulus_pa"] for o in observations])["mean"]


def crush_mismatch(observations, targets):
    """[log(first-break strain / target)] with a first-break strain target, else
    [log((strength / E) / (target strength / target E))] (lambda scales both alike)."""
    mean = {name: st.statistics([o["values"][name] for o in observations])["mean"]
            for name in CRUSH_TARGETS.values()}
    if targets.get("first_break_strain") is not None:
        return np.array([math.log(mean["strain_at_first_break"]
                                  / targets["first_break_strain"])])
    return np.array([math.log(mean["peak_stress_pa"] / mean["youngs_modulus_pa"]
                              / (targets["strength"] / targets["E"]))])


def crush_met(observations, targets):
    """The limit target (the first-break strain, else the strength) within st.GATE_SIGMA of the
    ensemble's pack-to-pack std, stresses x crush_lam (the E target is met exactly by it)."""
    name = "first_break_strain" if targets.get("first_break_strain") is not None else "strength"
    observable = CRUSH_TARGETS[name]
    stats = {observable: st.statistics([o["values"][observable] for o in observations])}
    return within(stats, [(observable, targets[name], observable in CRUSH_STRESSES)],
                  crush_lam(observations, targets), st.GATE_SIGMA)


def crush_search(crush, params, targets, iterations):
    """The crush's limit factor: mu = 1, then the scaling's guess (strains at break and the
    strength in proportion to mu, E not: a Jacobian of 1), then secant steps in log mu, until
    the target is met. crush(mu, parameters) returns the observations (studies.crush.observe)
    of the ensemble's members, on every rank. Returns (mu, observations, lambda) of the
    evaluation closest to the target, and every (mu, observations) in the order run."""
    done, best = search(lambda mu: crush(mu, scaled(params, mu_t=mu, mu_c=mu, loading="crush")),
                        lambda obs: crush_mismatch(obs, targets),
                        lambda obs: crush_met(obs, targets), [[1.0]], CRUSH_MU_RANGE,
                        iterations)
    (mu,), observations = done[best]
    return (mu, observations, crush_lam(observations, targets)), [(m, o) for (m,), o in done]


def scaled_statistics(observations, lam, names):
    """The ensemble's statistics of the crush's observables `names` with its stresses x lam:
    those of the calibrated scene."""
    out = {}
    for name in names:
        factor = lam if name in CRUSH_STRESSES else 1.0
        out[name] = st.statistics([None if o["values"][name] is None else
                                   o["values"][name] * factor for o in observations])
    return out


def crush_verdicts(targets, stats, values):
    """Per target: the calibrated ensemble's statistics (scaled_statistics) against it and the
    check run's value (values: the observables of a fresh pack)."""
    return {name: verdict(value, stats[CRUSH_TARGETS[name]]["mean"],
                          stats[CRUSH_TARGETS[name]]["std"], stats[CRUSH_TARGETS[name]]["pi"],
                          values[CRUSH_TARGETS[name]])
            for name, value in targets.items() if value is not None}


# the quasi-static tests

def tests_summary(found):
    """The statistics of E, nu, UCS and T over the members ({test report: observations}: the
    uniaxial and tension tests on the same packs), of UCS / T pack by pack, and whether every
    test was quasi-static, went past a real peak and read valid (reading_problems: the
    reasons of those that did not, once each)."""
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
            "all_real_peaks": all(o["values"]["peak_is_real"] for o in ucs + pull),
            "all_valid": all(o["values"]["valid"] for o in ucs + pull),
            "reading_problems": sorted({o["values"]["reading_problems"] for o in ucs + pull
                                        if not o["values"]["valid"]})}


def tests_verdict(stats):
    """One line on an ensemble's tests (tests_summary): quasi-static, real peaks, valid."""
    said = ["every test quasi-static" if stats["all_quasi_static"]
            else "NOT every test quasi-static",
            "every peak real" if stats["all_real_peaks"] else "NOT every peak real",
            "every reading valid" if stats["all_valid"]
            else "NOT valid: " + "; ".join(stats["reading_problems"])]
    return ", ".join(said)


def tests_lam(stats, targets):
    """The stiffness factor that gives the E target exactly."""
    return targets["E"] / stats["youngs_modulus_tangent_pa"]["mean"]


def tests_mismatch(stats, targets):
    """(log((UCS/E) / target's), log((T/E) / target's)[, log(nu / target's)]) of an ensemble
    (tests_summary); nu where the targets search it (searches_nu)."""
    e = stats["youngs_modulus_tangent_pa"]["mean"]
    f = [math.log(stats["ucs_pa"]["mean"] / e / (targets["ucs"] / targets["E"])),
         math.log(stats["tensile_strength_pa"]["mean"] / e / (targets["tensile"] / targets["E"]))]
    if searches_nu(targets):
        # a nu <= 0 (no material's, flagged by the reading) counts as far below any target
        nu = max(stats["poisson_ratio_tangent"]["mean"], 1e-3)
        f.append(math.log(nu / targets["nu"]))
    return np.array(f)


def searches_nu(targets):
    """Whether the search has nu among its targets (targets["search_nu"]: the parallel model,
    whose k_s / k_n sets it; the central model has no lever, its nu is only checked)."""
    return targets.get("nu") is not None and targets.get("search_nu", False)


# the target UCS / T counts as reached within this many pack-to-pack std of an ensemble's
RATIO_GATE = 2.0


def ratio_reached(done, targets):
    """What the search reached of the target UCS / T, the ratio that E, UCS and T cannot all
    meet unless the model reaches it: {"target", "closest" (the evaluated ensemble's UCS / T
    nearest the target, mean and std), "reached" (the target within RATIO_GATE of its
    std)}."""
    target = targets["ucs"] / targets["tensile"]
    ratios = [stats["ucs_over_tensile"] for _, stats, _ in done]
    closest = min(ratios, key=lambda s: abs(math.log(s["mean"] / target)))
    return {"target": target, "closest": closest["mean"], "closest_std": closest["std"],
            "reached": abs(closest["mean"] - target) <= RATIO_GATE * closest["std"]}


def tests_met(stats, targets, gate=TEST_GATE):
    """Whether UCS and T, stresses x tests_lam, and nu where searched, are within `gate`
    pack-to-pack std of their targets (E is met exactly by lambda)."""
    wanted = [("ucs_pa", targets["ucs"], True), ("tensile_strength_pa", targets["tensile"], True)]
    if searches_nu(targets):
        wanted.append(("poisson_ratio_tangent", targets["nu"], False))
    return within(stats, wanted, tests_lam(stats, targets), gate)


def tests_search(evaluate, targets, iterations):
    """Broyden's method in (log mu_t, log mu_c[, log mu_s]) on tests_mismatch, from the
    Jacobian guess that UCS follows the compression limit, T the tension limit (and nu k_s / k_n
    with the slope NU_SLOPE), each step within STEP_FACTOR, until the targets are met;
    evaluate(mu_t, mu_c[, mu_s]) returns the tests_summary of that ensemble. Returns the
    evaluations [(factors, summary, lambda)], factors (mu_t, mu_c, mu_s) (mu_s 1 where nu is
    not searched), and the best's index."""
    jacobian, structure = [[0.0, 1.0], [1.0, 0.0]], None
    if searches_nu(targets):
        # UCS / E and T / E learn how they follow the limits; nu follows k_s / k_n with the
        # measured NU_SLOPE, not learned
        jacobian = [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, NU_SLOPE]]
        structure = [[1, 1, 0], [1, 1, 0], [0, 0, 0]]
    done, best = search(evaluate, lambda stats: tests_mismatch(stats, targets),
                        lambda stats: tests_met(stats, targets), jacobian,
                        TEST_MU_RANGE, iterations, STEP_FACTOR, structure)
    return [((tuple(factors) + (1.0,))[:3], stats, tests_lam(stats, targets))
            for factors, stats in done], best
