"""The README's example input and the neighbour styles it can use."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bondgran.engine import ROOT
from lmpscripts import preamble, runs_ok

README = Path(__file__).resolve().parents[1] / "README.md"


def readme_example():
    text = README.read_text()
    start = text.index("names only the styles")
    return re.search(r"```\n(.*?)```", text[start:], re.S).group(1)


@pytest.mark.slow
def test_the_readme_example_runs(small_run, tmp_path):
    (tmp_path / "pack.data").write_bytes((small_run / "pack" / "pack.data").read_bytes())
    out = runs_ok(tmp_path, readme_example())
    assert "bondgran/create:" in out
    rows = [line.split() for line in out.splitlines() if re.match(r"\s+100 ", line)]
    assert rows, out[-2000:]
    bonds, tension, compression = (int(v) for v in rows[-1][1:4])
    assert bonds > 0 and tension == compression == 0
    assert float(rows[-1][4]) >= 0 and float(rows[-1][5]) >= 0
    assert (tmp_path / "breaks.txt").exists()


@pytest.mark.slow
def test_the_readme_python_examples_run(small_run):
    """The MDAnalysis examples of 'Opening the results', on the small scene's results; the
    one through bondgran.universe prints no warning."""
    text = README.read_text()
    start = text.index("## Outputs and how to open them")
    section = text[start:text.index("\n## ", start + 1)]
    plain, ours = re.findall(r"```python\n(.*?)```", section, re.S)
    for code, quiet in ((plain, False), (ours, True)):
        proc = subprocess.run([sys.executable, "-c",
                               code.replace("results/reference", str(small_run))],
                              capture_output=True, text=True, cwd=ROOT,
                              env={"PYTHONPATH": str(ROOT / "scripts")})
        assert proc.returncode == 0, proc.stderr[-3000:]
        if quiet:
            assert proc.stderr == "", proc.stderr
            assert "'breaks':" in proc.stdout        # BreakMap's counts, the last line


FORCES = preamble("m m m") + """
bondgran/read_data {data} nocoeff
pair_style bondgran/contact
pair_coeff * * 1000
bond_style bondgran
bond_coeff * 1000 1e-3 1e-3
comm_modify cutoff 0.013
neighbor 5e-4 {style}
{collections}
neigh_modify every 1 delay 0 check yes
displace_atoms all random 2e-4 2e-4 2e-4 8123 units box
run 0 post no
write_dump all custom forces.txt id fx fy fz modify sort id format float %.17g
"""


@pytest.mark.slow
def test_neighbor_multi_gives_the_same_forces_as_bin(small_run, tmp_path):
    """Size-aware collections (atom2cut/radii2cut) find the same contacts as plain binning."""
    forces = {}
    for style, collections in (("bin", ""),
                               ("multi", "neigh_modify collection/interval 3 0.0034 0.0056 0.0101")):
        folder = tmp_path / style
        folder.mkdir()
        runs_ok(folder, FORCES.format(data=small_run / "bond" / "bonded.data", style=style,
                                      collections=collections))
        forces[style] = np.loadtxt(folder / "forces.txt", skiprows=9)
    f = forces["bin"][:, 1:]
    assert np.count_nonzero(np.linalg.norm(f, axis=1)) > 0.9 * len(f)   # displaced: loaded
    np.testing.assert_allclose(forces["multi"][:, 1:], f, rtol=0,
                               atol=1e-12 * np.abs(f).max())


@pytest.mark.slow
def test_compress_script_runs_without_python_into_a_new_folder(small_run, tmp_path):
    """inputs/compress.in as the README shows it, with only -var values: it makes -var out."""
    from bondgran.engine import INPUTS, run_subprocess
    from bondgran.pipeline.runfolder import RunFolder
    out = tmp_path / "new" / "run"
    run_subprocess(INPUTS / "compress.in", {"data": small_run / "bond" / "bonded.data", "out": out,
                                       "steps": 20, "dump1": 5, "dump2": 10, "dump3": 15,
                                       "dump4": 20})
    table = RunFolder(out).steps
    assert table["step"][-1] == 20 and table["F_bottom"][-1] > 0
