"""The second model's frictional contacts and platens (pair_style bondgran/friction, fix
wall/bondgran friction): the tangential spring sticks, then slips at mu F_n, gives the spheres
the torque of its force at the contact point, and keeps its displacement across list builds,
ranks and a restart in the middle of a slip; a broken bond leaves such a contact."""

import math

import numpy as np
import pytest

from bondgran.engine import PREAMBLE, new_lammps
from lmpscripts import runs_ok
from rotating import by_id, evaluate, system

R = 1.0e-3
OVERLAP = 1e-5
KC, KT, MU = 1e12, 5e11, 0.5
AREA = math.pi * R ** 2
FN = KC * AREA * OVERLAP
V, DT = 0.01, 1e-7                   # the sliding speed and the time step
STICK = MU * FN / (KT * AREA * V * DT)    # steps until the spring reaches mu F_n


def sliding(newton="on", steps=0):
    """Two overlapping spheres, a held, b slid along y at V by fix move."""
    lmp = system([(0.0, 0.0, 0.0, R), (2 * R - OVERLAP, 0.0, 0.0, R)], bond=False, kc=KC, kt=KT,
                 mu=MU, newton=newton, integrate=False)
    lmp.commands_string(f"""
        group b id 2
        fix slide b move linear 0 {V} 0
        timestep {DT!r}
        """)
    if steps:
        lmp.command(f"run {steps}")
    return lmp


@pytest.mark.parametrize("newton", ["on", "off"])
def test_the_tangential_spring_sticks_then_slips_at_mu_times_the_normal_force(newton):
    """Before STICK steps the tangential force is k_t A V t; after it, mu F_n (the normal force
    grows by b's sideways drift: F_n along the centre line, F_t across it)."""
    lmp = sliding(newton)
    for steps in (int(STICK * 0.4), int(STICK * 0.9), int(STICK * 1.5)):
        lmp.command(f"run {steps} post no")
        n = lmp.extract_global("ntimestep")
        x = by_id(lmp, "x")
        d = x[1] - x[0]
        normal = d / np.linalg.norm(d)
        _, f, t = evaluate(lmp)
        tangential = f[1] - np.dot(f[1], normal) * normal
        fn = np.dot(f[1], normal)
        expected = min(KT * AREA * V * DT * n, MU * fn)
        assert np.linalg.norm(tangential) == pytest.approx(expected, rel=1e-4)
        assert tangential[1] < 0                      # against the sliding
        # torque of the tangential force at the contact point (r - overlap/2 from each centre)
        lever = R - 0.5 * (2 * R - np.linalg.norm(d))
        np.testing.assert_allclose(t[1], np.cross(-lever * normal, tangential), rtol=1e-8,
                                   atol=1e-12 * lever * np.abs(f).max())
        np.testing.assert_allclose(t[0], t[1], rtol=1e-12, atol=1e-20)
    lmp.close()


def test_a_slip_dissipates_the_spring_energy_it_lets_go():
    """Past the slip the spring stays at mu F_n / (k_t A): every further increment is
    dissipated, k_t A |xi| V dt a step (fix BONDGRAN/HISTORY's scalar)."""
    lmp = sliding(steps=int(STICK * 2))
    lmp.command("run 0 post no")
    slip = lmp.extract_fix("bondgran_history", 0, 0)
    spring = MU * FN / (KT * AREA)
    slipping_steps = int(STICK * 2) - math.ceil(STICK)
    assert slip == pytest.approx(KT * AREA * spring * V * DT * slipping_steps, rel=2e-2)
    lmp.close()


SLIDE_SCRIPT = PREAMBLE.replace("atom_style", "comm_modify vel yes\natom_style") + """
region box block -0.01 0.01 -0.01 0.01 -0.01 0.01
create_box 1 box bond/types 1 extra/bond/per/atom 4 extra/special/per/atom 4
create_atoms 1 single 0 0 0
create_atoms 1 single {x2!r} 0 0
set group all diameter 0.002 density 2650
mass * 1.0
pair_style bondgran/friction
pair_coeff * * {kc} {kt} {mu}
neighbor 1e-4 bin
neigh_modify every 1 delay 0 check yes
group a id 1
group b id 2
fix hold a setforce 0 0 0
fix slide b move linear 0 {v} 0
timestep {dt!r}
"""


