"""bond_style bondgran/parallel, the second model's bond, at two spheres: its forces and torques
are its energy's derivatives and conserve momentum and angular momentum; a rigid motion loads it
with nothing (objective); at small deformations it is the parallel bond's beam (normal, shear,
bending and twisting springs K_n = k_n A, K_s = k_s A, K_b = k_n I, K_t = k_s J); its energy
is conserved without damping."""

import math

import numpy as np
import pytest

from bondgran.formats import datafile
from rotating import evaluate, place, qmul, quat, rotate, system

R = 1.0e-3
GAP = 0.1e-3
L0 = 2 * R + GAP
KN, KS = 1e12, 4e11
A, I = math.pi * R ** 2, math.pi * R ** 4 / 4
J = 2 * I
LEVER = R + GAP / 2          # from each centre to the bond's material point


def dimer(r2=R, **kw):
    return system([(0.0, 0.0, 0.0, R), (R + r2 + GAP, 0.0, 0.0, r2)], kn=KN, ks=KS, pair=False,
                  **kw)


@pytest.mark.parametrize("newton", ["on", "off"])
def test_forces_and_torques_are_the_energys_derivatives(newton):
    """A general deformation (stretch, shear, both spheres turned, unequal radii): each force
    and torque component equals minus the central difference of the energy (positions by 1e-10
    m, turns by 1e-7 rad), and the two forces and torques balance momentum and angular
    momentum to round-off."""
    r2 = 1.5e-3
    lmp = dimer(r2=r2, newton=newton)
    x2 = np.array([R + r2 + GAP + 2e-6, 3e-6, -1e-6])
    q1, q2 = quat([0.3, 1, 0.2], 2e-3), quat([1, -0.5, 2], 3e-3)

    def energy(x=x2, qa=q1, qb=q2):
        place(lmp, 2, x=x, q=qb)
        place(lmp, 1, q=qa)
        return evaluate(lmp)

    _, f, t = energy()
    assert np.abs(f[0] + f[1]).max() <= 1e-14 * np.abs(f).max()
    lever_arm = np.cross([[0, 0, 0], x2], f).sum(axis=0)
    assert np.abs(t.sum(axis=0) + lever_arm).max() <= 1e-12 * np.abs(t).max()
    h, turn = 1e-10, 1e-7
    for k in range(3):
        step = np.eye(3)[k]
        de = energy(x=x2 + h * step)[0] - energy(x=x2 - h * step)[0]
        assert -de / (2 * h) == pytest.approx(f[1, k], rel=2e-6, abs=1e-8 * np.abs(f).max())
        for atom, (qa, qb) in ((0, (qmul(quat(step, turn), q1), q2)),
                               (1, (q1, qmul(quat(step, turn), q2)))):
            back = (qmul(quat(step, -turn), q1), q2) if atom == 0 else \
                (q1, qmul(quat(step, -turn), q2))
            de = energy(qa=qa, qb=qb)[0] - energy(qa=back[0], qb=back[1])[0]
            assert -de / (2 * turn) == pytest.approx(t[atom, k], rel=2e-6,
                                                     abs=1e-8 * np.abs(t).max())
    lmp.close()


@pytest.mark.parametrize("angle", [1e-3, 0.3, 2.0, 3.0])
def test_a_rigid_motion_of_a_bonded_pair_loads_it_with_nothing(angle):
    """Both spheres turned by one rotation, their centres carried round with it and shifted:
    the forces stay at the round-off of the positions (K_n x 1e-16 l0), the energy at zero. A
    force of the bond at a strain of 1e-4 is 8 orders larger."""
    lmp = dimer()
    q = quat([0.2, -1.0, 0.7], angle)
    shift = np.array([1e-3, -2e-3, 5e-4])
    place(lmp, 1, x=shift, q=q)
    place(lmp, 2, x=shift + rotate(q, [L0, 0, 0]), q=q)
    energy, f, t = evaluate(lmp)
    typical = KN * A * 1e-4 * L0
    assert abs(energy) < 1e-28
    assert np.abs(f).max() < 1e-11 * typical
    assert np.abs(t).max() < 1e-11 * typical * R
    lmp.close()


def test_a_stretch_gives_the_normal_spring():
    lmp = dimer()
    place(lmp, 2, x=[L0 + 1e-7, 0, 0])
    energy, f, t = evaluate(lmp)
    assert f[1, 0] == pytest.approx(-KN * A * 1e-7, rel=1e-9)
    assert np.abs(f[:, 1:]).max() == 0 and np.abs(t).max() == 0
    assert energy == pytest.approx(0.5 * KN * A * 1e-14, rel=1e-8)
    lmp.close()


