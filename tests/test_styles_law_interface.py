"""A second contact law is added without touching the first (doc/adding_a_law.md): the Hertzian
law of tests/cpp/pair_bondgran_hertz.cpp, in the central contact style's template and
registered from its own library, serves the bond style and the break fix through the
contact-law interface as pair bondgran/contact does."""

import ctypes
import math

import pytest

from bondgran.engine import BUILD
from spheres import bookkeeping, by_id, forces, move, sphere_mass, system

TEST_LAWS = BUILD / "libbondgran_testlaws.so"
KH = 2.0e6           # Hertz stiffness k_h [N/m^(5/2) per sqrt(m)]: F = k_h sqrt(R*) overlap^1.5
R = 1.0e-3


def hertz(overlap, r1=R, r2=R):
    """(force, energy, dF/d(overlap)) of the test law."""
    ka = KH * math.sqrt(r1 * r2 / (r1 + r2))
    return ka * overlap ** 1.5, 0.4 * ka * overlap ** 2.5, 1.5 * ka * overlap ** 0.5


def with_hertz(atoms, **kw):
    """spheres.system with pair bondgran/contact/hertz, registered from the test library."""
    lmp = system(atoms, pair=False, **kw)
    ctypes.CDLL(str(TEST_LAWS)).bondgran_register_test_laws(ctypes.c_void_p(lmp.lmp.value))
    lmp.commands_string(f"pair_style bondgran/contact/hertz\npair_coeff * * {KH!r}")
    return lmp


@pytest.mark.parametrize("newton", ["on", "off"])
def test_the_added_law_pushes_overlapping_spheres_apart(newton):
    overlap = 0.1e-3
    lmp = with_hertz([(0.0, 0.0, 0.0, R), (2 * R - overlap, 0.0, 0.0, R)], bond=False,
                     newton=newton)
    f = forces(lmp)
    assert f[1, 0] == pytest.approx(hertz(overlap)[0], rel=1e-12)
    assert f[0, 0] == -f[1, 0]
    lmp.command("compute pe all pe")
    lmp.command("run 0 post no")
    assert lmp.extract_compute("pe", 0, 0) == pytest.approx(hertz(overlap)[1], rel=1e-12)
    lmp.close()


def test_a_compression_break_gives_the_pair_the_added_law_in_the_same_evaluation():
    """Bonded with a 0.2 mm overlap, then squeezed by 0.3 mm more past its 0.25 mm compression
    limit: the evaluation that breaks the bond applies the Hertz force of the 0.5 mm overlap
    (the bond style asks the pair style through the interface) and the break fix counts the bond
    energy less the Hertz energy the pair keeps."""
    k, limit = 1000.0, 0.25e-3
    lmp = with_hertz([(0.0, 0.0, 0.0, R), (2 * R - 0.2e-3, 0.0, 0.0, R)], k=k, tension=limit,
                     compression=limit, dp=0.3e-3)
    lmp.command("run 0 post no")          # the bonds are checked before the first run
    move(lmp, 2, x=2 * R - 0.5e-3)
    f = forces(lmp)
    force, energy, _ = hertz(0.5e-3)
    assert f[1, 0] == pytest.approx(force, rel=1e-12)
    intact, _, compression, released = bookkeeping(lmp)
    assert (intact, compression) == (0, 1)
    bond_energy = 0.5 * k * math.pi * R ** 2 * 0.3e-3 ** 2
    assert released == pytest.approx(bond_energy - energy, rel=1e-12)
    lmp.close()


def test_the_time_step_estimate_takes_the_added_law_s_tangent():
    """Two equal overlapping spheres: omega^2 = 2 (dF/d overlap) / m, dt = 2 / omega."""
    overlap = 0.1e-3
    lmp = with_hertz([(0.0, 0.0, 0.0, R), (2 * R - overlap, 0.0, 0.0, R)], bond=False)
    lmp.commands_string("compute dt all bondgran/dt\nrun 0 post no")
    expected = 2.0 / math.sqrt(2.0 * hertz(overlap)[2] / sphere_mass(R))
    assert lmp.extract_compute("dt", 0, 0) == pytest.approx(expected, rel=1e-12)
    lmp.close()
