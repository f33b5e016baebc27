"""Figures (PNG) of packs, compress runs (run.Run) and reports."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt                     # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
import numpy as np                                  # noqa: E402

from . import analysis                              # noqa: E402

MM = 1e3


def particle_colours(natoms, seed=7):
    """A random colour per particle, the same in every snapshot."""
    return np.random.default_rng(seed).uniform(0.15, 0.95, size=(natoms, 3))


def _side_view(positions):
    """Side view coordinates [mm]: x about the frame's median x, and z."""
    return (positions[:, 0] - np.median(positions[:, 0])) * MM, positions[:, 2] * MM


def snapshot_limits(frames, radii, z_platens=()):
    """(x limits, z limits) [mm] of side views that hold every sphere of every frame
    [(step, positions)] and the platens, with a 3 % margin: one pair for all panels."""
    r = radii * MM
    views = [_side_view(positions) for _, positions in frames]
    x_lo = min(np.min(x - r) for x, _ in views)
    x_hi = max(np.max(x + r) for x, _ in views)
    z_lo = min([np.min(z - r) for _, z in views] + [z * MM for z in z_platens])
    z_hi = max([np.max(z + r) for _, z in views] + [z * MM for z in z_platens])
    dx, dz = 0.03 * (x_hi - x_lo), 0.03 * (z_hi - z_lo)
    return (x_lo - dx, x_hi + dx), (z_lo - dz, z_hi + dz)


def shown_discs(x, z, r, cell, block=4096):
    """Which discs (centres x, z, radii r) show when drawn in index order, each over those
    before it. Checked on a square grid of spacing `cell`, front to back in blocks of `block`
    discs: a disc is hidden only if every grid point within its radius + cell lies inside a
    disc of a block in front of its own, shrunk by cell, and then each of its points lies
    inside a later disc. So any cell leaves the picture as it is, but for antialiased rims; a
    smaller one finds more hidden discs, in more time."""
    pad = r.max() + 3 * cell
    x0, z0 = x.min() - pad, z.min() - pad
    nz = int((z.max() + pad - z0) / cell) + 1
    covered = np.zeros((int((x.max() + pad - x0) / cell) + 1) * nz, dtype=bool)
    ix, iz = ((x - x0) / cell).astype(np.int64), ((z - z0) / cell).astype(np.int64)
    half = np.ceil(r / cell).astype(np.int64) + 2       # grid points either side of a centre
    visible = np.zeros(len(x), dtype=bool)
    for end in range(len(x), 0, -block):
        discs, covers = np.arange(max(0, end - block), end), []
        for k in np.unique(half[discs]):
            sel = discs[half[discs] == k]
            d = np.arange(-k, k + 1)
            dx = (x0 + (ix[sel, None] + d + 0.5) * cell - x[sel, None]) ** 2
            dz = (z0 + (iz[sel, None] + d + 0.5) * cell - z[sel, None]) ** 2
            points = (ix[sel] * nz + iz[sel])[:, None] + (d[:, None] * nz + d).ravel()
            dist2 = (dx[:, :, None] + dz[:, None, :]).reshape(len(sel), -1)
            visible[sel] = (~covered[points] & (dist2 <= (r[sel, None] + cell) ** 2)).any(axis=1)
            shrunk = np.where(r[sel] > cell, (r[sel] - cell) ** 2, -1.0)
            covers.append(points[dist2 <= shrunk[:, None]])
        for points in covers:           # after the block: it is checked against those in front
            covered[points] = True
    return visible


def _draw_pack(ax, positions, radii, colours, limits, z_platens=None):
    """Orthographic side view along +y: spheres drawn back to front, farther ones darker."""
    y = positions[:, 1]
    order = np.argsort(-y)
    depth = (y - y.min()) / max(np.ptp(y), 1e-300)
    shade = (0.55 + 0.45 * (1.0 - depth))[:, None]
    x, z = _side_view(positions)
    # only the spheres that show (9 % of 10^6, 17 % of 10^5): a tenth of the memory to draw.
    # Cells of 0.4 median radii (0.5 mm here): finer ones find few more hidden spheres in much
    # more time (10^6 spheres: 61k shown in 3.7 s with 0.25 mm cells, 87k in 1.5 s with 0.52)
    r = radii[order] * MM
    order = order[shown_discs(x[order], z[order], r, 0.4 * np.median(r))]
    # one collection of discs sized in data units: ten times faster to draw than one patch per
    # sphere, which matters at 10^5 spheres and more
    diameters = 2 * radii[order] * MM
    ax.add_collection(EllipseCollection(diameters, diameters, np.zeros(len(order)), units="xy",
                                        offsets=np.column_stack([x[order], z[order]]),
                                        offset_transform=ax.transData,
                                        facecolors=(colours * shade)[order], edgecolors="none"))
    if z_platens is not None:
        for zp in z_platens:
            ax.axhline(zp * MM, color="k", lw=2.0)
    ax.set_aspect("equal")
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_xlabel("x - median x [mm]")
    ax.set_ylabel("z [mm]")


