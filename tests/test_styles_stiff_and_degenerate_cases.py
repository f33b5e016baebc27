"""Stiff and extreme cases: each ends in a clear error or a stable run, never a crash, a hang
or a silent NaN."""

import math

import numpy as np
import pytest

from bondgran.studies.dimer import dimer_omega, run_dimer
from lmpscripts import create, fails_with, preamble, run, runs_ok, styles, two_spheres


def dimer_case(tmp_path, steps_per_period=40, periods=5, **dimer):
    """Runs inputs/dimer.in; returns (table, omega) after checking it ran."""
    case = {"r1": 1e-3, "r2": 1e-3, "gap": 1e-4, "k": 1000.0, "s0": 2e-4, **dimer}
    omega = dimer_omega(**case)
    dt = 2 * math.pi / omega / steps_per_period
    table, _, proc = run_dimer(tmp_path, dt, steps_per_period * periods, dimer=case)
    assert proc.returncode == 0, proc.stdout[-2000:]
    return table, omega, dt


@pytest.mark.parametrize("k", [1e6, 1e9])
def test_stiff_bond_with_matching_dt_is_stable_and_accurate(tmp_path, k):
    table, omega, dt = dimer_case(tmp_path, k=k, s0=1e-6, gap=1e-6)
    exact = 1e-6 * np.cos(omega * table["step"] * dt)
    assert np.all(np.isfinite(table["stretch"]))
    assert np.max(np.abs(table["stretch"] - exact)) < 0.05 * 1e-6       # 40 steps a period
    e0 = table["energy"][0]
    assert np.max(np.abs(table["energy"] - e0)) / e0 < 0.01


def test_stiff_bond_with_the_default_dt_is_refused(tmp_path):
    script = two_spheres() + styles(k=1e9) + create() + run(dt=1e-3)
    error = fails_with(tmp_path, script, "exceeds 0.5 x the critical time step")
    assert "dt/safety none" in error


def test_radius_ratio_1_to_100(tmp_path):
    """A 0.1 mm sphere bonded to a 10 mm one: A = pi*(0.1 mm)^2, mu ~ the small mass."""
    table, omega, dt = dimer_case(tmp_path, r1=1e-4, r2=1e-2, gap=1e-5, s0=1e-6,
                                  steps_per_period=100)
    exact = 1e-6 * np.cos(omega * table["step"] * dt)
    assert np.max(np.abs(table["stretch"] - exact)) < 0.01 * 1e-6


def test_coincident_centres_stop_the_run(tmp_path):
    script = two_spheres(x2=0) + styles() + run()
    fails_with(tmp_path, script, "atoms 1 2 have coincident centres")


def test_a_sphere_leaving_the_box_stops_the_run(tmp_path):
    script = two_spheres() + styles() + create() + \
        "velocity all set 0 0 0\nset atom 2 vx 50.0\n" + run(steps=100)
    fails_with(tmp_path, script, "Lost atoms")


@pytest.mark.slow
@pytest.mark.parametrize("setting, message", [
    ("set atom 2 diameter 0.0", "atom 2 has radius 0"),
    ("set atom 2 diameter 0.2", "atom 2 has diameter 0.2, larger than the box (0.1 along x)"),
    ("set atom 2 density 0.0", "Invalid density in set command"),      # LAMMPS refuses it
    ("set atom 2 mass 0.0", "Invalid mass in set command"),
])
def test_zero_radius_or_mass_or_a_sphere_larger_than_the_box(tmp_path, setting, message):
    fails_with(tmp_path, two_spheres() + setting + "\n" + styles() + create() + run(), message)


