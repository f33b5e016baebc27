"""The pieces of a quasi-static test: the ramped platens, local damping against its formula and
in the energy ledger, the unbalanced-force ratio against hand counts and on a pack at rest and
in motion, and the best-fit strain of an affine displacement."""

import math

import numpy as np
import pytest

from lmpscripts import create, fails_with, run, runs_ok, styles, two_spheres
from spheres import by_id, system

K = 1000.0


@pytest.mark.slow
def test_a_ramped_platen_reaches_its_speed_smoothly_and_keeps_its_path_through_a_restart(
        tmp_path):
    """c0 ramp V T: the inward travel is V T (u^3 - u^4/2), u = t/T, then V (t - T/2): speed
    and acceleration without jumps. Split by a restart file, the path goes on unchanged (the
    time origin is in the file); [2n+3] is the largest mean platen force so far."""
    v, ramp, dt = 2e-3, 0.05, 1e-3

    def script(steps, restart=None):
        head = (f"units si\natom_style hybrid sphere bond\nread_restart {restart}\n"
                if restart else two_spheres())
        return head + styles() + f"""
fix move all nve
fix walls all wall/bondgran 1000 zlo -0.00105 ramp {v} {ramp} zhi 0.00105 ramp {v} {ramp}
timestep {dt}
variable zlo equal f_walls[3]
variable zhi equal f_walls[4]
variable peak equal f_walls[7]
variable mean equal 0.5*(f_walls[1]+f_walls[2])
fix out all print 1 "$(step) $(v_zlo:%.17g) $(v_zhi:%.17g) $(v_mean:%.17g) $(v_peak:%.17g)" append path.txt screen no
run {steps}
""" + ("write_restart half.restart\n" if not restart else "")

    runs_ok(tmp_path, script(60))
    whole = np.loadtxt(tmp_path / "path.txt")
    t = whole[:, 0] * dt
    u = np.minimum(t / ramp, 1.0)
    travel = np.where(t < ramp, v * ramp * u ** 3 * (1 - 0.5 * u), v * (t - 0.5 * ramp))
    np.testing.assert_allclose(whole[:, 1], -0.00105 + travel, rtol=0, atol=1e-16)
    np.testing.assert_allclose(whole[:, 2], 0.00105 - travel, rtol=0, atol=1e-16)
    speed = np.diff(whole[:, 1]) / dt
    assert speed[0] < 1e-3 * v and abs(speed[-1] - v) < 1e-9          # from rest to V
    assert np.max(np.abs(np.diff(speed))) < 1.6 * v * dt / ramp       # no jump: <= 1.5 V/T
    np.testing.assert_array_equal(whole[:, 4], np.maximum.accumulate(whole[:, 3]))
    assert whole[-1, 3] > 0                                            # the spheres were hit

    (tmp_path / "path.txt").unlink()
    runs_ok(tmp_path, script(30))
    runs_ok(tmp_path, script(30, restart="half.restart"))
    split = np.loadtxt(tmp_path / "path.txt")
    split = split[np.unique(split[:, 0], return_index=True)[1]]
    np.testing.assert_array_equal(split[:, :3], whole[:, :3])


@pytest.mark.slow
@pytest.mark.parametrize("line, message", [
    ("fix w all wall/bondgran 1000 zlo 0 ramp 1e-3", "needs 'c0 ramp V T'"),
    ("fix w all wall/bondgran 1000 zlo 0 ramp 1e-3 -1", "ramp time T finite and >= 0"),
    ("fix d all bondgran/damping 1.0", "must be in [0, 1)"),
    ("fix d all bondgran/damping", "needs: alpha"),
])
def test_bad_ramps_and_dampings(tmp_path, line, message):
    fails_with(tmp_path, two_spheres() + styles() + line + "\n" + create() + run(), message)


def test_damping_must_come_after_the_fixes_that_add_forces(tmp_path):
    script = two_spheres() + styles() + create() + """
fix damp all bondgran/damping 0.7
fix push all addforce 1e-3 0 0
""" + run()
    fails_with(tmp_path, script, "define fix push (addforce) before it")


