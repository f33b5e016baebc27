"""engine.py's runs of input scripts as subprocesses: runs started at once each report, a failed
one gives its error, and a timeout kills every process of every run."""

import subprocess
import time

import pytest

from bondgran.engine import run_subprocesses
from lmpscripts import create, run, styles, two_spheres


def test_runs_started_at_once_each_report_and_a_failed_one_is_its_error(tmp_path):
    """The benchmarks start independent runs together (bench --parts ranks): each gives its
    own complete output, the same for the same script; one mistake is LAMMPS's error."""
    path = tmp_path / "in.ok"
    path.write_text(two_spheres() + styles() + create() + run() + "print \"x2 $(x[2])\"\n")
    procs = run_subprocesses(path, copies=2, cwd=tmp_path, timeout=120)
    assert len(procs) == 2
    finals = [[line for line in p.stdout.splitlines() if line.startswith("x2 ")] for p in procs]
    assert len(finals[0]) == 1 and finals[0] == finals[1], finals
    bad = tmp_path / "in.bad"
    bad.write_text(two_spheres() + styles(k=-5) + create() + run())
    with pytest.raises(RuntimeError, match="stiffness k = -5 must be finite and > 0"):
        run_subprocesses(bad, copies=2, cwd=tmp_path, timeout=120)


@pytest.mark.slow
def test_runs_started_at_once_overlap_and_a_timeout_kills_every_process(tmp_path):
    """Two runs of 3 s each finish within 5 s only if they run at the same time; at a timeout
    no process of any run is left, /usr/bin/time's child and what it started included."""
    path = tmp_path / "in.sleep"
    path.write_text("shell sleep 3\n")
    run_subprocesses(path, copies=2, cwd=tmp_path, timeout=5)
    path.write_text("shell sleep 30.25\n")
    with pytest.raises(subprocess.TimeoutExpired):
        run_subprocesses(path, copies=2, cwd=tmp_path, timeout=1, peak_memory=True)
    time.sleep(0.5)
    left = subprocess.run(["pgrep", "-f", "sleep 30.25"], capture_output=True, text=True)
    assert left.stdout == "", left.stdout