def snapshots(run, title, path):
    """2x2 snapshots at the scene's four dump steps (not the --dump-every frames), with the
    platens as black lines; all panels on the same axes, fitted to the spheres."""
    radii, table = run.radii, run.steps
    colours = particle_colours(len(radii))
    scene_steps = {int(run.info["variables"][f"dump{i}"]) for i in range(1, 5)}
    frames = run.snapshots(scene_steps)
    rows = [np.searchsorted(table["step"], step) for step, _ in frames]
    platens = [(table["z_bottom"][row], table["z_top"][row]) for row in rows]
    limits = snapshot_limits(frames, radii, [z for pair in platens for z in pair])
    aspect = np.ptp(limits[1]) / np.ptp(limits[0])      # panels as tall as the data
    fig, axes = plt.subplots(2, 2, figsize=(10, 2 * (4.6 * aspect + 0.9) + 0.4),
                             constrained_layout=True)
    for ax, (step, positions), row, z_platens in zip(axes.flat, frames, rows, platens):
        _draw_pack(ax, positions, radii, colours, limits, z_platens)
        ax.set_title(f"step {step}: {int(table['bonds'][row])} bonds")
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _per_run(runs, path, draw):
    """One panel per (label, Run), drawn by draw(ax, the run's steps table)."""
    fig, axes = plt.subplots(1, len(runs), figsize=(5.5 * len(runs), 4), constrained_layout=True,
                             squeeze=False)
    for ax, (label, run) in zip(axes[0], runs):
        draw(ax, run.steps)
        ax.set_xlabel("step")
        ax.set_title(label)
        ax.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def bonds_vs_step(runs, path):
    """Intact bonds and breaks by kind against step, one panel per run."""
    def draw(ax, table):
        ax.plot(table["step"], table["bonds"], "k-", label="intact bonds")
        ax.plot(table["step"], table["broken_tension"], "C3-", label="broken in tension")
        ax.plot(table["step"], table["broken_compression"], "C0-", label="broken in compression")
        ax.set_ylabel("bonds")
        ax.set_ylim(bottom=0)
    _per_run(runs, path, draw)


def forces_vs_step(runs, path):
    """Force of the pack on the top (F1) and bottom (F2) platen against step."""
    def draw(ax, table):
        ax.plot(table["step"], table["F_top"], "C1-", label="F1, top platen")
        ax.plot(table["step"], table["F_bottom"], "C2--", label="F2, bottom platen")
        ax.set_ylabel("force [N]")
    _per_run(runs, path, draw)


def diameter_histogram(diameters, pack, path):
    """Number histogram of the diameters with the power law n(d) ~ d^-q it samples."""
    a, b, q = pack["dmin"], pack["dmax"], pack["q"]
    edges = np.linspace(a, b, 33)
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    counts, _, _ = ax.hist(diameters * MM, bins=edges * MM, color="0.7", label="pack")
    d = np.linspace(a, b, 200)
    norm = (a ** (1 - q) - b ** (1 - q)) / (q - 1)
    density = d ** -q / norm * len(diameters) * (edges[1] - edges[0])
    ax.plot(d * MM, density, "C3-", label=f"n(d) ~ d^-{q}")
    ax.set_yscale("log")
    ax.set_xlabel("diameter [mm]")
    ax.set_ylabel("spheres per bin")
    ax.set_title(f"{len(diameters)} spheres, mean d^3 = {np.mean((diameters * MM) ** 3):.1f} mm^3")
    ax.legend()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def bonds_vs_d0(curve, d0, nbonds, target, path):
    """Bond count of the pack against the gap tolerance d0."""
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    ax.plot(np.array(curve["d0"]) * MM, curve["bonds"], "k.-")
    ax.axhline(target, color="C0", ls=":", label=f"target {target}")
    ax.plot([d0 * MM], [nbonds], "C3o", label=f"d0 = {d0 * MM:.3g} mm: {nbonds} bonds")
    ax.set_xlabel("d0, largest bonded gap [mm]")
    ax.set_ylabel("bonds")
    ax.legend()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def energy_ledger(runs, path):
    """Energy terms and the balance against step."""
    def draw(ax, table):
        total, drift = analysis.energy_ledger(table)
        for name, colour in (("kinetic", "C0"), ("potential", "C1"), ("platen_work", "C2"),
                             ("broken_energy", "C3")):
            ax.plot(table["step"], table[name], color=colour, label=name.replace("_", " "))
        ax.plot(table["step"], total - total[0], "k--",
                label=f"balance - initial (max {drift:.1e} of the work)")
        ax.set_ylabel("energy [J]")
    _per_run(runs, path, draw)


