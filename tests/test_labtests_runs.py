"""The direct tension, Brazilian and triaxial tests run on small packs by their commands (the grips
hold and move as prescribed; the servo holds sigma3 on an elastic pack on one and two ranks;
the disc's centre stress is measured; the numbers are those of the tables' own reading), the
input scripts alone with the scene's defaults, and UCS / T pack by pack."""

import json
import math
import re

import numpy as np
import pytest

from bondgran.labtests import brazilian, pace, tension
from bondgran.formats import breaklog, datafile, dumpfile
from bondgran import engine, scene
from helpers import SMALL_PACK, SMALL_SCENE, bondgran


@pytest.mark.slow
def test_tension_on_the_committed_small_pack_with_grips_that_hold(tmp_path):
    """The tension command on a pack of one's own: its files, its numbers as the reading of its
    own table gives them; the grips moved as rigid bodies by the travel the table reports (no
    lateral motion), and no bond inside a grip broke."""
    out = tmp_path / "tension"
    proc = bondgran("--quiet", "tension", "--config", SMALL_SCENE, "--pack", SMALL_PACK,
                    "--set", "tension.rate=0.005", "--out", out)
    for name in ("tension.json", "members.csv", "tension.png", "test/tension.dat",
                 "test/breaks.txt", "test/grips.txt", "test/snap.lammpstrj", "test/test.json"):
        assert (out / name).exists(), name
    member = json.loads((out / "tension.json").read_text())["members"][0]
    o = tension.observe(out / "test")
    for name in tension.OBSERVABLES:
        assert member[name] == pytest.approx(o["values"][name], rel=1e-12), name
    _, table = tension.labtest.read_test(out / "test", tension.TABLE)
    stress = 0.5 * (table["F_top"] + table["F_bottom"]) / json.loads(
        (out / "test" / "test.json").read_text())["area_m2"]
    assert member["tensile_strength_pa"] == stress.max() > 0
    assert "tensile strength, the peak pull / cross-section" in proc.stdout

    start = datafile.read(out / "bond" / "bonded.data")
    end = dumpfile.read(out / "test" / "snap.lammpstrj")[-1].columns
    z0, bottom, top, _ = np.loadtxt(out / "test" / "grips.txt")
    travel = table["z_top"][-1] - table["z_top"][0]
    assert travel > 0
    shift = np.c_[end["x"], end["y"], end["z"]] - start.positions
    for group, sign in ((start.positions[:, 2] <= bottom, -1), (start.positions[:, 2] >= top, 1)):
        assert group.sum() > 10
        np.testing.assert_allclose(shift[group, :2], 0.0, atol=1e-15)
        np.testing.assert_allclose(shift[group, 2], sign * travel, rtol=1e-9)
    z_of = dict(zip(start.ids.tolist(), start.positions[:, 2]))
    log = breaklog.read(out / "test" / "breaks.txt")
    assert len(log) > 0
    ends = np.array([[z_of[a], z_of[b]] for a, b in zip(log.column("atom1").astype(int),
                                                        log.column("atom2").astype(int))])
    assert not np.any((ends <= bottom).all(axis=1) | (ends >= top).all(axis=1))


@pytest.mark.slow
def test_the_servo_holds_sigma3_on_an_elastic_pack_on_one_and_two_ranks(tmp_path):
    """Bonds that cannot break: through consolidation and loading every lateral wall's stress
    stays within 2 % of sigma3 (every table row), nothing breaks; on 2 ranks (the pack over
    both: the walls' forces summed over ranks) the numbers agree with 1 rank's."""
    reports = {}
    for nprocs in (1, 2):
        out = tmp_path / f"np{nprocs}"
        bondgran("--quiet", "triaxial", "--np", nprocs, "--pack", SMALL_PACK,
                 "--config", SMALL_SCENE, "--sigma3", "0.05", "0.1",
                 "--out", out, "--set", "material.tension=1", "--set", "material.compression=1",
                 "--set", "triaxial.final_strain=0.05", "--set", "ucs.rate=0.005")
        reports[nprocs] = json.loads((out / "triaxial.json").read_text())
        for row in reports[nprocs]["members"]:
            assert row["lateral_miss_max"] <= 0.02, row
            assert row["broken_tension_final"] == row["broken_compression_final"] == 0
            assert row["consolidation_miss"] <= 0.005
            assert row["youngs_modulus_tangent_pa"] > 0
        assert reports[nprocs]["all_lateral_held"]
    for a, b in zip(reports[1]["members"], reports[2]["members"]):
        assert a["steps"] == b["steps"] and a["consolidation_steps"] == b["consolidation_steps"]
        # the consolidation to round-off; the loading's round-off grows (local damping's
        # sign(v) flips amplify it) to ~1e-3 over 2000 steps
        assert a["consolidation_miss"] == pytest.approx(b["consolidation_miss"], rel=1e-7)
        for name in ("sigma1_peak_pa", "youngs_modulus_tangent_pa", "poisson_ratio_tangent"):
            assert a[name] == pytest.approx(b[name], rel=5e-3), name
        assert a["lateral_miss_max"] == pytest.approx(b["lateral_miss_max"], abs=1e-3)


