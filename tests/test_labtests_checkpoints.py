"""A uniaxial test with checkpoints (ucs.restart_every), killed part-way and continued with
'resume' on its folder, ends with the files of the same test run uninterrupted, byte for byte
(its local damping's set-up after the restart included: fix bondgran/damping's stored signs);
what resume refuses."""

import os
import signal
import subprocess

import pytest

from bondgran import engine
from bondgran.errors import OutputError
from bondgran.formats import runinfo
from bondgran.commands.scenes import RESUMABLE
from bondgran.labtests import base, checkpoints
from bondgran.pipeline.compress import complete_restart
from helpers import COMMAND, SMALL_PACK, SMALL_SCENE, bondgran

# the parallel model on the small pack, slowed to 500 transits (~20 000 steps, ~7 s on 1 rank)
# so that a kill lands part-way; a restart file every 2000 steps
TEST = ["ucs", "--config", SMALL_SCENE, "--pack", SMALL_PACK, "--set", "material.model=parallel",
        "--set", "ucs.restart_every=2000", "--set", "ucs.transits=500"]
FILES = ("ucs.dat", "breaks.txt", "snap.lammpstrj", "bonds.dump")


def killed_part_way(out, nprocs):
    """The test started into `out` and killed (with all its ranks) once its third restart file
    is complete."""
    proc = subprocess.Popen([str(COMMAND), "--quiet", *map(str, TEST), "--np", str(nprocs),
                             "--out", str(out)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, env=engine.subprocess_env(),
                            start_new_session=True)
    third = out / "test" / "restart.6000"
    try:
        while not complete_restart(third):
            assert proc.poll() is None, "the test ended before its third restart file: " + \
                proc.stderr.read().decode()
            try:
                proc.wait(timeout=0.1)
            except subprocess.TimeoutExpired:
                pass
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert not (out / "test" / runinfo.TEST_INFO).exists(), "killed after the test ended"


@pytest.mark.parametrize("nprocs", [1, pytest.param(2, marks=pytest.mark.slow)])
def test_a_killed_uniaxial_test_resumes_to_the_uninterrupted_files(tmp_path, nprocs):
    whole = tmp_path / "whole"
    bondgran("--quiet", *TEST, "--np", nprocs, "--out", whole)
    part = tmp_path / "part"
    killed_part_way(part, nprocs)
    resumed = bondgran("--quiet", "resume", part / "test")
    assert "ucs: resuming" in resumed.stdout and "UCS " in resumed.stdout
    for name in FILES:
        assert (part / "test" / name).read_bytes() == (whole / "test" / name).read_bytes(), name
    # done: its record written, the checkpoints gone, as after an uninterrupted test
    folder = part / "test"
    assert (folder / runinfo.TEST_INFO).exists() and not (folder / base.TEST_START).exists()
    assert not list(folder.glob("restart.*"))
    assert not list((whole / "test").glob("restart.*"))
    # a finished test's folder is taken for one, and refused as such
    again = bondgran("--quiet", "resume", whole / "test", check=False)
    assert again.returncode != 0 and "the test has finished" in again.stdout + again.stderr


def test_what_resume_refuses(tmp_path):
    """A finished test, a test whose script has no checkpoints, a test with no complete restart
    file: each one error that says what to do."""
    runner = engine.Runner(screen=False)
    folder = tmp_path / "t"
    folder.mkdir()
    (folder / runinfo.TEST_INFO).write_text("{}")
    with pytest.raises(OutputError, match="the test has finished"):
        checkpoints.resume_test(runner, folder, RESUMABLE)
    (folder / runinfo.TEST_INFO).unlink()
    runinfo.write(folder / base.TEST_START, {"test": "direct tension", "ranks": 1, "variables": {}})
    with pytest.raises(OutputError, match="a direct tension test cannot be resumed"):
        checkpoints.resume_test(runner, folder, RESUMABLE)
    runinfo.write(folder / base.TEST_START, {"test": "uniaxial compression", "ranks": 1, "variables": {}})
    (folder / "restart.2000").write_bytes(b"cut short")
    with pytest.raises(OutputError, match="no complete restart.<step> file to continue from "
                                          r"\(run the test with --set ucs.restart_every=N\)"):
        checkpoints.resume_test(runner, folder, RESUMABLE)
