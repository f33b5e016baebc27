"""What the figures hold: the section's spheres and their colours, the time series against time
and strain in plain units without offsets, the peak called a peak only when the stress fell,
the break map's counts at the sample's own positions, the format and resolution options, and
the style module's prefixes."""

import json

import matplotlib
import numpy as np
import pytest

from bondgran.formats import datafile
from bondgran.figures import style as figstyle, runs as plots
from bondgran.pipeline.runfolder import RunFolder
from helpers import bondgran


def draw(fig):
    fig.canvas.draw()       # tick labels and offset texts exist once the figure is drawn
    return fig


@pytest.mark.slow
def test_the_section_shows_the_cut_spheres_coloured_by_their_intact_bonds(small_run, tmp_path):
    run = RunFolder(small_run / "crush")
    fig = draw(plots.snapshots(run, "crush", tmp_path / "s.png"))
    assert (tmp_path / "s.png").exists()
    panels = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
    bars = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]
    assert len(panels) == 4 and len(bars) == 1
    assert bars[0].get_ylabel() == "share of the sphere's bonds intact"
    start = datafile.read(run.data_file)
    initial = np.bincount(start.bonds.ravel() - 1, minlength=len(run.radii)).astype(float)
    frames = run.dump_frames
    chosen = [i for i, step in enumerate(frames.steps)
              if step in {int(run.info["variables"][f"dump{k}"]) for k in range(1, 5)}]
    y_cut = None
    for ax, i in zip(panels, chosen):
        frame = frames.read(i, ("id", "x", "y", "z", "c_nbonds"))
        positions = frame.vectors("x", "y", "z")
        if y_cut is None:
            y_cut = 0.5 * (positions[:, 1].min() + positions[:, 1].max())
        index, section = plots.slice_of(positions, run.radii, y_cut)
        (discs,) = ax.collections
        assert len(discs.get_offsets()) == len(index) > 10
        np.testing.assert_allclose(discs.get_offsets(), positions[index][:, [0, 2]] * 1e3)
        with np.errstate(invalid="ignore", divide="ignore"):
            expected = frame.columns["c_nbonds"][index] / initial[index]
        np.testing.assert_allclose(np.ma.filled(discs.get_array(), np.nan), expected)
        assert ax.get_xlabel() == "x [mm]" and ax.get_ylabel() == "z [mm]"
        assert f"step {frame.step} (t = " in ax.get_title()
        row = np.searchsorted(run.steps["step"], frame.step)
        platens = sorted(line.get_ydata()[0] for line in ax.lines)
        np.testing.assert_allclose(platens, 1e3 * np.array([run.steps["z_bottom"][row],
                                                            run.steps["z_top"][row]]))
    # the crush broke bonds: the last section has spheres that lost some
    assert np.nanmin(np.ma.filled(panels[-1].collections[0].get_array(), np.nan)) < 1


@pytest.mark.slow
def test_time_series_are_against_time_and_strain_in_plain_units(small_run, tmp_path):
    runs = [(f"{s} scene", RunFolder(small_run / s)) for s in ("literal", "crush")]
    fig = draw(plots.forces_vs_step(runs, tmp_path / "f.png"))
    panels = [ax for ax in fig.axes if ax.get_xlabel() == "time [s]"]
    assert len(panels) == 2
    for ax, (_, run) in zip(panels, runs):
        table = run.steps
        top, bottom = ax.lines[:2]
        factor, unit = figstyle.prefixed(np.concatenate([table["F_top"], table["F_bottom"]]), "N")
        np.testing.assert_allclose(top.get_xdata(), table["step"] * float(run.info["variables"]
                                                                          ["dt"]))
        np.testing.assert_allclose(top.get_ydata(), factor * table["F_top"])
        assert ax.get_ylabel() == f"force on the platen [{unit}]"
        assert ax.yaxis.get_offset_text().get_text() == ""
        assert ax.xaxis.get_offset_text().get_text() == ""
        assert 1 <= np.abs(top.get_ydata()).max() < 1000
    # the literal scene's forces are nanonewtons here, its strain a few 1e-4 %: no offsets
    assert panels[0].get_ylabel() == "force on the platen [nN]"
    strain_axes = [child for ax in panels for child in ax.child_axes]
    assert len(strain_axes) == 2
    for ax in strain_axes:
        assert ax.get_xlabel() == "nominal strain of the platens [%]"
        assert ax.xaxis.get_offset_text().get_text() == ""
        labels = [t.get_text() for t in ax.get_xticklabels() if t.get_text()]
        assert labels and all("e" not in t for t in labels), labels