def restart_continues(tmp_path, base, first, resumed_setup):
    """`base` run `first` steps, a restart file written, then 200 steps on; the same 200 steps
    from the file with `resumed_setup` (the styles and fixes the file does not hold): the
    frames after the first (each run's set-up, the resumed one's from the file's state) equal
    to the last bit, forces and torques."""
    dump = ("compute t all property/atom tqx tqy tqz\n"
            "dump out all custom 1 {name} id fx fy fz c_t[1] c_t[2] c_t[3]\n"
            "dump_modify out format float %.17g\n")
    runs_ok(tmp_path, "boundary f f f\n" + base + f"run {first}\nwrite_restart mid.restart\n" +
            dump.format(name="through.dump") + "run 200\n")
    runs_ok(tmp_path, "boundary f f f\ncomm_modify vel yes\nread_restart mid.restart\n"
            + resumed_setup + "neighbor 1e-4 bin\nneigh_modify every 1 delay 0 check yes\n"
            f"timestep {DT!r}\n" + dump.format(name="resumed.dump") + "run 200\n")
    through = (tmp_path / "through.dump").read_text().split("ITEM: TIMESTEP")
    resumed = (tmp_path / "resumed.dump").read_text().split("ITEM: TIMESTEP")
    assert len(through) == len(resumed) == 202
    assert through[2:] == resumed[2:]


def test_a_restart_in_the_middle_of_a_slip_continues_bit_for_bit(tmp_path):
    """Slipping at the restart step: the run resumed from the file gives the same forces and
    torques, to the last bit, as the one that went on (the file holds the spring of its step;
    the resumed set-up recomputes that step's forces without moving the spring)."""
    restart_continues(tmp_path, SLIDE_SCRIPT.format(x2=2 * R - OVERLAP, kc=KC, kt=KT, mu=MU,
                                                    v=V, dt=DT), int(STICK * 1.3),
                      f"pair_style bondgran/friction\npair_coeff * * {KC} {KT} {MU}\n"
                      f"fix hold a setforce 0 0 0\nfix slide b move linear 0 {V} 0\n")


def test_a_broken_bond_leaves_a_frictional_contact():
    """A bonded pair squeezed past its compression strength and then slid: the contact takes the
    pair from the break on, and its tangential spring grows from zero."""
    lmp = system([(0.0, 0.0, 0.0, R), (2 * R, 0.0, 0.0, R)], bond_extra="compression 1e6",
                 kc=KC, kt=KT, mu=MU, integrate=False, d0=1e-5)
    assert int(lmp.get_thermo("bonds")) == 1
    lmp.commands_string(f"""
        set atom 2 x {2 * R - OVERLAP!r}
        group b id 2
        fix slide b move linear 0 {V} 0
        timestep {DT!r}
        run 100
        """)
    assert int(lmp.get_thermo("bonds")) == 0
    _, f, _ = evaluate(lmp)
    assert f[1, 1] == pytest.approx(-KT * AREA * V * DT * 100, rel=2e-2)
    lmp.close()