@pytest.mark.slow
@pytest.mark.parametrize("field, value, message", [      # LAMMPS's own number parser
    (2, "nan", "Expected floating point parameter instead of 'nan'"),    # position
    (5, "inf", "Expected floating point parameter instead of 'inf'"),    # diameter
    (6, "nan", "Expected floating point parameter instead of 'nan'"),    # density
    (5, "-0.002", "atom 1 has radius -0.001; radii must be finite and > 0"),
    (6, "0", "Invalid density"),
])
def test_nan_or_inf_in_a_data_file(tmp_path, field, value, message):
    text = ("LAMMPS data file\n\n2 atoms\n1 atom types\n\n-0.05 0.05 xlo xhi\n"
            "-0.05 0.05 ylo yhi\n-0.05 0.05 zlo zhi\n\nMasses\n\n1 1.0\n\nAtoms # hybrid\n\n")
    rows = [["1", "1", "0.0", "0.0", "0.0", "0.002", "1000", "0"],
            ["2", "1", "0.0021", "0.0", "0.0", "0.002", "1000", "0"]]
    rows[0][field] = value
    (tmp_path / "bad.data").write_text(text + "\n".join(" ".join(r) for r in rows) + "\n")
    script = (preamble() + "read_data bad.data extra/bond/types 1 extra/bond/per/atom 4 "
              "extra/special/per/atom 4\n") + styles() + create() + run()
    fails_with(tmp_path, script, message)


def test_empty_group(tmp_path):
    """A platen on an empty group exerts nothing; bonding an empty group makes no bonds."""
    script = two_spheres() + styles() + "group nobody empty\n" + create(group="nobody") + \
        "fix w nobody wall/bondgran 1000 zlo -0.0005 0 0\n" + \
        "thermo_style custom step f_w[1] bonds\n" + run()
    out = runs_ok(tmp_path, script)
    assert "bondgran/create: 0 bonds among 0 atoms" in out
    last = [line.split() for line in out.splitlines() if line.strip().startswith("10 ")][-1]
    assert float(last[1]) == 0.0 and int(last[2]) == 0


def test_bonding_a_box_without_atoms(tmp_path):
    """No atoms at all: 0 bonds, not a message about the neighbour skin."""
    script = preamble() + """
region box block -0.05 0.05 -0.05 0.05 -0.05 0.05
create_box 1 box bond/types 1 extra/bond/per/atom 4 extra/special/per/atom 4
""" + styles() + create() + run()
    out = runs_ok(tmp_path, script)
    assert "bondgran/create: 0 bonds among 0 atoms" in out


def test_platen_passing_through_the_whole_pack(tmp_path):
    """A bottom platen driven at 0.1 m/s into a bonded 5x5x5 cluster: sphere centres pass its
    plane (the soft platen lets them), bonds break, the platen sweeps every sphere ahead of it,
    and every value stays finite."""
    script = preamble("m m m") + """
region box block -0.02 0.02 -0.02 0.02 -0.02 0.02
create_box 1 box bond/types 1 extra/bond/per/atom 12 extra/special/per/atom 12
lattice sc 0.0031
region cluster block -2.4 2.4 -2.4 2.4 -2.4 2.4
create_atoms 1 region cluster
set group all diameter 0.003 density 1000
""" + styles(ghost=0.008) + create(dp=0) + """
fix move all nve
fix platen all wall/bondgran 1000 zlo -0.009 0.1 0
timestep 1e-3
variable zmin equal bound(all,zmin)
thermo_style custom step f_platen[1] f_platen[2] f_platen[4] bonds ke v_zmin
thermo_modify format float %.6g
thermo 50
run 400
"""
    out = runs_ok(tmp_path, script)
    rows = [line.split() for line in out.splitlines()
            if line.strip() and line.split()[0] in {str(s) for s in range(0, 401, 50)}]
    values = np.array(rows[-9:], dtype=float)    # step F z_platen behind bonds ke zmin
    assert np.all(np.isfinite(values))
    assert np.max(values[:, 3]) > 50                      # many centres behind the plane
    assert values[-1, 4] < values[0, 4]                   # bonds broke
    final = values[-1]
    assert final[2] == pytest.approx(-0.009 + 0.4 * 0.1, rel=1e-9)    # platen at z = 3.1 cm
    assert final[3] == 0 and final[1] == 0 and final[6] > final[2]   # all swept ahead
