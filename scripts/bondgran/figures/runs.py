"""Figures of packs, compress runs (pipeline.runfolder.RunFolder) and reports, in the style of
figures.style.

Coordinates are the sample's own, in mm, in every figure: the positions of the data files (the
reference pack fills [0, side]^3). Time series are drawn against time, with the platens' nominal
strain on a second axis."""

from pathlib import Path

from . import style as figstyle

figstyle.apply()
import matplotlib.pyplot as plt                     # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
import numpy as np                                  # noqa: E402

from ..analyses import tables                       # noqa: E402

MM = 1e3
# the kinds of break every figure shows, and the parallel bond's third kind, shown only where
# bonds broke in shear (the break log's kind 3; the central model's log has no such kind)
KINDS = ("tension", "compression")
SHEAR = "shear"
# the break map's density colours of each kind, the hues of figstyle.KIND_COLOURS
KIND_MAPS = {"tension": "Reds", "compression": "Blues", "shear": "Greens"}
INTACT_MAP = plt.get_cmap("viridis").with_extremes(bad="0.75")


def break_counts(breaks):
    """{kind: breaks of that kind} of a break log (formats.breaklog.BreakLog) for the kinds its
    figures show: tension and compression always, shear only when the log has shear breaks."""
    kind = breaks.column("kind")
    counts = {name: int(np.sum(kind == breaks.kinds[name])) if name in breaks.kinds else 0
              for name in KINDS}
    if SHEAR in breaks.kinds:
        shear = int(np.sum(kind == breaks.kinds[SHEAR]))
        if shear:
            counts[SHEAR] = shear
    return counts


def break_kinds(breaks):
    """The kinds of break the figures of a break log show, in their order (break_counts)."""
    return tuple(break_counts(breaks))


def cumulative_breaks(breaks, steps, kinds=None):
    """{kind: breaks of that kind at or before each of `steps`} of a break log, for `kinds`
    (default: break_kinds)."""
    step = breaks.column("step")
    kind = breaks.column("kind")
    return {name: np.searchsorted(np.sort(step[kind == breaks.kinds[name]]), steps,
                                  side="right") if name in breaks.kinds
            else np.zeros(len(steps), dtype=int)
            for name in (break_kinds(breaks) if kinds is None else kinds)}


def snapshot_limits(frames, radii, z_platens=(), keep=0.99):
    """(x limits, z limits) [mm] of views that hold the sample in every frame [(step,
    positions)] and the platens, with a 3 % margin: one pair for all panels. The sample: the
    spheres between the `keep` quantiles of x and z of each frame (with their radii), so that a
    few spheres flung far off do not shrink the sample to a dot; the view holds every sphere
    whenever none lies far out."""
    r = radii * MM
    lo_q, hi_q = 1.0 - keep, keep
    x_lo = min(np.quantile(p[:, 0] * MM - r, lo_q) for _, p in frames)
    x_hi = max(np.quantile(p[:, 0] * MM + r, hi_q) for _, p in frames)
    z_lo = min([np.quantile(p[:, 2] * MM - r, lo_q) for _, p in frames]
               + [z * MM for z in z_platens])
    z_hi = max([np.quantile(p[:, 2] * MM + r, hi_q) for _, p in frames]
               + [z * MM for z in z_platens])
    dx, dz = 0.03 * (x_hi - x_lo), 0.03 * (z_hi - z_lo)
    return (x_lo - dx, x_hi + dx), (z_lo - dz, z_hi + dz)


def slice_of(positions, radii, y_cut):
    """The spheres the plane y = y_cut cuts: their indices and the radii of their sections."""
    depth = positions[:, 1] - y_cut
    cut = np.abs(depth) < radii
    return np.nonzero(cut)[0], np.sqrt(radii[cut] ** 2 - depth[cut] ** 2)


