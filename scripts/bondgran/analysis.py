"""Reading a compress run folder (steps.dat, breaks.txt, snap.lammpstrj, bonds.dump) and
reducing it to numbers. Atom dumps are read with MDAnalysis; the per-step table, the break log
and the local bond dump are plain numeric tables read with numpy."""

import json
import warnings
from pathlib import Path

import numpy as np


def read_steps(run):
    """The per-step table of compress.in as a structured array (column names from its title)."""
    return np.genfromtxt(Path(run) / "steps.dat", names=True)


def read_breaks(run):
    """(n, 9): step atom1 atom2 kind x y z stretch energy, kind 1 = tension, 2 = compression."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)    # a log without breaks: no rows
        return np.loadtxt(Path(run) / "breaks.txt", ndmin=2).reshape(-1, 9)


def read_radii(run):
    """Radius of each atom, indexed by atom ID - 1."""
    table = np.loadtxt(Path(run) / "spheres.csv", delimiter=",", skiprows=1, ndmin=2)
    radii = np.empty(int(table[:, 0].max()))
    radii[table[:, 0].astype(int) - 1] = table[:, 4]
    return radii


def snapshots(run):
    """[(step, positions)]: positions (N, 3) in m, ordered by atom ID.

    MDAnalysis stores coordinates relative to the box's lower corner; compress.in keeps z fixed
    (boundary f), so z is shifted back by the box origin recorded in run.json, while x and y
    (shrink-wrapped, free sides) stay relative to the box.
    """
    with warnings.catch_warnings():
        # MDAnalysis 2.4 warns of a deprecated module and that it guesses masses (unused here)
        warnings.simplefilter("ignore")
        import MDAnalysis as mda
        universe = mda.Universe(str(Path(run) / "snap.lammpstrj"), format="LAMMPSDUMP",
                                topology_format="LAMMPSDUMP")
    info = json.loads((Path(run) / "run.json").read_text())
    frames = []
    for ts in universe.trajectory:
        positions = ts.positions.astype(np.float64)
        positions[:, 2] += info["box_lo"][2]
        frames.append((int(ts.data["step"]), positions))
    return frames


def read_bond_frames(run):
    """{step: (n, 2) atom-ID pairs of the intact bonds} from the local dump bonds.dump."""
    frames = {}
    with open(Path(run) / "bonds.dump") as handle:
        lines = handle.read().split("\n")
    i = 0
    while i < len(lines) and lines[i].startswith("ITEM: TIMESTEP"):
        step = int(lines[i + 1])
        count = int(lines[i + 3])
        rows = lines[i + 9:i + 9 + count]
        frames[step] = np.array([row.split() for row in rows], dtype=np.int64).reshape(-1, 2)
        i += 9 + count
    return frames


def fragments(pairs, natoms):
    """Sizes (descending) of the connected components of the intact-bond graph over all atoms;
    unbonded atoms are fragments of size 1."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    if len(pairs) == 0:
        return np.ones(natoms, dtype=int)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0] - 1, pairs[:, 1] - 1)),
                       shape=(natoms, natoms))
    _, labels = connected_components(graph, directed=False)
    return np.sort(np.bincount(labels))[::-1]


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


def scene_summary(run, params, scene):
    """Numbers of one compress run, for the JSON summary and the README."""
    table = read_steps(run)
    info = json.loads((Path(run) / "run.json").read_text())
    sc = params[scene]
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


def stress_strain(run, fit=None):
    """Nominal axial stress (mean platen force / initial cross-section of the pack) against
    nominal strain (platen gap change / initial gap), with the apparent Young's modulus of a
    least-squares line through the origin-free linear part.

    fit = (strain_lo, strain_hi) of that part; default: where the stress lies between 10 % and
    40 % of the peak, before the peak (above the platens' seating at the start, below the onset
    of breaking).
    """
    table = read_steps(run)
    info = json.loads((Path(run) / "run.json").read_text())
    lo, hi = np.array(info["pack_lo"]), np.array(info["pack_hi"])
    area = (hi[0] - lo[0]) * (hi[1] - lo[1])
    gap = table["z_top"] - table["z_bottom"]
    strain = (gap[0] - gap) / gap[0]
    stress = 0.5 * (table["F_top"] + table["F_bottom"]) / area
    ipeak = int(np.argmax(stress))
    if fit is None:
        before = np.arange(ipeak + 1)
        band = before[(stress[before] >= 0.1 * stress[ipeak]) &
                      (stress[before] <= 0.4 * stress[ipeak])]
        fit = (float(strain[band[0]]), float(strain[band[-1]])) if band.size > 1 else (0.0, 0.0)
    use = (strain >= fit[0]) & (strain <= fit[1])
    if use.sum() < 2:
        raise ValueError(f"the fit range of strain {fit[0]:.4g} to {fit[1]:.4g} holds "
                         f"{int(use.sum())} points; the run's strain goes from 0 to "
                         f"{strain.max():.4g} (use --fit LO HI inside it)")
    modulus, intercept = np.polyfit(strain[use], stress[use], 1)
    step, index = first_break(table)
    return {
        "area_m2": float(area), "height_m": float(gap[0]),
        "strain": strain, "stress": stress, "bonds_fraction": table["bonds"] / table["bonds"][0],
        "fit_strain_range": [float(fit[0]), float(fit[1])], "fit_points": int(use.sum()),
        "youngs_modulus_pa": float(modulus), "fit_intercept_pa": float(intercept),
        "peak_stress_pa": float(stress[ipeak]), "strain_at_peak": float(strain[ipeak]),
        "peak_is_last_step": bool(ipeak == len(stress) - 1),
        "stress_at_first_break_pa": None if index is None else float(stress[index]),
        "strain_at_first_break": None if index is None else float(strain[index]),
    }


def fragments_over_time(run, steps=None):
    """Fragments of the intact-bond graph at many steps, from the bonds at the first dump and
    the break log (bonds never reform): {step: sizes}. Checked against the dumped bond lists
    by the tests."""
    frames = read_bond_frames(run)
    first_step = min(frames)
    breaks = read_breaks(run)
    natoms = len(read_radii(run))
    initial = np.vstack([frames[first_step],
                         breaks[breaks[:, 0] <= first_step][:, 1:3].astype(np.int64)])
    key = lambda pairs: np.minimum(pairs[:, 0], pairs[:, 1]) * (natoms + 1) + \
        np.maximum(pairs[:, 0], pairs[:, 1])
    initial_keys = key(initial)
    broken_keys, broken_steps = key(breaks[:, 1:3].astype(np.int64)), breaks[:, 0]
    table = read_steps(run)
    if steps is None:
        steps = np.unique(np.linspace(0, table["step"][-1], 101).astype(int))
    out = {}
    for step in steps:
        gone = broken_keys[broken_steps <= step]
        intact = initial[~np.isin(initial_keys, gone)]
        out[int(step)] = fragments(intact, natoms)
    return out
