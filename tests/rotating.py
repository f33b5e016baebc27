"""Small LAMMPS systems of the second model for the style tests: rotating spheres joined by
bond_style bondgran/parallel, with pair_style bondgran/friction, in SI units; and the algebra to
state their answers (quaternions, rotations)."""

import math

import numpy as np

from bondgran.engine import PREAMBLE, new_lammps

RHO = 2650.0


def sphere_mass(r):
    return RHO * 4.0 / 3.0 * math.pi * r ** 3


def quat(axis, angle):
    """The unit quaternion (w, x, y, z) of a rotation by `angle` about `axis`."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.array([math.cos(angle / 2), *(math.sin(angle / 2) * axis)])


def qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def rotate(q, v):
    u = np.asarray(q[1:], float)
    t = 2.0 * np.cross(u, v)
    return np.asarray(v, float) + q[0] * t + np.cross(u, t)


def system(atoms, kn=1e12, ks=4e11, lam=1.0, tension=1e9, cohesion=1e9, bond_extra="",
           kc=1e12, kt=4e11, mu=0.5, pair=True, bond=True, d0=2e-4, dp=1e-4, newton="on",
           half_box=0.05, skin=1e-3, ghost=0.02, bond_settings="", extra=(), boundary="f f f",
           integrate=True, rolling=0.0):
    """A lammps object holding spheres atoms = [(x, y, z, r), ...] (IDs 1..n), of density RHO,
    bonded by the rule (d0, dp) with bond_style bondgran/parallel (bond_coeff 1 kn ks lam
    tension cohesion bond_extra), pair_style bondgran/friction (kc kt mu [rolling]) if pair, fix
    nve/sphere if integrate, and one run 0 (the bonds are checked before the first run)."""
    lmp = new_lammps(screen=False)
    h = half_box
    lmp.commands_string(f"""
        boundary {boundary}
        newton {newton}
        {PREAMBLE}
        atom_modify sort 0 0
        comm_modify vel yes
        region box block {-h!r} {h!r} {-h!r} {h!r} {-h!r} {h!r}
        create_box 1 box bond/types 1 extra/bond/per/atom 12 extra/special/per/atom 24
        """)
    for n, (x, y, z, r) in enumerate(atoms, start=1):
        lmp.command(f"create_atoms 1 single {x!r} {y!r} {z!r}")
        lmp.command(f"set atom {n} diameter {2 * r!r} density {RHO}")
    if pair:
        lmp.command("pair_style bondgran/friction")
        lmp.command(f"pair_coeff * * {kc!r} {kt!r} {mu!r}"
                    + (f" rolling {rolling!r}" if rolling else ""))
    lmp.commands_string(f"""
        bond_style bondgran/parallel {bond_settings}
        bond_coeff 1 {kn!r} {ks!r} {lam!r} {tension!r} {cohesion!r} {bond_extra}
        neighbor {skin} bin
        neigh_modify every 1 delay 0 check yes
        comm_modify cutoff {ghost}
        """)
    if bond:
        lmp.command(f"bondgran/create all 1 {d0!r} {dp!r}")
    if integrate:
        lmp.command("fix move all nve/sphere")
    for line in extra:
        lmp.command(line)
    lmp.command("compute pe all pe")
    lmp.command("run 0 post no")
    return lmp


def by_id(lmp, name):
    ids = lmp.numpy.extract_atom("id")
    return np.array(lmp.numpy.extract_atom(name))[np.argsort(ids)]


def place(lmp, atom, x=None, q=None):
    """Put atom `atom` at x and give it the orientation q (17 digits)."""
    if x is not None:
        for axis, value in zip("xyz", x):
            lmp.command(f"set atom {atom} {axis} {float(value)!r}")
    if q is not None:
        for c in range(4):
            lmp.command(f"set atom {atom} d2_bgquat[{c + 1}] {float(q[c])!r}")


def evaluate(lmp):
    """(potential energy, forces, torques) of the current state (a run 0)."""
    lmp.command("run 0 post no")
    return lmp.extract_compute("pe", 0, 0), by_id(lmp, "f"), by_id(lmp, "torque")
