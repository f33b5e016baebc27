"""The variants of the crush studies on ensembles of packs (run by crush.py): is the crush
quasi-static (loading-rate: the platen acceleration a, a/2, a/4, each run to the same strain),
and how do E and the peak stress depend on the sample's size (size-effect: 3.3k, 33k, 100k
spheres at the reference porosity and loading)."""

import math
from copy import deepcopy

from . import statistics as st

RATE_FACTORS = (1.0, 0.5, 0.25)
SIZES = (3334, 33340, 100020)


def rate_variants(params, factors=RATE_FACTORS):
    """The crush at a*f for each f, with steps / sqrt(f) so that the platens travel as far
    (travel = a t^2 / 2) and reach the same strain."""
    variants = {}
    for f in factors:
        p = deepcopy(params)
        p["crush"]["accel"] = params["crush"]["accel"] * f
        p["crush"]["steps"] = round(params["crush"]["steps"] / math.sqrt(f))
        variants[f"accel_x{f:g}"] = p
    return variants


def size_params(params, spheres):
    """The scene for `spheres` spheres: the cube side scaled to keep the porosity (the bonds
    per sphere, bond.bonds_per_sphere, stay as they are); the platens accelerate at a * L0/L
    for steps * L/L0, so that they travel in proportion to the side and reach each strain at
    the same speed, i.e. at the same ratio of platen speed to wave speed (equally
    quasi-static)."""
    p = deepcopy(params)
    scale = (spheres / params["pack"]["N"]) ** (1 / 3)
    p["pack"]["N"] = spheres
    p["pack"]["side"] = params["pack"]["side"] * scale
    p["crush"]["accel"] = params["crush"]["accel"] / scale
    p["crush"]["steps"] = round(params["crush"]["steps"] * scale)
    return p


def size_rows(found):
    """One row per size (found: crush.run_ensembles' {label: (parameters, observations, wall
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
