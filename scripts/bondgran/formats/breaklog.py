"""The break log of bond_style bondgran and bondgran/parallel (their keyword log FILE): a title
line naming the columns and the kinds of break, then one row per broken bond. The columns and
the kind codes are read from the title line, which the C++ styles write
(lammps_src/fix_bondgran_breaks.cpp):

    # bond breaks: step atom1 atom2 kind(1=tension,2=compression) x y z stretch(l-l0) energy

(bond_style bondgran, the central model) or, where bonds also break in shear (bond_style
bondgran/parallel), kind(1=tension,2=compression,3=shear).
"""

import re
import warnings

import numpy as np

from .files import table_rows, write_text

TITLE = "# bond breaks:"
# the kinds of break the styles name, with their codes (a log's title names those it can hold)
KINDS = {"tension": 1, "compression": 2, "shear": 3}


class BreakLog(np.ndarray):
    """The rows of a break log, (n, columns): an array with the log's column names (`columns`)
    and kind codes (`kinds`, e.g. {"tension": 1, "compression": 2}, and "shear": 3 in a log of
    the parallel bond) from its title line; column(name) is one column."""

    def __new__(cls, rows, columns, kinds):
        log = np.asarray(rows, dtype=float).reshape(-1, len(columns)).view(cls)
        log.columns, log.kinds = tuple(columns), dict(kinds)
        return log

    def __array_finalize__(self, obj):
        self.columns = getattr(obj, "columns", None)
        self.kinds = getattr(obj, "kinds", None)

    def column(self, name):
        """The values of column `name` (step, atom1, atom2, kind, x, y, z, stretch, energy)."""
        return np.asarray(self)[:, self.columns.index(name)]

    def of_kind(self, kind):
        """The rows of breaks of one kind ("tension", "compression" or "shear"); none of a kind
        of KINDS that the log's title does not name (shear in a log of the central model)."""
        if kind not in self.kinds and kind in KINDS:
            return self[:0]
        return self[self.column("kind") == self.kinds[kind]]


def parse_title(line):
    """(column names, {kind: code}) of a title line."""
    if not line.startswith(TITLE):
        raise ValueError(f"not a break log title line: {line.strip()[:60]!r}")
    words = line[len(TITLE):].split()
    names = [word.partition("(")[0] for word in words]
    kinds = {}
    for word in words:
        if word.startswith("kind("):
            kinds = {name: int(code) for code, name in
                     re.findall(r"(\d+)=(\w+)", word)}
    if "kind" not in names or not kinds:
        raise ValueError(f"a break log title line names no kinds: {line.strip()[:80]!r}")
    return names, kinds


def read_kinds(path):
    """{kind: code} of the log at `path`, from its title line alone (its rows unread)."""
    with open(path) as handle:
        return parse_title(handle.readline())[1]


def read(path):
    """The break log at `path` (a BreakLog)."""
    with open(path) as handle:
        names, kinds = parse_title(handle.readline())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)    # a log without breaks: no rows
        rows = np.loadtxt(path, ndmin=2, comments="#")
    return BreakLog(rows, names, kinds)


def cut_back(path, keep):
    """Rewrites the log with the complete rows whose step passes keep(step)."""
    with open(path) as handle:
        names, _ = parse_title(handle.readline())
    head, rows = table_rows(path, len(names), keep)
    write_text(path, "".join(head + rows))