@pytest.mark.slow
def test_the_input_scripts_alone_run_the_scene_defaults(tmp_path, small_run):
    """inputs/tension.in, triaxial.in and brazilian.in declare the scene's defaults, and run
    without Python."""
    defaults = scene.load(None, [])
    expected = {"tension.in": {**{k: defaults["tension"][k] for k in (
                    "rate", "grip", "final_strain", "stop_fraction", "rows")},
                    **{k: defaults["ucs"][k] for k in ("ramp_strain", "damping",
                                                       "dt_fraction", "skin")}},
                "triaxial.in": {**{k: defaults["triaxial"][k] for k in (
                    "relax", "servo_speed", "final_strain", "stop_fraction",
                    "consolidate_tolerance", "rows")},
                    **{k: defaults["ucs"][k] for k in ("rate", "ramp_strain", "damping",
                                                       "dt_fraction", "skin")}},
                "brazilian.in": {**{k: defaults["brazilian"][k] for k in (
                    "rate", "final_strain", "stop_fraction", "centre_fraction", "rows")},
                    **{k: defaults["ucs"][k] for k in ("ramp_strain", "damping",
                                                       "dt_fraction", "skin")}}}
    data = small_run / "bond" / "bonded.data"
    for script, values in expected.items():
        path = engine.INPUTS / script
        declared = dict(re.findall(r"^variable\s+(\w+)\s+index\s+(\S+)", path.read_text(), re.M))
        for name, value in values.items():
            if value == "auto":     # the scene's loading in the sample's own time: the script's
                value = (pace.FINAL_CAP[script[:-3]] if name == "final_strain"    # own fallback
                         else pace.SCRIPT_DEFAULTS[name])
            assert float(declared[name]) == value, (script, name)
        out = tmp_path / script
        out.mkdir()
        extra = {"sigma3": 0.05, "consolidate_steps": 30} if script == "triaxial.in" else {}
        engine.run_subprocess(path, {"data": data, "out": out, "steps": 20, **extra},
                              log=out / "log")
        table = np.genfromtxt(next(out.glob("*.dat")), names=True)
        assert len(table) >= 21


