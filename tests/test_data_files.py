"""Data files: bondgran/read_data refuses a malformed or truncated file with the line and reason
(LAMMPS's own readers would hang, crash or misread it), on one and on two ranks."""

import pytest

from bondgran.datafile import REFERENCE_SECTION
from lmpscripts import create, fails_with, preamble, run, runs_ok, styles, two_spheres


@pytest.fixture(scope="module")
def bonded(tmp_path_factory):
    """A bonded two-sphere data file, as write_data writes it with fix bondgran/bonds."""
    folder = tmp_path_factory.mktemp("data")
    runs_ok(folder, two_spheres() + styles() + create() + "write_data bonded.data\n")
    return (folder / "bonded.data").read_text()


def read_back(text, tmp_path, nprocs):
    """A script that reads `text` as a data file with bondgran/read_data and runs it."""
    (tmp_path / "in.data").write_text(text)
    return preamble("p p p") + "bondgran/read_data in.data nocoeff\n" + styles() + run()


def test_a_written_file_reads_back_and_runs(bonded, tmp_path):
    runs_ok(tmp_path, read_back(bonded, tmp_path, 1))


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("value, reason", [
    ("nan", "the reference position is not finite"),
    ("inf", "the reference position is not finite"),
    ("0.0o1", "expected 'ID x y z' (4 numbers)"),
])
def test_a_bad_reference_value_is_refused_with_its_line(bonded, tmp_path, nprocs, value, reason):
    """fix property/atom's own reader hangs on 'nan' with 2 ranks; the check stops first."""
    head, section = bonded.split(REFERENCE_SECTION)
    rows = section.splitlines()
    line = len(head.splitlines()) + 3          # the section's keyword line, blank, first row
    fields = rows[2].split()
    rows[2] = " ".join([fields[0], value] + fields[2:])
    error = fails_with(tmp_path, read_back(head + REFERENCE_SECTION + "\n".join(rows) + "\n",
                                           tmp_path, nprocs), reason, nprocs=nprocs)
    assert f"in.data:{line}:" in error


@pytest.mark.parametrize("nprocs", [1, 2])
def test_a_short_reference_section_is_refused(bonded, tmp_path, nprocs):
    """One reference row for two atoms: property/atom's reader would crash."""
    text = bonded.rstrip("\n").rsplit("\n", 1)[0] + "\n"
    fails_with(tmp_path, read_back(text, tmp_path, nprocs),
               f"section {REFERENCE_SECTION} has 1 rows, the header announces 2", nprocs=nprocs)


@pytest.mark.parametrize("cut, message", [
    ("Bonds", "section Atoms has 1 rows, the header announces 2"),     # cut after a row
    (None, "the file ends in the middle of a line"),                  # cut inside a row
])
def test_a_truncated_file_is_refused(bonded, tmp_path, cut, message):
    """A data file cut off (a full disk, a kill) is named as truncated instead of misread."""
    atoms = bonded.index("Atoms")
    rows = bonded[atoms:].splitlines(keepends=True)
    end = atoms + sum(len(r) for r in rows[:3])          # keyword, blank, first row
    text = bonded[:end] if cut else bonded[:end + 5]
    fails_with(tmp_path, read_back(text, tmp_path, 1), message)


def test_a_repeated_atom_in_the_reference_section_is_refused(bonded, tmp_path):
    head, section = bonded.split(REFERENCE_SECTION)
    rows = section.splitlines()
    rows[3] = rows[2]
    fails_with(tmp_path, read_back(head + REFERENCE_SECTION + "\n".join(rows) + "\n",
                                   tmp_path, 1), "has a second row")
