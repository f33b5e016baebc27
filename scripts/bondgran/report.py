"""Figures and summary.json of a results folder made by 'bondgran run', and the analyses of a
compress run (stress-strain, fragments, break map; frame_analysis), each as CSV + JSON + PNG.
plots (matplotlib takes 0.5 s to load) and frame_analysis (MDAnalysis, 0.4 s) are imported
where they are used, so that building the command line stays quick."""

import csv
import time
from pathlib import Path

from . import analysis, figstyle, spherecsv
from .results import replacing, write_columns, write_json


def make(out, params, pack_summary, bond_summary, runs):
    """Writes out/summary.json and the figures (in figstyle's format) for the compress runs
    {scene: Run}; returns the summary dict (with report_wall_time_s, the time this took)."""
    from . import plots
    start = time.perf_counter()
    out = Path(out)
    figures = []
    _, _, radii = spherecsv.read_spheres(out / "pack" / "spheres.csv")
    plots.diameter_histogram(2 * radii, params["pack"], out / "pack_diameters.png")
    plots.bonds_vs_d0(bond_summary["bonds_vs_d0"], bond_summary["d0"], bond_summary["bonds"],
                      bond_summary["target_bonds"], out / "bonds_vs_d0.png")
    figures += [figstyle.name("pack_diameters"), figstyle.name("bonds_vs_d0")]
    panels, summaries = [], {}
    for scene, run in runs.items():
        sc = params[scene]
        title = f"{scene} scene: a = {sc['accel']:g} m/s^2, {sc['steps']} steps of {sc['dt']:g} s"
        plots.snapshots(run, title, out / f"snapshots_{scene}.png")
        figures.append(figstyle.name(f"snapshots_{scene}"))
        panels.append((title, run))
        summaries[scene] = analysis.scene_summary(run)
    analyses = {}
    if "crush" in runs:
        run = runs["crush"]
        analyses = {"stress_strain": stress_strain(run, out),
                    "fragments": fragments(run, out), "breakmap": breakmap(run, out)}
        for part in analyses.values():
            part.pop("parameters")
        for d in analyses["fragments"]["dumped"].values():
            d.pop("sizes")
        figures += [figstyle.name(n) for n in ("stress_strain", "fragments", "breakmap")]
    plots.bonds_vs_step(panels, out / "bonds_vs_step.png")
    plots.forces_vs_step(panels, out / "forces_vs_step.png")
    plots.energy_ledger(panels, out / "energy.png")
    figures += [figstyle.name(n) for n in ("bonds_vs_step", "forces_vs_step", "energy")]
    for scene, run in runs.items():
        table = run.steps
        write_columns(out / f"{scene}_steps.csv", table.dtype.names,
                      [table[n] for n in table.dtype.names])
    summary = {"parameters": params, "pack": pack_summary,
               "bond": {k: v for k, v in bond_summary.items() if k != "bonds_vs_d0"},
               "scenes": summaries, "crush_analysis": analyses, "figures": figures,
               "report_wall_time_s": time.perf_counter() - start}
    write_json(out / "summary.json", summary)
    return summary


def stress_strain(run, out, fit=None):
    """stress_strain.csv/.json/.png of a compress run; returns the JSON summary."""
    from . import plots
    from .frame_analysis import StressStrain
    result = StressStrain(run, fit=fit).run().results
    write_columns(Path(out) / "stress_strain.csv", ("strain", "stress_pa", "bonds_fraction"),
                  [result["strain"], result["stress"], result["bonds_fraction"]])
    summary = {k: v for k, v in result.items()
               if k not in ("strain", "stress", "bonds_fraction", "frame_steps", "frame_strain",
                            "frame_stress")}
    summary["parameters"] = run.parameters
    write_json(Path(out) / "stress_strain.json", summary)
    plots.stress_strain(result, run.name, Path(out) / "stress_strain.png")
    return summary


def fragments(run, out):
    """fragments.csv/.json/.png of a compress run; returns the JSON summary."""
    from . import plots
    from .frame_analysis import Fragments
    analysed = Fragments(run).run()
    natoms = len(analysed.universe.atoms)
    dumped = dict(zip(analysed.results.steps.tolist(), analysed.results.sizes))
    curve = analysed.results.curve
    with replacing(Path(out) / "fragments.csv") as handle:
        writer = csv.writer(handle)
        writer.writerow(["step", "fragments", "fragments_2_or_more", "largest",
                         "largest_fraction"])
        for step, sizes in sorted(curve.items()):
            writer.writerow([step, len(sizes), int((sizes > 1).sum()), int(sizes[0]),
                             f"{sizes[0] / natoms:.6g}"])
    summary = {"spheres": natoms, "parameters": run.parameters,
               "dumped": {str(step): {"fragments": len(s),
                                      "fragments_2_or_more": int((s > 1).sum()),
                                      "largest": int(s[0]), "sizes": s.tolist()}
                          for step, s in dumped.items()}}
    write_json(Path(out) / "fragments.json", summary)
    plots.fragments(curve, dumped, natoms, run.name, Path(out) / "fragments.png")
    return summary


def breakmap(run, out):
    """breaks.csv, breakmap.json/.png of a compress run; returns the JSON summary."""
    from . import plots
    from .frame_analysis import BreakMap
    result = BreakMap(run).run().results
    write_columns(Path(out) / "breaks.csv", result.breaks.columns, result.breaks.T)
    summary = dict(result.counts, parameters=run.parameters)
    write_json(Path(out) / "breakmap.json", summary)
    from . import datafile
    plots.break_map(result, datafile.read(run.data_file), run.name,
                    Path(out) / "breakmap.png")
    return summary
