"""The styles on a current LAMMPS (4 Feb 2025, scripts/build_current_lammps.sh): loaded as a
plugin, they give the Debian 12 build's results. Run with

    BONDGRAN_CURRENT_LMP=.cache/lammps-current/build/lmp /usr/bin/python3 -m pytest -q \\
        tests/test_current_lammps.py

(the plugin is taken from build-current/, or BONDGRAN_CURRENT_PLUGINS); skipped without it."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from bondgran import datafile
from bondgran.scene import load as load_scene
from bondgran.engine import INPUTS, ROOT
from helpers import bondgran

LMP = os.environ.get("BONDGRAN_CURRENT_LMP")
PLUGINS = Path(os.environ.get("BONDGRAN_CURRENT_PLUGINS", ROOT / "build-current"))
pytestmark = pytest.mark.skipif(
    not LMP or not (PLUGINS / "libbondgran_plugin.so").exists(),
    reason="no current LAMMPS: run scripts/build_current_lammps.sh and set "
           "BONDGRAN_CURRENT_LMP=.cache/lammps-current/build/lmp")


def current(script, variables, cwd, log):
    """The current lmp on an input script, the plugin loaded at start-up (LAMMPS_PLUGIN_PATH)."""
    args = [LMP, "-in", str(script), "-log", str(log), "-screen", "none"]
    for name, value in variables.items():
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
    assert "LAMMPS (4 Feb 2025" in text


@pytest.mark.parametrize("scene", ["literal", "crush"])
def test_a_compress_run_is_the_debian_12_builds_byte_for_byte(small_run, tmp_path, scene):
    """The same bonded data file: the table, the break log and the snapshots as the Debian 12
    build wrote them, byte for byte; the bond dump too, but for its header line (the 2025
    LAMMPS leaves out a trailing space)."""
    variables = json.loads((small_run / scene / "run.json").read_text())["variables"]
    variables.update(data=small_run / "bond" / "bonded.data", out=tmp_path / scene)
    current(INPUTS / "compress.in", variables, tmp_path, tmp_path / f"{scene}.log")
    for name in ("steps.dat", "breaks.txt", "snap.lammpstrj"):
        assert (tmp_path / scene / name).read_bytes() == (small_run / scene / name).read_bytes(), \
            name
    ours = [line.rstrip() for line in (tmp_path / scene / "bonds.dump").read_text().splitlines()]
    theirs = [line.rstrip() for line in (small_run / scene / "bonds.dump").read_text()
              .splitlines()]
    assert ours == theirs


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