def _draw_slice(ax, positions, radii, values, y_cut, limits, z_platens, cmap=None, norm=None):
    """The section of the sample by the plane y = y_cut: each cut sphere a disc of its section's
    radius, coloured by its value (default: the share of its bonds still intact, grey where it
    had none); the platens as black lines."""
    index, section = slice_of(positions, radii, y_cut)
    diameters = 2 * section * MM
    discs = EllipseCollection(diameters, diameters, np.zeros(len(index)), units="xy",
                              offsets=positions[index][:, [0, 2]] * MM,
                              offset_transform=ax.transData, cmap=cmap or INTACT_MAP,
                              norm=norm or plt.Normalize(0.0, 1.0), edgecolors="none")
    discs.set_array(np.ma.masked_invalid(values[index]))
    ax.add_collection(discs)
    for zp in z_platens:
        ax.axhline(zp * MM, color="k", lw=1.5)
    ax.set_aspect("equal")
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm]")
    return discs


def _sections(run, colour="bonds"):
    """frame(i): frame i of the run's snapshot dump, parsed when asked for, as (step, positions,
    values): the share of each sphere's bonds intact, those of the data file the run started
    from, or with colour="displacement" its vertical displacement [m] since then."""
    from ..formats import datafile
    radii = run.radii
    start = datafile.read(run.data_file, sections=("Atoms", "Bonds"))
    initial = np.bincount(start.bonds.ravel() - 1, minlength=len(radii)).astype(float)
    initial[initial == 0] = np.nan

    def frame(i):
        f = run.dump_frames.read(i, ("id", "x", "y", "z", "c_nbonds"))
        positions = f.vectors("x", "y", "z")
        values = (positions[:, 2] - start.positions[:, 2] if colour == "displacement"
                  else f.columns["c_nbonds"] / initial)
        return f.step, positions, values
    return frame


def movie(run, path, fps=5):
    """The section of every frame of the run's snapshot dump, as movie.mp4 (ffmpeg) or
    movie.gif (Pillow) at `path` with its suffix; returns (the path written, the frames)."""
    from matplotlib import animation
    frame = _sections(run)
    table, radii = run.steps, run.radii
    count = len(run.dump_frames)
    first = frame(0)
    y_cut = 0.5 * (first[1][:, 1].min() + first[1][:, 1].max())
    limits = snapshot_limits([(0, first[1])] + [(0, frame(count - 1)[1])], radii,
                             [table["z_bottom"][0], table["z_top"][0]])
    fig, ax = plt.subplots(figsize=figstyle.size(1, 0.9), constrained_layout=True)
    dt = run.dt

    def show(i):
        ax.cla()
        step, positions, intact = frame(i)
        row = min(np.searchsorted(table["step"], step), len(table) - 1)
        discs = _draw_slice(ax, positions, radii, intact, y_cut, limits,
                            (table["z_bottom"][row], table["z_top"][row]))
        ax.set_title(f"t = {step * dt:.3g} s: {int(table['bonds'][row])} bonds intact")
        return [discs]

    show(0)
    bar = fig.colorbar(ax.collections[0], ax=ax, shrink=0.8)
    bar.set_label("share of the sphere's bonds intact")
    movie_ = animation.FuncAnimation(fig, show, frames=count, blit=False)
    if animation.writers.is_available("ffmpeg"):
        path = Path(path).with_suffix(".mp4")
        movie_.save(path, writer=animation.FFMpegWriter(fps=fps), dpi=150)
    else:
        path = Path(path).with_suffix(".gif")
        movie_.save(path, writer=animation.PillowWriter(fps=fps), dpi=100)
    plt.close(fig)
    return path, count


