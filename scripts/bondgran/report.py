"""Figures and summary.json of a results folder made by 'bondgran run'."""

import json
from pathlib import Path

import numpy as np

from . import analysis, plots
from .stages import write_json

SCENE_TITLES = {"literal": "literal scene: a = 0.001 m/s^2, 100 steps of 1e-3 s",
                "crush": "crush scene"}


def make(out, params, pack_summary, bond_summary, scenes):
    """Writes out/summary.json and out/*.png; returns the summary dict."""
    out = Path(out)
    figures = []
    spheres = np.loadtxt(out / "pack" / "spheres.csv", delimiter=",", skiprows=1, ndmin=2)
    plots.diameter_histogram(2 * spheres[:, 4], params["pack"], out / "pack_diameters.png")
    plots.bonds_vs_d0(bond_summary["bonds_vs_d0"], bond_summary["d0"], bond_summary["bonds"],
                      params["bond"]["target_bonds"], out / "bonds_vs_d0.png")
    figures += ["pack_diameters.png", "bonds_vs_d0.png"]
    runs, summaries = [], {}
    for scene in scenes:
        run = out / scene
        sc = params[scene]
        title = (SCENE_TITLES["literal"] if scene == "literal" else
                 f"crush scene: a = {sc['accel']} m/s^2, {sc['steps']} steps of {sc['dt']} s")
        plots.snapshots(run, title, out / f"snapshots_{scene}.png")
        figures.append(f"snapshots_{scene}.png")
        runs.append((title, run))
        summaries[scene] = analysis.scene_summary(run, params, scene)
    plots.bonds_vs_step(runs, out / "bonds_vs_step.png")
    plots.forces_vs_step(runs, out / "forces_vs_step.png")
    plots.energy_ledger(runs, out / "energy.png")
    figures += ["bonds_vs_step.png", "forces_vs_step.png", "energy.png"]
    summary = {"parameters": params, "pack": pack_summary,
               "bond": {k: v for k, v in bond_summary.items() if k != "bonds_vs_d0"},
               "scenes": summaries, "figures": figures}
    write_json(out / "summary.json", summary)
    for scene, s in summaries.items():
        csv = out / f"{scene}_steps.csv"
        table = analysis.read_steps(out / scene)
        np.savetxt(csv, np.column_stack([table[n] for n in table.dtype.names]), delimiter=",",
                   header=",".join(table.dtype.names), comments="", fmt="%.10g")
    return summary


def load(out):
    return json.loads((Path(out) / "summary.json").read_text())
