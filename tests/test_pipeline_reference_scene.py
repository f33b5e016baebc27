"""A small version of the reference scene (417 spheres, tests/small_scene.toml) end to end,
run as a user would: ./bondgran run."""

import json
import subprocess

import numpy as np
import pytest

from bondgran.analyses import tables
from bondgran.errors import PackFormatError
from bondgran.formats import spherecsv
from bondgran.figures import runs as plots
from bondgran.pipeline.runfolder import RunFolder
from helpers import SMALL_PACK, SMALL_SCENE, SMALL_SCENE as CONFIG, bondgran


@pytest.fixture(scope="module")
def one_rank(small_run):
    return small_run


@pytest.fixture(scope="module")
def two_ranks(one_rank):
    """The same pack, bonded and compressed on 2 ranks (packing itself is chaotic, so its
    result depends on the decomposition; every later stage must not)."""
    out = one_rank.parent / "np2"
    bondgran("run", "--np", 2, "--config", CONFIG, "--pack", one_rank / "pack" / "pack.data",
             "--out", out)
    return out


def summary(out):
    return json.loads((out / "summary.json").read_text())


@pytest.mark.slow
def test_bond_rule_exactly(one_rank):
    """Every bond satisfies -dp <= gap <= d0 and no such pair is missing (brute force check)."""
    s = summary(one_rank)["bond"]
    spheres = np.loadtxt(one_rank / "pack" / "spheres.csv", delimiter=",", skiprows=1)
    x, r = spheres[:, 1:4], spheres[:, 4]
    gap = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=-1) - r[:, None] - r[None, :]
    i, j = np.triu_indices(len(r), k=1)
    gap = gap[i, j]
    rule = (gap <= s["d0"]) & (gap >= -s["dp"])
    # no pair sits so close to a limit that the brute-force round-off could decide it
    assert np.min(np.abs(gap - s["d0"])) > 1e-12
    expected = {(a + 1, b + 1) for a, b in zip(i[rule], j[rule])}
    first = min(RunFolder(one_rank / "literal").bond_frames.items())[1]
    created = {tuple(sorted(pair)) for pair in first.tolist()}
    assert created == expected
    assert s["bonds"] == len(expected)


@pytest.mark.slow
def test_overlap_deeper_than_dp_stops_the_bond_stage(one_rank, tmp_path):
    s = summary(one_rank)["bond"]
    proc = bondgran("bond", one_rank / "pack" / "pack.data", "--config", CONFIG,
                    "--set", f"bond.dp={s['max_overlap'] / 2}", "--out", tmp_path, check=False)
    assert proc.returncode != 0
    assert "overlap by" in proc.stdout and "more than dp" in proc.stdout


@pytest.mark.slow
@pytest.mark.parametrize("scene_name", ["literal", "crush"])
def test_platen_forces_and_bond_counts(one_rank, scene_name):
    table = RunFolder(one_rank / scene_name).steps
    assert np.all(table["F_top"] >= 0) and np.all(table["F_bottom"] >= 0)
    assert table["F_top"][-1] > 0 and table["F_bottom"][-1] > 0
    assert np.all(np.diff(table["bonds"]) <= 0)
    assert np.all(table["bonds"] + table["broken_tension"] + table["broken_compression"]
                  == table["bonds"][0])