def stress_strain(result, title, path):
    """Nominal stress against nominal strain, the modulus fit, the peak and the first break."""
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    strain, stress = result["strain"], result["stress"]
    ax.plot(strain, stress, "k-", lw=1.2, label="nominal stress")
    lo, hi = result["fit_strain_range"]
    e = result["youngs_modulus_pa"]
    if np.isfinite(e):
        s = np.linspace(lo, hi, 20)
        ax.plot(s, e * s + result["fit_intercept_pa"], "C3-", lw=3, alpha=0.6,
                label=f"fit on strain [{lo:.3g}, {hi:.3g}]: E = {e:.3g} Pa")
    ax.plot([result["strain_at_peak"]], [result["peak_stress_pa"]], "C0o",
            label=f"peak {result['peak_stress_pa']:.3g} Pa at strain "
                  f"{result['strain_at_peak']:.3g}")
    if result["strain_at_first_break"] is not None:
        ax.axvline(result["strain_at_first_break"], color="C2", ls=":",
                   label=f"first break, strain {result['strain_at_first_break']:.3g}")
    ax2 = ax.twinx()
    ax2.plot(strain, result["bonds_fraction"], "C7--", lw=1)
    ax2.set_ylabel("intact bonds / initial", color="C7")
    ax2.set_ylim(0, 1.05)
    ax.set_xlabel("nominal strain (platen gap change / initial gap)")
    ax.set_ylabel("nominal stress [Pa]")
    ax.set_title(title)
    ax.legend(fontsize=8, loc="upper left")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fragments(curve, dumped, natoms, title, path):
    """Largest fragment and fragment count against step; size distributions at the dumps."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    steps = np.array(sorted(curve))
    largest = np.array([curve[s][0] / natoms for s in steps])
    count = np.array([np.sum(curve[s] > 1) for s in steps])
    a.plot(steps, largest, "k-", label="largest fragment / spheres")
    a.set_ylim(0, 1.05)
    a.set_xlabel("step")
    a.set_ylabel("largest fragment fraction")
    a2 = a.twinx()
    a2.plot(steps, count, "C1--", label="fragments of >= 2 spheres")
    a2.set_ylabel("fragments of >= 2 spheres", color="C1")
    for step in dumped:
        a.plot([step], [dumped[step][0] / natoms], "C3o")
    a.set_title(title + " (dots: from the dumped bond lists)")
    for step, sizes in dumped.items():
        values, counts = np.unique(sizes, return_counts=True)
        b.loglog(values, counts, "o-", ms=3, label=f"step {step}")
    b.set_xlabel("fragment size (spheres)")
    b.set_ylabel("number of fragments")
    b.set_title("fragment size distribution")
    b.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def break_map(result, title, path):
    """Where and when bonds broke: side and top views coloured by step, marker by kind; the
    cumulative counts of each kind against step (result: frame_analysis.BreakMap's)."""
    breaks, cumulative = result.breaks, result.cumulative
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), constrained_layout=True)
    step, kind = breaks.column("step"), breaks.column("kind")
    pos = np.column_stack([breaks.column(axis) for axis in "xyz"]) * MM
    last = max(cumulative["step"][-1], 1)
    for ax, (i, j, xl, yl) in zip(axes[:2], ((0, 2, "x [mm]", "z [mm]"),
                                           (0, 1, "x [mm]", "y [mm]"))):
        for label, marker in (("tension", "^"), ("compression", "o")):
            sel = kind == breaks.kinds[label]
            points = ax.scatter(pos[sel, i], pos[sel, j], c=step[sel], s=4, marker=marker,
                                cmap="viridis", vmin=0, vmax=last, label=label)
        ax.set_aspect("equal")
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        if len(breaks):
            ax.legend(fontsize=8, markerscale=3)
        else:
            ax.text(0.5, 0.5, "no bond broke", transform=ax.transAxes, ha="center")
    axes[0].set_title(title + ": side view")
    axes[1].set_title("top view")
    fig.colorbar(points, ax=axes[1], label="step of the break")
    c = axes[2]
    c.plot(cumulative["step"], cumulative["tension"], "C3-", label="tension")
    c.plot(cumulative["step"], cumulative["compression"], "C0-", label="compression")
    c.set_xlabel("step")
    c.set_ylabel("broken bonds (cumulative)")
    c.legend()
    fig.savefig(path, dpi=110)
    plt.close(fig)
