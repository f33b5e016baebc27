"""Figures and summary.json of a results folder made by 'bondgran run', and the analyses of a
compress run (stress-strain, fragments, break map), each as CSV + JSON + PNG."""

import csv
import json
from pathlib import Path

import numpy as np

from . import analysis, plots
from .stages import write_json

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
        title = f"{scene} scene: a = {sc['accel']:g} m/s^2, {sc['steps']} steps of {sc['dt']:g} s"
        plots.snapshots(run, title, out / f"snapshots_{scene}.png")
        figures.append(f"snapshots_{scene}.png")
        runs.append((title, run))
        summaries[scene] = analysis.scene_summary(run, params, scene)
    analyses = {}
    if "crush" in scenes:
        run = out / "crush"
        analyses = {"stress_strain": stress_strain(run, out),
                    "fragments": fragments(run, out), "breakmap": breakmap(run, out)}
        for part in analyses.values():
            part.pop("parameters")
        for d in analyses["fragments"]["dumped"].values():
            d.pop("sizes")
        figures += ["stress_strain.png", "fragments.png", "breakmap.png"]
    plots.bonds_vs_step(runs, out / "bonds_vs_step.png")
    plots.forces_vs_step(runs, out / "forces_vs_step.png")
    plots.energy_ledger(runs, out / "energy.png")
    figures += ["bonds_vs_step.png", "forces_vs_step.png", "energy.png"]
    summary = {"parameters": params, "pack": pack_summary,
               "bond": {k: v for k, v in bond_summary.items() if k != "bonds_vs_d0"},
               "scenes": summaries, "crush_analysis": analyses, "figures": figures}
    write_json(out / "summary.json", summary)
    for scene, s in summaries.items():
        csv = out / f"{scene}_steps.csv"
        table = analysis.read_steps(out / scene)
        np.savetxt(csv, np.column_stack([table[n] for n in table.dtype.names]), delimiter=",",
                   header=",".join(table.dtype.names), comments="", fmt="%.10g")
    return summary


def _run_parameters(run):
    return json.loads((Path(run) / "run.json").read_text()).get("parameters")


def stress_strain(run, out, fit=None):
    """stress_strain.csv/.json/.png of a compress run; returns the JSON summary."""
    result = analysis.stress_strain(run, fit=fit)
    np.savetxt(Path(out) / "stress_strain.csv",
               np.column_stack([result["strain"], result["stress"], result["bonds_fraction"]]),
               delimiter=",", header="strain,stress_pa,bonds_fraction", comments="", fmt="%.10g")
    summary = {k: v for k, v in result.items()
               if k not in ("strain", "stress", "bonds_fraction")}
    summary["parameters"] = _run_parameters(run)
    write_json(Path(out) / "stress_strain.json", summary)
    plots.stress_strain(result, Path(run).name, Path(out) / "stress_strain.png")
    return summary


def fragments(run, out):
    """fragments.csv/.json/.png of a compress run; returns the JSON summary."""
    natoms = len(analysis.read_radii(run))
    dumped = {step: analysis.fragments(pairs, natoms)
              for step, pairs in sorted(analysis.read_bond_frames(run).items())}
    curve = analysis.fragments_over_time(run)
    with open(Path(out) / "fragments.csv", "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["step", "fragments", "fragments_2_or_more", "largest",
                         "largest_fraction"])
        for step, sizes in sorted(curve.items()):
            writer.writerow([step, len(sizes), int((sizes > 1).sum()), int(sizes[0]),
                             f"{sizes[0] / natoms:.6g}"])
    summary = {"spheres": natoms, "parameters": _run_parameters(run),
               "dumped": {str(step): {"fragments": len(s),
                                      "fragments_2_or_more": int((s > 1).sum()),
                                      "largest": int(s[0]), "sizes": s.tolist()}
                          for step, s in dumped.items()}}
    write_json(Path(out) / "fragments.json", summary)
    plots.fragments(curve, dumped, natoms, Path(run).name, Path(out) / "fragments.png")
    return summary


def breakmap(run, out):
    """breaks.csv, breakmap.json/.png of a compress run; returns the JSON summary."""
    breaks = analysis.read_breaks(run)
    table = analysis.read_steps(run)
    np.savetxt(Path(out) / "breaks.csv", breaks, delimiter=",", comments="", fmt="%.10g",
               header="step,atom1,atom2,kind,x,y,z,stretch,energy")
    summary = {"breaks": int(len(breaks)), "tension": int((breaks[:, 3] == 1).sum()),
               "compression": int((breaks[:, 3] == 2).sum()),
               "first_step": int(breaks[0, 0]) if len(breaks) else None,
               "last_step": int(breaks[-1, 0]) if len(breaks) else None,
               "parameters": _run_parameters(run)}
    write_json(Path(out) / "breakmap.json", summary)
    plots.break_map(breaks, table, Path(run).name, Path(out) / "breakmap.png")
    return summary
