"""What a result folder holds, by name, and the files that describe a run in it: run.json of a
compress run and test.json of a laboratory test, with their -var values as the input script got
them (strings: `variables`, what a resume passes again) and as numbers (`var_values`, what the
readers take). A folder written before `var_values` existed reads the same: its values are
parsed from its strings here, once. The output folder is made and checked before a run starts.
doc/outputs.md lists every file and column."""

import json
import os
import tempfile
from pathlib import Path

from ..errors import OutputFolderError
from .files import write_json

INFO = "run.json"             # a compress run's (pipeline.compress)
TEST_INFO = "test.json"       # a laboratory test's (labtests.base)
SCRIPT_VARS = "script_vars.txt"   # what a script writes by itself (test_record.in, compress.in)
STEPS = "steps.dat"
BREAKS = "breaks.txt"
SPHERES = "spheres.csv"
SNAPSHOTS = "snap.lammpstrj"
BOND_DUMP = "bonds.dump"
# the columns of bonds.dump after the two atom IDs (compute bondgran/bond/local)
BOND_COLUMNS = ("rest_length", "length", "stretch", "force")


def output_folder(path):
    """`path` made (with its parents) and checked to take files, before anything runs that
    would fail later, e.g. LAMMPS opening its log there."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise OutputFolderError(f"{path} is a file, not a folder (give another --out)")
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".bondgran-write-test-") as probe:
            probe.write(b"x")
            probe.flush()
            os.fsync(probe.fileno())
    except OSError as exc:
        raise OutputFolderError(f"cannot write into {path}: {exc.strerror or exc}") from None
    return path


def typed(text):
    """A -var value as a number where it is one (an int, else a float), else the word or path
    as it stands."""
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def var_fields(variables):
    """run.json's and test.json's two forms of the -var values of a run: {"variables": {name:
    the string LAMMPS got}, "var_values": {name: typed(string)}}."""
    strings = {k: str(v) for k, v in variables.items()}
    return {"variables": strings, "var_values": {k: typed(v) for k, v in strings.items()}}


def write(path, info):
    """run.json or test.json (info with var_fields)."""
    write_json(path, info)


def read(path):
    """run.json or test.json as written, with var_values (parsed from variables for a folder
    written before it had them)."""
    info = json.loads(Path(path).read_text())
    if "var_values" not in info:
        info["var_values"] = var_fields(info["variables"])["var_values"]
    return info


def script_path(name, out, folder):
    """A path a script was given, relative to the folder it ran in: the one that `out` (its
    output folder as the script was given it) is relative to."""
    name, out = Path(name), Path(out)
    if name.is_absolute() or out.is_absolute():
        return name
    return folder.resolve().parents[len(out.parts) - 1] / name if out.parts else folder / name


def read_script_record(path):
    """(the -var values as strings, the data file's path) of a script's own record
    (SCRIPT_VARS, in the folder it wrote)."""
    variables = read_script_vars(path)
    return variables, script_path(variables["data"], variables["out"], Path(path).parent)


def read_script_vars(path):
    """A lab test script's own record (inputs/test_record.in: "name value" lines, the value
    being the rest of the line) as {name: the string the script had}."""
    values = {}
    for number, line in enumerate(Path(path).read_text().splitlines(), start=1):
        if not line.strip():
            continue
        name, _, value = line.strip().partition(" ")
        if not value:
            raise ValueError(f"{path}:{number}: '{line}' is not a 'name value' line")
        values[name] = value.strip()
    return values
