"""The contact list that pair bondgran/contact builds itself, against a brute-force sum over all
pairs: a bonded 417-sphere pack squeezed so that hundreds of unbonded pairs overlap (a missed
or a doubled contact, or a bonded pair taken as a contact, changes some sphere's force by
far more than the tolerance)."""

import json

import numpy as np
import pytest

import spheres
from bondgran.formats import datafile
from bondgran.engine import run_subprocess
from helpers import SMALL_PACK
from lmpscripts import preamble, styles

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


@pytest.mark.slow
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


@pytest.mark.parametrize("newton", ["on", "off"])
def test_a_contact_that_forms_between_list_builds_gets_its_force_from_the_step_it_touches(
        newton, tmp_path):
    """The force loop visits the listed pairs within r_i + r_j + skin/4 of the positions they
    were picked at, picked again once a sphere has moved skin/8. Sphere 2 is driven toward
    sphere 1 from a gap of 1.5 mm (left out at the first pick) to an overlap of 0.3 mm, 1.8 mm in
    all, with a 4 mm skin, so LAMMPS never rebuilds its lists in the run: the force on sphere 1
    is k_c A overlap from the step they touch on, and 0 before."""
    r, kc, dt, speed, steps = 1e-3, 1000.0, 1e-3, -0.1, 18
    lmp = spheres.system([(0.0, 0.0, 0.0, r), (2 * r + 1.5e-3, 0.0, 0.0, r)], bond=False,
                         kc=kc, newton=newton, skin=4e-3)
    table = tmp_path / "forces.txt"
    lmp.commands_string(f"""
        group mover id 2
        fix drive mover move linear {speed} 0 0
        timestep {dt}
        variable f1 equal fx[1]
        variable x2 equal x[2]
        fix table all print 1 "$(step) $(v_x2:%.17g) $(v_f1:%.17g)" file {table} screen no
        run {steps}
        """)
    rows = np.loadtxt(table)
    overlap = np.maximum(2 * r - rows[:, 1], 0.0)
    assert overlap[-1] > 2.5e-4 and (overlap == 0).sum() > 10
    np.testing.assert_allclose(rows[:, 2], -kc * np.pi * r * r * overlap, rtol=1e-12, atol=0)
    lmp.close()


@pytest.mark.slow
@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("newton", ["on", "off"])
def test_the_global_energy_the_loops_sum_is_the_sum_of_the_per_atom_energies(
        tmp_path, small_run, nprocs, newton):
    """With only the global energy asked for (compute pe, as the energy ledger of every step
    asks), the bond and contact loops sum it themselves, in ev_tally's halves with newton off;
    with per-atom energies asked for as well, LAMMPS's ev_tally does. The small pack shaken until
    bonds stretch, compress and break and contacts overlap: the two agree to round-off, on 1 and
    2 ranks (pairs across the ranks: each rank its halves)."""
    variables = json.loads((small_run / "crush" / "run.json").read_text())["variables"]
    script = tmp_path / "in.energy"
    script.write_text(preamble() + f"""
newton {newton}
bondgran/read_data {small_run / "bond" / "bonded.data"} nocoeff
""" + styles(ghost=float(variables["ghost"])) + f"""
velocity all create 3e14 4928459 dist gaussian loop geom
fix move all nve
fix bounce all wall/reflect xlo EDGE xhi EDGE ylo EDGE yhi EDGE zlo EDGE zhi EDGE
timestep 1e-3
thermo_style custom step pe f_bondgran[2] f_bondgran[3]
run 60
print "global $(pe:%.17g) $(ebond:%.17g) $(evdwl:%.17g) breaks $(f_bondgran[2]+f_bondgran[3])"
compute atoms all pe/atom
compute total all reduce sum c_atoms
thermo_style custom step c_total
run 0 post no
print "per-atom $(c_total:%.17g)"
""")
    proc = run_subprocess(script, nprocs=nprocs, cwd=tmp_path, check=False, timeout=300)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    line = next(l for l in proc.stdout.splitlines() if l.startswith("global "))
    total, ebond, evdwl, _, breaks = line.split()[1:]
    per_atom = float(next(l for l in proc.stdout.splitlines() if l.startswith("per-atom ")).split()[1])
    assert float(ebond) > 0 and float(evdwl) > 0 and float(breaks) > 0
    assert float(total) == pytest.approx(per_atom, rel=1e-12)
