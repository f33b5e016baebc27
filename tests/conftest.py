"""Shared set-up: the bondgran package on sys.path, and the small reference scene (417 spheres,
tests/small_scene.toml) run once per session as a user runs it, with ./bondgran."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bondgran.engine import subprocess_env  # noqa: E402

SMALL_SCENE = Path(__file__).parent / "small_scene.toml"


def bondgran(*args, check=True, timeout=900):
    """Runs ./bondgran ARGS; returns the CompletedProcess (fails the test if it failed)."""
    proc = subprocess.run([str(ROOT / "bondgran"), *map(str, args)], capture_output=True,
                          text=True, timeout=timeout, env=subprocess_env())
    if check and proc.returncode != 0:
        raise AssertionError(f"exit {proc.returncode}: {args}\n" + proc.stdout[-3000:]
                             + proc.stderr[-3000:])
    return proc


@pytest.fixture(scope="session")
def small_run(tmp_path_factory):
    """results of './bondgran run --config tests/small_scene.toml' (1 rank)."""
    out = tmp_path_factory.mktemp("small") / "np1"
    bondgran("run", "--config", SMALL_SCENE, "--out", out)
    return out
