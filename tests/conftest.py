"""Fixtures: the small reference scene (417 spheres, tests/small_scene.toml) run once per
session as a user runs it, with ./bondgran. (pytest.ini puts scripts/ and tests/ on sys.path.)"""

import os

# before numpy loads its BLAS: OpenBLAS's threads, spinning for a core while LAMMPS runs in
# another process, made a sparse solve of 2457 spheres take 259 s instead of 1 s
os.environ.setdefault("OMP_NUM_THREADS", "1")

import pytest                                            # noqa: E402

from bondgran import engine
from helpers import SMALL_PACK, SMALL_SCENE, bondgran    # noqa: E402


def pytest_configure(config):
    """An error in a test's in-process LAMMPS ends the pytest process (Debian's LAMMPS has no
    C++ exceptions), before pytest reports anything: its ERROR line goes to the stderr the
    session started with, past the output capture (tests/spheres.py)."""
    engine.ERRORS_FD = os.dup(2)


@pytest.fixture(scope="session")
def small_run(tmp_path_factory):
    """results of './bondgran run --config tests/small_scene.toml --pack
    tests/data/small_pack.data' (1 rank): the committed pack bonded and crushed."""
    out = tmp_path_factory.mktemp("small") / "np1"
    bondgran("run", "--config", SMALL_SCENE, "--pack", SMALL_PACK, "--out", out)
    return out


@pytest.fixture(scope="session")
def movie_run(small_run):
    """The small scene's crush run again with snapshots every 100 steps as well (a movie:
    12 frames, bonds breaking between them): './bondgran compress ... --dump-every 100'."""
    out = small_run.parent / "movie"
    bondgran("compress", small_run / "bond" / "bonded.data", "--scene", "crush", "--config",
             SMALL_SCENE, "--dump-every", 100, "--out", out)
    return out
