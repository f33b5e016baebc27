"""Stability limit of the time step: the dimer (where the estimate is exact) and the reference
pack (where it is a safe bound), run with the dt check switched off on both sides of it."""

import math
from copy import deepcopy
from pathlib import Path

import numpy as np

from ..pipeline import compress
from .dimer import DIMER, dimer_omega, run_dimer
from ..engine import INPUTS, error_message, run_subprocess
from ..pipeline.runfolder import RunFolder


def dimer_runs(out, fractions=(0.9, 0.98, 1.02, 1.1), steps=400):
    """dt = fraction * 2/omega; largest |stretch| / s0 and what stopped the run, if anything."""
    dt_crit = 2.0 / dimer_omega(**DIMER)
    rows = []
    for f in fractions:
        table, wall, proc = run_dimer(out, f * dt_crit, steps, dt_safety="none")
        amplitude = (float(np.max(np.abs(table["stretch"]))) / DIMER["s0"]
                     if table is not None and len(table) else math.inf)
        rows.append({"case": "dimer", "dt_over_estimate": f, "dt": f * dt_crit,
                     "steps": steps, "max_stretch_over_s0": amplitude,
                     "outcome": ("stable" if proc.returncode == 0 and amplitude < 10 else
                                 "unstable: " + (error_message(proc.stdout) if proc.returncode
                                                 else f"amplitude x{amplitude:.3g}"))})
    return rows, dt_crit


def pack_estimate(runner, params, data, d0, geometry, out):
    """bond_style bondgran's critical time step estimate for the bonded pack, from a 1-step
    run."""
    p = deepcopy(params)
    p["literal"]["steps"] = 1
    run = Path(out) / "estimate"
    run.mkdir(parents=True, exist_ok=True)
    lmp, _ = runner.script("compress.in", compress.compress_variables(p, "literal", data, run, d0,
                                                                      geometry),
                           run / "compress.log")
    estimate = lmp.extract_fix("bondgran_dt", 0, 0)
    lmp.close()
    return estimate


def pack_runs(params, data, d0, geometry, dt_estimate, out,
              fractions=(0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0), end_time=2.0):
    """The crush scene's platens until end_time (before any bond breaks) at
    dt = fraction * estimate, check off. Each run is a separate process, so a blow-up that
    LAMMPS stops cannot stop this report."""
    rows = []
    for f in fractions:
        p = deepcopy(params)
        p["crush"]["dt"] = f * dt_estimate
        steps = max(1, round(end_time / p["crush"]["dt"]))
        p["crush"]["steps"] = steps
        run = Path(out) / f"pack_x{f:g}"
        run.mkdir(parents=True, exist_ok=True)
        variables = compress.compress_variables(p, "crush", data, run, d0, geometry)
        variables["dt_safety"] = "none"
        proc = run_subprocess(INPUTS / "compress.in", variables, check=False, timeout=1800)
        row = {"case": "pack", "dt_over_estimate": f, "dt": f * dt_estimate, "steps": steps}
        if proc.returncode != 0:
            row["outcome"] = "stopped: " + error_message(proc.stdout)
        else:
            table = RunFolder(run).steps
            work = max(table["platen_work"][-1], 1e-300)
            row["kinetic_over_work"] = float(table["kinetic"][-1] / work)
            row["bonds_broken"] = int(table["bonds"][0] - table["bonds"][-1])
            stable = np.isfinite(row["kinetic_over_work"]) and row["kinetic_over_work"] < 1.0
            row["outcome"] = "stable" if stable else \
                f"unstable: kinetic energy {row['kinetic_over_work']:.3g} x the platen work"
        rows.append(row)
    return rows