def test_a_largest_stress_at_the_end_is_not_called_a_peak(tmp_path):
    strain = np.linspace(0, 0.5, 51)
    rising = {"strain": strain, "stress": 2.0 * strain, "bonds_fraction": np.ones(51),
              "fit_strain_range": (0.1, 0.2), "youngs_modulus_pa": 2.0,
              "fit_intercept_pa": 0.0, "strain_at_peak": 0.5, "peak_stress_pa": 1.0,
              "strain_at_first_break": 0.3}
    fig = plots.stress_strain(rising, "test", tmp_path / "a.png")
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert "largest stress 1 Pa (at the end: no peak)" in labels
    assert "fit on strain 0.1–0.2: E = 2 Pa" in labels
    falling = dict(rising, stress=np.where(strain < 0.3, 2 * strain, 0.6 - 2 * (strain - 0.3)),
                   strain_at_peak=0.3, peak_stress_pa=0.6)
    fig = plots.stress_strain(falling, "test", tmp_path / "b.png")
    assert "peak 0.6 Pa" in fig.axes[0].get_legend_handles_labels()[1]
    assert fig.axes[0].get_title() == "test scene: nominal stress and strain"


@pytest.mark.slow
def test_the_break_map_counts_each_kind_where_it_broke_in_the_sample(small_run, tmp_path):
    from bondgran.analyses.frames import BreakMap
    run = RunFolder(small_run / "crush")
    result = BreakMap(run).run().results
    data = datafile.read(run.data_file)
    fig = plots.break_map(result, data, "crush", tmp_path / "m.png")
    kinds = result.breaks.column("kind")
    hexbins = [(ax, ax.collections[0]) for ax in fig.axes
               if ax.collections and ax.get_label() != "<colorbar>"]
    assert len(hexbins) == 4
    reference = data.reference if data.reference is not None else data.positions
    for (ax, cells), name in zip(hexbins, ("tension", "tension", "compression", "compression")):
        assert cells.get_array().sum() == np.sum(kinds == result.breaks.kinds[name]) > 0
        assert ax.get_title().startswith(f"{name}, ")
        assert ax.get_xlim() == pytest.approx((reference[:, 0].min() * 1e3,
                                               reference[:, 0].max() * 1e3))
    mid = plots.break_midpoints(np.asarray(result.breaks), data)
    assert np.all(mid >= reference.min(axis=0) - 1e-12)
    assert np.all(mid <= reference.max(axis=0) + 1e-12)


@pytest.mark.slow
def test_figure_format_and_dpi_options(small_run, tmp_path):
    out = tmp_path / "svg"
    proc = bondgran("--figure-format", "svg", "stress-strain", small_run / "crush", "--out", out)
    assert (out / "stress_strain.svg").read_text().lstrip().startswith("<?xml")
    assert not (out / "stress_strain.png").exists()
    assert "stress_strain.svg" in proc.stdout
    out = tmp_path / "png"
    bondgran("--dpi", 72, "stress-strain", small_run / "crush", "--out", out)
    from PIL import Image
    width, _ = Image.open(out / "stress_strain.png").size
    assert width < 72 * figstyle.COLUMN * 1.2              # one column wide at 72 dpi
    bad = bondgran("--dpi", 10, "stress-strain", small_run / "crush", check=False)
    assert bad.returncode != 0 and "figure dpi 10" in bad.stderr
    summary = json.loads((small_run / "summary.json").read_text())
    assert all(name.endswith(".png") for name in summary["figures"])


def test_prefixes_and_the_style():
    assert figstyle.prefixed([2e-6, -1e-6], "N") == (1e6, "µN")
    assert figstyle.prefixed([5e-4], "J") == (pytest.approx(1e6), "µJ")
    assert figstyle.prefixed([3.0], "Pa") == (1.0, "Pa")
    assert figstyle.prefixed([0.0], "Pa") == (1.0, "Pa")
    assert matplotlib.rcParams["axes.formatter.useoffset"] is False
    with pytest.raises(ValueError, match="one of png, pdf, svg"):
        figstyle.configure("jpg")
    assert figstyle.size(1)[0] == figstyle.COLUMN and figstyle.size(2)[0] == figstyle.PAGE


