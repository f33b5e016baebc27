"""A cantilever of bonded spheres against beam theory: a straight chain of N + 1 equal touching
spheres, the first clamped (neither moving nor turning), a small transverse force P on the last,
damped to rest. Its tip deflection is the discrete chain's exact answer (the linear system of
the bonds' shear and bending springs, solved here) to the rest's round-off, and Timoshenko's
P L^3 / (3 EI) + P L / (kappa G A) of the equivalent beam (EI = K_b l, kappa G A = K_s l per bond
length l = 2 r) to the order 1 / N^2 of the chain's discreteness."""

import math

import numpy as np
import pytest

from rotating import by_id, system

R = 1.0e-3
N = 10
KN, KS = 1e12, 4e11
A, I = math.pi * R ** 2, math.pi * R ** 4 / 4
KB, KSA = KN * I, KS * A
LEVER = R        # touching spheres: the bond's material point is where they touch
P = 1e-3         # N: a deflection of ~1e-6 of the length (linear)


def discrete_tip_deflection():
    """The chain's exact static deflection: unknowns (y_i, theta_i) of spheres 1..N, each bond
    i-(i+1) with shear u = y_(i+1) - y_i - L (theta_i + theta_(i+1)) and bend theta_(i+1) -
    theta_i, energy K_s u^2 / 2 + K_b bend^2 / 2."""
    size = 2 * (N + 1)
    stiffness = np.zeros((size, size))
    for i in range(N):
        y0, t0, y1, t1 = 2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3
        shear = np.zeros(size)
        shear[[y1, y0, t0, t1]] = [1.0, -1.0, -LEVER, -LEVER]
        bend = np.zeros(size)
        bend[[t1, t0]] = [1.0, -1.0]
        stiffness += KSA * np.outer(shear, shear) + KB * np.outer(bend, bend)
    free = np.arange(2, size)                 # sphere 0 clamped
    load = np.zeros(size)
    load[2 * N] = P
    solution = np.linalg.solve(stiffness[np.ix_(free, free)], load[free])
    return solution[2 * N - 2]


def timoshenko_tip_deflection():
    l = 2 * R
    length = N * l
    return P * length ** 3 / (3 * KB * l) + P * length / (KSA * l)


def test_a_cantilever_of_bonded_spheres_bends_as_its_discrete_beam_and_as_timoshenko_s():
    atoms = [(2 * R * k, 0.0, 0.0, R) for k in range(N + 1)]
    lmp = system(atoms, kn=KN, ks=KS, pair=False, integrate=False, d0=1e-9, dp=1e-9)
    lmp.commands_string(f"""
        group root id 1
        group free subtract all root
        group tip id {N + 1}
        fix move free nve/sphere
        fix load tip addforce 0 {P!r} 0
        fix damp free bondgran/damping 0.7
        compute dt all bondgran/dt
        run 0 post no
        """)
    lmp.command(f"timestep {0.25 * lmp.extract_compute('dt', 0, 0)!r}")
    lmp.command("run 60000")
    tip = by_id(lmp, "x")[N, 1]
    lmp.close()
    exact = discrete_tip_deflection()
    assert tip == pytest.approx(exact, rel=1e-5)
    beam = timoshenko_tip_deflection()
    # 1.7014e-6 m against 1.7056e-6 m (the bending part alone: 1.6977e-6 m)
    assert exact == pytest.approx(beam, rel=0.005)
