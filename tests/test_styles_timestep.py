"""The critical time step estimate (compute bondgran/dt, used by bond_style bondgran's dt/safety
check) against the stability limit measured by running, on bonded, contact-only and wall-only
systems of unequal masses: the estimate is never larger than the limit, and at most a stated
factor smaller. The measured limit is cross-checked against 2/omega_max from the eigenvalues of
the systems' mass-weighted stiffness matrix, computed here independently with numpy."""

import math

import numpy as np
import pytest

from spheres import sphere_mass, system

K = 1000.0                     # N/m^3, bond, contact and wall stiffness
FORCE = K * math.pi * 1e-3**2 * 2e-4    # N, in every contact of the contact-only ring
NO_CHECK = "dt/safety none"    # the systems run at time steps beyond the estimate


def bonded_chain():
    """Five spheres of radii 1-3 mm on a line, neighbours 0.1 mm apart and bonded (no contact
    overlaps: the system is linear)."""
    radii = [1.0e-3, 2.5e-3, 1.2e-3, 3.0e-3, 1.5e-3]
    x, atoms = -0.012, []
    for i, r in enumerate(radii):
        if i:
            x += radii[i - 1] + r + 1e-4
        atoms.append((x, 0.0, 0.0, r))
    lmp = system(atoms, d0=2e-4, dp=0.0, bond_settings=NO_CHECK)
    springs = [(i, i + 1, K * math.pi * min(radii[i], radii[i + 1]) ** 2)
               for i in range(len(radii) - 1)]
    return lmp, radii, springs, [], "x"


def contact_ring():
    """Six spheres of radii 1-2.5 mm in a ring along a periodic x, each pressing on both its
    neighbours with the same force (overlaps of 0.2 mm and less): contacts only, at rest, and
    linear while the overlaps last."""
    radii = [1.0e-3, 2.5e-3, 1.4e-3, 2.0e-3, 1.1e-3, 1.8e-3]
    n = len(radii)

    def overlap(i, j):
        return FORCE / (K * math.pi * min(radii[i], radii[j]) ** 2)

    x, atoms = 0.0, []
    for i, r in enumerate(radii):
        if i:
            x += radii[i - 1] + r - overlap(i - 1, i)
        atoms.append((x, 0.0, 0.0, r))
    period = x + radii[-1] + radii[0] - overlap(n - 1, 0)
    lmp = system(atoms, bond=False, boundary="p f f", ghost=0.008, bond_settings=NO_CHECK,
                 box=(-0.5 * radii[0], period - 0.5 * radii[0], -0.01, 0.01, -0.01, 0.01))
    springs = [(i, (i + 1) % n, K * math.pi * min(radii[i], radii[(i + 1) % n]) ** 2)
               for i in range(n)]
    return lmp, radii, springs, [], "x"


def walled_spheres():
    """Spheres of radii 1-3 mm, far apart, each squeezed between two walls 1.8 mm apart."""
    radii = [1.0e-3, 2.0e-3, 3.0e-3]
    atoms = [(-0.02 + 0.015 * i, 0.0, 0.0, r) for i, r in enumerate(radii)]
    walls = "fix walls all wall/bondgran {k} zlo -9e-4 0 0 zhi 9e-4 0 0".format(k=K)
    lmp = system(atoms, bond=False, extra=[walls], bond_settings=NO_CHECK)
    fixed = [(i, 2 * K * math.pi * r**2) for i, r in enumerate(radii)]
    return lmp, radii, [], fixed, "z"


def exact_limit(radii, springs, fixed):
    """2 / omega_max of the linearised system along the springs' direction: springs (i, j, k*A)
    between spheres (their centres lie on the x axis), fixed (i, k*A) springs tie a sphere to
    the walls."""
    n = len(radii)
    stiffness = np.zeros((n, n))
    for i, j, ka in springs:
        stiffness[[i, j], [i, j]] += ka
        stiffness[i, j] -= ka
        stiffness[j, i] -= ka
    for i, ka in fixed:
        stiffness[i, i] += ka
    scale = 1.0 / np.sqrt([sphere_mass(r) for r in radii])
    omega2 = np.linalg.eigvalsh(scale[:, None] * stiffness * scale[None, :])
    return 2.0 / math.sqrt(omega2.max())


def stable(make, dt, steps=1500):
    """Released from rest after small random displacements along its springs (transverse
    motions of a compressed ring would buckle), does the motion stay within 20 times them? (fix
    halt ends a growing run before it overflows.)"""
    lmp, radii, _, _, axis = make()
    rng = np.random.default_rng(7)
    for atom, shift in enumerate(rng.uniform(-1e-6, 1e-6, len(radii)), start=1):
        move = [shift if a == axis else 0.0 for a in "xyz"]
        lmp.command(f"group one id {atom}")
        lmp.command(f"displace_atoms one move {move[0]!r} {move[1]!r} {move[2]!r} units box")
        lmp.command("group one delete")
    lmp.commands_string(f"""
        velocity all set 0 0 0
        compute moved all displace/atom
        compute furthest all reduce max c_moved[4]
        variable furthest equal c_furthest
        fix move all nve
        fix stop all halt 10 v_furthest > 2e-5 error soft
        timestep {dt!r}
        thermo 0
        run {steps}
        """)
    ended = lmp.extract_global("ntimestep")
    furthest = lmp.extract_compute("furthest", 0, 0)
    lmp.close()
    return ended == steps and furthest < 2e-5


def measured_limit(make, low, high, tolerance=0.005):
    """(stable, unstable) time steps that bracket the limit within `tolerance`, by bisection
    between a stable `low` and an unstable `high`."""
    assert stable(make, low) and not stable(make, high)
    while high / low > 1 + tolerance:
        middle = math.sqrt(low * high)
        low, high = (middle, high) if stable(make, middle) else (low, middle)
    return low, high


def estimate(make):
    """compute bondgran/dt of the system at rest."""
    lmp, *_ = make()
    lmp.commands_string("compute dtc all bondgran/dt\nrun 0 post no")
    value = lmp.extract_compute("dtc", 0, 0)
    lmp.close()
    return value


@pytest.mark.parametrize("make, factor", [
    (bonded_chain, 1.15),       # measured 1.11
    (contact_ring, 1.15),       # measured 1.10
    (walled_spheres, 1.0),      # independent oscillators: Gershgorin is exact
], ids=["bonded", "contact-only", "wall-only"])
def test_estimate_is_below_the_measured_limit_and_close_to_it(make, factor):
    """The estimate is no larger than a time step measured unstable, and the largest time step
    measured stable is at most `factor` times the estimate."""
    lmp, radii, springs, fixed, _ = make()
    lmp.close()
    exact = exact_limit(radii, springs, fixed)
    stable_dt, unstable_dt = measured_limit(make, 0.9 * exact, 1.1 * exact)
    assert stable_dt <= exact <= unstable_dt            # running agrees with the eigenvalues
    dt_c = estimate(make)
    assert dt_c <= unstable_dt
    assert stable_dt <= factor * dt_c * (1 + 1e-12), \
        f"the estimate {dt_c:.4g} is {stable_dt / dt_c:.3f} times below the limit"
