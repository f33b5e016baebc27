"""Statistics over ensembles (analyses.statistics): the intervals against hand computations, the
curve bands on a common grid, the paired comparison of variants and the recommendation."""

import math

import numpy as np
import pytest

from bondgran.studies import crush
from bondgran.analyses import statistics


def observation(values, strain=(0.0, 1.0), stress=(0.0, 1.0), seed=0):
    """A synthetic member: the observables `values` (the others 1.0) and straight curves."""
    strain = np.array(strain, dtype=float)
    curve = np.array(stress, dtype=float)
    return {"values": {**{name: 1.0 for name in {**crush.OBSERVABLES, **crush.ENERGY}},
                       **values},
            "curves": {"strain": strain, "stress_pa": curve, "intact_fraction": curve,
                       "fragments_strain": strain, "fragments": curve},
            "wall_s": 1.0, "seed": seed, "group": 0, "setup_s": 0.0}


def test_statistics_match_hand_computation():
    s = statistics.statistics([1.0, 2.0, None, 3.0, 4.0])        # None: no value, left out
    std = math.sqrt(5 / 3)                                     # sum of squares 5, n - 1 = 3
    t = 3.182446305284263                                      # t(0.975, 3 degrees)
    assert s["n"] == 4 and s["mean"] == pytest.approx(2.5, rel=1e-15)
    assert s["std"] == pytest.approx(std, rel=1e-14)
    assert s["t"] == pytest.approx(t, rel=1e-12)
    assert s["ci"] == pytest.approx([2.5 - t * std / 2, 2.5 + t * std / 2], rel=1e-12)
    assert s["pi"] == pytest.approx([2.5 - t * std * math.sqrt(1.25),
                                     2.5 + t * std * math.sqrt(1.25)], rel=1e-12)
    one = statistics.statistics([7.0])
    assert one["mean"] == 7.0 and one["std"] is None and one["ci"] is None


def test_curve_bands_interpolate_members_onto_the_common_grid():
    a = observation({}, strain=(0.0, 0.5, 1.0), stress=(0.0, 1.0, 2.0))      # stress = 2 e
    b = observation({}, strain=(0.0, 0.8), stress=(0.0, 0.8))                # stress = e
    grid = statistics.strain_grid([a, b], points=5)
    assert grid[-1] == 0.8                     # the smaller final strain: both defined
    band = statistics.curve_bands([a, b], grid)["stress_pa"]
    np.testing.assert_allclose(band["mean"], 1.5 * grid, rtol=1e-14)
    np.testing.assert_allclose(band["std"], np.sqrt(0.5) * grid, rtol=1e-14)


def test_compare_gives_paired_errors_in_reference_sigma_and_the_recommendation():
    peaks = [1.0, 2.0, 3.0]                                    # reference: std 1
    ref = [observation({"peak_stress_pa": p}) for p in peaks]
    near = [observation({"peak_stress_pa": p + d}) for p, d in zip(peaks, (0.04, 0.05, 0.06))]
    far = [observation({"peak_stress_pa": p + 0.5}) for p in peaks]
    out = statistics.compare({"fine": ref, "near": near, "far": far}, "fine",
                             gate=tuple(crush.OBSERVABLES))
    e = out["variants"]["near"]["observables"]["peak_stress_pa"]
    assert e["error_sigma"] == pytest.approx(0.05, rel=1e-12)
    assert e["error_se_sigma"] == pytest.approx(0.01 / math.sqrt(3), rel=1e-9)
    assert out["variants"]["far"]["observables"]["peak_stress_pa"]["error_sigma"] == \
        pytest.approx(0.5)
    # every other observable is 1.0 in every member: std 0, identical -> error 0
    assert out["variants"]["far"]["observables"]["fragments_final"]["error_sigma"] == 0.0
    assert [out["variants"][k]["within_gate"] for k in ("fine", "near", "far")] == \
        [True, True, False]
    sweep = {"fine": 1, "near": 2, "far": 4}
    assert crush.recommend(out, {k: k for k in sweep}, sweep.get) == "near"
