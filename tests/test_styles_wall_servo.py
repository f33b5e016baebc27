"""The servo walls of fix wall/bondgran (the confinement of the triaxial test): the speed limit
while nothing touches, the relaxation onto the force the target stress sets on the area the
other walls span (a fixed sphere: the analytic fixed point), the servo state through a restart
file, the switch of a wall's motion with fix_modify, and the errors."""

import math

import numpy as np
import pytest

from lmpscripts import fails_with, preamble, runs_ok, styles

R_SPHERE, KW, SIGMA, RELAX, VMAX, DT = 1e-3, 1000.0, 1e-4, 0.5, 1e-2, 1e-3
START = 1.05e-3       # every wall this far from the sphere's centre: 0.05 mm from its surface


def one_sphere():
    """A sphere of diameter 2 mm at the origin, without an integrator: it stays where it is."""
    return preamble() + """
region box block -0.01 0.01 -0.01 0.01 -0.01 0.01
create_box 1 box bond/types 1 extra/bond/per/atom 1 extra/special/per/atom 1
create_atoms 1 single 0 0 0
set group all diameter 0.002 density 1000
mass * 1.0
"""


def six_servos(sigma=SIGMA, relax=RELAX, vmax=VMAX):
    faces = " ".join(f"{d}lo {-START} servo {sigma} {relax} {vmax} "
                     f"{d}hi {START} servo {sigma} {relax} {vmax}" for d in "xyz")
    return f"fix walls all wall/bondgran {KW} {faces}\n"


# a row per step: the step, the six forces and the six positions
TABLE = ("fix out all print 1 \"$(step) " + " ".join(f"$(f_walls[{n}]:%.17g)" for n in range(1, 13))
         + "\" append path.txt screen no\n")


def fixed_point():
    """The overlap d of each wall at rest: K d = sigma (2 (r - d))^2, K = k_w pi r^2."""
    k = KW * math.pi * R_SPHERE ** 2
    a, b, c = 4 * SIGMA, -(8 * SIGMA * R_SPHERE + k), 4 * SIGMA * R_SPHERE ** 2
    return (-b - math.sqrt(b * b - 4 * a * c)) / (2 * a)


def test_servo_walls_approach_at_their_speed_limit_then_hold_the_stress(tmp_path):
    runs_ok(tmp_path, one_sphere() + styles() + six_servos() + f"timestep {DT}\n" + TABLE
            + "run 80\n")
    path = np.loadtxt(tmp_path / "path.txt")
    force, xlo = path[:, 1:7], path[:, 7]
    # nothing touches: inward by vmax*dt a step (the first row is the setup's: no step yet)
    free = force[:, 0] == 0
    np.testing.assert_allclose(np.diff(xlo[free]), VMAX * DT, rtol=1e-9)
    d = fixed_point()
    target = SIGMA * (2 * (R_SPHERE - d)) ** 2
    np.testing.assert_allclose(force[-1], target, rtol=1e-9)
    np.testing.assert_allclose(path[-1, 7:], np.tile([-(R_SPHERE - d), R_SPHERE - d], 3),
                               rtol=1e-9)
    # each step takes the force relax of the way to the target (the area's change is second
    # order): the miss shrinks by about 1 - relax a step once the sphere is touched
    miss = np.abs(force[:, 0] - target)
    touching = np.nonzero(~free)[0][1:12]
    ratios = miss[touching[1:]] / miss[touching[:-1]]
    np.testing.assert_allclose(ratios, 1 - RELAX, rtol=1e-3)


@pytest.mark.slow
def test_the_servo_state_goes_through_a_restart_file(tmp_path):
    def script(steps, restart=None):
        head = (preamble() + f"read_restart {restart}\n" if restart else one_sphere())
        return (head + styles() + six_servos() + f"timestep {DT}\n" + TABLE + f"run {steps}\n"
                + ("write_restart half.restart\n" if not restart else ""))

    runs_ok(tmp_path, script(40))
    whole = np.loadtxt(tmp_path / "path.txt")
    (tmp_path / "path.txt").unlink()
    runs_ok(tmp_path, script(20))
    runs_ok(tmp_path, script(20, restart="half.restart"))
    split = np.loadtxt(tmp_path / "path.txt")
    split = split[np.unique(split[:, 0], return_index=True)[1]]
    np.testing.assert_array_equal(split, whole)


def test_fix_modify_gives_a_servo_wall_a_ramp_from_where_it_is(tmp_path):
    """The consolidation of a triaxial test ends: the z walls become platens that start from
    their place with the ramp's law counted from this step; the x and y walls stay servos."""
    v, ramp = 2e-4, 0.01
    script = one_sphere() + styles() + six_servos() + f"timestep {DT}\n" + TABLE + f"""
run 30
fix_modify walls zlo $(f_walls[11]:%.17g) ramp {v} {ramp} zhi $(f_walls[12]:%.17g) ramp {v} {ramp}
run 30
"""
    runs_ok(tmp_path, script)
    path = np.loadtxt(tmp_path / "path.txt")
    path = path[np.unique(path[:, 0], return_index=True)[1]]
    after = path[:, 0] >= 30
    t = (path[after, 0] - 30) * DT
    u = np.minimum(t / ramp, 1.0)
    travel = np.where(t < ramp, v * ramp * u ** 3 * (1 - 0.5 * u), v * (t - 0.5 * ramp))
    z0 = path[path[:, 0] == 30][0, 11]
    np.testing.assert_allclose(path[after, 11], z0 + travel, rtol=0, atol=1e-18)
    np.testing.assert_allclose(path[after, 12], -z0 - travel, rtol=0, atol=1e-18)
    # the lateral servos felt the platens squeeze the sphere: it pushes back harder, they yield
    # and hold the stress on the smaller area
    assert path[-1, 8] > path[path[:, 0] == 30][0, 8]
    assert path[-1, 1] / ((path[-1, 10] - path[-1, 9]) * (path[-1, 12] - path[-1, 11])) \
        == pytest.approx(SIGMA, rel=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("fix, message", [
    (f"fix w all wall/bondgran {KW} xlo 0 servo 1 0.5 1 xhi 1 servo 1 0.5 1 zlo 0 0 0",
     "servo face xlo needs both walls normal to y"),
    (f"fix w all wall/bondgran {KW} zlo 0 servo 1 0.5", "needs 'c0 servo S R V'"),
    (six_servos(relax=1.5).strip(), "the relaxation R in (0, 1]"),
    (six_servos(sigma=-1).strip(), "the stress S >= 0"),
    (six_servos().strip() + "\nfix_modify walls zlo 0 0 0 xhi v_x", "variable x does not exist"),
])
def test_bad_servos(tmp_path, fix, message):
    fails_with(tmp_path, one_sphere() + styles() + fix + "\nrun 0\n", message)


def test_fix_modify_names_a_face_the_fix_lacks(tmp_path):
    script = one_sphere() + styles() + f"fix w all wall/bondgran {KW} zlo 0 0 0\n" \
        + "fix_modify w zhi 0 0 0\nrun 0\n"
    fails_with(tmp_path, script, "zhi is not a face of this fix wall/bondgran")
