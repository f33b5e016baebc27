"""The line a lab test updates on the terminal while its input script runs: the step, the load
against its peak so far and the time left. A thread on rank 0 reads the rows the script's fix
print adds to the test's table (it flushes each) while LAMMPS runs (its library calls release
Python's lock), so the run itself is untouched.

Time left: before the peak the test can run at most to its final strain, at
t_end = (final_strain + ramp_strain) / rate of model time (the scripts' step count; the ramp
covers half its strain); past the peak it stops once the load falls below stop_fraction of the
peak, and the recent fall, carried on, says when. The wall time per unit of model time is the
run's own since the rows it found at its start (a resumed test's table holds the first run's)."""

import threading
import time

import numpy as np

# rows back over which the fall past the peak is measured
FALL_ROWS = 5
# the load: the mean magnitude of the two loading platens' (or grips') forces
LOAD_COLUMNS = (("F_top", "F_bottom"), ("F_zlo", "F_zhi"))


def load_columns(names):
    """The indices of the table's two loading-force columns."""
    for pair in LOAD_COLUMNS:
        if all(n in names for n in pair):
            return [names.index(n) for n in pair]
    raise ValueError(f"no loading-force columns among {names}")


def duration(seconds):
    """A wall time in words: 42 s, 3.5 min, 1.2 h."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


class Estimate:
    """What the line says, from the table's rows as they come (add); the load is a stress where
    `area` is given (force / area), else the force."""

    def __init__(self, names, pace, stop_fraction, area=None):
        self.forces = load_columns(names)
        self.step, self.time = names.index("step"), names.index("time")
        self.stage = names.index("stage") if "stage" in names else None
        self.t_end = (pace["final_strain"] + pace["ramp_strain"]) / pace["rate"]
        self.stop_fraction = stop_fraction
        self.area = area
        self.rows = []          # (model time of the loading, load)
        self.start = None       # the loading's first model time (a triaxial test confines first)
        self.clock = None       # (model time, wall time) of the last row of the first read: the
        self.row = None         # pace is timed from there (a resumed test's table has rows)

    def add(self, row, wall):
        """One table row (its numbers in column order), read `wall` seconds into the run."""
        if self.stage is not None and row[self.stage] < 2:
            self.row = row
            return
        if self.start is None:
            self.start = row[self.time]
        if self.clock is None or self.clock[1] == wall:
            self.clock = (row[self.time] - self.start, wall)
        force = 0.5 * (abs(row[self.forces[0]]) + abs(row[self.forces[1]]))
        load = force / self.area if self.area else force
        self.rows.append((row[self.time] - self.start, load))
        self.row = row

    def line(self, wall):
        """The progress line after `wall` seconds of the run."""
        if self.row is None:
            return "setting up"
        head = f"step {int(self.row[self.step])}"
        if not self.rows:
            return head + ", confining"
        t = np.array([r[0] for r in self.rows])
        load = np.array([r[1] for r in self.rows])
        peak_row = int(np.argmax(load))
        unit = "Pa" if self.area else "N"
        text = f"{head}, {'stress' if self.area else 'load'} {load[-1]:.4g} {unit}"
        if t[-1] <= self.clock[0]:
            return text
        per_model_s = (wall - self.clock[1]) / (t[-1] - self.clock[0])
        fallen = peak_row < len(load) - 1 and load[-1] < load[peak_row]
        if not fallen:
            left = max(self.t_end - t[-1], 0.0) * per_model_s
            return f"{text} (the peak so far), at most {duration(left)} left"
        text += f" ({load[-1] / load[peak_row]:.0%} of the peak {load[peak_row]:.4g} {unit})"
        back = max(len(load) - 1 - FALL_ROWS, peak_row)
        rate = (load[back] - load[-1]) / (t[-1] - t[back]) if t[-1] > t[back] else 0.0
        if rate <= 0:
            return f"{text}, past the peak"
        to_stop = max(load[-1] - self.stop_fraction * load[peak_row], 0.0) / rate
        return (f"{text}, stops below {self.stop_fraction:.0%}: about "
                f"{duration(to_stop * per_model_s)} left at this fall")


class Watch:
    """A context that updates one line on `stream` every `every` seconds from the rows of
    `table` (a file the test's script writes), prefixed with `label`; on exit the line ends."""

    def __init__(self, table, estimate_of, label, stream, every=1.0):
        self.table, self.estimate_of, self.label = table, estimate_of, label
        self.stream, self.every = stream, every
        self.done = threading.Event()
        self.thread = threading.Thread(target=self._follow, daemon=True)
        self.width = 0

    def __enter__(self):
        self.t0 = time.perf_counter()
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.done.set()
        self.thread.join()
        if self.width:
            self.stream.write("\n")
            self.stream.flush()
        return False

    def _follow(self):
        estimate, handle, partial = None, None, ""
        while True:
            stop = self.done.wait(self.every)
            if handle is None:
                try:
                    handle = open(self.table)
                except FileNotFoundError:
                    if stop:
                        return
                    continue
            partial += handle.read()
            *lines, partial = partial.split("\n")   # the last may be a row being written
            wall = time.perf_counter() - self.t0
            for text in lines:
                if estimate is None:
                    estimate = self.estimate_of(text.lstrip("# ").split())
                elif text.strip():
                    estimate.add([float(x) for x in text.split()], wall)
            if estimate is not None:
                self._show(estimate.line(wall))
            if stop:
                handle.close()
                return

    def _show(self, text):
        text = f"{self.label}{text}"
        self.stream.write("\r" + text.ljust(self.width))
        self.stream.flush()
        self.width = len(text)