def test_a_contact_a_bond_leaves_is_free_of_stress_where_the_bond_was_made(tmp_path):
    """A pair bonded overlapping by REST and broken by a push of OVERLAP more: its contact
    pushes by K_c A OVERLAP (the overlap beyond the bonding configuration's), not by K_c A
    (REST + OVERLAP), in the break's evaluation, after list builds and after a restart."""
    rest = 4 * OVERLAP
    lmp = system([(0.0, 0.0, 0.0, R), (2 * R - rest, 0.0, 0.0, R)], bond_extra="compression 1e6",
                 kc=KC, kt=KT, mu=MU, integrate=False, d0=1e-5)
    assert int(lmp.get_thermo("bonds")) == 1
    lmp.command(f"set atom 2 x {2 * R - rest - OVERLAP!r}")
    expected = KC * AREA * OVERLAP
    for _ in range(3):                     # the break's evaluation, then two list builds
        _, f, _ = evaluate(lmp)
        assert int(lmp.get_thermo("bonds")) == 0
        assert f[1, 0] == pytest.approx(expected, rel=1e-6)
    lmp.command(f"write_restart {tmp_path / 'broken.restart'}")
    lmp.close()
    again = new_lammps(screen=False)
    again.commands_string(f"""
        read_restart {tmp_path / 'broken.restart'}
        comm_modify vel yes
        pair_style bondgran/friction
        pair_coeff * * {KC!r} {KT!r} {MU!r}
        compute pe all pe
        """)
    _, f, _ = evaluate(again)
    assert f[1, 0] == pytest.approx(expected, rel=1e-6)
    again.close()


def test_a_frictional_platen_sticks_then_slips_and_turns_the_sphere():
    """A sphere pressed into a platen (overlap 1e-5 m) and slid along it: the platen's
    tangential force grows as k_t A V t, then stays at mu F_n, with its torque about the
    sphere's centre."""
    lmp = system([(0.0, 0.0, R - OVERLAP, R)], bond=False, pair=False, integrate=False)
    lmp.commands_string(f"""
        fix platen all wall/bondgran {KC} friction {MU} {KT} zlo 0.0 0 0
        fix slide all move linear {V} 0 0
        timestep {DT!r}
        """)
    for steps in (int(STICK * 0.5), int(STICK * 1.5)):
        lmp.command(f"run {steps} post no")
        n = lmp.extract_global("ntimestep")
        _, f, t = evaluate(lmp)
        assert f[0, 2] == pytest.approx(FN, rel=1e-12)
        assert -f[0, 0] == pytest.approx(min(KT * AREA * V * DT * n, MU * FN), rel=1e-6)
        # the friction at the bottom spins the sphere up toward rolling (+y for motion along +x)
        assert t[0, 1] == pytest.approx(-f[0, 0] * (R - OVERLAP / 2), rel=1e-9)
    lmp.close()


@pytest.mark.parametrize("where", ["contact", "platen"])
def test_friction_without_a_coefficient_dissipates_nothing(where):
    """At mu = 0 a sliding surface carries no tangential force, so no work is lost to slip: the
    slip energy stays 0 over the contact's and the platen's sliding (the spring is let go every
    step: a count of the energy it lets go, not of the work, would grow by k_t A (V dt)^2 / 2 a
    step)."""
    if where == "contact":
        lmp = system([(0.0, 0.0, 0.0, R), (2 * R - OVERLAP, 0.0, 0.0, R)], bond=False, kc=KC,
                     kt=KT, mu=0.0, integrate=False)
        lmp.commands_string(f"group b id 2\nfix slide b move linear 0 {V} 0\ntimestep {DT!r}")
        slip = lambda: lmp.extract_fix("bondgran_history", 0, 0)       # noqa: E731
    else:
        lmp = system([(0.0, 0.0, R - OVERLAP, R)], bond=False, pair=False, integrate=False)
        lmp.commands_string(f"fix platen all wall/bondgran {KC} friction 0 {KT} zlo 0.0 0 0\n"
                            f"fix slide all move linear {V} 0 0\ntimestep {DT!r}")
        slip = lambda: lmp.extract_fix("platen", 0, 1, 5)               # noqa: E731 (2n+4)
    lmp.command(f"run {int(STICK)} post no")
    assert slip() == 0.0
    _, f, t = evaluate(lmp)
    x = by_id(lmp, "x")
    normal = (x[-1] - x[0]) / np.linalg.norm(x[-1] - x[0]) if where == "contact" else [0, 0, 1]
    assert np.linalg.norm(f[-1] - np.dot(f[-1], normal) * np.asarray(normal)) < 1e-12 * FN
    assert np.abs(t).max() == 0.0
    lmp.close()


