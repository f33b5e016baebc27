"""Data files: bondgran/read_data refuses a malformed or truncated file with the line and reason
(LAMMPS's own readers would hang, crash or misread it), on one and on two ranks."""

import pytest

from bondgran.formats.datafile import REFERENCE_SECTION
from lmpscripts import create, fails_with, preamble, run, runs_ok, styles, two_spheres


@pytest.fixture(scope="module")
def bonded(tmp_path_factory):
    """A bonded two-sphere data file, as write_data writes it for the bondgran styles."""
    folder = tmp_path_factory.mktemp("data")
    runs_ok(folder, two_spheres() + styles() + create() + "write_data bonded.data\n")
    return (folder / "bonded.data").read_text()


def read_back(text, tmp_path, nprocs):
    """A script that reads `text` as a data file with bondgran/read_data and runs it."""
    (tmp_path / "in.data").write_text(text)
    return preamble("p p p") + "bondgran/read_data in.data nocoeff\n" + styles() + run()


def test_a_written_file_reads_back_and_runs(bonded, tmp_path):
    runs_ok(tmp_path, read_back(bonded, tmp_path, 1))


@pytest.mark.slow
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


def line_of(text, start):
    """The line number of the first line that starts with `start`."""
    return next(n for n, line in enumerate(text.splitlines(), start=1) if line.startswith(start))


@pytest.mark.slow
@pytest.mark.parametrize("nprocs", [1, 2])
def test_a_short_reference_section_is_refused_with_its_line(bonded, tmp_path, nprocs):
    """One reference row for two atoms: property/atom's reader would crash. The message names
    the line where the missing row would be and the section's own line."""
    text = bonded.rstrip("\n").rsplit("\n", 1)[0] + "\n"
    section = line_of(text, REFERENCE_SECTION)
    fails_with(tmp_path, read_back(text, tmp_path, nprocs),
               f"in.data:{section + 3}: section {REFERENCE_SECTION} (line {section}) has 1 rows, "
               "the header announces 2", nprocs=nprocs)


@pytest.mark.parametrize("cut, message", [
    ("Bonds", "in.data:{after}: section Atoms (line {atoms}) has 1 rows, the header announces "
              "2"),                                               # cut after a row
    (None, "the file ends in the middle of a line"),              # cut inside a row
])
def test_a_truncated_file_is_refused(bonded, tmp_path, cut, message):
    """A data file cut off (a full disk, a kill) is named as truncated instead of misread."""
    atoms = bonded.index("Atoms")
    rows = bonded[atoms:].splitlines(keepends=True)
    end = atoms + sum(len(r) for r in rows[:3])          # keyword, blank, first row
    text = bonded[:end] if cut else bonded[:end + 5]
    section = line_of(bonded, "Atoms")
    fails_with(tmp_path, read_back(text, tmp_path, 1),
               message.format(atoms=section, after=section + 3))


def test_a_repeated_atom_in_the_reference_section_is_refused(bonded, tmp_path):
    head, section = bonded.split(REFERENCE_SECTION)
    rows = section.splitlines()
    rows[3] = rows[2]
    fails_with(tmp_path, read_back(head + REFERENCE_SECTION + "\n".join(rows) + "\n",
                                   tmp_path, 1), "has a second row")


def atoms_row_with(text, column, value):
    """The text with column `column` of the first Atoms row set to `value`; and that row's line."""
    lines = text.splitlines()
    row = line_of(text, "Atoms") + 2
    fields = lines[row - 1].split()
    fields[column] = value
    lines[row - 1] = " ".join(fields)
    return "\n".join(lines) + "\n", row


@pytest.mark.slow
@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("column, value, reason", [
    (2, "nan", "x = nan is not a finite number"),
    (4, "inf", "z = inf is not a finite number"),
    (5, "0", "diameter = 0 must be > 0"),
    (6, "-1000", "density = -1000 must be > 0"),
])
def test_a_bad_atoms_row_is_refused_with_its_line(bonded, tmp_path, nprocs, column, value,
                                                  reason):
    """LAMMPS's own reader refuses a NaN without a line, and takes a diameter of 0."""
    text, row = atoms_row_with(bonded, column, value)
    fails_with(tmp_path, read_back(text, tmp_path, nprocs),
               f"in.data:{row}: section Atoms: {reason}", nprocs=nprocs)


@pytest.mark.slow
@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("atoms, reason", [
    ("1 7", "a bond to atom 7, which the Atoms section does not have"),
    ("2 2", "atom 2 is bonded to itself"),
])
def test_a_bad_bond_is_refused_with_its_line(bonded, tmp_path, nprocs, atoms, reason):
    lines = bonded.splitlines()
    row = line_of(bonded, "Bonds") + 2
    fields = lines[row - 1].split()
    lines[row - 1] = " ".join(fields[:2] + atoms.split())
    fails_with(tmp_path, read_back("\n".join(lines) + "\n", tmp_path, nprocs),
               f"in.data:{row}: section Bonds", nprocs=nprocs)
    fails_with(tmp_path, read_back("\n".join(lines) + "\n", tmp_path, nprocs), reason,
               nprocs=nprocs)
