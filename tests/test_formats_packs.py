"""Packs made elsewhere: GenGeo .geo files (particles, optionally its connections as the
bonds), CSVs numbered from 0, empty packs; gaps for d0 and the bond statistics in double
precision."""

import json

import numpy as np
import pytest

from bondgran.errors import PackFormatError
from bondgran.formats import datafile, packs, spherecsv
from bondgran.pipeline import geometry
from bondgran.engine import ROOT
from helpers import SMALL_SCENE, bondgran, small_pack, write_geo

GENGEO_SAMPLE = ROOT.parent / "shared" / "data" / "gengeo_pack.geo"


@pytest.mark.slow
def test_a_geo_pack_runs_with_its_own_bonds_or_the_gap_rule(small_run, tmp_path):
    """The small pack as a GenGeo file in mm whose connections are the gap rule's bonds:
    'run --pack X.geo --bonds file' uses exactly them (no bond stage), and the ids from 0
    become 1..N."""
    x, r = small_pack(small_run)
    expected = datafile.read(small_run / "bond" / "bonded.data").bonds
    write_geo(tmp_path / "pack.geo", x, r, expected - 1)
    out = tmp_path / "file"
    proc = bondgran("run", "--pack", tmp_path / "pack.geo", "--unit", "mm", "--bonds", "file",
                    "--config", SMALL_SCENE, "--scenes", "literal", "--out", out)
    assert "ids 0..416 shifted to 1..417" in proc.stdout
    assert "bond: 1100 bonds from the pack file" in proc.stdout
    assert "the scenes are dynamic" in proc.stdout and "not quasi-static tests" in proc.stdout
    bonded = datafile.read(out / "bond" / "bonded.data")
    assert {tuple(p) for p in bonded.bonds.tolist()} == {tuple(p) for p in expected.tolist()}
    np.testing.assert_array_equal(bonded.reference, bonded.positions)
    np.testing.assert_allclose(bonded.positions, x, rtol=1e-15, atol=0)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["bond"]["source"] == "file" and summary["bond"]["bonds"] == 1100
    assert summary["scenes"]["literal"]["bonds_final"] == 1100
    # the gap rule on the same file finds the same bonds (its d0 from bond.json)
    d0 = json.loads((small_run / "bond" / "bond.json").read_text())["d0"]
    bondgran("bond", tmp_path / "pack.geo", "--unit", "mm", "--config", SMALL_SCENE,
             "--set", f"bond.d0={d0}", "--out", tmp_path / "gap")
    assert json.loads((tmp_path / "gap" / "bond.json").read_text())["bonds"] == 1100


@pytest.mark.skipif(not GENGEO_SAMPLE.exists(), reason=f"{GENGEO_SAMPLE} not present")
def test_the_gengeo_sample_reads_in_mm_without_spurious_overlaps():
    """GenGeo's sample (3338 spheres, 10772 connections, gaps of nanometres): in double
    precision no pair overlaps (float32 distances made 3493 of them)."""
    pack = packs.read_pack(GENGEO_SAMPLE, "mm", "file")
    assert len(pack.ids) == 3338 and len(pack.bonds) == 10772 and pack.first_id == 0
    assert pack.radii.min() == pytest.approx(1.0e-3, rel=1e-3)
    assert pack.radii.max() == pytest.approx(4.96e-3, rel=1e-3)
    gaps = geometry.gap_curve(pack.positions, pack.radii, 1e-3)
    assert gaps.min() > 0
    assert 0 < packs.bond_gaps(pack).min() and packs.longest_bond_gap(pack) < 1e-7


def test_gaps_of_nanometres_are_resolved():
    """Spheres 5 cm from the origin with surface gaps of 1 nm: float32 positions there are
    3.7 nm apart, so the gaps must be computed in double precision."""
    r = 1e-3
    grid = np.array([(i, j, k) for i in range(4) for j in range(4) for k in range(4)], float)
    x = 0.05 + grid * (2 * r + 1e-9)
    gaps = geometry.gap_curve(x, np.full(len(x), r), 1e-4)
    assert len(gaps) == 3 * 4 * 4 * 3
    np.testing.assert_allclose(gaps, 1e-9, rtol=0, atol=1e-16)
    stats = geometry.bond_statistics(gaps, 2e-9, 1e-4, len(gaps), len(x))
    assert stats["contacts_overlapping"] == 0 and stats["max_overlap"] == 0