def test_damping_force_is_minus_alpha_abs_force_sign_velocity():
    """F_damp = -alpha |F| sign(v) per component, on the total force, at the half-step velocity;
    a zero velocity component leaves its force alone."""
    alpha, force = 0.7, np.array([1e-3, 2e-3, -3e-3])
    lmp = system([(0.0, 0.0, 0.0, 1e-3), (0.01, 0.0, 0.0, 1e-3)], bond=False, extra=[
        f"fix push all addforce {force[0]!r} {force[1]!r} {force[2]!r}",
        f"fix damp all bondgran/damping {alpha}", "velocity all set 1e-4 -2e-4 0"])
    lmp.command("run 0 post no")
    f = by_id(lmp, "f")
    expected = force - alpha * np.abs(force) * np.sign([1e-4, -2e-4, 0.0])
    np.testing.assert_allclose(f, np.tile(expected, (2, 1)), rtol=1e-14, atol=0)
    lmp.close()


def test_damping_closes_the_energy_ledger():
    """A stretched, damped dimer: kinetic + potential energy + the energy the damping removed
    stays the initial energy (to the integration error), while the oscillation dies out."""
    r, gap, stretch = 1e-3, 1e-4, 2e-4
    lmp = system([(0.0, 0.0, 0.0, r), (2 * r + gap, 0.0, 0.0, r)], d0=2 * gap, dp=0.0,
                 tension=1e-2, compression=1e-2)
    lmp.command(f"set atom 2 x {2 * r + gap + stretch!r}")
    lmp.commands_string("""
        fix move all nve
        fix damp all bondgran/damping 0.3
        compute kinetic all ke
        compute potential all pe
        variable total equal c_kinetic+c_potential+f_damp
        variable elastic equal c_potential
        timestep 2e-3
        thermo_style custom step v_total v_elastic
        run 0 post no
        """)
    start = lmp.extract_variable("total", None, 0)
    lmp.command("run 3000 post no")
    end, elastic = lmp.extract_variable("total", None, 0), lmp.extract_variable("elastic", None, 0)
    lmp.close()
    assert elastic < 1e-6 * start                       # damped out
    assert abs(end - start) < 2e-3 * start


def test_unbalanced_ratio_counts_spheres_and_interactions():
    """Two spheres, one stretched bond: both carry its force, one interaction: ratio 1. Three in a
    row, both bonds stretched alike: the middle one is balanced: ratio 2/3. The same on either
    newton setting."""
    r, gap = 1e-3, 1e-4
    for newton in ("on", "off"):
        for n, ratio in ((2, 1.0), (3, 2.0 / 3.0)):
            atoms = [((2 * r + gap) * i, 0.0, 0.0, r) for i in range(n)]
            lmp = system(atoms, d0=2 * gap, dp=0.0, newton=newton)
            for i in range(n):      # each bond stretched by the same 0.1 mm
                lmp.command(f"set atom {i + 1} x {(2 * r + gap + 1e-4) * i!r}")
            lmp.commands_string("compute b all bondgran/balance\nrun 0 post no")
            values = [lmp.extract_compute("b", 0, 1)[k] for k in range(4)]
            lmp.close()
            force = K * math.pi * r ** 2 * 1e-4
            assert values[0] == pytest.approx(ratio, rel=1e-12), (newton, n)
            assert values[2] == pytest.approx(force, rel=1e-12)
            assert values[3] == n - 1


def test_unbalanced_ratio_counts_a_contact_in_its_denominator():
    """Two overlapping spheres without a bond (the balance tests above have bonds only): one
    interaction, the contact's k_c pi r^2 overlap, carried by both spheres: ratio 1, the mean
    interaction force that force, its count 1, on either newton setting."""
    r, overlap, kc = 1e-3, 2e-5, 3000.0
    for newton in ("on", "off"):
        lmp = system([(0.0, 0.0, 0.0, r), (2 * r - overlap, 0.0, 0.0, r)], bond=False, kc=kc,
                     newton=newton)
        lmp.commands_string("compute b all bondgran/balance\nrun 0 post no")
        values = [lmp.extract_compute("b", 0, 1)[k] for k in range(4)]
        lmp.close()
        force = kc * math.pi * r ** 2 * overlap
        assert values[0] == pytest.approx(1.0, rel=1e-12), newton
        assert values[1] == pytest.approx(force, rel=1e-9)
        assert values[2] == pytest.approx(force, rel=1e-9)
        assert values[3] == 1


