"""Error against run time: ladders of time steps against a fine reference run at the same
physical end time (literal and crush scenes; the dimer's analytic case is in dimer.py); the
crush's time-step variants for an ensemble ladder are studies.variants.dt_variants."""

import math
from copy import deepcopy
from pathlib import Path

import numpy as np

from ..analyses import tables
from ..pipeline import compress, geometry as geo
from ..pipeline.runfolder import RunFolder


def scene_ladder(runner, params, scene, data, d0, out, factors=(1, 2, 4, 8), reference=32):
    """The scene at dt/f for each f, and at dt/reference as the reference; same end time."""
    results = {}
    geometry = geo.pack_geometry(runner, data)
    for f in list(factors) + [reference]:
        p = deepcopy(params)
        p[scene]["dt"] = params[scene]["dt"] / f
        p[scene]["steps"] = params[scene]["steps"] * f
        run = Path(out) / f"{scene}_x{f}"
        run.mkdir(parents=True, exist_ok=True)
        lmp, wall = runner.script("compress.in",
                                  compress.compress_variables(p, scene, data, run, d0, geometry),
                                  run / "compress.log")
        x, _ = geo.gather_spheres(lmp)
        lmp.close()
        results[f] = (x, RunFolder(run).steps if runner.root else None, wall,
                      p[scene]["dt"])
    if not runner.root:
        return None
    x_ref, t_ref, _, dt_ref = results[reference]
    ref_break, _ = tables.first_break(t_ref)
    # a time before the first break, on the coarsest time grid, to show the smooth-phase order
    dt0 = params[scene]["dt"]
    t_smooth = dt0 * math.floor(0.9 * (ref_break * dt_ref if ref_break else t_ref["step"][-1]
                                       * dt_ref) / dt0)

    def force_at(table, dt, t):
        return table["F_top"][int(round(t / dt))]

    f_smooth_ref = force_at(t_ref, dt_ref, t_smooth)
    rows = []
    for f in factors:
        x, table, wall, dt = results[f]
        dist = np.linalg.norm(x - x_ref, axis=1)
        step, _ = tables.first_break(table)
        rows.append({
            "dt": dt, "steps": int(table["step"][-1]), "wall_s": wall,
            "error_position_rms": float(np.sqrt(np.mean(dist**2))),
            "error_position_max": float(dist.max()),
            "error_F_top": float(abs(table["F_top"][-1] - t_ref["F_top"][-1])
                                 / max(t_ref["F_top"][-1], 1e-300)),
            "error_F_bottom": float(abs(table["F_bottom"][-1] - t_ref["F_bottom"][-1])
                                    / max(t_ref["F_bottom"][-1], 1e-300)),
            "t_smooth": t_smooth,
            "error_F_top_smooth": float(abs(force_at(table, dt, t_smooth) - f_smooth_ref)
                                        / max(f_smooth_ref, 1e-300)),
            "bonds_final": int(table["bonds"][-1]),
            "bonds_final_reference": int(t_ref["bonds"][-1]),
            "first_break_time": None if step is None else step * dt,
            "first_break_time_reference": None if ref_break is None else ref_break * dt_ref,
        })
    return rows


def orders(rows, key):
    """Observed convergence order between successive dt: log(e1/e2)/log(dt1/dt2)."""
    out = []
    for a, b in zip(rows, rows[1:]):
        if a[key] > 0 and b[key] > 0:
            out.append(math.log(a[key] / b[key]) / math.log(a["dt"] / b["dt"]))
        else:
            out.append(None)
    return out
