"""The analyses of a run's frames a DEM user expects (analyses.frames, analyses.tables): fragments
of hand-made graphs and against the dumped bond lists, the analyses of a Universe against the
run's own numbers, the modulus of a simple cubic lattice against the hand estimate."""

import json
import math

import numpy as np
import pytest

from bondgran.analyses import tables
from bondgran.formats import breaklog, universe
from bondgran.errors import AnalysisError
from bondgran.analyses.frames import BreakMap, Fragments, StressStrain
from bondgran.pipeline.runfolder import RunFolder
from helpers import bondgran


def test_fragments_of_a_hand_made_graph():
    # 1-2-3 chain, 4-5 pair, 6 alone, 7-8-9-7 triangle
    pairs = np.array([[1, 2], [2, 3], [4, 5], [7, 8], [8, 9], [9, 7]])
    np.testing.assert_array_equal(tables.fragments(pairs, 9), [3, 3, 2, 1])
    np.testing.assert_array_equal(tables.fragments(pairs - 1, 9, first=0), [3, 3, 2, 1])
    np.testing.assert_array_equal(tables.fragments(np.zeros((0, 2), int), 3), [1, 1, 1])


@pytest.mark.slow
def test_fragments_from_the_break_log_match_the_dumped_bond_lists(small_run):
    run = RunFolder(small_run / "crush")
    natoms = len(run.radii)
    frames = run.bond_frames
    curve = Fragments(run, steps=sorted(frames)).run().results.curve
    assert len(frames) == 4
    for step, pairs in frames.items():
        np.testing.assert_array_equal(curve[step], tables.fragments(pairs, natoms))
    last = curve[max(frames)]
    assert (last > 1).sum() > 1                  # the crushed sample fell apart


@pytest.mark.slow
def test_the_analyses_of_a_universe_give_the_run_s_numbers(movie_run):
    """StressStrain, Fragments and BreakMap on universe.load(data, dump), with the steps table
    and break log given, equal those on the Run; per frame the fragments are those of the
    dumped bond lists and each sphere's lost bonds those its intact-bond count says."""
    run = RunFolder(movie_run)
    u = universe.load(run.data_file, movie_run / "snap.lammpstrj")
    table = np.genfromtxt(movie_run / "steps.dat", names=True)
    breaks = breaklog.read(movie_run / "breaks.txt")
    lo, hi = run.info["pack_lo"], run.info["pack_hi"]
    area = (hi[0] - lo[0]) * (hi[1] - lo[1])
    frame_steps = [frame.step for frame in run.dump_frames]

    of_run = StressStrain(run).run().results
    of_universe = StressStrain(u, table=table, area=area).run().results
    for key in ("youngs_modulus_pa", "peak_stress_pa", "strain_at_first_break"):
        assert of_universe[key] == of_run[key]
    np.testing.assert_array_equal(of_universe.frame_steps, frame_steps)
    rows = np.searchsorted(table["step"], frame_steps)
    np.testing.assert_array_equal(of_universe.frame_stress, of_run.stress[rows])
    # without area: the spheres' x-y extent at the first frame, near the pack's before the run
    assert StressStrain(u, table=table).run().results.area_m2 == pytest.approx(area, rel=0.03)

    fragments = Fragments(u, breaks=breaks).run().results
    np.testing.assert_array_equal(fragments.steps, frame_steps)
    for step, sizes in zip(fragments.steps, fragments.sizes):
        np.testing.assert_array_equal(sizes, tables.fragments(run.bond_frames[step], 417))
    assert fragments.largest[0] > 400 and fragments.fragments_2_or_more[-1] > 1

    breakmap = BreakMap(u, breaks=breaks).run().results
    np.testing.assert_array_equal(breakmap.tension, table["broken_tension"][rows])
    np.testing.assert_array_equal(breakmap.compression, table["broken_compression"][rows])
    np.testing.assert_array_equal(breakmap.cumulative["tension"], table["broken_tension"])
    initial = np.bincount(u.bonds.indices.ravel(), minlength=len(u.atoms))
    for lost, frame in zip(breakmap.per_sphere, run.dump_frames):
        np.testing.assert_array_equal(lost, initial - frame.columns["c_nbonds"])
    assert breakmap.counts == BreakMap(run).run().results.counts

    with pytest.raises(AnalysisError, match="needs breaks="):
        Fragments(u)


def lattice_csv(path, n=(5, 5, 8), r=1.5e-3, a=3.1e-3):
    """A simple cubic lattice of equal spheres: bonds only between axial neighbours."""
    grid = np.array([(i, j, k) for i in range(n[0]) for j in range(n[1]) for k in range(n[2])])
    x = grid * a + r
    rows = [f"{i + 1},{p[0]!r},{p[1]!r},{p[2]!r},{r!r}" for i, p in enumerate(x)]
    path.write_text("id,x,y,z,r\n" + "\n".join(rows) + "\n")


@pytest.mark.slow
def test_modulus_of_a_simple_cubic_lattice_matches_the_hand_estimate(tmp_path):
    """Columns of N_z spheres joined by N_z - 1 bonds (k*A each) and touching the platens by
    two wall springs (k_w*A) in series; lateral bonds do not stretch (no Poisson effect in a
    simple cubic lattice of axial bonds):
        E = h0 / A0 * N_columns / ((N_z - 1)/(k A) + 2/(k_w A))."""
    n, r, a = (5, 5, 8), 1.5e-3, 3.1e-3
    lattice_csv(tmp_path / "lattice.csv", n, r, a)
    out = tmp_path / "run"
    bondgran("run", "--pack", tmp_path / "lattice.csv", "--scenes", "crush", "--out", out,
             "--set", "bond.d0=2e-4", "--set", "bond.dp=0", "--set", "crush.accel=1e-4",
             "--set", "crush.steps=1200", "--set", "crush.skin=5e-4")
    bonds = json.loads((out / "bond" / "bond.json").read_text())["bonds"]
    assert bonds == 3 * 5 * 5 * 8 - 5 * 8 - 5 * 8 - 5 * 5      # axial neighbours only
    result = StressStrain(RunFolder(out / "crush"), fit=(0.0, 0.01)).run().results
    k = kw = 1000.0
    area = math.pi * r**2
    column = 1.0 / ((n[2] - 1) / (k * area) + 2 / (kw * area))
    h0 = (n[2] - 1) * a + 2 * r
    a0 = ((n[0] - 1) * a + 2 * r) * ((n[1] - 1) * a + 2 * r)
    expected = h0 / a0 * n[0] * n[1] * column
    assert result["height_m"] == pytest.approx(h0, rel=1e-9)
    assert result["area_m2"] == pytest.approx(a0, rel=1e-9)
    assert result["youngs_modulus_pa"] == pytest.approx(expected, rel=0.002)
