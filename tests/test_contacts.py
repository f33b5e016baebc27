"""The contact list that pair bondgran/contact builds itself, against a brute-force sum over all
pairs: a bonded 417-sphere pack squeezed so that hundreds of unbonded pairs overlap (a missed
or a doubled contact, or a bonded pair taken as a contact, changes some sphere's force by
far more than the tolerance)."""

import numpy as np
import pytest

import spheres
from bondgran import datafile
from helpers import SMALL_PACK

K = KC = 1000.0


def brute_force(x, r, ref, bonds):
    """Per-atom forces of the model by a sum over all n^2 pairs: the bond law on the bonded
    pairs (rest length from the reference positions), the contact law on the others."""
    n = len(r)
    bonded = np.zeros((n, n), dtype=bool)
    bonded[bonds[:, 0], bonds[:, 1]] = bonded[bonds[:, 1], bonds[:, 0]] = True
    d = x[:, None, :] - x[None, :, :]
    dist = np.sqrt((d ** 2).sum(axis=2))
    np.fill_diagonal(dist, np.inf)
    area = np.pi * np.minimum(r[:, None], r[None, :]) ** 2
    overlap = r[:, None] + r[None, :] - dist
    contact = np.where(~bonded & (overlap > 0), KC * area * overlap, 0.0)
    l0 = np.sqrt(((ref[:, None, :] - ref[None, :, :]) ** 2).sum(axis=2))
    bond = np.where(bonded, -K * area * (dist - l0), 0.0)
    magnitude = contact + bond                       # > 0 pushes i away from j
    return (magnitude[:, :, None] * d / dist[:, :, None]).sum(axis=1), int(
        np.triu(~bonded & (overlap > 0), 1).sum())


@pytest.mark.parametrize("newton", ["on", "off"])
def test_contact_forces_of_a_squeezed_pack_equal_the_brute_force_sum(newton):
    pack = datafile.read(SMALL_PACK)
    r = pack.diameters / 2
    atoms = [(*p, ri) for p, ri in zip(pack.positions, r)]
    lmp = spheres.system(atoms, d0=0.0, dp=2e-4, newton=newton, half_box=0.05,
                         box=tuple(v for lo, hi in zip(pack.box[0] - 0.01, pack.box[1] + 0.01)
                                   for v in (lo, hi)))
    nb, flat = lmp.gather_bonds()
    bonds = np.ctypeslib.as_array(flat, shape=(nb * 3,)).reshape(nb, 3)[:, 1:] - 1
    # the overlapping pairs are bonded; squeezed by 5 % toward the centre, the bonds compress
    # and 200 unbonded neighbours overlap
    centre = pack.positions.mean(axis=0)
    squeezed = centre + 0.95 * (pack.positions - centre)
    for atom, p in enumerate(squeezed, start=1):
        spheres.move(lmp, atom, *p)
    f = spheres.forces(lmp)
    expected, contacts = brute_force(squeezed, r, pack.positions, bonds)
    assert nb > 900 and contacts > 200
    scale = np.abs(expected).max()
    np.testing.assert_allclose(f, expected, rtol=0, atol=1e-12 * scale)
    lmp.close()


@pytest.mark.parametrize("newton", ["on", "off"])
def test_contacts_after_long_runs_of_atoms_without_any(newton):
    """The contact list stores each contact's first atom as a step of at most 255 from the
    one before: overlapping pairs separated by runs of 254 to 600 isolated spheres (atom IDs
    in creation order) get the forces of the brute-force sum."""
    r = 1e-3
    atoms, row = [], 0
    for isolated in (0, 254, 255, 256, 600, 3):
        for n in range(isolated):                    # 3.5 mm apart: no contact
            atoms.append((-0.045 + 3.5e-3 * (n % 25), -0.045 + 3.5e-3 * (n // 25),
                          -0.045 + 3.5e-3 * row, r))
        row += 1
        z = -0.045 + 3.5e-3 * row
        atoms += [(0.0, 0.0, z, r), (1.9e-3, 0.0, z, r)]
        row += 1
    lmp = spheres.system(atoms, bond=False, newton=newton)
    f = spheres.forces(lmp)
    x, radii = np.array([a[:3] for a in atoms]), np.full(len(atoms), r)
    expected, contacts = brute_force(x, radii, x, np.zeros((0, 2), dtype=int))
    assert contacts == 6 and len(atoms) > 1300
    np.testing.assert_allclose(f, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
    lmp.close()
