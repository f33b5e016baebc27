"""Calibration to the quasi-static tests: the scaling it rests on (stiffness x lambda with rates
x sqrt(lambda) scales every stress by lambda), the Broyden search on a model with a known
answer, and the reach and calibrate commands end to end on small packs."""

import json
import math

import pytest

from bondgran.studies import calibration
from bondgran import scene
from helpers import SMALL_PACK, SMALL_SCENE, bondgran

SMALL = ["--set", "pack.N=1000", "--set", "pack.side=0.0342", "--set", "ucs.rate=0.005",
         "--set", "tension.rate=0.005"]


@pytest.mark.slow
def test_stiffness_times_lambda_scales_every_stress_by_lambda(tmp_path):
    """The uniaxial test of the small pack with k, k_c, k_w x 4 and the rate x 2: the same test,
    dynamically similar: the same steps, stresses x 4, strains and ratios unchanged (to 5e-3:
    ucs.in prints the time step to six digits, and the breaks amplify that round-off)."""
    base = scene.load(SMALL_SCENE, ["ucs.rate=0.005", "ucs.final_strain=0.2"])
    found = {}
    for lam in (1.0, 4.0):
        p = calibration.scaled(base, lam=lam)
        assert p["material"]["k"] == 1000.0 * lam and p["ucs"]["rate"] == 0.005 * math.sqrt(lam)
        out = tmp_path / f"lam{lam:g}"
        config = out.with_suffix(".toml")
        config.write_text(scene.to_toml(p))
        bondgran("--quiet", "ucs", "--config", config, "--pack", SMALL_PACK, "--out", out)
        found[lam] = json.loads((out / "ucs.json").read_text())["members"][0]
    one, four = found[1.0], found[4.0]
    for name in ("ucs_pa", "youngs_modulus_tangent_pa", "youngs_modulus_secant_pa"):
        assert four[name] == pytest.approx(4 * one[name], rel=5e-3), name
    for name in ("strain_at_peak", "poisson_ratio_tangent"):
        assert four[name] == pytest.approx(one[name], rel=5e-3), name
    assert four["steps"] == one["steps"]


def test_the_search_finds_the_limits_of_a_model_with_a_known_answer():
    """UCS/E = 0.3 mu_c^1.3 mu_t^0.2 and T/E = 0.15 mu_t^0.9 mu_c^0.15 (E = 2 mu_t^0.1): the
    search meets UCS = 0.9, T = 0.2, E = 5 (lambda) within a hundredth of the scatter."""
    def evaluate(mu_t, mu_c):
        e = 2.0 * mu_t ** 0.1
        stat = lambda v, s: {"mean": v, "std": s, "pi": [v - 3 * s, v + 3 * s]}
        return {"youngs_modulus_tangent_pa": stat(e, 0.01 * e),
                "ucs_pa": stat(e * 0.3 * mu_c ** 1.3 * mu_t ** 0.2, 1e-4),
                "tensile_strength_pa": stat(e * 0.15 * mu_t ** 0.9 * mu_c ** 0.15, 1e-4)}

    targets = {"E": 5.0, "ucs": 0.9, "tensile": 0.2}
    done, best = calibration.tests_search(evaluate, targets, 12)
    (mu_t, mu_c, mu_s), stats, lam = done[best]
    assert lam * stats["youngs_modulus_tangent_pa"]["mean"] == pytest.approx(5.0, rel=1e-12)
    assert lam * stats["ucs_pa"]["mean"] == pytest.approx(0.9, abs=0.25 * 1e-4 * lam)
    assert lam * stats["tensile_strength_pa"]["mean"] == pytest.approx(0.2, abs=0.25e-4 * lam)
    assert len(done) < 12 and mu_s == 1.0


