"""Analytic two-sphere cases of bond_style bondgran and pair_style bondgran/contact."""

import math

import numpy as np
import pytest

from bondgran.formats import breaklog
from spheres import bookkeeping, by_id, forces, move, nbonds, system

K = 1000.0          # N/m^3, bond and contact stiffness
R1, R2 = 1.0e-3, 2.5e-3
A = math.pi * min(R1, R2) ** 2
L0 = R1 + R2 + 0.2e-3   # bonded with a 0.2 mm gap


def dimer(**kw):
    return system([(0.0, 0.0, 0.0, R1), (L0, 0.0, 0.0, R2)], **kw)


@pytest.mark.parametrize("newton", ["on", "off"])
@pytest.mark.parametrize("stretch", [0.3e-3, -0.15e-3, -0.6e-3, 0.9999e-3, -0.9999e-3])
def test_bond_force_is_k_area_stretch(stretch, newton):
    """F = k*pi*r_min^2*(l - l0) along the centre line, also when the spheres overlap
    (stretch < -0.2 mm): an intact bond cancels the contact force."""
    lmp = dimer(newton=newton)
    move(lmp, 2, x=L0 + stretch)
    f = forces(lmp)
    expected = K * A * stretch          # on atom 1, toward atom 2 when stretched
    assert f[0, 0] == pytest.approx(expected, rel=1e-12, abs=0)
    assert f[1, 0] == pytest.approx(-expected, rel=1e-12, abs=0)
    assert np.all(f[:, 1:] == 0.0)
    assert nbonds(lmp) == 1
    lmp.close()


def test_bond_force_direction_off_axis():
    """The force lies along the centre line for any orientation."""
    lmp = dimer()
    d = np.array([1.0, -2.0, 0.5]) / math.sqrt(5.25)
    l = L0 + 0.4e-3
    move(lmp, 2, x=l * d[0], y=l * d[1], z=l * d[2])
    f = forces(lmp)
    np.testing.assert_allclose(f[0], K * A * 0.4e-3 * d, rtol=1e-11, atol=0)
    np.testing.assert_array_equal(f[0], -f[1])
    lmp.close()


# Binary-exact numbers, so that l - l0 equals the limit exactly in floating point.
L0_EXACT = 2.0 ** -8          # 3.90625 mm
LIMIT = 2.0 ** -10            # 0.9765625 mm
R_EXACT = 1.5e-3


def exact_dimer():
    return system([(0.0, 0.0, 0.0, R_EXACT), (L0_EXACT, 0.0, 0.0, R_EXACT)],
                  tension=LIMIT, compression=LIMIT, bond_settings="log breaks.txt")


