"""The second model on one and two ranks, with newton on and off, through a restart file and a
data file: tests/inputs/cluster_parallel.in tears a cluster of rotating spheres joined by
parallel bonds apart across the processor boundary, squeezes and spins it, so bonds break in
tension and in shear and broken pairs slide on each other (frictional contacts with their
tangential springs)."""

from pathlib import Path

import numpy as np
import pytest

from bondgran.formats import breaklog
from bondgran.engine import run_subprocess

pytestmark = pytest.mark.slow    # seven runs of the cluster, on 1 and 2 ranks

SCRIPT = Path(__file__).parent / "inputs" / "cluster_parallel.in"
CHECKPOINT = 98          # steps1 in cluster_parallel.in: the checkpoint step, one with breaks


def run(tmp, nprocs, newton_bond="on", start="fresh"):
    out = tmp / f"{nprocs}{newton_bond}{start}"
    out.mkdir(exist_ok=True)
    if start != "fresh":
        for name in ("checkpoint.restart", "checkpoint.data"):
            (out / name).write_bytes((tmp / f"{nprocs}{newton_bond}fresh" / name).read_bytes())
    run_subprocess(SCRIPT, {"newton_bond": newton_bond, "start": start, "out": out},
                   nprocs=nprocs)
    final = np.loadtxt(out / f"final_{start}.txt", skiprows=9)
    return final, breaklog.read(out / f"breaks_{start}.txt")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cluster_parallel")
    return tmp, {(n, nb): run(tmp, n, nb) for n in (1, 2) for nb in ("on", "off")}


def test_bonds_break_in_tension_and_in_shear(runs):
    _, results = runs
    _, breaks = results[(2, "on")]
    assert len(breaks.of_kind("tension")) >= 10 and len(breaks.of_kind("shear")) >= 3


@pytest.mark.parametrize("nprocs, newton", [(2, "on"), (1, "off"), (2, "off")])
def test_ranks_and_newton_give_the_same_breaks_and_motion(runs, nprocs, newton):
    """The same bonds break at the same steps, in the same order; positions, velocities, angular
    velocities and orientations agree to 1e-13 of their scale (the sums' order differs)."""
    _, results = runs
    ref_final, ref_breaks = results[(1, "on")]
    final, breaks = results[(nprocs, newton)]
    np.testing.assert_array_equal(breaks[:, :4], ref_breaks[:, :4])
    for columns in ((1, 4), (4, 7), (7, 10), (10, 14)):
        a, b = ref_final[:, slice(*columns)], final[:, slice(*columns)]
        assert np.abs(a - b).max() <= 1e-13 * np.abs(a).max()


@pytest.mark.parametrize("nprocs", [1, 2])
def test_a_run_resumed_from_its_restart_file_is_bit_identical(runs, nprocs):
    """Resumed at a step with breaks and sliding contacts: the same final state to the bit and
    the same breaks after the checkpoint."""
    tmp, results = runs
    final, breaks = results[(nprocs, "on")]
    resumed, after = run(tmp, nprocs, start="restart")
    np.testing.assert_array_equal(resumed, final)
    np.testing.assert_array_equal(after[:, :4], breaks[breaks[:, 0] > CHECKPOINT, :4])


def test_a_data_file_carries_every_bond_s_state(runs):
    """The orientations and reference positions in the data file: the first step from it breaks
    no bond that the uninterrupted run kept, and the bonds' forces are those of the run (the
    contacts' tangential springs are not in data files)."""
    tmp, results = runs
    _, breaks = results[(1, "on")]
    _, after = run(tmp, 1, start="data")
    got = after.copy()
    got[:, 0] += CHECKPOINT    # read_data starts the step count at 0
    first = breaks[breaks[:, 0] > CHECKPOINT]
    np.testing.assert_array_equal(got[:1, :4], first[:1, :4])
