"""The crush on ensembles of packs (studies.crush, studies.variants, pipeline.ensemble) and its
calibration (studies.calibration): the variants reach the same strain, the members are the
same on one and two ranks and their statistics the ensemble's, the scaling law the calibration
relies on, the dt ladder's recommendation, and a small calibration with its check run.

The runs use small packs: 1000 spheres in a 34.2 mm cube (porosity 0.39, which the geometric
packer reaches in 0.1 s) crushed for 600 steps (the platens fit), 3 members."""

import csv
import json
import math

import numpy as np
import pytest

from bondgran.studies import calibration, crush, variants as crush_variants
from bondgran.pipeline import geometry, ensemble
from bondgran import scene
from bondgran.analyses import statistics
from helpers import bondgran


SMALL = {"pack": {"N": 1000, "side": 0.0342}, "crush": {"steps": 600}}


SMALL_SETS = [arg for section, keys in SMALL.items() for key, value in keys.items()
              for arg in ("--set", f"{section}.{key}={value}")]


def small_params(**crush):
    return scene.merge(scene.defaults(), {**SMALL, "crush": {**SMALL["crush"], **crush}})


def test_ladders_reach_the_same_strain_and_sizes_keep_porosity_and_platen_speed():
    p = scene.defaults()
    for v in crush_variants.rate_variants(p).values():
        travel, _ = scene.platen_travel(v["crush"])
        assert travel == pytest.approx(scene.platen_travel(p["crush"])[0], rel=1e-3)
    for v in crush_variants.dt_variants(p).values():
        assert v["crush"]["steps"] * v["crush"]["dt"] == pytest.approx(6.0, rel=1e-12)
    big = crush_variants.size_params(p, 33340)
    assert scene.expected_porosity(big["pack"]) == pytest.approx(
        scene.expected_porosity(p["pack"]), abs=1e-12)
    travel, speed = scene.platen_travel(big["crush"])
    travel0, speed0 = scene.platen_travel(p["crush"])
    assert travel / big["pack"]["side"] == pytest.approx(travel0 / p["pack"]["side"], rel=1e-3)
    assert speed == pytest.approx(speed0, rel=1e-3)
    assert geometry.target_bonds(big["bond"], 33340) == round(6.21 * 33340 / 2)


@pytest.fixture(scope="module")
def spread(tmp_path_factory):
    """The same 3-member ensemble on 1 rank and on 2 ranks (2 groups of 1 rank)."""
    tmp = tmp_path_factory.mktemp("ensemble")
    for np_ in (1, 2):
        bondgran("--quiet", "ensemble", "--np", np_, "--members", 3, *SMALL_SETS,
                 "--out", tmp / f"np{np_}")
    return {n: json.loads((tmp / f"np{n}" / "ensemble.json").read_text()) for n in (1, 2)}


@pytest.mark.slow
def test_ensemble_members_are_the_same_on_one_and_two_ranks(spread):
    one, two = spread[1], spread[2]
    assert [m["group"] for m in one["members"]] == [0, 0, 0]
    assert [m["group"] for m in two["members"]] == [0, 1, 0]      # dealt round-robin
    assert [m["seed"] for m in one["members"]] == [20261213, 20261214, 20261215]
    for a, b in zip(one["members"], two["members"]):
        for name in crush.OBSERVABLES:
            assert a[name] == b[name], name
    assert one["statistics"] == two["statistics"]
    # the packs differ: a member is not another's copy
    assert len({m["youngs_modulus_pa"] for m in one["members"]}) == 3


@pytest.mark.slow
def test_ensemble_statistics_are_those_of_its_members(spread, tmp_path):
    report = spread[1]
    for name in ("youngs_modulus_pa", "strain_at_first_break"):
        values = [m[name] for m in report["members"]]
        s = report["statistics"][name]
        assert s["mean"] == pytest.approx(np.mean(values), rel=1e-14)
        assert s["std"] == pytest.approx(np.std(values, ddof=1), rel=1e-12)
    curve = report["curves"]["intact_fraction"]
    assert curve["mean"][0] == 1.0 and curve["mean"][-1] < 1.0     # bonds broke, none at 0
    assert report["parameters"]["pack"]["N"] == 1000


