"""The scene's parameters (scene.py): bad values refused with the key named, platens that would
meet refused before the scene runs, units and scene files, a result JSON re-run with its
parameters."""

import json

import pytest

from bondgran import scene
from bondgran.engine import ROOT
from bondgran.formats import datafile
from bondgran.errors import SceneError
from helpers import bondgran


@pytest.mark.slow
@pytest.mark.parametrize("sets, message", [
    (["pack.radius=1"], "unknown key pack.radius"),
    (["packing.N=10"], "unknown section [packing]"),
    (["pack.N=many"], "pack.N = 'many': expected a number"),
    (["pack.dmin=2 kg"], "'kg' is not a unit of length"),
    (["crush.dt=-1e-3"], "crush.dt = '-1e-3': must be > 0"),
    (["crush.steps=2.5"], "expected an integer"),
    (["pack.dmin=0.02"], "must be below pack.dmax"),
    (["pack.dmax=0.024"], "times the cube of side 0.05 m: lower pack.N or pack.dmax"),
    (["crush.accel=1e999"], "must be finite"),
    (["crush.dt"], "expected section.key=value"),
])
def test_bad_scene_parameters_are_refused(tmp_path, sets, message):
    with pytest.raises(SceneError, match=None) as info:
        scene.load(None, sets)
    assert message in str(info.value)
    args = [a for s in sets for a in ("--set", s)]
    proc = bondgran("run", *args, "--out", tmp_path, check=False)
    assert proc.returncode != 0 and message in proc.stderr


@pytest.mark.slow
def test_platens_that_would_meet_are_refused_before_the_scene_runs(small_run, tmp_path):
    """The crush's travel is checked against the sample it would squeeze (another command, e.g.
    ucs, takes any sample whatever the crush's settings)."""
    proc = bondgran("compress", small_run / "bond" / "bonded.data", "--scene", "crush",
                    "--set", "crush.accel=1 m/s^2", "--set", "crush.steps=100000",
                    "--out", tmp_path, check=False)
    assert proc.returncode != 0
    assert "crush: the platens would meet" in proc.stderr
    assert not (tmp_path / "steps.dat").exists()


def test_units_and_files(tmp_path):
    (tmp_path / "scene.toml").write_text('[pack]\ndmin = "2 mm"\n[crush]\ndt = "5 ms"\n')
    params = scene.load(tmp_path / "scene.toml", ["literal.accel=1 mm/s^2"])
    assert params["pack"]["dmin"] == pytest.approx(0.002)
    assert params["crush"]["dt"] == pytest.approx(0.005)
    assert params["literal"]["accel"] == pytest.approx(0.001)
    (tmp_path / "bad.toml").write_text("[pack\nN = 3\n")
    with pytest.raises(SceneError, match="not valid TOML"):
        scene.load(tmp_path / "bad.toml")


@pytest.mark.slow
def test_a_result_json_re_runs_with_its_parameters(small_run):
    """summary.json holds the validated parameters; loading it gives them back."""
    summary = json.loads((small_run / "summary.json").read_text())
    again = scene.load(small_run / "summary.json")
    assert again == summary["parameters"]
    assert again["pack"]["N"] == 417 and again["bond"]["dp"] == 2e-4


MATERIALS = sorted((ROOT / "inputs" / "materials").glob("*.toml"))


def material_targets(path):
    """The '# target: E = .. nu = .. ucs = .. tensile = .. density = ..' line of a material
    file, as numbers."""
    (line,) = [l for l in path.read_text().splitlines() if l.startswith("# target:")]
    words = line.split(":", 1)[1].replace("=", " ").split()
    return {k: float(v) for k, v in zip(words[::2], words[1::2])}


@pytest.mark.parametrize("path", MATERIALS, ids=lambda p: p.stem)
def test_the_material_files_are_si_scenes_near_their_targets(path, small_run):
    """Each of inputs/materials/ loads as a scene (SI, validated), is the parallel model at
    its target density, and its bond network's affine E bound on a bonded pack lies 1.0-1.35
    times the target E (the packs' E was 0.84-0.86 of the bound: doc/model.md), so that the
    file starts a calibration near its answer."""
    from bondgran import model
    from bondgran.analyses import affine
    params = scene.load(path, [])
    target = material_targets(path)
    assert params["material"]["model"] == "parallel"
    assert params["pack"]["density"] == target["density"]
    data = datafile.read(small_run / "bond" / "bonded.data")
    e_aff, _ = affine.of_bonded_data(data, *model.bond_springs(params["material"]))
    assert 1.0 < e_aff / target["E"] < 1.35, (e_aff, target["E"])
    assert set(target) == {"E", "nu", "ucs", "tensile", "density"}


def test_there_are_the_three_material_files():
    assert [p.stem for p in MATERIALS] == ["concrete", "granite", "sandstone"]


def test_a_lab_test_time_step_above_the_safety_check_is_refused_up_front():
    """The check stops a run once dt exceeds ucs.dt_safety x the estimate, which falls as the
    contacts form: a dt_fraction at or above it would stop every test part-way."""
    with pytest.raises(SceneError, match="ucs.dt_fraction = 1.0 is not below ucs.dt_safety = "
                                         "1.0"):
        scene.load(None, ["ucs.dt_fraction=1"])
    assert scene.load(None, ["ucs.dt_fraction=1", "ucs.dt_safety=2"])["ucs"]["dt_fraction"] \
        == 1.0
    assert scene.load(None, [])["ucs"]["dt_fraction"] == "auto"
    # auto is the model's fraction, checked as such
    with pytest.raises(SceneError, match=r"ucs.dt_fraction = auto \(0.5 for the parallel model\) "
                                         "is not below ucs.dt_safety = 0.4"):
        scene.load(None, ["material.model=parallel", "ucs.dt_safety=0.4"])
    assert scene.load(None, ["ucs.dt_safety=0.4"])["ucs"]["dt_safety"] == 0.4


def test_a_grain_strength_without_grains_is_refused():
    """material.grain_strength multiplies the strengths of the bonds inside grains: without
    bond.grain_size there are none, and the value would be ignored without a word."""
    with pytest.raises(SceneError, match="material.grain_strength = 30.0 acts on the bonds "
                                         "inside grains, and bond.grain_size = 0 makes none"):
        scene.load(None, ["material.grain_strength=30"])
    assert scene.load(None, ["material.grain_strength=30", "bond.grain_size=0.01"])[
        "material"]["grain_strength"] == 30.0
    assert scene.load(None, ["material.grain_strength=10"])["material"]["grain_strength"] == 10
