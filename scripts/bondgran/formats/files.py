"""Result files: JSON documents and CSV tables, in the formats every result of bondgran uses, and
the rows of the tables LAMMPS writes (table_rows).

Every file is written whole or not at all: into a temporary file next to it, flushed to disk,
then renamed over the old one, so that a kill or a full disk never leaves a half-written file
where a later stage would read it (a failed write raises OSError and removes the temporary)."""

import contextlib
import csv
import io
import json
import os
from pathlib import Path

import numpy as np


@contextlib.contextmanager
def replacing(path, mode="w"):
    """A file handle whose contents replace `path` when the block ends without an error."""
    path = Path(path)
    part = path.with_name(path.name + ".part")
    try:
        with open(part, mode, **({} if "b" in mode else {"newline": ""})) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(part, path)
    finally:
        part.unlink(missing_ok=True)


def write_text(path, text):
    with replacing(path) as handle:
        handle.write(text)


def write_json(path, data):
    write_text(path, json.dumps(data, indent=2, sort_keys=False) + "\n")


def write_columns(path, names, columns):
    """A CSV of equal-length numeric columns with a header line of their names."""
    text = io.StringIO()
    np.savetxt(text, np.column_stack(columns), delimiter=",", header=",".join(names),
               comments="", fmt="%.10g")
    write_text(path, text.getvalue())


def write_rows(path, rows):
    """A CSV of dict rows; the columns are every key in the order first seen."""
    keys = list(dict.fromkeys(k for row in rows for k in row))
    with replacing(path) as handle:
        writer = csv.DictWriter(handle, fieldnames=keys)
        writer.writeheader()
        writer.writerows(rows)


def table_rows(path, fields, keep):
    """The lines of a table written by LAMMPS (the per-step table, the break log), tidied: the
    comment and header lines before the first row, then the complete rows (`fields` words, a
    newline) whose step passes keep(step). A title comment a resumed run added and a line a
    kill cut short are dropped."""
    head, rows = [], []
    for line in path.read_text().splitlines(keepends=True):
        words = line.split()
        if not rows and (not words or not words[0].isdigit()):
            head.append(line)
        elif (line.endswith("\n") and len(words) == fields and words[0].isdigit()
              and keep(int(words[0]))):
            rows.append(line)
    return head, rows