def test_similar_run_scales_stresses_by_lambda_exactly(tmp_path):
    """k, k_c, k_w and the platen acceleration x 2, dt / sqrt(2): the same breaks at the same
    steps, every stress x 2; the break limits x 0.8 move the first break (not a scaling)."""
    p = small_params(steps=600)
    variants = {"base": p, "lam2": calibration.scaled(p, lam=2.0, loading="crush"),
                "mu0.8": calibration.scaled(p, mu_t=0.8, mu_c=0.8, loading="crush")}
    groups = ensemble.Groups(1)
    out = crush.run_members(groups, p, [p["pack"]["seed"]], variants, tmp_path)
    base, lam2, mu = (out[k][0] for k in variants)
    for name in calibration.CRUSH_STRESSES:
        assert lam2["values"][name] == pytest.approx(2 * base["values"][name], rel=1e-9), name
    assert lam2["values"]["strain_at_first_break"] == base["values"]["strain_at_first_break"]
    np.testing.assert_allclose(lam2["curves"]["stress_pa"], 2 * base["curves"]["stress_pa"],
                               rtol=1e-8, atol=1e-14)
    np.testing.assert_array_equal(lam2["curves"]["intact_fraction"],
                                  base["curves"]["intact_fraction"])
    assert mu["values"]["strain_at_first_break"] < base["values"]["strain_at_first_break"]


@pytest.mark.slow
def test_dt_ladder_recommends_within_the_gate(tmp_path):
    p = small_params(steps=600)
    variants = crush_variants.dt_variants(p, factors=(1, 2))
    comparison = crush.run_ladder(ensemble.Groups(1), p, 3, variants, list(variants)[-1],
                                  tmp_path, "ensemble_dt", "dt ladder",
                                  sweep=lambda v: v["crush"]["dt"])
    labels = list(comparison["variants"])
    assert labels == ["dt=5ms", "dt=2.5ms"]
    coarse = comparison["variants"]["dt=5ms"]
    assert comparison["recommended"] == ("dt=5ms" if coarse["within_gate"] else "dt=2.5ms")
    # before any break the motion is smooth and converges: E barely moves with dt
    assert abs(coarse["observables"]["youngs_modulus_pa"]["error_sigma"]) < 0.1
    rows = list(csv.DictReader(open(tmp_path / "ensemble_dt.csv")))
    assert [r["variant"] for r in rows] == labels


@pytest.mark.slow
def test_calibrate_to_a_first_break_strain(tmp_path):
    out = tmp_path / "cal"
    bondgran("--quiet", "calibrate", "--E", 2.0, "--strength", 0.6, "--first-break-strain",
             0.18, "--members", 3, *SMALL_SETS, "--out", out)
    report = json.loads((out / "calibration.json").read_text())
    lam, mu = report["lambda"], report["mu"]
    material = report["calibrated_parameters"]["material"]
    assert material["k"] == pytest.approx(1000 * lam) and material["kw"] == material["k"]
    assert material["tension"] == pytest.approx(1e-3 * mu)
    assert report["calibrated_parameters"]["crush"]["dt"] == pytest.approx(5e-3 / math.sqrt(lam))
    assert 0.6 < mu < 1.0          # an earlier first break than the 0.22 of the limits of 1 mm
    stats = report["calibrated_statistics"]
    assert stats["youngs_modulus_pa"]["mean"] == pytest.approx(2.0, rel=1e-12)
    z = stats["strain_at_first_break"]
    assert abs(z["mean"] - 0.18) < statistics.GATE_SIGMA * z["std"]
    assert report["check_seed"] not in [20261213, 20261214, 20261215]
    assert report["verdicts"]["E"]["check_in_interval"]
    # the scene file reads back as the calibrated parameters
    shown = bondgran("params", "--config", out / "calibrated.toml").stdout
    assert shown == scene.to_toml(report["calibrated_parameters"])
