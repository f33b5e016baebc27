"""Calibration: the stiffnesses k, k_c, k_w and the break limits whose crush gives a target E
and strength (peak stress) or first-break strain, and a check run on a fresh pack.

The model's scaling (checked in tests/test_ensemble.py and the README): multiplying k, k_c,
k_w and the platen acceleration by lambda and dividing dt by sqrt(lambda) gives a dynamically
similar run (the same positions at the same step), so every stress scales by exactly lambda
and no strain changes. Multiplying both break limits by mu scales the strains at break by
about mu, but E of the default fit and the peak stress depend on mu too (the intact pack
stiffens with strain, and the fit and the peak move with the breaking), so mu is found on an
ensemble of packs (a secant search in log mu, started from the scaling guess) and lambda
follows from E at that mu exactly.
"""

import math
from copy import deepcopy

from . import statistics as st

STRESSES = ("youngs_modulus_pa", "peak_stress_pa", "stress_at_first_break_pa")
TARGETS = {"E": "youngs_modulus_pa", "strength": "peak_stress_pa",
           "first_break_strain": "strain_at_first_break"}
MU_RANGE = (0.2, 5.0)


def scaled(params, lam=1.0, mu=1.0):
    """The scene with k, k_c, k_w x lam (the crush dynamically similar: accel x lam, dt /
    sqrt(lam)) and both break limits x mu."""
    p = deepcopy(params)
    for key in ("k", "kc", "kw"):
        p["material"][key] *= lam
    for key in ("tension", "compression"):
        p["material"][key] *= mu
    p["crush"]["accel"] *= lam
    p["crush"]["dt"] /= math.sqrt(lam)
    return p


class Search:
    """The ensemble's means at limit factors mu and the mismatch of the limit target:
    log(first-break strain / target) with a first-break strain target, else
    log((strength / E) / (target strength / target E)) (lambda scales both alike).
    crush(label, parameters) runs the crush with those parameters on the ensemble's packs and
    returns the observations (crush.observe) of its members, on every rank."""

    def __init__(self, crush, params, targets):
        self.crush, self.params, self.targets = crush, params, targets
        self.evaluated = []        # (mu, observations) in the order run

    def evaluate(self, mu):
        observations = self.crush(f"limits_x{mu:.6g}", scaled(self.params, mu=mu))
        self.evaluated.append((mu, observations))
        return self.mismatch(observations)

    def mismatch(self, observations):
        mean = {name: st.statistics([o["values"][name] for o in observations])["mean"]
                for name in TARGETS.values()}
        if self.targets.get("first_break_strain") is not None:
            return math.log(mean["strain_at_first_break"] / self.targets["first_break_strain"])
        return math.log(mean["peak_stress_pa"] / mean["youngs_modulus_pa"]
                        / (self.targets["strength"] / self.targets["E"]))


def within(observations, targets, lam, gate=st.GATE_SIGMA):
    """Whether the ensemble, stresses x lam, has the limit target's mean within `gate` of its
    pack-to-pack std (the E target is met exactly by lam)."""
    name = "first_break_strain" if targets.get("first_break_strain") is not None else "strength"
    stats = st.statistics([o["values"][TARGETS[name]] for o in observations])
    factor = lam if TARGETS[name] in STRESSES else 1.0
    return abs(stats["mean"] * factor - targets[name]) < gate * stats["std"] * factor


def search_mu(search, iterations):
    """The limit factor: mu = 1, then the scaling's guess (strains at break and the strength
    in proportion to mu, E not), then secant steps in log mu, until the target is within
    GATE_SIGMA; returns the evaluated (mu, observations, lambda) closest to the target."""
    points, log_mu = [], 0.0
    for _ in range(iterations):
        points.append((log_mu, search.evaluate(math.exp(log_mu))))
        mu, obs = search.evaluated[-1]
        if within(obs, search.targets, lam_for(obs, search.targets)):
            break
        if len(points) == 1:
            log_mu = log_mu - points[0][1]      # the scaling: mismatch = log(mu) + const
        else:
            (x0, y0), (x1, y1) = points[-2], points[-1]
            log_mu = x1 - y1 * (x1 - x0) / (y1 - y0) if y1 != y0 else x1
        log_mu = min(max(log_mu, math.log(MU_RANGE[0])), math.log(MU_RANGE[1]))
    best = min(range(len(points)), key=lambda k: abs(points[k][1]))
    mu, obs = search.evaluated[best]
    return mu, obs, lam_for(obs, search.targets)


def lam_for(observations, targets):
    """The stiffness factor that gives the E target exactly (stresses scale with it)."""
    return targets["E"] / st.statistics(
        [o["values"]["youngs_modulus_pa"] for o in observations])["mean"]


def scaled_statistics(observations, lam, names):
    """The ensemble's statistics of the observables `names` with its stresses x lam: those of
    the calibrated scene."""
    out = {}
    for name in names:
        factor = lam if name in STRESSES else 1.0
        out[name] = st.statistics([None if o["values"][name] is None else
                                         o["values"][name] * factor for o in observations])
    return out


def verdicts(targets, stats, values):
    """Per target: the calibrated ensemble's mean, std and 95 % interval for one more pack, the
    check run's value (values: observables of a fresh pack), and whether the target and the
    check run lie in that interval."""
    out = {}
    for name, value in targets.items():
        if value is None:
            continue
        s = stats[TARGETS[name]]
        got = values[TARGETS[name]]
        out[name] = {"target": value, "ensemble_mean": s["mean"], "ensemble_std": s["std"],
                     "prediction_interval": s["pi"], "check_run": got,
                     "target_in_interval": s["pi"][0] <= value <= s["pi"][1],
                     "check_in_interval": got is not None and s["pi"][0] <= got <= s["pi"][1]}
    return out