@pytest.mark.slow
def test_crush_platen_forces_are_symmetric(one_rank):
    """Once the load has crossed the sample (quasi-static), top and bottom carry the same."""
    table = RunFolder(one_rank / "crush").steps
    late = table[len(table) // 2:]
    assert late["F_top"].mean() == pytest.approx(late["F_bottom"].mean(), rel=0.05)


@pytest.mark.slow
def test_literal_breaks_nothing_crush_breaks_partway(one_rank):
    scenes = summary(one_rank)["scenes"]
    literal, crush = scenes["literal"], scenes["crush"]
    assert literal["bonds_final"] == literal["bonds_initial"]
    assert literal["first_break_step"] is None
    assert literal["platen_travel_m"] == pytest.approx(5e-6, rel=1e-12)
    assert 0.2 * crush["steps"] < crush["first_break_step"] < 0.9 * crush["steps"]
    assert crush["bonds_final"] < 0.5 * crush["bonds_initial"]
    assert crush["broken_tension"] > 0 and crush["broken_compression"] > 0


@pytest.mark.slow
def test_energy_ledger_balances_without_breaks(one_rank):
    """kinetic + potential + released by breaks - platen work stays constant: to O(dt^2) in
    the literal scene (no break); breaks make the crush scene's error first order in dt."""
    scenes = summary(one_rank)["scenes"]
    assert scenes["literal"]["energy_drift_relative"] < 1e-4
    assert scenes["crush"]["energy_drift_relative"] < 0.05


@pytest.mark.slow
def test_figures_and_results_exist(one_rank):
    for name in summary(one_rank)["figures"] + ["literal_steps.csv", "crush_steps.csv"]:
        assert (one_rank / name).stat().st_size > 1000, name


@pytest.mark.slow
def test_snapshot_axes_hold_the_sample_and_not_a_flung_sphere(movie_run):
    """The snapshot figures' axes are fitted to the sample in its own coordinates: every sphere
    of the crushed frames lies inside them when none is far out, and one flung 0.2 m sideways
    does not stretch the view (the quantiles of the spheres' extent set it)."""
    run = RunFolder(movie_run)
    frames = run.snapshots()
    r = run.radii
    (x_lo, x_hi), (z_lo, z_hi) = plots.snapshot_limits(frames, r, [0.0, 0.03], keep=1.0)
    for _, x in frames:
        assert x_lo <= np.min(x[:, 0] - r) * 1e3 and np.max(x[:, 0] + r) * 1e3 <= x_hi
        assert z_lo <= np.min(x[:, 2] - r) * 1e3 and np.max(x[:, 2] + r) * 1e3 <= z_hi
    flung = frames[-1][1].copy()
    flung[0, 0] += 0.2
    wide = plots.snapshot_limits(frames + [(0, flung)], r, [0.0, 0.03])
    assert wide[0][1] < 100 and z_lo <= 0 and z_hi >= 30


@pytest.mark.slow
def test_one_and_two_ranks_agree(one_rank, two_ranks):
    assert summary(two_ranks)["scenes"]["crush"]["ranks"] == 2
    assert summary(two_ranks)["bond"]["bonds"] == summary(one_rank)["bond"]["bonds"]
    lit1, lit2 = (RunFolder(o / "literal").steps for o in (one_rank, two_ranks))
    # potential energy is a sum with cancelling terms (bonded pairs' contact energy, which the
    # bonds subtract again), so compare it on the scale of its largest value
    for name in ("F_top", "F_bottom", "kinetic", "potential"):
        scale = np.max(np.abs(lit1[name]))
        np.testing.assert_allclose(lit2[name], lit1[name], rtol=1e-9, atol=1e-9 * scale)
    c1, c2 = (RunFolder(o / "crush").steps for o in (one_rank, two_ranks))
    first, _ = tables.first_break(c1)
    assert tables.first_break(c2)[0] == first
    before = c1["step"] < first
    np.testing.assert_allclose(c2["F_top"][before], c1["F_top"][before], rtol=1e-7, atol=1e-30)


@pytest.mark.slow
def test_pack_from_a_csv(one_rank, tmp_path):
    """A pack made elsewhere (CSV id,x,y,z,r) goes through bond and compression."""
    bondgran("run", "--config", CONFIG, "--pack", one_rank / "pack" / "spheres.csv",
             "--scenes", "literal", "--out", tmp_path)
    assert summary(tmp_path)["bond"]["bonds"] == summary(one_rank)["bond"]["bonds"]


@pytest.mark.parametrize("row, message", [
    ("1,0,0,0", "expected 5 values"),
    ("1.5,0,0,0,0.001", "id '1.5' must be a positive integer"),
    ("1,0,0,zero,0.001", "not numbers"),
    ("1,0,0,0,-0.001", "radius -0.001 must be > 0"),
    ("1,0,0,nan,0.001", "non-finite"),
    ("0,0,0,0,0.001", "must be a positive integer"),
])
def test_malformed_csv_rows_are_refused_with_their_line(tmp_path, row, message):
    """Every row is checked; the message names the file and line (a spreadsheet's BOM is fine)."""
    path = tmp_path / "bad.csv"
    path.write_text("\ufeffid,x,y,z,r\n2,0.01,0,0,0.001\n" + row + "\n", encoding="utf-8")
    with pytest.raises(PackFormatError, match=message) as info:
        spherecsv.read_spheres(path)
    assert "bad.csv:3:" in str(info.value)


@pytest.mark.slow
def test_a_run_into_an_earlier_runs_folder_does_not_mix_their_results(small_run, tmp_path):
    """A run of the crush alone into a copy of a run of both scenes would leave the old literal
    scene beside new results: refused, nothing changed."""
    out = tmp_path / "copy"
    subprocess.run(["cp", "-r", str(small_run), str(out)], check=True)
    before = sorted(p.name for p in out.iterdir())
    proc = bondgran("run", "--scenes", "crush", "--config", SMALL_SCENE, "--pack", SMALL_PACK,
                    "--out", out, check=False)
    assert proc.returncode != 0
    assert "holds an earlier run's literal" in proc.stderr
    assert sorted(p.name for p in out.iterdir()) == before


@pytest.mark.slow
@pytest.mark.parametrize("args, message", [
    (["--pack", "pack.xyz"], "pack.xyz: not a pack format bondgran reads ('.xyz')"),
    (["--pack", "notdata.data"], "notdata.data: no 'N atoms' header line"),
    (["--config", "conf.yaml"], "conf.yaml: a scene file is TOML (.toml) or JSON (.json"),
])
def test_wrong_input_files_are_named_as_given(tmp_path, args, message):
    for name in ("pack.xyz", "notdata.data", "conf.yaml"):
        (tmp_path / name).write_text("key: value\n")
    args = [str(tmp_path / a) if a in ("pack.xyz", "notdata.data", "conf.yaml") else a
            for a in args]
    proc = bondgran("run", *args, "--out", tmp_path / "out", check=False)
    assert proc.returncode != 0 and message in proc.stderr, proc.stderr
    assert "pack/pack.data" not in proc.stderr