@pytest.mark.slow
def test_brazilian_on_a_small_disc(tmp_path):
    """A disc of 5 cm (the reference scene at half the size: spheres and break limits) packed by
    the project's packer, bonded and loaded: the files, BTS = 2 F_peak / (pi D t) of its own
    table, the central region's stresses of the elastic solution's signs and size (the stress
    measure works), the breaks where the report says they began."""
    disc = tmp_path / "disc"
    sets = ["--set", "pack.dmin=0.001", "--set", "pack.dmax=0.005"]      # the scene at half size
    bondgran("--quiet", "pack", "--set", "pack.side=0.05", "--set", "pack.thickness=0.025",
             "--set", "pack.N=5000", *sets, "--out", disc)
    out = tmp_path / "bts"
    proc = bondgran("--quiet", "brazilian", "--pack", disc / "pack.data", *sets,
                    "--set", "material.tension=5e-4", "--set", "material.compression=5e-4",
                    "--set", "brazilian.rate=0.0025", "--out", out)
    for name in ("brazilian.json", "members.csv", "brazilian.png", "test/brazilian.dat",
                 "test/disc.txt", "test/breaks.txt", "test/test.json"):
        assert (out / name).exists(), name
    member = json.loads((out / "brazilian.json").read_text())["members"][0]
    _, table = brazilian.labtest.read_test(out / "test", brazilian.TABLE)
    xc, zc, diameter, thickness, a, count = np.loadtxt(out / "test" / "disc.txt")
    # the spheres' extent: the rim is touched at the platens' line by chance, not exactly
    assert diameter == pytest.approx(0.05, rel=3e-3)
    assert thickness == pytest.approx(0.025, rel=3e-3)
    assert a == pytest.approx(0.15 * diameter) and count > 50
    load = 0.5 * (table["F_top"] + table["F_bottom"])
    assert member["bts_pa"] == pytest.approx(2 * load.max() / (math.pi * diameter * thickness),
                                             rel=1e-12)
    # the central region's stresses have the elastic solution's signs and size (519 spheres:
    # the ratios scatter; the reference disc's are 1.07 and 0.61, doc/brazilian.md)
    assert 0.6 < member["centre_compression_ratio"] < 1.5
    assert 0.3 < member["centre_tension_ratio"] < 2.0
    log = breaklog.read(out / "test" / "breaks.txt")
    first = np.median(np.hypot(log.column("x")[:10] - xc, log.column("z")[:10] - zc))
    assert member["first_breaks_distance"] == pytest.approx(first / (diameter / 2), rel=1e-9)
    # the disc's turn by the peak, from its own table, and the check on it
    turn = table["rotation"][int(np.argmax(load))]
    assert member["rotation_at_peak_deg"] == turn and 0 <= turn < 180
    assert ("the sample turned" in member["reading_problems"]) == (turn > 5)
    assert "BTS = 2 F_peak / (pi D t)" in proc.stdout


@pytest.mark.slow
def test_a_flattened_disc_has_its_flats_and_its_bts(tmp_path):
    """pack.flat_angle = 20 cuts two flats at R cos(10 deg) from the centre (no sphere reaches
    past them, the highest reach within a small diameter of them); the Brazilian test on it
    takes D as its width, loads the flats and reads BTS = 0.965 x 2 F_peak / (pi D t)."""
    disc = tmp_path / "disc"
    sets = ["--set", "pack.dmin=0.001", "--set", "pack.dmax=0.005"]
    bondgran("--quiet", "pack", "--set", "pack.side=0.05", "--set", "pack.thickness=0.025",
             "--set", "pack.N=5000", "--set", "pack.flat_angle=20", *sets, "--out", disc)
    data = datafile.read(disc / "pack.data")
    reach = np.abs(data.positions[:, 2] - 0.025) + 0.5 * data.diameters
    flat = 0.025 * math.cos(math.radians(10))
    assert reach.max() <= flat and reach.max() > flat - 0.002
    assert len(data.ids) < 5000
    out = tmp_path / "bts"
    bondgran("--quiet", "brazilian", "--pack", disc / "pack.data", *sets,
             "--set", "material.tension=5e-4", "--set", "material.compression=5e-4",
             "--set", "brazilian.rate=0.0025", "--set", "brazilian.flat_angle=20",
             "--out", out)
    member = json.loads((out / "brazilian.json").read_text())["members"][0]
    _, table = brazilian.labtest.read_test(out / "test", brazilian.TABLE)
    xc, zc, diameter, thickness, a, count = np.loadtxt(out / "test" / "disc.txt")
    x, r = data.positions[:, 0], 0.5 * data.diameters
    assert diameter == pytest.approx((x + r).max() - (x - r).min(), rel=1e-12)   # its width
    assert diameter == pytest.approx(0.05, rel=1e-2)
    gap = table["z_top"][0] - table["z_bottom"][0]
    z = data.positions[:, 2]
    assert gap == pytest.approx((z + r).max() - (z - r).min(), rel=1e-9)  # on the flats
    assert gap <= 2 * flat
    load = 0.5 * (table["F_top"] + table["F_bottom"])
    assert member["bts_pa"] == pytest.approx(
        brazilian.centre_tension_factor(20) * 2 * load.max() / (math.pi * diameter * thickness),
        rel=1e-12)
    assert 0.6 < member["centre_compression_ratio"] < 1.5


