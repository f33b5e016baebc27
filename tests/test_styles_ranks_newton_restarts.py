"""MPI rank counts, newton_bond on/off, restart and data-file round trips agree.

tests/inputs/cluster.in tears a bonded 6x3x3 cluster apart along x (the plane x = 0 is the
processor boundary with 2 ranks) and squeezes it along y, so bonds break in tension and in
compression, some across the boundary, and the torn slabs drift further apart than the ghost
cut-off while the run goes on.
"""

from pathlib import Path

import numpy as np
import pytest

from bondgran.engine import run_subprocess
from bondgran.formats import breaklog

SCRIPT = Path(__file__).parent / "inputs" / "cluster.in"
GHOST_CUTOFF = 0.008     # comm_modify cutoff in cluster.in
CHECKPOINT = 42          # steps1 in cluster.in: the checkpoint step, one with breaks


def run(tmp, nprocs, newton_bond="on", start="fresh"):
    out = tmp / f"{nprocs}{newton_bond}{start}"
    out.mkdir(exist_ok=True)
    if start != "fresh":        # continue from the checkpoint a fresh run wrote
        for name in ("checkpoint.restart", "checkpoint.data"):
            (out / name).write_bytes((tmp / f"{nprocs}{newton_bond}fresh" / name).read_bytes())
    run_subprocess(SCRIPT, {"newton_bond": newton_bond, "start": start, "out": out}, nprocs=nprocs)
    final = np.loadtxt(out / f"final_{start}.txt", skiprows=9)
    breaks = breaklog.read(out / f"breaks_{start}.txt")
    return final, breaks


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cluster")
    return tmp, {(n, nb): run(tmp, n, nb) for n in (1, 2) for nb in ("on", "off")}


@pytest.mark.slow
def test_bonds_break_both_ways_and_across_the_processor_boundary(runs):
    tmp, results = runs
    final, breaks = results[(2, "on")]
    kinds = breaks[:, 3]
    assert np.sum(kinds == 1) > 10 and np.sum(kinds == 2) > 10
    initial = np.loadtxt(tmp / "2onfresh" / "initial.txt", skiprows=9)
    side = dict(zip(initial[:, 0].astype(int), np.sign(initial[:, 1])))
    assert 0 not in side.values()
    crossing = [b for b in breaks if side[int(b[1])] != side[int(b[2])]]
    assert any(b[3] == 1 for b in crossing), "no tension break across x = 0"
    # the torn slabs end up further apart than the ghost cut-off (no 'Bond atoms missing')
    x = np.sort(final[:, 1])
    assert np.max(np.diff(x)) > GHOST_CUTOFF


@pytest.mark.slow
@pytest.mark.parametrize("config", [(2, "on"), (1, "off"), (2, "off")])
def test_same_trajectory_for_ranks_and_newton_bond(runs, config):
    _, results = runs
    ref_final, ref_breaks = results[(1, "on")]
    final, breaks = results[config]
    # the same bonds break at the same steps in the same way
    np.testing.assert_array_equal(breaks[:, :4], ref_breaks[:, :4])
    # positions and velocities agree to round-off (force summation order differs)
    np.testing.assert_allclose(final[:, 1:4], ref_final[:, 1:4], rtol=0, atol=1e-13)
    np.testing.assert_allclose(final[:, 4:], ref_final[:, 4:], rtol=0, atol=1e-13)


@pytest.mark.slow
@pytest.mark.parametrize("start", ["restart", "data"])
def test_checkpoint_continues_to_the_same_state(runs, start):
    """From the restart file, written at a step with breaks, the run continues bit for bit; from
    the data file (read_data sorts the atoms anew) to round-off."""
    tmp, results = runs
    ref_final, ref_breaks = results[(2, "on")]
    final, breaks = run(tmp, 2, "on", start)
    if start == "restart":
        np.testing.assert_array_equal(final[:, 1:], ref_final[:, 1:])
    else:
        np.testing.assert_allclose(final[:, 1:], ref_final[:, 1:], rtol=0, atol=1e-15)
    # the breaks after the checkpoint are those of the uninterrupted run
    after = ref_breaks[ref_breaks[:, 0] > CHECKPOINT]
    assert len(after) >= 20
    got = breaks.copy()
    if start == "data":
        got[:, 0] += CHECKPOINT   # read_data starts the step count at 0
    np.testing.assert_array_equal(got[:, :4], after[:, :4])


BREAK_ORDER = """
units si
atom_style hybrid sphere bond
atom_modify map array
{early}
region box block -0.05 0.05 -0.05 0.05 -0.05 0.05
create_box 1 box bond/types 1 extra/bond/per/atom 4 extra/special/per/atom 4
create_atoms 1 single -0.00105 0 0
create_atoms 1 single 0.00105 0 0
create_atoms 1 single 0.00315 0 0
set group all diameter 0.002 density 1000
mass * 1.0
variable step equal step
variable tension equal f_bondgran[2]
variable intact equal bonds
fix table all print 1 "${{step}} ${{intact}} ${{tension}}" file table.txt screen no
pair_style bondgran/contact
pair_coeff * * 1000
{late}
bond_coeff 1 1000 2e-4 2e-4
neighbor 0.001 bin
comm_modify cutoff 0.012
bondgran/create all 1 2e-4 1e-4
velocity all set 0 0 0
set atom 3 vx 0.05
fix move all nve
timestep 1e-3
run 40
"""


@pytest.mark.slow
@pytest.mark.parametrize("nprocs", [1, 2])
def test_break_counts_are_current_wherever_the_bookkeeper_sits(tmp_path, nprocs):
    """The handshake of bond and fix (bondgran_breaks.h): breaks are applied once the force
    evaluation is over, so that every fix and output of that step sees them. A bond_style named
    before the box makes its companions at the run's set-up, after the user's fix print; the
    table of counts is then the same, and the count steps where the log says the bond broke."""
    tables = {}
    for name, early, late in (("named after the box", "", "bond_style bondgran log breaks.txt"),
                              ("named before the box", "bond_style bondgran log breaks.txt", "")):
        folder = tmp_path / name.replace(" ", "_")
        folder.mkdir()
        (folder / "in.test").write_text(BREAK_ORDER.format(early=early, late=late))
        run_subprocess(folder / "in.test", nprocs=nprocs, cwd=folder)
        tables[name] = np.loadtxt(folder / "table.txt", ndmin=2)
        log = breaklog.read(folder / "breaks.txt")
        assert len(log) == 1 and log.kinds["tension"] == log.column("kind")[0]
        step = int(log.column("step")[0])
        table = tables[name]
        assert table[table[:, 0] == step - 1, 1:].tolist() == [[2, 0]]
        assert table[table[:, 0] == step, 1:].tolist() == [[1, 1]]
    np.testing.assert_array_equal(*tables.values())