@pytest.mark.slow
def test_a_movie_has_a_frame_per_snapshot(movie_run, tmp_path):
    """./bondgran movie: one frame per frame of the snapshot dump (12 with --dump-every 100);
    a GIF where Debian's ffmpeg is not installed, MP4 where it is."""
    from PIL import Image
    from matplotlib import animation
    proc = bondgran("movie", movie_run, "--fps", 4, "--out", tmp_path)
    frames = len(RunFolder(movie_run).dump_frames)
    assert f"movie: {frames} frames in" in proc.stdout and frames >= 10
    if animation.writers.is_available("ffmpeg"):
        assert (tmp_path / "movie.mp4").stat().st_size > 1000
    else:
        gif = Image.open(tmp_path / "movie.gif")
        assert gif.n_frames == frames
        assert gif.info["duration"] == 250          # ms per frame at 4 frames per second


@pytest.mark.slow
def test_a_scene_that_breaks_nothing_shows_how_the_load_went_in(small_run, tmp_path):
    """No bond broke in the literal scene: its sections are coloured by each sphere's vertical
    displacement since the start (the data file's positions), in the SI prefix that fits, on a
    scale symmetric about 0; the spheres next to the top platen moved down, those at the
    bottom up."""
    run = RunFolder(small_run / "literal")
    assert run.steps["bonds"][-1] == run.steps["bonds"][0]
    fig = plots.snapshots(run, "literal", tmp_path / "l.png")
    (bar,) = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]
    assert bar.get_ylabel().startswith("vertical displacement since the start [")
    start = datafile.read(run.data_file).positions
    last = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"][-1]
    frame = run.dump_frames.read(len(run.dump_frames) - 1, ("id", "x", "y", "z"))
    first = run.dump_frames.read(0, ("id", "x", "y", "z")).vectors("x", "y", "z")
    y_cut = 0.5 * (first[:, 1].min() + first[:, 1].max())
    index, _ = plots.slice_of(frame.vectors("x", "y", "z"), run.radii, y_cut)
    uz = frame.columns["z"][index] - start[index, 2]
    shown = np.ma.filled(last.collections[0].get_array(), np.nan)
    factor = shown[np.argmax(np.abs(uz))] / uz[np.argmax(np.abs(uz))]
    np.testing.assert_allclose(shown, factor * uz, rtol=1e-9)
    low, high = last.collections[0].get_clim()
    assert low == -high and high > 0
    # the spheres the platens touch first: the highest moved down, the lowest up
    z, r = start[:, 2], run.radii
    moved = frame.columns["z"] - z
    assert moved[np.argmax(z + r)] < 0 < moved[np.argmin(z - r)]


CENTRAL_TITLE = ("# bond breaks: step atom1 atom2 kind(1=tension,2=compression) x y z "
                 "stretch(l-l0) energy\n")
PARALLEL_TITLE = ("# bond breaks: step atom1 atom2 kind(1=tension,2=compression,3=shear) x y z "
                  "stretch(l-l0) energy\n")


