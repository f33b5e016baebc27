"""The variants of the crush for the studies on ensembles of packs (run by studies.crush): how
accurate is its time step (accuracy --ensemble: dt, dt/2, dt/4, dt/8 to the same end time), is
it quasi-static (loading-rate: the platen acceleration a, a/2, a/4, each run to the same
strain), and how do E and the peak stress depend on the sample's size (size-effect: 3.3k, 33k,
100k spheres at the reference porosity and loading; bench.users times the same schedule)."""

import math
from copy import deepcopy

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


DT_FACTORS = (1, 2, 4, 8)


def dt_variants(params, factors=DT_FACTORS):
    """The crush scene at dt/f with f times the steps (the same end time), for each f."""
    variants = {}
    for f in factors:
        p = deepcopy(params)
        p["crush"]["dt"] = params["crush"]["dt"] / f
        p["crush"]["steps"] = params["crush"]["steps"] * f
        variants[f"dt={p['crush']['dt'] * 1e3:.4g}ms"] = p
    return variants
