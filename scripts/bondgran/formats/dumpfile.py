"""LAMMPS text dumps (dump custom / bondgran/custom: ITEM: ATOMS ...; dump local /
bondgran/local: ITEM: ENTRIES ...), as inputs/compress.in writes them: read frame by frame in
double precision, their frames located by byte range, and cut back to complete frames."""

from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .files import replacing


class DumpFrame(NamedTuple):
    """One frame of a LAMMPS text dump (atom or local), in double precision."""
    step: int
    lo: np.ndarray          # box lower corner
    hi: np.ndarray          # box upper corner
    columns: dict           # column name -> (n,) values; atom dumps sorted by id

    def vectors(self, *names):
        """(n, k) array of the named columns, e.g. vectors("x", "y", "z")."""
        return np.column_stack([self.columns[name] for name in names])


def read(path):
    """The frames of a LAMMPS dump 'custom' (ITEM: ATOMS ...) or 'local' (ITEM: ENTRIES ...)
    file, each with its columns by name; rows of atom dumps sorted by id. Read frame by frame:
    no more than the frames themselves in memory (a 10^6-sphere snapshot is 0.2 GB of text)."""
    frames = []
    with open(path) as f:
        while (frame := _read_frame(f, path)) is not None:
            frames.append(frame)
    return frames


def _read_frame(f, path, names=None):
    """The frame of a dump that starts at f's position (None at the file's end), with the
    columns `names` (default: all)."""
    line = f.readline()
    if not line:
        return None
    if line.strip() != "ITEM: TIMESTEP":
        raise ValueError(f"{path}: expected 'ITEM: TIMESTEP', got {line.strip()[:40]!r}")
    step = int(f.readline())
    f.readline()                                  # ITEM: NUMBER OF ATOMS / ENTRIES
    count = int(f.readline())
    f.readline()                                  # ITEM: BOX BOUNDS ...
    bounds = np.array([f.readline().split()[:2] for _ in range(3)], dtype=float)
    header = f.readline().split()[2:]
    names = header if names is None else list(names)
    values = np.loadtxt(f, max_rows=count, ndmin=2, usecols=[header.index(n) for n in names]) \
        if count else np.zeros((0, len(names)))
    if values.shape != (count, len(names)):
        raise ValueError(f"{path}: step {step} holds {values.shape[0]} rows of "
                         f"{values.shape[1]} values, not {count} of {len(names)}")
    if "id" in names:
        ids = values[:, names.index("id")]
        if np.any(ids[1:] < ids[:-1]):      # sorted already, as on 1 rank: no copy (0.1 GB)
            values = values[np.argsort(ids, kind="stable")]
    return DumpFrame(step, bounds[:, 0], bounds[:, 1],
                     {name: values[:, i] for i, name in enumerate(names)})


def frame_ranges(path, keep=None, check=True):
    """(step, start, end) byte ranges of the frames of a LAMMPS dump whose step passes
    keep(step) (default: all). check: read every row and stop at the first frame a kill cut
    short; without it the rows are only counted, and a frame that does not start with
    'ITEM: TIMESTEP' is an error. Read line by line: a snapshot dump of 10^6 spheres is ~1 GB
    of text."""
    frames = []
    with open(path, "rb") as handle:
        start = 0
        while True:
            head = [handle.readline() for _ in range(9)]
            if not head[0]:
                break
            if not head[0].startswith(b"ITEM: TIMESTEP") or not head[8].endswith(b"\n"):
                if check:
                    break
                raise ValueError(f"{path}: expected 'ITEM: TIMESTEP', got "
                                 f"{head[0].strip()[:40].decode(errors='replace')!r}")
            step, count = int(head[1]), int(head[3])
            if check:
                columns = len(head[8].split()) - 2          # ITEM: ATOMS|ENTRIES name ...
                rows = (handle.readline() for _ in range(count))
                if not all(row.endswith(b"\n") and len(row.split()) == columns for row in rows):
                    break
            else:
                for _ in range(count):
                    handle.readline()
            end = handle.tell()
            if keep is None or keep(step):
                frames.append((step, start, end))
            start = end
    return frames


class DumpFrames(Sequence):
    """The frames of a dump as read_dump reads them, each parsed each time it is asked for,
    and their steps: a 10^6-sphere run then holds the frame in use (0.1 GB) instead of all. A
    scan of the file's lines finds where each frame starts."""

    def __init__(self, path):
        self.path = Path(path)
        ranges = frame_ranges(self.path, check=False)
        self.steps = [step for step, _, _ in ranges]
        self._starts = [start for _, start, _ in ranges]

    def __len__(self):
        return len(self._starts)

    def __getitem__(self, index):
        return self.read(index)

    def read(self, index, names=None):
        """Frame `index` with the columns `names` (default: all; "id" sorts the rows)."""
        with open(self.path) as f:
            f.seek(self._starts[index])             # a byte offset: the text is ASCII
            return _read_frame(f, self.path, names)


def keep_frames(path, keep):
    """Cuts a dump down to its complete frames that pass keep(step), replacing it whole (it is
    left alone when that is all of it); returns the steps of the frames kept."""
    frames = frame_ranges(path, keep)
    steps = [step for step, _, _ in frames]
    contiguous = all(a[2] == b[1] for a, b in zip(frames, frames[1:]))
    if contiguous and (frames[0][1] if frames else 0) == 0 and \
            (frames[-1][2] if frames else 0) == path.stat().st_size:
        return steps
    with open(path, "rb") as source, replacing(path, "wb") as handle:
        for _, start, end in frames:
            source.seek(start)
            while start < end:
                chunk = source.read(min(end - start, 1 << 24))
                handle.write(chunk)
                start += len(chunk)
    return steps