MUR, W = 0.1, 2.0                     # the rolling coefficient and b's spin [rad/s]
REFF = R / 2                          # R* of two equal spheres
KR = KT * AREA * REFF ** 2            # the rolling spring
ROLL_STICK = MUR * REFF * FN / (KR * W * DT)      # steps until the moment reaches mu_r R* F_n


def spinning(rolling=MUR, mu=0.0, together=False):
    """Two overlapping spheres, held in place (no integration); b spins about y at W (and a too
    with `together`): without friction (mu = 0) only the rolling spring gives a moment."""
    lmp = system([(0.0, 0.0, 0.0, R), (2 * R - OVERLAP, 0.0, 0.0, R)], bond=False, kc=KC, kt=KT,
                 mu=mu, integrate=False, rolling=rolling)
    lmp.commands_string(f"set atom 2 omega 0 {W} 0\ntimestep {DT!r}")
    if together:
        lmp.command(f"set atom 1 omega 0 {W} 0")
    return lmp


def test_the_rolling_spring_sticks_then_slips_at_mu_r_r_star_times_the_normal_force():
    """b turning against a held a: the moment on b is -K_r W t about y (K_r = k_t A R*^2) until
    mu_r R* F_n, then stays there; a gets the opposite moment, neither a force from it; past the
    slip each step dissipates mu_r R* F_n W dt. Both turning together: no moment (the spring
    sees relative rolling only); mu_r = 0: none either."""
    lmp = spinning()
    done = 0
    for steps in (int(ROLL_STICK * 0.4), int(ROLL_STICK * 0.9), int(ROLL_STICK * 1.5)):
        lmp.command(f"run {steps - done} post no")
        done = steps
        _, f, t = evaluate(lmp)
        expected = min(KR * W * DT * steps, MUR * REFF * FN)
        assert t[1][1] == pytest.approx(-expected, rel=1e-9)
        assert t[0][1] == pytest.approx(expected, rel=1e-9)
        assert abs(t[1][0]) + abs(t[1][2]) < 1e-12 * expected
        np.testing.assert_allclose(f[1], [FN, 0, 0], rtol=1e-12)       # the push only
    slip = lmp.extract_fix("bondgran_history", 0, 0)
    slipping = done - math.ceil(ROLL_STICK)
    assert slip == pytest.approx(MUR * REFF * FN * W * DT * slipping, rel=2e-2)
    lmp.close()
    for lmp in (spinning(together=True), spinning(rolling=0.0)):
        lmp.command("run 500 post no")
        _, _, t = evaluate(lmp)
        assert np.abs(t).max() == 0.0
        lmp.close()


# b turning about its own centre at W (fix move rotate: its position held, its omega set)
SPIN = f"fix slide b move rotate {2 * R - OVERLAP!r} 0 0 0 1 0 {2 * math.pi / W!r}"


def test_a_restart_in_the_middle_of_a_rolling_slip_continues_bit_for_bit(tmp_path):
    """The rolling springs go into the restart file with the contacts' other values, and the
    coefficient with the pair's (no pair_coeff in the resumed run): resumed mid-slip, the
    torques are the uninterrupted run's."""
    base = SLIDE_SCRIPT.format(x2=2 * R - OVERLAP, kc=KC, kt=KT, mu=MU, v=V, dt=DT).replace(
        f"pair_coeff * * {KC} {KT} {MU}", f"pair_coeff * * {KC} {KT} {MU} rolling {MUR}").replace(
        f"fix slide b move linear 0 {V} 0", SPIN)
    restart_continues(tmp_path, base, int(ROLL_STICK * 1.3),
                      f"pair_style bondgran/friction\nfix hold a setforce 0 0 0\n{SPIN}\n")