def test_the_search_finds_k_s_over_k_n_for_a_target_nu():
    """The same model with nu = 0.15 mu_s^-0.6 (mu_s^0.05 in UCS/E as a cross term): with
    search_nu the search meets nu = 0.22 (mu_s = (0.15/0.22)^(1/0.6)) with UCS and T; without
    it (the central model) mu_s stays 1 and nu is left as it is."""
    def evaluate(mu_t, mu_c, mu_s=1.0):
        e = 2.0 * mu_t ** 0.1
        stat = lambda v, s: {"mean": v, "std": s, "pi": [v - 3 * s, v + 3 * s]}
        return {"youngs_modulus_tangent_pa": stat(e, 0.01 * e),
                "poisson_ratio_tangent": stat(0.15 * mu_s ** -0.6, 1e-4),
                "ucs_pa": stat(e * 0.3 * mu_c ** 1.3 * mu_t ** 0.2 * mu_s ** 0.05, 1e-4),
                "tensile_strength_pa": stat(e * 0.15 * mu_t ** 0.9 * mu_c ** 0.15, 1e-4)}

    targets = {"E": 5.0, "ucs": 0.9, "tensile": 0.2, "nu": 0.22, "search_nu": True}
    done, best = calibration.tests_search(evaluate, targets, 12)
    (mu_t, mu_c, mu_s), stats, lam = done[best]
    assert stats["poisson_ratio_tangent"]["mean"] == pytest.approx(0.22, abs=0.25e-4)
    assert mu_s == pytest.approx((0.15 / 0.22) ** (1 / 0.6), rel=1e-3)
    assert lam * stats["ucs_pa"]["mean"] == pytest.approx(0.9, abs=0.25 * 1e-4 * lam)
    assert lam * stats["tensile_strength_pa"]["mean"] == pytest.approx(0.2, abs=0.25e-4 * lam)
    done, best = calibration.tests_search(evaluate, {**targets, "search_nu": False}, 12)
    (_, _, mu_s), stats, _ = done[best]
    assert mu_s == 1.0 and stats["poisson_ratio_tangent"]["mean"] == 0.15


def test_a_target_the_model_cannot_reach_does_not_stall_the_others():
    """UCS / E that barely follows its limit (0.3 mu_c^0.05: the target lies far beyond the
    bounds, as concrete's UCS / T does for the parallel model, and rising a little with k_s /
    k_n) beside nu = 0.15 mu_s^-0.5 mu_t^0.02: each factor's step is bounded by itself, so nu
    reaches 0.2 (a step scaled as a whole by its largest part, mu_c's, would move mu_s by a few
    per cent a step) and stays there (nu's row keeps its slope: learned from steps in which the
    limits moved nu as well, it threw k_s / k_n off)."""
    def evaluate(mu_t, mu_c, mu_s=1.0):
        stat = lambda v, s: {"mean": v, "std": s, "pi": [v - 3 * s, v + 3 * s]}
        return {"youngs_modulus_tangent_pa": stat(2.0, 0.02),
                "poisson_ratio_tangent": stat(0.15 * mu_s ** -0.5 * mu_t ** 0.02, 1e-4),
                "ucs_pa": stat(2.0 * 0.3 * mu_c ** 0.05 * mu_s ** 0.2, 1e-4),
                "tensile_strength_pa": stat(2.0 * 0.15 * mu_t ** 0.9, 1e-4)}

    targets = {"E": 5.0, "ucs": 10.0, "tensile": 0.2, "nu": 0.2, "search_nu": True}
    done, _ = calibration.tests_search(evaluate, targets, 8)
    for _, stats, _ in done[3:]:
        assert stats["poisson_ratio_tangent"]["mean"] == pytest.approx(0.2, abs=2e-3)
    assert max(mu_c for (_, mu_c, _), _, _ in done) >= 8.0


def test_the_ensembles_tests_are_said_quasi_static_and_valid_or_not():
    """tests_summary over two packs: every test quasi-static, past a real peak and valid gives
    the line that says so; one uniaxial test that turned gives NOT valid with its reason."""
    def obs(**values):
        base = {"youngs_modulus_tangent_pa": 2.0, "poisson_ratio_tangent": 0.2, "ucs_pa": 1.0,
                "tensile_strength_pa": 0.5, "quasi_static": True, "peak_is_real": True,
                "valid": True, "reading_problems": ""}
        return {"values": {**base, **values}}
    good = calibration.tests_summary({"ucs": [obs(), obs()], "tension": [obs(), obs()]})
    assert good["all_valid"] and good["reading_problems"] == []
    assert calibration.tests_verdict(good) == ("every test quasi-static, every peak real, "
                                               "every reading valid")
    turned = obs(valid=False, reading_problems="the sample turned 9 deg by the peak")
    bad = calibration.tests_summary({"ucs": [obs(), turned], "tension": [obs(), obs()]})
    assert calibration.tests_verdict(bad).endswith(
        "NOT valid: the sample turned 9 deg by the peak")


def test_k_s_over_k_n_is_a_lever_of_the_parallel_model_only():
    parallel = scene.load(None, ["material.model=parallel"])
    assert calibration.scaled(parallel, mu_s=0.5)["material"]["stiffness_ratio"] == \
        0.5 * parallel["material"]["stiffness_ratio"]
    with pytest.raises(ValueError, match="parallel model only"):
        calibration.scaled(scene.load(None, []), mu_s=0.5)