def test_a_csv_numbered_from_0_is_shifted(tmp_path):
    path = tmp_path / "zero.csv"
    path.write_text("id,x,y,z,r\n0,0,0,0,0.001\n1,0.003,0,0,0.001\n2,0,0.003,0,0.002\n")
    ids, x, r = spherecsv.read_spheres(path)
    np.testing.assert_array_equal(ids, [1, 2, 3])
    np.testing.assert_array_equal(r, [0.001, 0.001, 0.002])
    proc = bondgran("import", path, tmp_path / "zero.data")
    assert "(ids 0..2 shifted to 1..3)" in proc.stdout
    np.testing.assert_array_equal(datafile.read(tmp_path / "zero.data").ids, [1, 2, 3])
    pack = packs.read_pack(path, "mm")
    np.testing.assert_array_equal(pack.radii, [1e-6, 1e-6, 2e-6])


GEO = """LSMGeometry 1.2
BoundingBox 0 0 0 10 10 10
PeriodicBoundaries {periodic}
Dimension 3D
BeginParticles
Simple
{count}
{rows}
EndParticles
BeginConnect
1
{connection}
EndConnect
"""


@pytest.mark.parametrize("change, message", [
    ({"rows": "1 1 1 1 0 0\n3 1 1 1 1"}, "pack.geo:9: expected 6 values 'x y z r id tag'"),
    ({"rows": "1 1 1 1 0 0\n3 1 1 -1 1 0"}, "pack.geo:9: radius -1.0 must be > 0"),
    ({"rows": "1 1 1 1 0 0\n3 1 1 1 0 0"}, "pack.geo:9: id 0 repeats line 8"),
    ({"connection": "0 5 0"}, "pack.geo:13: connection to particle id 5"),
    ({"periodic": "1 0 0"}, "pack.geo:3: periodic boundaries are not supported"),
    ({"count": "3"}, "pack.geo:10: expected 6 values"),
    ({"count": "0", "rows": ""}, "pack.geo: no spheres"),
])
def test_a_malformed_geo_file_is_refused_with_its_line(tmp_path, change, message):
    fields = {"periodic": "0 0 0", "count": "2", "rows": "1 1 1 1 0 0\n3 1 1 1 1 0",
              "connection": "0 1 0"}
    (tmp_path / "pack.geo").write_text(GEO.format(**(fields | change)))
    with pytest.raises(PackFormatError) as info:
        packs.read_pack(tmp_path / "pack.geo", "mm", "file")
    assert message in str(info.value)


@pytest.mark.slow
def test_a_geo_file_needs_its_unit_and_an_empty_pack_is_one_error(tmp_path):
    fields = {"periodic": "0 0 0", "count": "2", "rows": "1 1 1 1 0 0\n3 1 1 1 1 0",
              "connection": "0 1 0"}
    (tmp_path / "pack.geo").write_text(GEO.format(**fields))
    proc = bondgran("import", tmp_path / "pack.geo", tmp_path / "out.data", check=False)
    assert proc.returncode != 0 and "a .geo file has no length unit: give --unit" in proc.stderr
    (tmp_path / "pack.csv").write_text("id,x,y,z,r\n1,0,0,0,1e-3\n")
    proc = bondgran("import", tmp_path / "pack.csv", tmp_path / "out.data", "--bonds", "file",
                    check=False)
    assert proc.returncode != 0 and "--bonds file needs a .geo file" in proc.stderr
    (tmp_path / "empty.csv").write_text("id,x,y,z,r\n")
    proc = bondgran("run", "--pack", tmp_path / "empty.csv", "--out", tmp_path / "run",
                    check=False)
    assert proc.returncode != 0
    assert proc.stderr.strip().splitlines() == [f"bondgran: error: {tmp_path / 'empty.csv'}: "
                                                "no spheres"]


def _csv(path, rows):
    path.write_text("id,x,y,z,r\n" + "".join(f"{i},{x},{y},{z},{r}\n" for i, x, y, z, r in rows))
    return path


