"""Analyses of a compress run's tables (a pipeline.runfolder.RunFolder): numbers and arrays, no
files or figures (the caller writes CSV, JSON and PNG). The analyses over a run's frames
(stress-strain, fragments, break map) are MDAnalysis analyses, in analyses.frames."""

import numpy as np


def fragments(pairs, natoms, first=1):
    """Sizes (descending) of the connected components of the intact-bond graph over all atoms;
    unbonded atoms are fragments of size 1. pairs: atom numbers counted from `first` (atom
    IDs from 1; indices from 0, passed on as they are: 3 x 10^6 pairs are 48 MB)."""
    return np.sort(np.bincount(fragment_labels(pairs, natoms, first)))[::-1]


def fragment_labels(pairs, natoms, first=1):
    """The fragment (connected component, numbered from 0) of each atom; pairs as fragments'."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    if len(pairs) == 0:
        return np.arange(natoms)
    rows, cols = (pairs[:, 0] - first, pairs[:, 1] - first) if first else pairs.T
    graph = coo_matrix((np.ones(len(pairs), dtype=bool), (rows, cols)),
                       shape=(natoms, natoms))
    return connected_components(graph, directed=False)[1]


def first_break(table):
    """(step, index) of the first step with fewer intact bonds than at step 0, or (None, None)."""
    broken = np.nonzero(table["bonds"] < table["bonds"][0])[0]
    return (int(table["step"][broken[0]]), int(broken[0])) if broken.size else (None, None)


def energy_ledger(table):
    """Total energy E = kinetic + potential (bonds, contacts, platens) + energy carried away by
    broken bonds - work of the platens; constant up to the integration error."""
    total = table["kinetic"] + table["potential"] + table["broken_energy"] - table["platen_work"]
    scale = max(np.max(np.abs(table["platen_work"])), np.max(table["potential"]), 1e-300)
    return total, float(np.max(np.abs(total - total[0])) / scale)


def scene_summary(run):
    """Numbers of one compress run, for the JSON summary and the README."""
    table, info = run.steps, run.info
    scene = run.scene
    sc = run.parameters[scene]
    step, index = first_break(table)
    total, drift = energy_ledger(table)
    f_top, f_bottom = table["F_top"], table["F_bottom"]
    peak = max(np.max(f_top), np.max(f_bottom), 1e-300)
    return {
        "scene": scene, "steps": sc["steps"], "dt": sc["dt"], "accel": sc["accel"],
        "platen_travel_m": info["platen_travel_m"],
        "platen_final_speed": info["platen_final_speed"],
        "bonds_initial": int(table["bonds"][0]), "bonds_final": int(table["bonds"][-1]),
        "broken_tension": int(table["broken_tension"][-1]),
        "broken_compression": int(table["broken_compression"][-1]),
        "first_break_step": step,
        "first_break_time": None if step is None else step * sc["dt"],
        "first_break_platen_travel_m": None if index is None else
        float(table["z_bottom"][index] - table["z_bottom"][0]),
        "F_top_max": float(np.max(f_top)), "F_bottom_max": float(np.max(f_bottom)),
        "F_top_final": float(f_top[-1]), "F_bottom_final": float(f_bottom[-1]),
        "F_asymmetry_max": float(np.max(np.abs(f_top - f_bottom)) / peak),
        "energy_drift_relative": drift,
        "wall_time_s": info["wall_time_s"], "ranks": info["ranks"],
    }
