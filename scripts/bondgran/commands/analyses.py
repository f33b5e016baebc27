"""stress-strain, fragments, breakmap, vtk: the analyses of a compress run folder, and its VTK
files for ParaView."""

from pathlib import Path

from ..figures import style as figstyle
from ..formats import vtk
from ..formats.runinfo import output_folder
from ..pipeline.runfolder import RunFolder
from ..studies import reference


def register(commands):
    for name, func, helptext, description in (
            ("stress-strain", cmd_stress_strain,
             "nominal stress-strain curve, Young's modulus, peak strength",
             "Stress = mean platen force / initial cross-section of the pack, strain = platen "
             "gap change / initial gap. The modulus is a least-squares line over --fit, by "
             "default the part where the stress is 10-40 % of its peak, before the peak."),
            ("fragments", cmd_fragments, "fragments of the intact-bond graph against step",
             "Connected components of the intact bonds: from the dumped bond lists at the "
             "snapshot steps, and at 101 steps from the first dump and the break log."),
            ("breakmap", cmd_breakmap, "where and when bonds broke, by kind",
             "The density of the broken bonds (breaks.txt) of each kind at their midpoints in "
             "the sample as it was made (the data file's positions), in a side and a top "
             "view, with their cumulative counts.")):
        cmd = commands.add_parser(name, help=helptext, description=description)
        cmd.add_argument("run", type=Path, help="a compress run folder, e.g. "
                                                "results/reference/crush")
        cmd.add_argument("--out", type=Path, help="output folder (default: the run folder)")
        if name == "stress-strain":
            cmd.add_argument("--fit", type=float, nargs=2, metavar=("LO", "HI"),
                             help="strain range of the modulus fit")
        cmd.set_defaults(func=func)
    _register_vtk(commands)
    _register_movie(commands)


def _register_movie(commands):
    cmd = commands.add_parser(
        "movie", help="a movie of a compress run for talks, from its snapshots",
        description="The section through the middle of the sample at every frame of the run's "
                    "snapshot dump (compress --dump-every N gives more frames), each sphere "
                    "coloured by the share of its bonds intact, the platens as lines. Writes "
                    "movie.mp4 with ffmpeg (Debian's ffmpeg package) when it is installed, "
                    "else movie.gif.")
    cmd.add_argument("run", type=Path, help="a compress run folder, e.g. results/reference/crush")
    cmd.add_argument("--fps", type=int, default=5, help="frames per second (default 5)")
    cmd.add_argument("--out", type=Path, help="output folder (default: the run folder)")
    cmd.set_defaults(func=cmd_movie)


def cmd_movie(args):
    from ..figures import runs as plots
    if args.fps < 1:
        raise SystemExit(f"movie: --fps {args.fps} must be at least 1")
    path, frames = plots.movie(RunFolder(args.run), _analysis_out(args) / "movie", args.fps)
    print(f"movie: {frames} frames in {path}")


def _analysis_out(args):
    return output_folder(args.out or args.run)


def _analyse(args, name, **options):
    """The analysis `name` of studies.reference (its CSV and JSON) of the run folder RUN and its
    figure (figures.reference): (the JSON summary, the output folder)."""
    out = _analysis_out(args)
    run = RunFolder(args.run)
    summary, found = getattr(reference, name)(run, out, **options)
    from ..figures import reference as reference_figures    # matplotlib: only to draw
    getattr(reference_figures, name)(found, run, out)
    return summary, out


def cmd_stress_strain(args):
    r, out = _analyse(args, "stress_strain", fit=args.fit)
    print(f"E = {r['youngs_modulus_pa']:.4g} Pa (strain {r['fit_strain_range'][0]:.3g} to "
          f"{r['fit_strain_range'][1]:.3g}), peak {r['peak_stress_pa']:.4g} Pa at strain "
          f"{r['strain_at_peak']:.3g}" + (" (the last step)" if r["peak_is_last_step"] else ""))
    print(f"stress_strain.csv, .json and {figstyle.name('stress_strain')} in {out}")


def cmd_fragments(args):
    r, out = _analyse(args, "fragments")
    for step, d in r["dumped"].items():
        print(f"step {step}: {d['fragments_2_or_more']} fragments of >= 2 spheres, largest "
              f"{d['largest']} of {r['spheres']} spheres")
    print(f"fragments.csv, .json and {figstyle.name('fragments')} in {out}")


def cmd_breakmap(args):
    r, out = _analyse(args, "breakmap")
    print(f"{r['breaks']} breaks: {r['tension']} tension, {r['compression']} compression")
    print(f"breaks.csv, breakmap.json and {figstyle.name('breakmap')} in {out}")


def _register_vtk(commands):
    cmd = commands.add_parser(
        "vtk", help="VTK files of a compress run for ParaView (.vtu per frame, .pvd series)",
        description="Writes, for every frame of the run's snapshot dump, spheres_<step>.vtu "
                    "(points with id, radius, velocity, force, intact_bonds) and "
                    "bonds_<step>.vtu (lines with rest_length, length, stretch, force), and "
                    "the series spheres.pvd and bonds.pvd (time in s). In ParaView: open the "
                    ".pvd files; draw the spheres with the Point Gaussian representation, "
                    "scaled by radius, or with a Glyph filter (sphere, scale by radius, factor "
                    "2 for the diameter). More frames: run with --dump-every N.")
    cmd.add_argument("run", type=Path, help="a compress run folder, e.g. results/reference/crush")
    cmd.add_argument("--out", type=Path, help="output folder (default RUN/vtk)")
    cmd.set_defaults(func=cmd_vtk)


def cmd_vtk(args):
    out = args.out or args.run / "vtk"
    frames = vtk.write_run(RunFolder(args.run), out)
    print(f"{frames} frames: spheres_<step>.vtu, bonds_<step>.vtu, spheres.pvd and bonds.pvd "
          f"in {out}")