def test_radii_in_mm_without_a_unit_ask_for_it(tmp_path):
    """Radii of 1 read in metres (the CSV's default) are refused with the fix, --unit mm reads
    them as 1 mm, and --unit m takes them in metres as asked; 0.1 m is still a sphere."""
    path = _csv(tmp_path / "mm.csv", [(1, 0, 0, 0, 1.0), (2, 3, 0, 0, 1.0)])
    with pytest.raises(PackFormatError, match=r"radii up to 1, read in metres.*--unit mm"):
        packs.read_pack(path)
    assert packs.read_pack(path, "mm").radii.max() == pytest.approx(1e-3, rel=1e-15)
    assert packs.read_pack(path, "m").radii.max() == 1.0
    edge = _csv(tmp_path / "edge.csv", [(1, 0, 0, 0, 0.1), (2, 0.3, 0, 0, 0.1)])
    assert packs.read_pack(edge).radii.max() == 0.1


def test_the_deepest_overlap_is_found_across_size_classes():
    """Spheres of 1 and 4 mm (two size classes) and a pair of 1 mm ones: the deepest overlap is
    the small sphere in the large one, 0.3 mm, by hand; apart, none."""
    x = np.array([[0, 0, 0], [4.7e-3, 0, 0], [0, 9e-3, 0], [1.95e-3, 9e-3, 0]])
    r = np.array([4e-3, 1e-3, 1e-3, 1e-3])
    overlap, i, j = geometry.deepest_overlap(x, r)
    assert (i, j) == (0, 1) and overlap == pytest.approx(3e-4, rel=1e-12)
    x[1, 0] = 5.1e-3
    overlap, i, j = geometry.deepest_overlap(x, r)
    assert (i, j) == (2, 3) and overlap == pytest.approx(5e-5, rel=1e-9)
    x[3, 0] = 2.1e-3
    assert geometry.deepest_overlap(x, r) is None


def test_import_refuses_an_overlap_the_bond_stage_would(tmp_path):
    """'import' names the pair of a 0.5 mm overlap of 1 mm spheres (the issue's case) and the
    --dp that admits it, writes no data file, and with that --dp imports it; a lab test of the
    same CSV stops before it writes a folder."""
    path = _csv(tmp_path / "over.csv", [(1, 0, 0, 0, 1), (2, 1.5, 0, 0, 1), (3, 5, 0, 0, 1)])
    proc = bondgran("import", path, tmp_path / "over.data", "--unit", "mm", check=False)
    assert proc.returncode != 0
    assert ("spheres 1 and 2 (radii 0.001 and 0.001 m) overlap by 0.0005 m, deeper than the "
            "bond stage takes (bond.dp = 0.0001 m)") in proc.stderr
    assert "--dp 0.00051" in proc.stderr
    assert not (tmp_path / "over.data").exists()
    bondgran("import", path, tmp_path / "over.data", "--unit", "mm", "--dp", "0.00051")
    assert datafile.atom_count(tmp_path / "over.data") == 3
    proc = bondgran("ucs", "--pack", path, "--unit", "mm", "--out", tmp_path / "ucs",
                    check=False)
    assert proc.returncode != 0 and "--set bond.dp=0.00051" in proc.stderr
    assert not (tmp_path / "ucs" / "pack").exists()


def test_pack_density_is_refused_for_a_data_file_with_its_own(small_run, tmp_path):
    """--set pack.density=2650 on a data-file pack of 1000 kg/m^3 spheres stops with both
    densities named (it was silently ignored) before any folder is written; at the file's
    own density, or at the default, the pack is taken."""
    from bondgran import scene
    from bondgran.engine import Runner
    from bondgran.pipeline import stages
    data = small_run / "pack" / "pack.data"
    params = scene.load(None, ["pack.density=2650"])
    with pytest.raises(PackFormatError, match=r"pack.density = 2650 kg/m\^3 does not apply to "
                                              r"a data-file pack.*\(1000 to 1000 kg/m\^3"):
        stages.prepare_pack(Runner(screen=False), params, tmp_path / "a", data)
    assert not (tmp_path / "a").exists()
    rock = tmp_path / "rock.data"
    datafile.write(rock, "two spheres of 2650 kg/m^3", (np.full(3, -0.01), np.full(3, 0.01)),
                   np.array([1, 2]), np.array([[0, 0, 0], [0.003, 0, 0]]), np.full(2, 1e-3),
                   2650.0)
    stages.check_density(rock, 2650.0)
    stages.check_density(rock, scene.defaults()["pack"]["density"])    # the file's own
    with pytest.raises(PackFormatError, match="2650 to 2650"):
        stages.check_density(rock, 3000.0)
