"""The parallel bond (bond_style bondgran/parallel) against LAMMPS's bond bpm/rotational in a
current LAMMPS (scripts/build_current_lammps.sh), on one bonded block: 63 equal touching spheres
on an FCC lattice, moved by a strain eps and turned by theta, every sphere at random, the same
in both. With matched stiffnesses (Kr = kn A, Ks = ks A, Kt = ks J, Kb = kn I; touching
equal spheres, where both laws put the shear spring's lever at half the centre distance) their
forces and torques agree to the order the two formulations differ by: a relative difference of
the order of max(eps, theta), linear in it. Run with

    BONDGRAN_CURRENT_LMP=.cache/lammps-20250204/build/lmp /usr/bin/python3 -m pytest -q \\
        tests/test_styles_bpm_rotational.py

(the plugin from build-VERSION/, as for the other current-LAMMPS tests); skipped without it."""

import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from bondgran.engine import ROOT

LMP = os.environ.get("BONDGRAN_CURRENT_LMP")
LMP = str(Path(LMP).resolve()) if LMP else None
VERSION = Path(LMP).parent.parent.name.removeprefix("lammps-") if LMP else ""
PLUGINS = Path(os.environ.get("BONDGRAN_CURRENT_PLUGINS", ROOT / f"build-{VERSION}"))
pytestmark = pytest.mark.skipif(
    not LMP or not (PLUGINS / "libbondgran_plugin.so").exists(),
    reason="no current LAMMPS: run scripts/build_current_lammps.sh and set "
           "BONDGRAN_CURRENT_LMP=.cache/lammps-20250204/build/lmp")

SCRIPT = Path(__file__).parent / "inputs" / "fcc_parallel.in"
R = 1e-3
ATOMS = 63


def forces(tmp_path, law, displacements, axes, angles):
    """(forces, torques) of the block under `law` after moving and turning every sphere."""
    lines = []
    for i, (d, axis, angle) in enumerate(zip(displacements, axes, angles), start=1):
        lines += [f"group g{i} id {i}",
                  f"displace_atoms g{i} move {d[0]!r} {d[1]!r} {d[2]!r} units box",
                  f"group g{i} delete"]
        if law == "bpm":
            lines.append(f"set atom {i} quat {axis[0]!r} {axis[1]!r} {axis[2]!r} "
                         f"{math.degrees(angle)!r}")
        else:
            q = [math.cos(angle / 2), *(math.sin(angle / 2) * axis)]
            lines += [f"set atom {i} d2_bgquat[{c + 1}] {q[c]!r}" for c in range(4)]
    deform, out = tmp_path / f"{law}.deform", tmp_path / f"{law}.dump"
    deform.write_text("\n".join(lines) + "\n")
    env = dict(os.environ, LAMMPS_PLUGIN_PATH=str(PLUGINS), OMP_NUM_THREADS="1")
    proc = subprocess.run([LMP, "-in", str(SCRIPT), "-var", "law", law, "-var", "deform",
                           str(deform), "-var", "out", str(out), "-log", "none", "-screen",
                           "none"], env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    rows = np.loadtxt(out, skiprows=9)
    assert len(rows) == ATOMS
    return rows[:, 1:4], rows[:, 4:7]


@pytest.mark.parametrize("strain, theta", [(1e-5, 1e-4), (1e-4, 1e-5), (1e-3, 1e-4)])
def test_the_parallel_bond_agrees_with_bpm_rotational_to_the_order_of_the_deformation(
        tmp_path, strain, theta):
    rng = np.random.default_rng(5)
    displacements = rng.normal(size=(ATOMS, 3)) * strain * R
    axes = rng.normal(size=(ATOMS, 3))
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    angles = rng.normal(size=ATOMS) * theta
    ours = forces(tmp_path, "bondgran", displacements, axes, angles)
    theirs = forces(tmp_path, "bpm", displacements, axes, angles)
    order = max(strain, theta)
    for mine, bpm in zip(ours, theirs):
        scale = np.abs(mine).max()
        difference = np.abs(mine - bpm).max() / scale
        assert difference < 2 * order, (difference, order)
        assert difference > 1e-3 * order     # two laws, not one: they differ at this order