def snapshots(run, title, path, colour=None):
    """2x2 sections through the middle of the sample (the plane y = its initial middle in y) at
    the scene's four dump steps, the platens as black lines, one colour bar, all panels on the
    same axes, fitted to the sample (snapshot_limits). colour "bonds": each sphere coloured by
    the share of its bonds (those of the data file the run started from) still intact, so that
    a crack shows as a band of broken spheres; "displacement": by its vertical displacement
    since the start, which shows how the load went in when nothing broke; None: bonds if any
    bond broke, else displacement. Returns the figure (closed)."""
    radii, table = run.radii, run.steps
    if colour is None:
        colour = "bonds" if table["bonds"][-1] < table["bonds"][0] else "displacement"
    scene_steps = {run.info["var_values"][f"dump{i}"] for i in range(1, 5)}
    chosen = [i for i, step in enumerate(run.dump_frames.steps) if step in scene_steps]
    frame = _sections(run, colour)
    frames = [frame(i) for i in chosen]
    cmap = norm = None
    label = "share of the sphere's bonds intact"
    if colour == "displacement":
        reach = max(float(np.abs(v).max()) for _, _, v in frames) or 1.0
        factor, unit = figstyle.prefixed([reach], "m")
        frames = [(step, p, factor * v) for step, p, v in frames]
        cmap, norm = "coolwarm", plt.Normalize(-factor * reach, factor * reach)
        label = f"vertical displacement since the start [{unit}]"
    rows = [np.searchsorted(table["step"], step) for step, _, _ in frames]
    platens = [(table["z_bottom"][row], table["z_top"][row]) for row in rows]
    limits = snapshot_limits([(s, p) for s, p, _ in frames], radii,
                             [z for pair in platens for z in pair])
    first = frames[0][1][:, 1]
    y_cut = 0.5 * (first.min() + first.max())
    aspect = np.ptp(limits[1]) / np.ptp(limits[0])
    fig, axes = plt.subplots(2, 2, figsize=(figstyle.PAGE, min(9.0, 0.85 * figstyle.PAGE * aspect
                                                               + 0.8)), constrained_layout=True)
    dt = run.dt
    for ax, (step, positions, values), row, z_platens in zip(axes.flat, frames, rows, platens):
        discs = _draw_slice(ax, positions, radii, values, y_cut, limits, z_platens, cmap, norm)
        ax.set_title(f"step {step} (t = {step * dt:.3g} s): {int(table['bonds'][row])} bonds")
    bar = fig.colorbar(discs, ax=axes, shrink=0.8)
    bar.set_label(label)
    fig.suptitle(f"{title}; section at y = {y_cut * MM:.1f} mm")
    figstyle.save(fig, path)
    return fig


def time_and_strain(ax, run):
    """The run's time [s] for the x axis of `ax`, with the platens' nominal strain (gap change /
    initial gap, in %) on a second axis above it, at round values of the strain; returns the
    times of the steps table's rows."""
    from matplotlib.ticker import FuncFormatter, MaxNLocator
    table = run.steps
    time = table["step"] * run.dt
    gap = table["z_top"] - table["z_bottom"]
    percent = 100.0 * (gap[0] - gap) / gap[0]
    ax.set_xlabel("time [s]")
    if np.all(np.diff(percent) > 0):     # a monotonic map, both ways
        top = ax.secondary_xaxis("top", functions=(lambda t: np.interp(t, time, percent),
                                                   lambda s: np.interp(s, percent, time)))
        ticks = MaxNLocator(nbins=5).tick_values(0.0, percent[-1])
        top.set_xticks(ticks[ticks <= percent[-1] * 1.0001])
        top.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        top.set_xlabel("nominal strain of the platens [%]")
    return time


def _per_run(runs, path, draw):
    """One panel per (label, RunFolder), drawn by draw(ax, run, time) against time and strain; the
    legend under each panel, so that it hides no data. Returns the figure (closed)."""
    fig, axes = plt.subplots(1, len(runs), figsize=figstyle.size(2, 0.95), squeeze=False,
                             constrained_layout=True)
    for ax, (label, run) in zip(axes[0], runs):
        draw(ax, run, time_and_strain(ax, run))
        ax.set_title(label, fontsize=figstyle.FONT_PT)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2)
    figstyle.save(fig, path)
    return fig


