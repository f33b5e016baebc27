"""Convergence order of velocity Verlet with the bondgran styles, the stability limit of the
time step and the energy ledger."""

import pytest

from bondgran.studies import accuracy, dimer, stability


@pytest.mark.slow
def test_dimer_converges_with_order_two(tmp_path):
    rows = dimer.dimer_ladder(tmp_path, periods=3, per_period=(25, 50, 100))
    for order in accuracy.orders(rows, "error_position_max"):
        assert order == pytest.approx(2.0, abs=0.05)
    for order in accuracy.orders(rows, "error_energy"):
        assert order == pytest.approx(2.0, abs=0.05)


def test_dimer_stable_just_below_the_limit_and_unstable_just_above(tmp_path):
    rows, dt_crit = stability.dimer_runs(tmp_path, fractions=(0.98, 1.02), steps=400)
    below, above = rows
    assert below["outcome"] == "stable"
    # released from rest, velocity Verlet gives x_n = s0 cos(n theta): never beyond s0
    assert below["max_stretch_over_s0"] <= 1.0 + 1e-9
    assert above["outcome"].startswith("unstable")
    assert dt_crit == pytest.approx(2 / dimer.dimer_omega(**dimer.DIMER), rel=1e-15)


def test_the_setup_estimate_of_the_dimer_is_its_exact_limit(tmp_path):
    """fix bondgran/bonds reports 2/omega for an equal-mass dimer (Gershgorin is exact)."""
    equal = dict(dimer.DIMER, r2=dimer.DIMER["r1"])
    table, _, proc = dimer.run_dimer(tmp_path, 1e-3, 1, dimer=equal)
    line = next(l for l in proc.stdout.splitlines() if "critical time step estimate" in l)
    estimate = float(line.split("estimate")[1].split()[0])
    assert estimate == pytest.approx(2 / dimer.dimer_omega(**equal), rel=1e-5)