def test_brazilian_refuses_a_pack_that_is_not_a_disc(tmp_path):
    """The small scene's cube between the Brazilian platens would be a uniaxial test read as a
    Brazilian one: refused, with the share of spheres outside the disc's circle."""
    proc = bondgran("--quiet", "brazilian", "--pack", SMALL_PACK, "--config", SMALL_SCENE,
                    "--out", tmp_path / "bts", check=False)
    assert proc.returncode != 0
    assert "not a disc with its axis along y" in proc.stderr + proc.stdout
    assert re.search(r"(1\d|2\d) % of its spheres lie outside", proc.stderr + proc.stdout)


def test_ucs_over_tensile_pairs_the_packs_by_seed(tmp_path):
    """tension --ucs: the ratio of each pack both tests ran on, matched by seed (a pack only one
    of them has is left out), and its statistics."""
    from bondgran.commands.labtests import ucs_over_tensile
    ucs = tmp_path / "ucs.json"
    ucs.write_text(json.dumps({"members": [{"seed": 1, "ucs_pa": 0.6}, {"seed": 2, "ucs_pa": 0.8},
                                           {"seed": 9, "ucs_pa": 5.0}]}))
    observations = [{"seed": 2, "values": {"tensile_strength_pa": 0.4}},
                    {"seed": 1, "values": {"tensile_strength_pa": 0.2}},
                    {"seed": 3, "values": {"tensile_strength_pa": 0.1}}]
    stats = ucs_over_tensile(ucs, observations)
    assert stats["n"] == 2 and stats["mean"] == pytest.approx(2.5)
    assert stats["std"] == pytest.approx(np.std([2.0, 3.0], ddof=1))
    with pytest.raises(SystemExit, match="1 of its packs"):
        ucs_over_tensile(ucs, observations[1:])


@pytest.mark.slow
def test_tension_and_triaxial_run_on_the_parallel_model(tmp_path):
    """The second model through the tension and triaxial commands (ucs: test_labtests_models):
    their tables carry the shear breaks and the slip energy, the tension reading is valid and
    quasi-static at rate = auto (tension.transits, 800), the tensile strength lies below the bonds' sigma_t (a pull
    across a network of bonds, with bending), the confined peak grows with sigma3, and the
    consolidation's breaks do not stop the loading at its first rows (they did: "the test's
    table has 2 rows")."""
    parallel = ("--config", SMALL_SCENE, "--pack", SMALL_PACK, "--set", "material.model=parallel")
    bondgran("--quiet", "tension", *parallel, "--out", tmp_path / "tension")
    (member,) = json.loads((tmp_path / "tension" / "tension.json").read_text())["members"]
    assert member["valid"] and member["quasi_static"], member
    assert 0 < member["tensile_strength_pa"] < 0.003
    assert member["broken_shear_at_peak"] >= 0
    _, table = tension.labtest.read_test(tmp_path / "tension" / "test", tension.TABLE)
    assert {"broken_shear", "slip_energy"} <= set(table.dtype.names)
    bondgran("--quiet", "triaxial", "--np", 2, *parallel, "--sigma3", "0.0005", "0.001",
             "--out", tmp_path / "triaxial")       # a confinement on each core
    report = json.loads((tmp_path / "triaxial" / "triaxial.json").read_text())
    # the triaxial loading at the uniaxial test's 100 transits is NOT quasi-static by the 95th
    # percentile on this small pack (0.016-0.020; no triaxial ladder yet): the verdict is its
    # definition's, and the report's the members'
    assert report["all_lateral_held"]
    for m in report["members"]:
        assert m["quasi_static"] == (m["unbalanced_loading_p95"] <= 0.01
                                     and m["kinetic_over_elastic_loading_p95"] <= 0.01)
    assert report["all_quasi_static"] == all(m["quasi_static"] for m in report["members"])
    low, high = sorted(report["members"], key=lambda m: m["sigma3_pa"])
    assert high["sigma1_peak_pa"] > low["sigma1_peak_pa"] > 0
    # this 417-sphere pack dilates by half the peak (lateral / axial strain 0.57-0.71): the
    # readings say so, and the report agrees with its members
    assert report["all_valid"] == all(m["valid"] for m in report["members"])
    for m in report["members"]:
        assert m["valid"] == (m["reading_problems"] == "")
        assert m["valid"] == (-1 < m["poisson_ratio_tangent"] < 0.5)