def shear_series(run):
    """The bonds broken in shear so far at each row of the run's steps table, or None when no
    bond broke in shear: the table's broken_shear column where it has one, else counted from
    the run's break log (steps.dat has no shear column; a run without a log shows none)."""
    from ..formats import breaklog, runinfo
    table = run.steps
    if f"broken_{SHEAR}" in (table.dtype.names or ()):
        series = np.asarray(table[f"broken_{SHEAR}"])
    else:
        try:       # the title first: a log that cannot hold shear breaks is not read
            if SHEAR not in breaklog.read_kinds(Path(run.folder) / runinfo.BREAKS):
                return None
            breaks = run.breaks
        except (AttributeError, OSError):
            return None
        series = cumulative_breaks(breaks, table["step"], (SHEAR,))[SHEAR]
    return series if np.any(series > 0) else None


def bonds_vs_step(runs, path):
    """Intact bonds and breaks by kind against time and strain, one panel per run; the breaks
    in shear too where the run has some (shear_series)."""
    def draw(ax, run, time):
        table = run.steps
        ax.plot(time, table["bonds"], "k-", label="intact bonds")
        for kind in KINDS:
            ax.plot(time, table[f"broken_{kind}"], color=figstyle.KIND_COLOURS[kind],
                    label=f"broken in {kind}")
        shear = shear_series(run)
        if shear is not None:
            ax.plot(time, shear, color=figstyle.KIND_COLOURS[SHEAR], label=f"broken in {SHEAR}")
        ax.set_ylabel("bonds")
        ax.set_ylim(bottom=0)
    return _per_run(runs, path, draw)


def forces_vs_step(runs, path):
    """Force of the pack on each platen against time and strain, in the SI prefix that fits."""
    def draw(ax, run, time):
        table = run.steps
        factor, unit = figstyle.prefixed(np.concatenate([table["F_top"], table["F_bottom"]]), "N")
        ax.plot(time, factor * table["F_top"], "C1-", label="top platen")
        ax.plot(time, factor * table["F_bottom"], "C2--", label="bottom platen")
        ax.set_ylabel(f"force on the platen [{unit}]")
    return _per_run(runs, path, draw)


def energy_ledger(runs, path):
    """Energy terms and the balance against time and strain."""
    def draw(ax, run, time):
        table = run.steps
        total, drift = tables.energy_ledger(table)
        terms = [table[name] for name in ("kinetic", "potential", "platen_work", "broken_energy")]
        factor, unit = figstyle.prefixed(np.concatenate(terms), "J")
        for name, values, colour in zip(("kinetic", "elastic (potential)", "work of the platens",
                                         "released by breaks"), terms, ("C1", "C2", "C3", "C4")):
            ax.plot(time, factor * values, color=colour, label=name)
        ax.plot(time, factor * (total - total[0]), "k--", label="balance - initial")
        ax.set_ylabel(f"energy [{unit}]")
        ax.text(0.02, 0.97, f"largest imbalance {drift:.1e} of the work", va="top",
                transform=ax.transAxes, fontsize=figstyle.FONT_PT - 1)
    return _per_run(runs, path, draw)


def diameter_histogram(diameters, pack, path):
    """Number histogram of the diameters with the power law n(d) ~ d^-q it samples."""
    a, b, q = pack["dmin"], pack["dmax"], pack["q"]
    edges = np.linspace(a, b, 33)
    fig, ax = plt.subplots(figsize=figstyle.size(1), constrained_layout=True)
    ax.hist(diameters * MM, bins=edges * MM, color="0.7", label="pack")
    d = np.linspace(a, b, 200)
    norm = (a ** (1 - q) - b ** (1 - q)) / (q - 1)
    density = d ** -q / norm * len(diameters) * (edges[1] - edges[0])
    ax.plot(d * MM, density, color=figstyle.CYCLE[2], label=f"n(d) ~ d^-{q}")
    ax.set_yscale("log")
    ax.set_xlabel("diameter [mm]")
    ax.set_ylabel("spheres per bin")
    ax.set_title(f"{len(diameters)} spheres, mean d³ = {np.mean((diameters * MM) ** 3):.1f} mm³")
    ax.legend()
    figstyle.save(fig, path)
    return fig