class _Run:
    """What bonds_vs_step reads of a compress run folder: its steps table (the columns of
    steps.dat), dt, and the break log in its folder."""

    def __init__(self, folder, steps):
        from bondgran.formats import breaklog
        self.folder, self.dt = folder, 1e-3
        self.steps = np.array([(s, 10 - s // 3, 0, 0, 0.05 - 1e-4 * s, 0.0) for s in range(steps)],
                              dtype=[(n, float) for n in ("step", "bonds", "broken_tension",
                                                           "broken_compression", "z_top",
                                                           "z_bottom")])
        self.breaks = breaklog.read(folder / "breaks.txt")


def _break_log(tmp_path, title, kinds):
    """A break log of breaks at steps 1, 2, ... of the given kinds, between atoms 1 and 2..n."""
    from bondgran.formats import breaklog
    rows = "".join(f"{step} 1 {step + 1} {kind} 0.001 0.002 0.003 1e-6 1e-9\n"
                   for step, kind in enumerate(kinds, start=1))
    (tmp_path / "breaks.txt").write_text(title + rows)
    return breaklog.read(tmp_path / "breaks.txt")


def _break_map(log):
    """break_map of a log of breaks between atoms 1..n of a small cube, with BreakMap's
    tension and compression counts (it counts no shear)."""
    from types import SimpleNamespace
    n = int(log.column("atom2").max()) if len(log) else 1
    positions = np.random.default_rng(1).uniform(0, 0.01, (n, 3))
    data = SimpleNamespace(ids=np.arange(1, n + 1), positions=positions, reference=None)
    steps = np.arange(int(log.column("step").max()) + 1 if len(log) else 1)
    counts = plots.cumulative_breaks(log, steps, plots.KINDS)
    return SimpleNamespace(breaks=log, cumulative={"step": steps, **counts}), data


def test_shear_breaks_are_counted_and_drawn_as_a_third_kind(tmp_path):
    """A break log of the parallel bond with kind-3 rows: shear counted (and cumulated) beside
    tension and compression, drawn in the third colour of the style as "broken in shear" in the
    bonds and the break map's counts, with a third row of views in the map."""
    log = _break_log(tmp_path, PARALLEL_TITLE, [1, 3, 2, 3, 3, 1])
    assert plots.break_counts(log) == {"tension": 2, "compression": 1, "shear": 3}
    assert plots.break_kinds(log) == ("tension", "compression", "shear")
    cumulative = plots.cumulative_breaks(log, np.array([0, 2, 4, 6]))
    np.testing.assert_array_equal(cumulative["shear"], [0, 1, 2, 3])
    np.testing.assert_array_equal(cumulative["tension"], [0, 1, 1, 2])
    assert len(log.of_kind("shear")) == 3

    run = _Run(tmp_path, 8)
    np.testing.assert_array_equal(plots.shear_series(run), [0, 0, 1, 1, 2, 3, 3, 3])
    fig = plots.bonds_vs_step([("parallel", run)], tmp_path / "b.png")
    (ax,) = [a for a in fig.axes if a.get_xlabel() == "time [s]"]
    lines = {line.get_label(): line for line in ax.lines}
    assert list(lines) == ["intact bonds", "broken in tension", "broken in compression",
                           "broken in shear"]
    assert lines["broken in shear"].get_color() == figstyle.KIND_COLOURS["shear"] == "#009E73"
    np.testing.assert_array_equal(lines["broken in shear"].get_ydata(), [0, 0, 1, 1, 2, 3, 3, 3])
    assert "broken in shear" in ax.get_legend_handles_labels()[1]

    result, data = _break_map(log)
    fig = plots.break_map(result, data, "parallel", tmp_path / "m.png")
    views = [ax for ax in fig.axes if ax.get_title().startswith(("tension, ", "compression, ",
                                                                 "shear, "))]
    assert [ax.get_title().split(",")[0] for ax in views] == ["tension"] * 2 + \
        ["compression"] * 2 + ["shear"] * 2
    assert all(ax.collections[0].get_array().sum() == 3 for ax in views[4:])
    (counts,) = [ax for ax in fig.axes if ax.get_ylabel() == "broken bonds (cumulative)"]
    shear = [line for line in counts.lines if line.get_label() == "broken in shear"]
    assert len(shear) == 1 and shear[0].get_ydata()[-1] == 3
    assert shear[0].get_color() == figstyle.KIND_COLOURS["shear"]


@pytest.mark.parametrize("title", [CENTRAL_TITLE, PARALLEL_TITLE])
def test_a_log_without_shear_breaks_shows_no_shear(tmp_path, title):
    """The central model's log (kinds 1 and 2), or the parallel bond's without a kind-3 row:
    no shear count, series or views, the figures as they were with two kinds."""
    log = _break_log(tmp_path, title, [1, 2, 1])
    assert plots.break_counts(log) == {"tension": 2, "compression": 1}
    assert plots.break_kinds(log) == ("tension", "compression")
    assert "shear" not in plots.cumulative_breaks(log, np.arange(4))
    assert len(log.of_kind("shear")) == 0

    run = _Run(tmp_path, 5)
    assert plots.shear_series(run) is None
    fig = plots.bonds_vs_step([("central", run)], tmp_path / "b.png")
    (ax,) = [a for a in fig.axes if a.get_xlabel() == "time [s]"]
    assert [line.get_label() for line in ax.lines] == ["intact bonds", "broken in tension",
                                                       "broken in compression"]

    result, data = _break_map(log)
    fig = plots.break_map(result, data, "central", tmp_path / "m.png")
    assert fig.get_size_inches() == pytest.approx((figstyle.PAGE, 0.58 * figstyle.PAGE))
    titles = [ax.get_title() for ax in fig.axes]
    assert not any(t.startswith("shear") for t in titles)
    assert sum(t.startswith(("tension, ", "compression, ")) for t in titles) == 4
    (counts,) = [ax for ax in fig.axes if ax.get_ylabel() == "broken bonds (cumulative)"]
    assert [line.get_label() for line in counts.lines] == ["broken in tension",
                                                           "broken in compression"]


def _loading_ensemble(problems, ucs=1.0):
    """Synthetic observations and report of a uniaxial test on len(problems) packs, linear to
    a peak of ucs [Pa] at 1 % strain; a member with problems is not valid."""
    from bondgran.labtests.loading import reading_checks
    strain = np.linspace(0.0, 0.012, 25)
    stress = np.minimum(strain, 0.01) * 100.0 * ucs
    observations = [{"curves": {"strain": strain, "stress_pa": stress, "lateral": 0.2 * strain},
                     "values": {"strain_at_peak": 0.01, "ucs_pa": ucs,
                                "unbalanced_loading_p95": 2e-3 * (1 + k),
                                **reading_checks(3, True, more=more)},
                     "unbalanced": np.full_like(strain, 1e-3)}
                    for k, more in enumerate(problems)]
    band = {"mean": stress, "ci_lo": 0.9 * stress, "ci_hi": 1.1 * stress}
    report = {"strain": strain, "curves": {"stress_pa": band, "lateral": {
        "mean": 0.2 * strain, "ci_lo": 0.2 * strain, "ci_hi": 0.2 * strain}},
        "statistics": {"youngs_modulus_tangent_pa": {"mean": 100.0 * ucs},
                       "poisson_ratio_tangent": {"mean": 0.2}, "ucs_pa": {"mean": ucs}}}
    return observations, report


def test_a_rock_in_si_gets_its_prefix_and_one_pack_no_band(tmp_path):
    """A UCS of 40 MPa is drawn in MPa (no x1e7 offset), its E in GPa in the legend; one pack
    draws its mean curve without a 95 % band (an interval of one pack says nothing), three
    packs draw the band."""
    from bondgran.figures import studies
    observations, report = _loading_ensemble([()], ucs=4e7)
    fig = draw(studies.loading(observations, report, "ucs_pa", "UCS", "compressive",
                               tmp_path / "rock.png"))
    stress = fig.axes[0]
    assert stress.get_ylabel() == "compressive stress [MPa]"
    assert stress.get_ylim()[1] == pytest.approx(42, rel=0.1)
    assert stress.get_title() == "UCS 40 MPa (mean of 1 packs)"
    labels = stress.get_legend_handles_labels()[1]
    assert "mean" in labels and "mean, 95 % interval" not in labels
    assert "E = 4 GPa (tangent at 50 % of the peak)" in labels
    assert not stress.collections        # no band
    observations, report = _loading_ensemble([(), (), ()], ucs=4e7)
    fig = studies.loading(observations, report, "ucs_pa", "UCS", "compressive",
                          tmp_path / "three.png")
    assert "mean, 95 % interval" in fig.axes[0].get_legend_handles_labels()[1]
    assert len(fig.axes[0].collections) == 1
    # the quasi-static panel marks each pack's 95th percentile, the statistic the check takes
    balance = fig.axes[2]
    handles, labels = balance.get_legend_handles_labels()
    assert "quasi-static: 95th percentile ≤ 0.01" in labels
    marks = [line for line in balance.lines if line.get_marker() == "o"]
    assert [float(m.get_ydata()[0]) for m in marks] == [2e-3, 4e-3, 6e-3]
    assert [float(m.get_xdata()[0]) for m in marks] == [0.01] * 3


def test_a_reading_that_is_not_valid_says_so_on_the_figure(tmp_path):
    """The loading figure of an ensemble with one member not valid carries a "NOT valid: 1 of 3
    tests" line with its reason; with every member valid it carries none."""
    from bondgran.figures import studies
    observations, report = _loading_ensemble([(), ("the sample tilted",), ()])
    fig = studies.loading(observations, report, "ucs_pa", "UCS", "compressive",
                          tmp_path / "bad.png")
    assert fig._suptitle is not None
    assert fig._suptitle.get_text() == "NOT valid: 1 of 3 tests (the sample tilted)"
    observations, report = _loading_ensemble([(), (), ()])
    fig = studies.loading(observations, report, "ucs_pa", "UCS", "compressive",
                          tmp_path / "good.png")
    assert fig._suptitle is None


def test_the_figure_names_each_reason_once_with_the_range_of_its_numbers(tmp_path):
    """Four packs turned by different angles, one of them also with no bond broken: the title
    gives the turn once, with the range of the angles (and the limit, the same in every pack,
    as it is), and the other reason once."""
    from bondgran.figures import studies
    turned = [(f"the sample turned {a} deg by the peak (more than 5)",) for a in
              ("14.4", "7.99", "15.4")]
    observations, report = _loading_ensemble(
        turned + [("the sample turned 9.8 deg by the peak (more than 5)",
                   "no bond broke by the peak")])
    fig = studies.loading(observations, report, "ucs_pa", "UCS", "compressive",
                          tmp_path / "turned.png")
    assert fig._suptitle.get_text().replace("\n", " ") == (
        "NOT valid: 4 of 4 tests (no bond broke by the peak; the sample turned 7.99-15.4 deg by "
        "the peak (more than 5))")
