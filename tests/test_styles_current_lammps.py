"""The styles on a current LAMMPS (scripts/build_current_lammps.sh VERSION): loaded as a
plugin, they give the Debian 12 build's results. Run with

    BONDGRAN_CURRENT_LMP=.cache/lammps-20250204/build/lmp /usr/bin/python3 -m pytest -q \\
        tests/test_styles_current_lammps.py

(the plugin is taken from build-VERSION/, VERSION from that path, or from
BONDGRAN_CURRENT_PLUGINS); skipped without it."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from bondgran.formats import datafile
from bondgran.scene import load as load_scene
from bondgran.engine import INPUTS, ROOT
from helpers import bondgran

LMP = os.environ.get("BONDGRAN_CURRENT_LMP")
LMP = str(Path(LMP).resolve()) if LMP else None
VERSION = Path(LMP).parent.parent.name.removeprefix("lammps-") if LMP else ""
PLUGINS = Path(os.environ.get("BONDGRAN_CURRENT_PLUGINS", ROOT / f"build-{VERSION}"))
pytestmark = pytest.mark.skipif(
    not LMP or not (PLUGINS / "libbondgran_plugin.so").exists(),
    reason="no current LAMMPS: run scripts/build_current_lammps.sh and set "
           "BONDGRAN_CURRENT_LMP=.cache/lammps-20250204/build/lmp")


def current(script, variables, cwd, log):
    """The current lmp on an input script, the plugin loaded at start-up (LAMMPS_PLUGIN_PATH),
    with -var inputs as engine.lammps_args gives every run (the scripts include material.in
    from there)."""
    args = [LMP, "-in", str(script), "-log", str(log), "-screen", "none"]
    for name, value in {"inputs": INPUTS, **variables}.items():
        args += ["-var", name, str(value)]
    env = dict(os.environ, LAMMPS_PLUGIN_PATH=str(PLUGINS), OMP_NUM_THREADS="1")
    proc = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, Path(log).read_text()[-3000:] if Path(log).exists() else proc
    return Path(log).read_text()


def test_the_plugin_registers_every_style(tmp_path):
    (tmp_path / "in.list").write_text("plugin list\n")
    text = current(tmp_path / "in.list", {}, tmp_path, tmp_path / "log")
    for style, name in (("pair", "bondgran/contact"), ("bond", "bondgran"),
                        ("fix", "wall/bondgran"), ("fix", "bondgran/damping"),
                        ("compute", "bondgran/dt"), ("compute", "bondgran/bond/local"),
                        ("compute", "bondgran/bonds/atom"), ("compute", "bondgran/balance"),
                        ("compute", "bondgran/strain"), ("command", "bondgran/create"),
                        ("command", "bondgran/pack"), ("command", "bondgran/read_data"),
                        ("command", "bondgran/write_data"), ("fix", "BONDGRAN/BREAKS")):
        assert f"{style} style plugin {name}\n" in text, name
    assert text.startswith("LAMMPS (")


# versions that compute a sphere's mass from its data file as Debian 12's LAMMPS does (4 pi / 3 r^3
# rho); 4 Jul 2026 writes MY_4PI3 r^3 rho, which rounds otherwise in the last place
SAME_MASSES = ("4 Feb 2025",)


@pytest.mark.slow
@pytest.mark.parametrize("scene", ["literal", "crush"])
def test_a_compress_run_is_the_debian_12_builds(small_run, tmp_path, scene):
    """The same bonded data file: the same bonds at every step and the same breaks in the same
    order; where the version computes the spheres' masses as Debian 12's LAMMPS does, the
    table, the break log and the snapshots byte for byte and the bond dump too, but for its
    header line (the 2025 LAMMPS leaves out a trailing space); else the forces to 1e-9 of their
    largest and the positions to 1e-9 m (the masses' last-place rounding, grown by the
    crush)."""
    from bondgran.formats import breaklog, dumpfile, steptable
    variables = json.loads((small_run / scene / "run.json").read_text())["variables"]
    variables.update(data=small_run / "bond" / "bonded.data", out=tmp_path / scene)
    log = current(INPUTS / "compress.in", variables, tmp_path, tmp_path / f"{scene}.log")
    ours, theirs = tmp_path / scene, small_run / scene
    a, b = steptable.read(ours / "steps.dat"), steptable.read(theirs / "steps.dat")
    np.testing.assert_array_equal(a["bonds"], b["bonds"])
    la, lb = np.asarray(breaklog.read(ours / "breaks.txt")), np.asarray(
        breaklog.read(theirs / "breaks.txt"))
    assert la.shape == lb.shape
    if len(lb):
        np.testing.assert_array_equal(la[:, :4], lb[:, :4])       # step, atoms, kind
    if any(f"LAMMPS ({version}" in log for version in SAME_MASSES):
        for name in ("steps.dat", "breaks.txt", "snap.lammpstrj"):
            assert (ours / name).read_bytes() == (theirs / name).read_bytes(), name
        mine = [line.rstrip() for line in (ours / "bonds.dump").read_text().splitlines()]
        assert mine == [line.rstrip() for line in (theirs / "bonds.dump").read_text()
                        .splitlines()]
        return
    for name in ("F_top", "F_bottom"):
        assert np.max(np.abs(a[name] - b[name])) <= 1e-9 * np.max(np.abs(b[name])), name
    fa = dumpfile.read(ours / "snap.lammpstrj")[-1].columns
    fb = dumpfile.read(theirs / "snap.lammpstrj")[-1].columns
    assert max(np.abs(fa[k] - fb[k]).max() for k in "xyz") < 1e-9


def test_the_pack_and_bond_stages_agree_but_for_the_diameters_last_digits(tmp_path):
    """The geometric pack and the bond rule of 1000 spheres on both builds: the same positions
    and bonds bit for bit; the diameters within 2 units in the last place, since LAMMPS 4 Feb
    2025's write_data prints per-atom scalars with 16 significant digits ({:.16}), not the 17
    that give every double back."""
    sets = ["--set", "pack.N=1000", "--set", "pack.side=0.0342"]
    bondgran("--quiet", "pack", *sets, "--out", tmp_path / "old")
    bondgran("--quiet", "bond", tmp_path / "old" / "pack.data", *sets, "--out",
             tmp_path / "old" / "bond")
    bond = json.loads((tmp_path / "old" / "bond" / "bond.json").read_text())
    pack = load_scene(None, [item for item in sets if item != "--set"])["pack"]
    variables = {k: pack[k] for k in ("N", "seed", "side", "dmin", "dmax", "q", "density",
                                      "tolerance")}
    variables.update(method="geometric", out=tmp_path / "pack.data")
    current(INPUTS / "pack.in", variables, tmp_path, tmp_path / "pack.log")
    current(INPUTS / "bond.in", {"pack": tmp_path / "pack.data", "d0": repr(bond["d0"]),
                                 "dp": repr(bond["dp"]), "out": tmp_path / "bonded.data"},
            tmp_path, tmp_path / "bond.log")
    ours = datafile.read(tmp_path / "bonded.data")
    theirs = datafile.read(tmp_path / "old" / "bond" / "bonded.data")
    np.testing.assert_array_equal(ours.positions, theirs.positions)
    np.testing.assert_array_equal(ours.bonds, theirs.bonds)
    np.testing.assert_array_equal(ours.reference, theirs.reference)
    np.testing.assert_allclose(ours.diameters, theirs.diameters, rtol=5e-16, atol=0)