def test_a_sideways_shift_gives_the_shear_spring_at_the_material_points():
    """b shifted by d across the bond: the shear displacement is l0 d / l, the force on b -K_s
    of it (to the order d / l0), each sphere's torque K_s L d."""
    d = 1e-9
    lmp = dimer()
    place(lmp, 2, x=[L0, d, 0])
    _, f, t = evaluate(lmp)
    assert f[1, 1] == pytest.approx(-KS * A * d, rel=1e-6)
    np.testing.assert_allclose(t[:, 2], [KS * A * LEVER * d] * 2, rtol=1e-6)
    lmp.close()


def test_opposite_turns_give_the_bending_spring():
    """a turned by -theta/2 and b by +theta/2 about an axis across the bond: no shear (the
    material points stay on the axis), a bending moment K_b theta exactly, no force."""
    theta = 1e-4
    lmp = dimer()
    place(lmp, 1, q=quat([0, 0, 1], -theta / 2))
    place(lmp, 2, q=quat([0, 0, 1], theta / 2))
    energy, f, t = evaluate(lmp)
    assert np.abs(f).max() < 1e-12 * KN * I * theta / L0
    assert t[1, 2] == pytest.approx(-KN * I * theta, rel=1e-12)
    assert t[0, 2] == pytest.approx(KN * I * theta, rel=1e-12)
    assert energy == pytest.approx(0.5 * KN * I * theta ** 2, rel=1e-10)
    lmp.close()


def test_a_turn_about_the_bond_gives_the_twisting_spring():
    theta = 1e-4
    lmp = dimer()
    place(lmp, 2, q=quat([1, 0, 0], theta))
    energy, f, t = evaluate(lmp)
    assert np.abs(f).max() < 1e-12 * KS * J * theta / L0
    assert t[1, 0] == pytest.approx(-KS * J * theta, rel=1e-12)
    assert t[0, 0] == pytest.approx(KS * J * theta, rel=1e-12)
    assert energy == pytest.approx(0.5 * KS * J * theta ** 2, rel=1e-10)
    lmp.close()


def test_the_energy_of_a_free_bonded_pair_is_conserved_without_damping(tmp_path):
    """Both spheres thrown and spun, 10^5 steps at 0.25 of the critical time step estimate: the
    mean total energy (kinetic, rotational and the bond's) over the last tenth of the run
    differs from its mean over the first tenth by less than 1e-4 of the mean stored energy."""
    lmp = dimer(r2=1.5e-3)
    lmp.commands_string("""
        set atom 2 vx 0.01 vy 0.02 vz -0.01
        set atom 1 omega 10 -5 3
        set atom 2 omega -4 8 1
        compute ke all ke
        compute erot all erotate/sphere
        compute dt all bondgran/dt
        variable total equal c_pe+c_ke+c_erot
        variable stored equal c_pe
        run 0 post no
        """)
    lmp.command(f"timestep {0.25 * lmp.extract_compute('dt', 0, 0)!r}")
    lmp.command(f"fix ledger all print 10 '$(v_total:%.17g) $(v_stored:%.17g)' screen no "
                f"file {tmp_path / 'ledger.txt'}")
    lmp.command("run 100000")
    lmp.close()
    total, stored = np.loadtxt(tmp_path / "ledger.txt", comments="#").T
    tenth = len(total) // 10
    drift = abs(total[-tenth:].mean() - total[:tenth].mean())
    assert drift < 1e-4 * stored.mean()


def test_the_python_reader_takes_the_orientations_of_a_data_file(tmp_path):
    """bondgran/write_data of a turned bonded pair writes its orientations (section Bond
    Orientations, 17 digits); formats.datafile reads them with the rest of the file."""
    lmp = system([(0.0, 0.0, 0.0, 1e-3), (2e-3, 0.0, 0.0, 1e-3)])
    q = quat([1.0, 2.0, 3.0], 0.3)
    place(lmp, 2, q=q)
    path = tmp_path / "turned.data"
    lmp.command(f"bondgran/write_data {path}")
    lmp.close()
    data = datafile.read(path)
    assert data.orientations.shape == (2, 4) and len(data.bonds) == 1
    np.testing.assert_array_equal(data.orientations[0], [1.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(data.orientations[1], q, rtol=0, atol=1e-16)
    assert datafile.read(path, sections=("Atoms",)).orientations is None