def test_a_ucs_over_t_beyond_the_model_is_reported_as_not_reached():
    """A model whose UCS / T saturates (as the parallel bond's did, 2.61 -> 3.77 -> 3.74 for
    the concrete of UCS / T 13.3): the target is NOT reached, the closest ensemble named; a
    target within two of its std is reached."""
    ensembles = [((1.0, 1.0, 1.0), {"ucs_over_tensile": {"mean": 2.61, "std": 0.08}}, 1.0),
                 ((0.5, 1.0, 1.0), {"ucs_over_tensile": {"mean": 3.77, "std": 0.10}}, 1.0),
                 ((0.25, 1.8, 1.0), {"ucs_over_tensile": {"mean": 3.74, "std": 0.12}}, 1.0)]
    far = calibration.ratio_reached(ensembles, {"E": 3e10, "ucs": 40e6, "tensile": 3e6})
    assert far == {"target": pytest.approx(13.333333), "closest": 3.77, "closest_std": 0.10,
                   "reached": False}
    near = calibration.ratio_reached(ensembles, {"E": 3e10, "ucs": 3.9e6, "tensile": 1e6})
    assert near["reached"] and near["closest"] == 3.77
    assert not calibration.ratio_reached(ensembles, {"E": 1, "ucs": 4.0, "tensile": 1})["reached"]


@pytest.mark.slow
def test_reach_then_calibrate_on_small_packs(tmp_path):
    """reach on one cell, then calibrate with --reach: the map's files, the calibrated scene
    (k = lambda k0, the limits mu_t and mu_c times the scene's) read back by --config, the
    verdicts of the check run on a fresh pack."""
    bondgran("--quiet", "reach", "--members", 2, *SMALL, "--bonds-per-sphere", 6.21,
             "--limit-ratios", 1, "--out", tmp_path / "reach")
    reach = json.loads((tmp_path / "reach" / "reach.json").read_text())
    (row,) = reach["rows"]
    assert reach["ucs_over_tensile_range"] == [row["ucs_over_tensile_mean"]] * 2
    assert (tmp_path / "reach" / "reach.png").exists()
    out = tmp_path / "cal"
    proc = bondgran("--quiet", "calibrate", "--E", 3.0, "--ucs", 1.0, "--tensile", 0.45,
                    "--nu", 0.3, "--members", 2, "--iterations", 2, *SMALL, "--reach",
                    tmp_path / "reach" / "reach.json", "--out", out)
    assert ("target UCS / T = 2.22; at 6.21 bonds per sphere (the map's nearest to "
            "bond.bonds_per_sphere = 6.21) the model reached") in proc.stdout
    report = json.loads((out / "calibration.json").read_text())
    calibrated = scene.load(out / "calibrated.toml", [])
    lam, mu_t, mu_c = report["lambda"], report["mu_tension"], report["mu_compression"]
    assert calibrated["material"]["k"] == pytest.approx(1000.0 * lam, rel=1e-6)
    assert calibrated["material"]["tension"] == pytest.approx(1e-3 * mu_t, rel=1e-6)
    assert calibrated["material"]["compression"] == pytest.approx(1e-3 * mu_c, rel=1e-6)
    assert calibrated["ucs"]["rate"] == pytest.approx(0.005 * math.sqrt(lam), rel=1e-6)
    assert len(report["search"]) == 2
    assert report["ucs_over_tensile"]["target"] == pytest.approx(1.0 / 0.45)
    assert ("is NOT reached" in proc.stdout) == (not report["ucs_over_tensile"]["reached"])
    # the central model has no lever for nu: it is checked, not searched
    assert report["mu_shear_stiffness"] == 1.0 and "nu" in report["verdicts"]
    assert "(not calibrated: the central model has no lever for nu" in proc.stdout
    assert "calibrate: the chosen ensemble: " in proc.stdout and "; the check run: " in proc.stdout
    e = report["verdicts"]["E"]
    assert e["ensemble_mean"] == pytest.approx(3.0, rel=1e-9)
    # each target's line says MET or NOT MET as its verdict does, with its unit
    for name, verdict in report["verdicts"].items():
        said = "MET" if verdict["target_in_interval"] else "NOT MET"
        unit = "" if name == "nu" else " Pa"
        assert f"calibrate: {name} target {verdict['target']:.4g}{unit}: {said}," in proc.stdout
    assert "calibrate: up to 2 ensembles of 2 packs" in proc.stdout
    assert "--members 2" in (out / "calibrated.toml").read_text().splitlines()[0]
    for verdict in report["verdicts"].values():
        assert verdict["check_run"] > 0
    with pytest.raises(AssertionError, match="either --ucs and --tensile"):
        bondgran("--quiet", "calibrate", "--E", 3.0, "--ucs", 1.0, "--out", out)
