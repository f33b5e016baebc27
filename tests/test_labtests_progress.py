"""The lab tests' updating progress line (labtests.progress): its time-left estimates on tables
with known answers, the line as a file's rows arrive, and where it is shown."""

import io
import time

import pytest

from bondgran import engine
from bondgran.labtests import progress

NAMES = ["step", "time", "bonds", "F_top", "F_bottom", "unbalanced"]
# rate 1e-3 1/s to a final strain of 0.099 after a ramp to 0.001: the test ends at t = 100 s
PACE = {"rate": 1e-3, "ramp_strain": 0.001, "final_strain": 0.099}


def estimate(area=2.0, names=NAMES):
    return progress.Estimate(names, PACE, stop_fraction=0.5, area=area)


def test_before_the_peak_the_bound_is_the_final_strain():
    """At t = 20 s of 100, 10 s of wall after the first row: 80 s of model time at 0.5 s of
    wall each, 40 s; the stress is the mean |force| over the area."""
    e = estimate()
    e.add([0, 0.0, 10, 0.0, 0.0, 0.0], wall=2.0)
    e.add([200, 20.0, 10, 3.0, -5.0, 0.0], wall=12.0)
    assert e.line(12.0) == "step 200, stress 2 Pa (the peak so far), at most 40 s left"


def test_past_the_peak_the_fall_carried_on():
    """A peak of 10 N, then a fall of 1 N per model second: at 7 N, 2 s more reach half the
    peak (5 N), at 1 s of wall per model second."""
    e = estimate(area=None)
    for t, force in [(0, 0.0), (1, 5.0), (2, 10.0), (3, 9.0), (4, 8.0), (5, 7.0)]:
        e.add([100 * t, float(t), 10, force, force, 0.0], wall=float(t))
    assert e.line(5.0) == ("step 500, load 7 N (70% of the peak 10 N), stops below 50%: about "
                           "2 s left at this fall")


def test_a_triaxial_test_counts_from_its_loading_stage():
    """The confining stage's rows only say the step; the loading's model time starts at its
    first row (50 s here), so 10 s into it 90 s remain (at 0.1 s of wall each: 9 s)."""
    names = ["stage", "step", "time", "F_zlo", "F_zhi"]
    e = estimate(area=1.0, names=names)
    e.add([1, 100, 10.0, 1.0, 1.0], wall=1.0)
    assert e.line(1.0) == "step 100, confining"
    e.add([2, 500, 50.0, 1.0, 1.0], wall=3.0)
    e.add([2, 600, 60.0, 2.0, 2.0], wall=4.0)
    assert e.line(4.0) == "step 600, stress 2 Pa (the peak so far), at most 9 s left"


def test_a_table_without_loading_forces_is_refused():
    with pytest.raises(ValueError, match="no loading-force columns"):
        estimate(names=["step", "time", "bonds"])


def test_the_line_follows_rows_as_the_script_writes_them(tmp_path):
    """Rows appended to the table while the watch runs (one in two parts, as a flush may cut
    it) are read once whole; the line ends with a newline when the test ends."""
    table = tmp_path / "ucs.dat"
    stream = io.StringIO()
    seen = []

    def make(names):
        e = estimate(names=names)
        original = e.add
        e.add = lambda row, wall: (seen.append(row), original(row, wall))
        return e

    with progress.Watch(table, make, "[bondgran] ucs: ", stream, every=0.02):
        time.sleep(0.1)                         # no table yet: nothing shown
        with open(table, "w") as handle:
            handle.write(" ".join(NAMES) + "\n0 0 10 0 0 0\n100 10 10 4")
            handle.flush()
            time.sleep(0.1)
            handle.write(" 4 0\n")
            handle.flush()
            time.sleep(0.1)
    assert seen == [[0, 0, 10, 0, 0, 0], [100, 10, 10, 4, 4, 0]]
    out = stream.getvalue()
    assert out.endswith("\n") and "\r[bondgran] ucs: step 100, stress 2 Pa (the peak so far)" in out


def test_shown_only_on_world_rank_0_at_a_terminal_and_not_quiet(monkeypatch):
    runner = engine.Runner(screen=True, comm=None)
    monkeypatch.setattr(engine, "on_terminal", lambda: True)
    assert runner.live
    runner.show_live = False                    # --quiet
    assert not runner.live
    runner.show_live = True
    monkeypatch.setattr(engine, "world_rank", lambda: 1)
    assert not runner.live
    monkeypatch.setattr(engine, "world_rank", lambda: 0)
    monkeypatch.setattr(engine, "on_terminal", lambda: False)   # a log file, CI
    assert not runner.live


def test_mpirun_passes_the_terminal_on(monkeypatch):
    """Under --np N rank 0's output reaches the terminal through mpirun's pipe: the relaunch
    says so in the environment."""
    monkeypatch.setattr(engine.sys.stdout, "isatty", lambda: False, raising=False)
    monkeypatch.delenv(engine.ON_TERMINAL, raising=False)
    assert not engine.on_terminal()
    monkeypatch.setenv(engine.ON_TERMINAL, "1")
    assert engine.on_terminal()


def test_a_resumed_table_is_timed_from_its_new_rows():
    """A resumed test's table holds the first run's rows up to t = 50 s, read at once 1 s in;
    a row at t = 60 s 2 s in: 0.1 s of wall per model second, so 40 s of model time left take
    4 s (timed from the first read's last row, not from t = 0)."""
    e = estimate()
    for t in range(0, 51, 10):
        e.add([10 * t, float(t), 10, 1.0, 1.0, 0.0], wall=1.0)
    e.add([600, 60.0, 10, 2.0, 2.0, 0.0], wall=2.0)
    assert e.line(2.0) == "step 600, stress 1 Pa (the peak so far), at most 4 s left"
