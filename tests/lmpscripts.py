"""Small LAMMPS input scripts run with lmp_bondgran in a subprocess, for outcomes that end the
process (errors) or must not depend on the in-process Python module.

A script is built from parts with parameters, e.g. two_spheres() + styles(k=1e9) + create() +
run(dt=1e-3): a variant names what it changes, so that no edit of a shared line can silently
turn it into the base script.
"""

from bondgran.engine import PREAMBLE, run_subprocess


def preamble(boundary="f f f"):
    """The box's boundary, then the opening of every bondgran script (engine.PREAMBLE)."""
    return f"boundary {boundary}\n{PREAMBLE}"


def two_spheres(x2=0.0021, reference_fix=None, special_bonds=None):
    """Two unbonded spheres of diameter 2 mm at x = 0 and x = x2 in a 10 cm box, after the
    preamble; reference_fix (a fix command, defined before the box) or special_bonds (its
    arguments) instead of what the styles would set up. The per-type mass of the hybrid style
    is unused (each sphere has its own), but a data file needs it set: LAMMPS leaves it
    uninitialised, and write_data writes whatever is there."""
    script = preamble()
    if reference_fix is not None:
        script += f"{reference_fix}\n"
    if special_bonds is not None:
        script += f"special_bonds {special_bonds}\n"
    return script + f"""
region box block -0.05 0.05 -0.05 0.05 -0.05 0.05
create_box 1 box bond/types 1 extra/bond/per/atom 4 extra/special/per/atom 4
create_atoms 1 single 0 0 0
create_atoms 1 single {x2:g} 0 0
set group all diameter 0.002 density 1000
mass * 1.0
"""


def styles(k=1000, ghost=0.01, settings=""):
    """The bondgran styles: bond stiffness k, break limits 1 mm, contact stiffness 1000,
    comm_modify cutoff ghost; settings: bond_style bondgran's keywords."""
    return f"""
pair_style bondgran/contact
pair_coeff * * 1000
bond_style bondgran {settings}
bond_coeff 1 {k:g} 1e-3 1e-3
neighbor 0.001 bin
neigh_modify every 1 delay 0 check yes
comm_modify cutoff {ghost:g}
"""


def create(group="all", dp=1e-4):
    """The bond rule on `group`: gaps up to 0.2 mm, overlaps up to dp."""
    return f"bondgran/create {group} 1 2e-4 {dp:g}\n"


def run(steps=10, dt=1e-4):
    return f"fix move all nve\ntimestep {dt:g}\nrun {steps}\n"


def fails_with(tmp_path, script, message, nprocs=1):
    path = tmp_path / "in.test"
    path.write_text(script)
    proc = run_subprocess(path, nprocs=nprocs, cwd=tmp_path, check=False, timeout=120)
    output = proc.stdout + proc.stderr
    assert proc.returncode != 0, output[-2000:]
    errors = [line for line in output.splitlines() if "ERROR" in line]
    assert errors, output[-2000:]
    assert message in errors[0], errors[0]
    return errors[0]


def runs_ok(tmp_path, script, nprocs=1):
    """Runs the script; returns LAMMPS's output (fails the test with it if the run failed)."""
    path = tmp_path / "in.test"
    path.write_text(script)
    proc = run_subprocess(path, nprocs=nprocs, cwd=tmp_path, check=False, timeout=300)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    return proc.stdout