@pytest.mark.slow
def test_unbalanced_ratio_is_small_at_rest_and_large_in_motion(small_run, tmp_path):
    """The small pack between two platens that squeeze it a little: relaxed with damping, its
    unbalanced-force ratio is below the quasi-static limit; its spheres displaced at random by
    0.1 mm, out of equilibrium, it is of order 1."""
    data = small_run / "bond" / "bonded.data"
    output = runs_ok(tmp_path, f"""
units si
atom_style hybrid sphere bond
boundary m m m
comm_modify cutoff 0.012
bondgran/read_data {data} nocoeff
pair_style bondgran/contact
pair_coeff * * 1000
bond_style bondgran
bond_coeff * 1000 1e-3 1e-3
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check yes
compute radius all property/atom radius
variable bottom atom z-c_radius
variable top atom z+c_radius
compute zb all reduce min v_bottom
compute zt all reduce max v_top
thermo_style custom step c_zb c_zt
run 0 post no
variable lo equal $(c_zb+3e-4)
variable hi equal $(c_zt-3e-4)
fix move all nve
fix walls all wall/bondgran 1000 zlo ${{lo}} 0 0 zhi ${{hi}} 0 0
fix damp all bondgran/damping 0.7
compute b all bondgran/balance
timestep 3e-3
thermo_style custom step c_b[1]
thermo 2000
run 6000
print "AT REST $(c_b[1]:%.6g)"
displace_atoms all random 1e-4 1e-4 1e-4 4928 units box
run 0
print "IN MOTION $(c_b[1]:%.6g)"
""")
    rest = float(output.split("AT REST ")[1].split()[0])
    motion = float(output.split("IN MOTION ")[1].split()[0])
    assert rest < 0.01 and motion > 0.3, (rest, motion)


def test_best_fit_strain_is_the_strain_of_an_affine_displacement():
    """Spheres moved by x = X + G (X - c): compute bondgran/strain gives the symmetric part of
    G (a rotation, the antisymmetric part, gives none), whatever the origin c."""
    rng = np.random.default_rng(11)
    atoms = [(*rng.uniform(-0.02, 0.02, 3), 1e-3) for _ in range(40)]
    g = np.array([[1e-3, 2e-4, -3e-4], [4e-4, -5e-4, 1e-4], [-2e-4, 6e-4, 2e-3]])
    lmp = system(atoms, bond=True, d0=1e-9, dp=1.0)      # sets the reference positions
    x = np.array([a[:3] for a in atoms])
    moved = x + (x - np.array([0.003, -0.001, 0.002])) @ g.T
    for i, p in enumerate(moved, start=1):
        lmp.command(f"set atom {i} x {p[0]!r} y {p[1]!r} z {p[2]!r}")
    lmp.commands_string("compute e all bondgran/strain\nrun 0 post no")
    strain = [lmp.extract_compute("e", 0, 1)[k] for k in range(6)]
    lmp.close()
    sym = 0.5 * (g + g.T)
    expected = [sym[0, 0], sym[1, 1], sym[2, 2], sym[0, 1], sym[0, 2], sym[1, 2]]
    np.testing.assert_allclose(strain, expected, rtol=0, atol=1e-15)


@pytest.mark.parametrize("angle", [0.0, 1e-4, 3.0, 12.0, 90.0, 170.0])
def test_best_fit_rotation_is_the_rotation_of_the_polar_decomposition(angle):
    """Spheres moved by x = c + R (I + E) (X - c), R a turn of `angle` degrees about an oblique
    axis, E a stretch (symmetric, 0.5 % to 3 %): the seventh value of compute bondgran/strain is
    `angle`, whatever the stretch (R U is F's polar decomposition, U = I + E)."""
    rng = np.random.default_rng(5)
    atoms = [(*rng.uniform(-0.02, 0.02, 3), 1e-3) for _ in range(40)]
    axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    t = math.radians(angle)
    cross = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    turn = np.eye(3) + math.sin(t) * cross + (1 - math.cos(t)) * cross @ cross
    stretch = np.eye(3) + np.array([[5e-3, 1e-2, 0], [1e-2, -3e-2, 2e-3], [0, 2e-3, 2e-2]])
    lmp = system(atoms, bond=True, d0=1e-9, dp=1.0)
    x = np.array([a[:3] for a in atoms])
    c = np.array([0.003, -0.001, 0.002])
    moved = c + (x - c) @ (turn @ stretch).T
    for i, p in enumerate(moved, start=1):
        lmp.command(f"set atom {i} x {p[0]!r} y {p[1]!r} z {p[2]!r}")
    lmp.commands_string("compute e all bondgran/strain\nrun 0 post no")
    rotation = lmp.extract_compute("e", 0, 1)[6]
    lmp.close()
    assert rotation == pytest.approx(angle, abs=1e-9)


