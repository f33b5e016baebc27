"""Small LAMMPS systems for the style tests: a few spheres, optionally bonded, in SI units."""

import numpy as np

from bondgran.engine import PREAMBLE, new_lammps

RHO = 1000.0


def sphere_mass(r):
    return RHO * 4.0 / 3.0 * np.pi * r**3


def system(atoms, types=None, ntypes=1, k=1000.0, tension=1e-3, compression=1e-3, kc=1000.0,
           bond=True, d0=1e-3, dp=1e-3, newton="on", half_box=0.05, skin=1e-3, ghost=0.03,
           pair=True, bond_settings="", extra=(), boundary="f f f", box=None):
    """A lammps object holding spheres atoms = [(x, y, z, r), ...] (IDs 1..n in that order),
    of atom types `types` (default all 1), in the box [-half_box, half_box]^3 or box =
    (xlo, xhi, ylo, yhi, zlo, zhi).

    bond=True applies the bond rule (bondgran/create with d0, dp) before anything runs.
    """
    lmp = new_lammps(screen=False)    # errors only (conftest.py)
    h = half_box
    box = box or (-h, h, -h, h, -h, h)
    lmp.commands_string(f"""
        boundary {boundary}
        newton {newton}
        {PREAMBLE}
        atom_modify sort 0 0
        region box block {" ".join(repr(float(b)) for b in box)}
        create_box {ntypes} box bond/types 1 extra/bond/per/atom 8 extra/special/per/atom 8
        """)
    types = types or [1] * len(atoms)
    for n, (x, y, z, r) in enumerate(atoms, start=1):
        lmp.command(f"create_atoms {types[n - 1]} single {x!r} {y!r} {z!r}")
        lmp.command(f"set atom {n} diameter {2 * r!r} density {RHO}")
    if pair:
        lmp.command("pair_style bondgran/contact")
        lmp.command(f"pair_coeff * * {kc!r}")
    lmp.commands_string(f"""
        bond_style bondgran {bond_settings}
        bond_coeff 1 {k!r} {tension!r} {compression!r}
        neighbor {skin} bin
        neigh_modify every 1 delay 0 check yes
        comm_modify cutoff {ghost}
        """)
    if bond:
        lmp.command(f"bondgran/create all 1 {d0!r} {dp!r}")
    for line in extra:
        lmp.command(line)
    return lmp


def by_id(lmp, name):
    """Per-atom array `name` of all (serial) atoms, ordered by atom ID."""
    ids = lmp.numpy.extract_atom("id")
    order = np.argsort(ids)
    return np.array(lmp.numpy.extract_atom(name))[order]


def forces(lmp):
    lmp.command("run 0 post no")
    return by_id(lmp, "f")


def move(lmp, atom, x=None, y=None, z=None):
    """Place atom `atom` exactly (set atom ... x with 17 digits)."""
    for axis, value in (("x", x), ("y", y), ("z", z)):
        if value is not None:
            lmp.command(f"set atom {atom} {axis} {value!r}")


def nbonds(lmp):
    return int(lmp.get_thermo("bonds"))


def bookkeeping(lmp):
    """(intact bonds, broken in tension, broken in compression, energy of broken bonds)."""
    return tuple(lmp.extract_fix("bondgran", 0, 1, i) for i in range(4))