def bonds_vs_d0(curve, d0, nbonds, target, path):
    """Bond count of the pack against the gap tolerance d0."""
    fig, ax = plt.subplots(figsize=figstyle.size(1), constrained_layout=True)
    ax.plot(np.array(curve["d0"]) * MM, curve["bonds"], "k.-")
    ax.axhline(target, color="C1", ls=":", label=f"target {target}")
    ax.plot([d0 * MM], [nbonds], "o", color="C2", label=f"d0 = {d0 * MM:.3g} mm: {nbonds} bonds")
    ax.set_xlabel("d0, largest bonded gap [mm]")
    ax.set_ylabel("bonds")
    ax.legend()
    figstyle.save(fig, path)
    return fig


def stress_strain(result, title, path):
    """Nominal stress against nominal strain: the modulus fit, the largest stress (called a
    peak only if the stress fell after it), the first break; the intact bonds below."""
    fig, (ax, low) = plt.subplots(2, 1, figsize=figstyle.size(1, 0.7, rows=2), sharex=True,
                                  gridspec_kw={"height_ratios": [2.2, 1]},
                                  constrained_layout=True)
    strain, stress = result["strain"], result["stress"]
    factor, unit = figstyle.prefixed(stress, "Pa")
    ax.plot(strain, factor * stress, "k-", lw=1.0, label="nominal stress")
    lo, hi = result["fit_strain_range"]
    e = result["youngs_modulus_pa"]
    if np.isfinite(e):
        s = np.linspace(lo, hi, 20)
        ax.plot(s, factor * (e * s + result["fit_intercept_pa"]), color="C2", lw=2.5, alpha=0.6,
                label=f"fit on strain {lo:.3g}–{hi:.3g}: E = {e:.3g} Pa")
    at = int(np.argmax(stress))
    real = at < len(stress) - 1 and stress[-1] < 0.95 * stress[at]
    ax.plot([result["strain_at_peak"]], [factor * result["peak_stress_pa"]], "v", color="C1",
            label=(f"peak {result['peak_stress_pa']:.3g} Pa" if real else
                   f"largest stress {result['peak_stress_pa']:.3g} Pa (at the end: no peak)"))
    if result["strain_at_first_break"] is not None:
        for a in (ax, low):
            a.axvline(result["strain_at_first_break"], color="C3", ls=":", lw=0.8,
                      label="first break" if a is ax else None)
    ax.set_ylabel(f"nominal stress [{unit}]")
    ax.set_title(f"{title} scene: nominal stress and strain")
    ax.legend(loc="upper left")
    low.plot(strain, result["bonds_fraction"], "k-")
    low.set_ylim(0, 1.05)
    low.set_ylabel("intact bonds / initial")
    low.set_xlabel("nominal strain (platen gap change / initial gap)")
    figstyle.save(fig, path)
    return fig


def fragments(curve, dumped, natoms, title, path):
    """The largest fragment and the fragment count against step; the size distribution at each
    dump as markers (no lines across the sparse sizes), hollow so that none hides another."""
    fig, (a, b) = plt.subplots(1, 2, figsize=figstyle.size(2, 0.85), constrained_layout=True)
    steps = np.array(sorted(curve))
    largest = np.array([curve[s][0] / natoms for s in steps])
    count = np.array([np.sum(curve[s] > 1) for s in steps])
    a.plot(steps, largest, "k-", label="largest fragment / spheres")
    a.set_ylim(0, 1.05)
    a.set_xlabel("step")
    a.set_ylabel("largest fragment / spheres")
    a2 = a.twinx()
    a2.plot(steps, count, "C1--")
    a2.set_ylabel("fragments of 2 or more spheres (dashed)", color="C1")
    for step in dumped:
        a.plot([step], [dumped[step][0] / natoms], "o", color="C2", ms=4)
    a.set_title(title + " (dots: from the dumped bond lists)")
    for n, (step, sizes) in enumerate(dumped.items()):
        values, counts = np.unique(sizes, return_counts=True)
        b.loglog(values, counts, "osD^"[n % 4], mfc="none", ms=4, color=f"C{n + 1}",
                 label=f"step {step}")
    b.set_xlabel("fragment size [spheres]")
    b.set_ylabel("fragments of that size")
    b.set_title("fragment sizes at the dumps")
    b.legend()
    figstyle.save(fig, path)
    return fig