@pytest.mark.parametrize("kind", ["tension", "compression"])
def test_break_exactly_at_the_limit_and_not_before(kind, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    sign = 1.0 if kind == "tension" else -1.0
    at_limit = L0_EXACT + sign * LIMIT
    just_before = math.nextafter(at_limit, L0_EXACT)
    lmp = exact_dimer()
    move(lmp, 2, x=just_before)
    f = forces(lmp)
    assert nbonds(lmp) == 1
    assert f[0, 0] == pytest.approx(K * math.pi * R_EXACT**2 * (just_before - L0_EXACT), rel=1e-12)

    move(lmp, 2, x=at_limit)
    f = forces(lmp)
    intact, tension, compression, energy = bookkeeping(lmp)
    assert (intact, tension, compression) == ((0, 1, 0) if kind == "tension" else (0, 0, 1))
    # released: the bond's energy, less the contact energy a compression break leaves
    overlap = max(0.0, 2 * R_EXACT - at_limit)
    assert energy == pytest.approx(0.5 * K * math.pi * R_EXACT**2 * (LIMIT**2 - overlap**2),
                                   rel=1e-12)
    log = breaklog.read("breaks.txt")
    assert log.shape == (1, 9)
    assert list(log[0, 1:4]) == [1, 2, 1 if kind == "tension" else 2]
    # from the evaluation in which it breaks on, the pair is a contact: apart after a tension
    # break (no force), overlapping by 3.0 - 2.93 mm after a compression break
    contact = -K * math.pi * R_EXACT**2 * overlap
    for evaluation in ("break", "next"):
        if kind == "tension":
            assert np.all(f == 0.0), evaluation
        else:
            assert f[0, 0] == pytest.approx(contact, rel=1e-12), evaluation
            assert f[1, 0] == -f[0, 0]
        f = forces(lmp)
    lmp.close()


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_strain_limits_break_at_strain_times_rest_length(sign):
    """bond_coeff N k strain et ec: the limits are et*l0 and ec*l0."""
    lmp = system([(0.0, 0.0, 0.0, R_EXACT), (L0_EXACT, 0.0, 0.0, R_EXACT)],
                 extra=["bond_coeff 1 1000 strain 0.25 0.25"])    # 0.25 * 2^-8 = 2^-10
    at_limit = L0_EXACT + sign * LIMIT
    move(lmp, 2, x=math.nextafter(at_limit, L0_EXACT))
    forces(lmp)
    assert nbonds(lmp) == 1
    move(lmp, 2, x=at_limit)
    forces(lmp)
    assert bookkeeping(lmp)[:3] == ((0, 1, 0) if sign > 0 else (0, 0, 1))
    lmp.close()


def test_tension_break_is_permanent_and_contact_returns_on_touching():
    lmp = dimer()
    forces(lmp)
    move(lmp, 2, x=L0 + 1.5e-3)
    forces(lmp)
    assert bookkeeping(lmp)[:3] == (0, 1, 0)
    for x in (L0 + 0.5e-3, L0, R1 + R2):      # back inside the limits: still broken, no force
        move(lmp, 2, x=x)
        assert np.all(forces(lmp) == 0.0)
    move(lmp, 2, x=R1 + R2 - 0.1e-3)          # touching again: contact repulsion only
    f = forces(lmp)
    assert f[0, 0] == pytest.approx(-K * A * 0.1e-3, rel=1e-12)
    assert bookkeeping(lmp)[:3] == (0, 1, 0)
    lmp.close()


def test_compression_break_turns_the_pair_into_a_contact_for_good():
    lmp = dimer()
    forces(lmp)
    move(lmp, 2, x=L0 - 1.2e-3)               # beyond the 1 mm compression limit
    overlap = R1 + R2 - (L0 - 1.2e-3)
    f = forces(lmp)                            # breaks, and is a contact in this evaluation
    assert bookkeeping(lmp)[:3] == (0, 0, 1)
    assert f[0, 0] == pytest.approx(-K * A * overlap, rel=1e-12)
    np.testing.assert_array_equal(forces(lmp), f)    # and in the next one, the same force
    move(lmp, 2, x=L0 + 0.5e-3)               # pulled apart: a contact never attracts
    assert np.all(forces(lmp) == 0.0)
    lmp.close()


@pytest.mark.parametrize("split", [0, -1, 1])
def test_a_run_split_at_its_compression_break_step_is_the_same_run(split, tmp_path,
                                                                   monkeypatch):
    """Two bonded spheres driven together break in compression at some step B. Splitting the
    run into two 'run' commands at B (and one step before or after it) recomputes that step's
    forces at the second set-up; since the pair is a contact in the evaluation in which its bond
    breaks, the set-up finds the same force and the split run ends bit-identical."""
    monkeypatch.chdir(tmp_path)
    dt, steps = 1e-3, 300

    def final_state(parts):
        lmp = dimer(bond_settings="log breaks.txt")
        forces(lmp)
        lmp.commands_string(f"""
            velocity all set 0 0 0
            set atom 2 vx -0.05
            fix move all nve
            timestep {dt!r}
            """)
        for n in parts:
            lmp.command(f"run {n}")
        state = np.hstack([by_id(lmp, "x"), by_id(lmp, "v")])
        lmp.close()
        return state, np.loadtxt("breaks.txt", ndmin=2)

    whole, log = final_state([steps])
    assert log.shape[0] == 1 and log[0, 3] == 2          # one compression break, at step B
    at = int(log[0, 0]) + split
    parts, split_log = final_state([at, steps - at])
    np.testing.assert_array_equal(parts, whole)
    np.testing.assert_array_equal(split_log, log)


@pytest.mark.parametrize("newton", ["on", "off"])
def test_contact_repulsion_only(newton):
    kc = 700.0
    lmp = system([(0.0, 0.0, 0.0, R1), (R1 + R2 + 1e-3, 0.0, 0.0, R2)], bond=False, kc=kc,
                 newton=newton)
    for gap in (1e-3, 1e-9, 0.0):
        move(lmp, 2, x=R1 + R2 + gap)
        assert np.all(forces(lmp) == 0.0), gap
    for overlap in (1e-9, 1e-4, 1.5e-3):
        move(lmp, 2, x=R1 + R2 - overlap)
        f = forces(lmp)
        assert f[0, 0] == pytest.approx(-kc * A * overlap, rel=1e-9), overlap
        assert f[1, 0] == -f[0, 0]
    lmp.close()


def test_second_stiffness_per_type_pair():
    """pair_coeff I J sets a distinct contact stiffness per type pair; unset I,J pairs use the
    geometric mean."""
    overlap = 1e-4
    x = R1 + R2 - overlap
    atoms = [(0.0, 0.0, 0.0, R1), (x, 0.0, 0.0, R2),          # types 1-1
             (0.0, 0.02, 0.0, R1), (x, 0.02, 0.0, R2),        # types 2-2
             (0.0, -0.02, 0.0, R1), (x, -0.02, 0.0, R2)]      # types 1-2
    lmp = system(atoms, types=[1, 1, 2, 2, 1, 2], ntypes=2, bond=False, pair=False,
                 extra=["pair_style bondgran/contact", "pair_coeff 1 1 1000.0",
                        "pair_coeff 2 2 4000.0"])
    f = forces(lmp)
    for atom, kc in ((0, 1000.0), (2, 4000.0), (4, 2000.0)):
        assert f[atom, 0] == pytest.approx(-kc * A * overlap, rel=1e-12), atom
    lmp.close()


def test_wall_force_law_and_platen_totals():
    """F = k_w*pi*r^2*overlap on each sphere; the platen's force is the sum over spheres and
    equal and opposite to what the spheres receive."""
    kw = 1500.0
    atoms = [(0.0, 0.0, 0.0012, 1.5e-3), (0.01, 0.0, 0.0021, 2.5e-3), (-0.01, 0.0, 0.004, 1e-3),
             (0.0, 0.01, 0.0295, 1e-3)]
    lmp = system(atoms, bond=False, pair=False,
                 extra=[f"fix platens all wall/bondgran {kw} zlo 0.0 0 0 zhi 0.03 0 0"])
    f = forces(lmp)
    ov_lo = np.array([1.5e-3 - 1.2e-3, 2.5e-3 - 2.1e-3, 0.0, 0.0])
    ov_hi = np.array([0.0, 0.0, 0.0, 1e-3 - 0.5e-3])
    r = np.array([a[3] for a in atoms])
    expected = kw * math.pi * r**2 * (ov_lo - ov_hi)
    np.testing.assert_allclose(f[:, 2], expected, rtol=1e-12, atol=0)
    f_lo, f_hi = lmp.extract_fix("platens", 0, 1, 0), lmp.extract_fix("platens", 0, 1, 1)
    assert f_lo == pytest.approx(np.sum(kw * math.pi * r**2 * ov_lo), rel=1e-12)
    assert f_hi == pytest.approx(np.sum(kw * math.pi * r**2 * ov_hi), rel=1e-12)
    assert np.sum(f[:, 2]) == pytest.approx(f_lo - f_hi, rel=1e-12)
    assert lmp.extract_fix("platens", 0, 0) == pytest.approx(
        np.sum(0.5 * kw * math.pi * r**2 * (ov_lo**2 + ov_hi**2)), rel=1e-12)
    lmp.close()
