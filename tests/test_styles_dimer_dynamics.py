"""Undamped bonded dimer: period, energy; single() against compute()."""

import math

import numpy as np
import pytest

from spheres import by_id, forces, move, sphere_mass, system

K = 1000.0
R1, R2 = 1.0e-3, 1.6e-3
L0 = R1 + R2 + 0.1e-3


def test_dimer_period_and_energy(tmp_path, monkeypatch):
    """Period 2*pi*sqrt(mu/(k*A)) within 0.1 %; total energy bounded, no drift."""
    monkeypatch.chdir(tmp_path)
    mu = sphere_mass(R1) * sphere_mass(R2) / (sphere_mass(R1) + sphere_mass(R2))
    ka = K * math.pi * min(R1, R2) ** 2
    period = 2 * math.pi * math.sqrt(mu / ka)
    dt = period / 400
    steps = int(round(10 * period / dt))
    lmp = system([(0.0, 0.0, 0.0, R1), (L0, 0.0, 0.0, R2)])
    forces(lmp)
    move(lmp, 2, x=L0 + 0.3e-3)          # released from rest, stretched by 0.3 mm
    lmp.commands_string(f"""
        fix move all nve
        timestep {dt!r}
        variable stretch equal x[2]-x[1]-{L0!r}
        variable etot equal ke+pe
        fix record all print 1 "$(step) ${{stretch}} ${{etot}}" file dimer.txt screen no
        thermo_modify norm no
        run {steps}
        """)
    lmp.close()
    step, stretch, energy = np.loadtxt("dimer.txt", unpack=True)
    t = step * dt
    # the period from successive maxima of the stretch, located by a parabola through 3 points
    i = np.where((stretch[1:-1] > stretch[:-2]) & (stretch[1:-1] >= stretch[2:]))[0] + 1
    a, b, c = stretch[i - 1], stretch[i], stretch[i + 1]
    t_max = t[i] + 0.5 * dt * (a - c) / (a - 2 * b + c)
    measured = np.mean(np.diff(t_max))
    assert len(t_max) >= 9
    assert measured == pytest.approx(period, rel=1e-3)
    e0 = 0.5 * ka * (0.3e-3) ** 2
    assert energy[0] == pytest.approx(e0, rel=1e-12)
    # velocity Verlet: bounded fluctuation of order (omega dt)^2, no secular drift
    assert np.max(np.abs(energy - e0)) / e0 < 2e-4
    first, last = energy[: steps // 10], energy[-(steps // 10):]
    assert abs(last.mean() - first.mean()) / e0 < 1e-6


def test_single_matches_compute(tmp_path, monkeypatch):
    """compute bond/local and pair/local use single(); they must agree with compute()."""
    monkeypatch.chdir(tmp_path)
    atoms = [(0.0, 0.0, 0.0, R1), (L0, 0.0, 0.0, R2),                       # bonded
             (0.0, 0.01, 0.0, R1), (R1 + R2 + 1e-3, 0.01, 0.0, R2)]          # not bonded
    lmp = system(atoms, d0=0.15e-3)
    forces(lmp)
    move(lmp, 2, x=L0 + 0.25e-3, y=0.1e-3)
    move(lmp, 4, x=R1 + R2 - 0.2e-3)           # an unbonded contact
    lmp.commands_string("""
        compute b all bond/local dist engpot force
        compute p all pair/local dist eng force
        compute eb all reduce sum c_b[2]
        compute ep all reduce sum c_p[2]
        thermo_style custom step c_eb c_ep ebond evdwl
        run 0 post no
        """)
    f = by_id(lmp, "f")
    bond = lmp.numpy.extract_compute("b", 2, 2)       # local arrays, one row per bond / pair
    pair = lmp.numpy.extract_compute("p", 2, 2)
    assert bond.shape == (1, 3) and pair.shape[1] == 3
    bond = bond[0]
    # bond/local force = -dU/dr, i.e. attractive (negative) when stretched
    assert bond[2] == pytest.approx(-np.linalg.norm(f[0]), rel=1e-12)
    assert bond[1] == pytest.approx(lmp.get_thermo("ebond"), rel=1e-12)
    contact = pair[np.argmin(np.abs(pair[:, 0] - (R1 + R2 - 0.2e-3)))]
    assert contact[2] == pytest.approx(np.linalg.norm(f[2]), rel=1e-12)
    assert contact[2] == pytest.approx(K * math.pi * R1**2 * 0.2e-3, rel=1e-12)
    assert lmp.get_thermo("evdwl") == pytest.approx(contact[1], rel=1e-12)
    lmp.close()
