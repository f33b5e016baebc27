"""The reference scene's results ('bondgran run'): the CSV tables of its compress runs, the
analyses of a compress run (stress-strain, fragments, break map: analyses.frames), each as CSV +
JSON, and summary.json, which lists the figures figures.reference draws of them. frames
(MDAnalysis takes 0.4 s to load) is imported where it is used, so that building the command line
stays quick."""

import csv
import time
from pathlib import Path

from ..analyses import tables
from ..formats.files import replacing, write_columns, write_json


def analyse(out, runs):
    """<scene>_steps.csv of each compress run {scene: RunFolder} and, with a crush, its
    analyses (stress_strain, fragments, breakmap: CSV and JSON); returns {analysis: (its JSON
    summary, what it found)} of the crush's (empty without one)."""
    for scene, run in runs.items():
        table = run.steps
        write_columns(Path(out) / f"{scene}_steps.csv", table.dtype.names,
                      [table[n] for n in table.dtype.names])
    if "crush" not in runs:
        return {}
    run = runs["crush"]
    return {"stress_strain": stress_strain(run, out), "fragments": fragments(run, out),
            "breakmap": breakmap(run, out)}


def write_summary(out, params, pack_summary, bond_summary, runs, analysed, figures, began):
    """out/summary.json: the parameters, the pack's and the bonds' summaries, each scene's
    numbers (tables.scene_summary), the crush's analyses (analyse) without their parameters
    and fragment sizes, the figures' names and the time since `began` (time.perf_counter());
    returns it."""
    analyses = {name: summary for name, (summary, _) in analysed.items()}
    for part in analyses.values():
        part.pop("parameters")
    if "fragments" in analyses:
        for d in analyses["fragments"]["dumped"].values():
            d.pop("sizes")
    summary = {"parameters": params, "pack": pack_summary,
               "bond": {k: v for k, v in bond_summary.items() if k != "bonds_vs_d0"},
               "scenes": {scene: tables.scene_summary(run) for scene, run in runs.items()},
               "crush_analysis": analyses, "figures": figures,
               "report_wall_time_s": time.perf_counter() - began}
    write_json(Path(out) / "summary.json", summary)
    return summary


def stress_strain(run, out, fit=None):
    """stress_strain.csv/.json of a compress run: (the JSON summary, StressStrain's results)."""
    from ..analyses.frames import StressStrain
    result = StressStrain(run, fit=fit).run().results
    write_columns(Path(out) / "stress_strain.csv", ("strain", "stress_pa", "bonds_fraction"),
                  [result["strain"], result["stress"], result["bonds_fraction"]])
    summary = {k: v for k, v in result.items()
               if k not in ("strain", "stress", "bonds_fraction", "frame_steps", "frame_strain",
                            "frame_stress")}
    summary["parameters"] = run.parameters
    write_json(Path(out) / "stress_strain.json", summary)
    return summary, result


def fragments(run, out):
    """fragments.csv/.json of a compress run: (the JSON summary, the Fragments analysis)."""
    from ..analyses.frames import Fragments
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
    return summary, analysed


def breakmap(run, out):
    """breaks.csv, breakmap.json of a compress run: (the JSON summary, BreakMap's results)."""
    from ..analyses.frames import BreakMap
    result = BreakMap(run).run().results
    write_columns(Path(out) / "breaks.csv", result.breaks.columns, result.breaks.T)
    summary = dict(result.counts, parameters=run.parameters)
    write_json(Path(out) / "breakmap.json", summary)
    return summary, result
