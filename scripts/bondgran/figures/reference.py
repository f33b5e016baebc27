"""The figures of a results folder made by 'bondgran run' (the pack's diameters, bonds against
d0, each scene's snapshots and time series, the crush's analyses from studies.reference), and
those of one analysis of a compress run (the stress-strain, fragments and breakmap commands), in
figures.style's format."""

from pathlib import Path

from . import runs as plots, style
from ..formats import datafile, spherecsv


def draw(out, params, bond_summary, runs, analysed):
    """The figures of a 'run' folder for its compress runs {scene: RunFolder} and the crush's
    analyses (studies.reference.analyse); returns their file names in the order drawn."""
    out = Path(out)
    _, _, radii = spherecsv.read_spheres(out / "pack" / "spheres.csv")
    plots.diameter_histogram(2 * radii, params["pack"], out / "pack_diameters.png")
    plots.bonds_vs_d0(bond_summary["bonds_vs_d0"], bond_summary["d0"], bond_summary["bonds"],
                      bond_summary["target_bonds"], out / "bonds_vs_d0.png")
    figures = [style.name("pack_diameters"), style.name("bonds_vs_d0")]
    panels = []
    for scene, run in runs.items():
        sc = params[scene]
        title = f"{scene} scene: a = {sc['accel']:g} m/s^2, {sc['steps']} steps of {sc['dt']:g} s"
        plots.snapshots(run, title, out / f"snapshots_{scene}.png")
        figures.append(style.name(f"snapshots_{scene}"))
        panels.append((title, run))
    if analysed:
        crush = runs["crush"]
        stress_strain(analysed["stress_strain"][1], crush, out)
        fragments(analysed["fragments"][1], crush, out)
        breakmap(analysed["breakmap"][1], crush, out)
        figures += [style.name(n) for n in ("stress_strain", "fragments", "breakmap")]
    plots.bonds_vs_step(panels, out / "bonds_vs_step.png")
    plots.forces_vs_step(panels, out / "forces_vs_step.png")
    plots.energy_ledger(panels, out / "energy.png")
    return figures + [style.name(n) for n in ("bonds_vs_step", "forces_vs_step", "energy")]


def stress_strain(result, run, out):
    """stress_strain.png of StressStrain's results of `run`."""
    plots.stress_strain(result, run.name, Path(out) / "stress_strain.png")


def fragments(analysed, run, out):
    """fragments.png of a Fragments analysis of `run`."""
    results = analysed.results
    plots.fragments(results.curve, dict(zip(results.steps.tolist(), results.sizes)),
                    len(analysed.universe.atoms), run.name, Path(out) / "fragments.png")


def breakmap(result, run, out):
    """breakmap.png of BreakMap's results of `run`, at the places of the data file it began
    from."""
    plots.break_map(result, datafile.read(run.data_file), run.name, Path(out) / "breakmap.png")