def break_midpoints(breaks, data):
    """The midpoints [m] of the broken bonds at the positions of the data file the run started
    from (its reference positions when it has them): where in the sample, as it was made,
    each bond broke."""
    reference = data.reference if data.reference is not None else data.positions
    index = np.searchsorted(data.ids, breaks[:, [1, 2]].astype(np.int64))
    return 0.5 * (reference[index[:, 0]] + reference[index[:, 1]])


def break_map(result, data, title, path):
    """Where bonds broke in the sample as it was made (the broken bonds' midpoints at the data
    file's positions: the sample's own coordinates), as the density of breaks of each kind in a
    side view (x-z) and a top view (x-y), and the cumulative counts of each kind against step
    (result: analyses.frames.BreakMap's; data: datafile.read of the run's data file). A row per
    kind of break_kinds: tension and compression, and shear where bonds broke in shear (counted
    here from the log when the result has no shear counts). Returns the figure (closed)."""
    breaks, cumulative = result.breaks, dict(result.cumulative)
    kinds = break_kinds(breaks)      # a third row of views where bonds broke in shear
    for name in kinds:
        if name not in cumulative:
            cumulative.update(cumulative_breaks(breaks, cumulative["step"], (name,)))
    fig = plt.figure(figsize=(figstyle.PAGE, 0.29 * len(kinds) * figstyle.PAGE),
                     constrained_layout=True)
    grid = fig.add_gridspec(len(kinds), 3, width_ratios=[1, 1, 0.9])
    kind = breaks.column("kind")
    reference = data.reference if data.reference is not None else data.positions
    lo, hi = reference.min(axis=0) * MM, reference.max(axis=0) * MM
    pos = break_midpoints(np.asarray(breaks), data) * MM if len(breaks) else np.zeros((0, 3))
    cell = max(hi - lo) / 20          # hexagons of the same size in every view
    for row, name in enumerate(kinds):
        sel = kind == breaks.kinds[name]
        for column, (i, j, xl, yl, view) in enumerate(((0, 2, "x [mm]", "z [mm]", "side"),
                                                      (0, 1, "x [mm]", "y [mm]", "top"))):
            ax = fig.add_subplot(grid[row, column])
            if sel.sum():
                cells = ax.hexbin(pos[sel, i], pos[sel, j], mincnt=1,
                                  gridsize=(max(1, int((hi[i] - lo[i]) / cell)),
                                            max(1, int((hi[j] - lo[j]) / cell))),
                                  extent=(lo[i], hi[i], lo[j], hi[j]),
                                  cmap=KIND_MAPS[name])
                fig.colorbar(cells, ax=ax, label="breaks per cell", shrink=0.8)
            else:
                ax.text(0.5, 0.5, f"no bond broke in {name}", transform=ax.transAxes,
                        ha="center")
            ax.set_xlim(lo[i], hi[i])
            ax.set_ylim(lo[j], hi[j])
            ax.set_aspect("equal")
            ax.set_xlabel(xl)
            ax.set_ylabel(yl)
            ax.set_title(f"{name}, {view} view: {int(sel.sum())} breaks")
    c = fig.add_subplot(grid[:, 2])
    for name in kinds:
        c.plot(cumulative["step"], cumulative[name], color=figstyle.KIND_COLOURS[name],
               label=f"broken in {name}")
    c.set_xlabel("step")
    c.set_ylabel("broken bonds (cumulative)")
    c.legend(loc="upper left")
    c.set_title(title)
    fig.suptitle("where bonds broke, at their places in the sample as it was made")
    figstyle.save(fig, path)
    return fig