def test_every_platen_motion_follows_its_law(tmp_path):
    """c0 v0 a: c0 + s (v0 t + a t^2 / 2), s = +1 for lo, -1 for hi; v_name: the variable's
    value; the speed between steps is the law's derivative at the half step."""
    dt, c0, v0, a = 1e-3, -0.02, 3e-3, 0.4
    script = two_spheres() + styles() + f"""
variable moving equal 0.021-0.5*step*dt*step*dt
fix move all nve
fix walls all wall/bondgran 1000 zlo {c0} {v0} {a} zhi v_moving
timestep {dt}
fix out all print 1 "$(step) $(f_walls[3]:%.17g) $(f_walls[4]:%.17g)" file path.txt screen no
run 40
"""
    runs_ok(tmp_path, script)
    path = np.loadtxt(tmp_path / "path.txt")
    t = path[:, 0] * dt
    np.testing.assert_allclose(path[:, 1], c0 + v0 * t + 0.5 * a * t ** 2, rtol=0, atol=1e-17)
    np.testing.assert_allclose(path[:, 2], 0.021 - 0.5 * t * t, rtol=0, atol=1e-17)
    speed = np.diff(path[:, 1]) / dt
    np.testing.assert_allclose(speed, v0 + a * (t[:-1] + 0.5 * dt), rtol=1e-9)


@pytest.mark.parametrize("nprocs", [1, 2])
def test_platen_forces_are_summed_over_the_ranks(tmp_path, nprocs):
    """Spheres on both sides of the processor boundary press on each platen: each platen's force
    is the sum of its k_w pi r^2 overlap over all of them, on 1 and on 2 ranks alike."""
    r, kw = 1e-3, 1000.0
    xs = [-0.03, -0.01, 0.01, 0.03]
    script = "\n".join(["boundary f f f", "units si", "atom_style hybrid sphere bond",
                        "processors 2 1 1" if nprocs == 2 else "",
                        "region box block -0.05 0.05 -0.05 0.05 -0.05 0.05",
                        "create_box 1 box bond/types 1 extra/bond/per/atom 2 "
                        "extra/special/per/atom 2"]
                       + [f"create_atoms 1 single {x} 0 {0.0005 * (i + 1)}"
                          for i, x in enumerate(xs)]
                       + ["set group all diameter 0.002 density 1000", "mass * 1.0"]) + f"""
pair_style bondgran/contact
pair_coeff * * 1000
bond_style bondgran
bond_coeff 1 1000 1e-3 1e-3
comm_modify cutoff 0.01
fix walls all wall/bondgran {kw} zlo 0.0008 0 0 zhi 0.0014 0 0
thermo_style custom step f_walls[1] f_walls[2]
thermo_modify format float %.17g
run 0 post no
print "FORCES $(f_walls[1]:%.17g) $(f_walls[2]:%.17g)"
"""
    output = runs_ok(tmp_path, script, nprocs=nprocs)
    lo, hi = (float(v) for v in output.split("FORCES ")[1].split()[:2])
    z = 0.0005 * np.arange(1, 5)
    spring = kw * math.pi * r * r
    assert lo == pytest.approx(spring * np.clip(r - (z - 0.0008), 0, None).sum(), rel=1e-12)
    assert hi == pytest.approx(spring * np.clip(r - (0.0014 - z), 0, None).sum(), rel=1e-12)
    assert lo > 0 and hi > 0


@pytest.mark.parametrize("overlap, bonds", [(0.99e-4, True), (1.01e-4, False)])
def test_overlaps_within_dp_bond_and_one_beyond_stops(tmp_path, overlap, bonds):
    """dp = 0.1 mm: two spheres overlapping by just less bond without a word, just more stop
    the bond rule with the pair named."""
    script = two_spheres(x2=0.002 - overlap) + styles() + create(dp=1e-4) + run()
    if bonds:
        assert "1 bonds among 2 atoms" in runs_ok(tmp_path, script)
    else:
        fails_with(tmp_path, script, "atoms 1 and 2 overlap by")
