"""The bonded dimer of inputs/dimer.in: two spheres released from rest with the bond stretched,
an undamped oscillator with a known answer, for the accuracy and stability reports."""

import math
import time
from pathlib import Path

import numpy as np

from ..engine import INPUTS, run_subprocess

DIMER = {"r1": 1.0e-3, "r2": 1.6e-3, "gap": 1e-4, "k": 1000.0, "s0": 2e-4}


def dimer_omega(r1, r2, k, density=1000.0, **_):
    """Angular frequency sqrt(k*pi*r_min^2/mu) of the bonded dimer."""
    m1, m2 = (density * 4.0 / 3.0 * math.pi * r**3 for r in (r1, r2))
    return math.sqrt(k * math.pi * min(r1, r2) ** 2 * (m1 + m2) / (m1 * m2))


def run_dimer(out, dt, steps, dt_safety="0.5", dimer=DIMER):
    """inputs/dimer.in on one rank; returns (table step/stretch/energy, wall time, process)."""
    path = Path(out) / f"dimer_dt{dt:.6g}.dat"
    variables = dict(dimer, dt=repr(dt), steps=steps, dt_safety=dt_safety, out=path)
    start = time.perf_counter()
    proc = run_subprocess(INPUTS / "dimer.in", variables, check=False)
    wall = time.perf_counter() - start
    table = np.genfromtxt(path, names=True) if path.exists() else None
    return table, wall, proc


def dimer_ladder(out, periods=5, per_period=(25, 50, 100, 200, 400)):
    """Stretch error at the end time against s0*cos(omega t); energy error."""
    omega = dimer_omega(**DIMER)
    period = 2 * math.pi / omega
    rows = []
    for n in per_period:
        dt = period / n
        steps = n * periods
        table, wall, proc = run_dimer(out, dt, steps)
        if proc.returncode != 0:
            raise RuntimeError(proc.stdout[-2000:])
        exact = DIMER["s0"] * np.cos(omega * table["step"] * dt)
        e0 = table["energy"][0]
        rows.append({"dt": dt, "steps": steps, "wall_s": wall,
                     "error_position": float(abs(table["stretch"][-1] - exact[-1])),
                     "error_position_max": float(np.max(np.abs(table["stretch"] - exact))),
                     "error_energy": float(np.max(np.abs(table["energy"] - e0)) / e0)})
    return rows
