"""The behaviour the project keeps: what the reference run writes (sha256 of every data file and
table) and what its numbers are, and the members' numbers of the four laboratory tests at their
defaults. tests/data/pinned.json holds them; test_pinned_behaviour.py checks a fresh run against
it. A change that is meant to change them regenerates the file and says so in its commit:

    ./bondgran --quiet run --out /tmp/ref
    for t in ucs tension brazilian triaxial; do ./bondgran --quiet $t --np 2 --out /tmp/lab/$t; done
    /usr/bin/python3 tests/pinned.py /tmp/ref /tmp/lab
"""

import hashlib
import json
import sys
from pathlib import Path

PINNED = Path(__file__).parent / "data" / "pinned.json"

# every file of the reference run that holds the model's behaviour: the LAMMPS outputs (data
# files, per-step tables, break logs, snapshots, bond dumps, per-sphere tables) and the
# analyses' CSV tables
REFERENCE_FILES = (
    "pack/pack.data", "pack/spheres.csv", "bond/bonded.data",
    *(f"{scene}/{name}" for scene in ("literal", "crush")
      for name in ("steps.dat", "breaks.txt", "snap.lammpstrj", "bonds.dump", "spheres.csv")),
    "literal_steps.csv", "crush_steps.csv", "breaks.csv", "fragments.csv", "stress_strain.csv",
)
LAB_TESTS = {"ucs": "ucs.json", "tension": "tension.json", "brazilian": "brazilian.json",
             "triaxial": "triaxial.json"}


def sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def numbers(value):
    """A JSON value without what differs from run to run (wall times, ranks and the MPI group
    of a member, the parameters, which grow keys as the scene does)."""
    if isinstance(value, dict):
        return {k: numbers(v) for k, v in value.items()
                if not (k.endswith("_s") or k in ("ranks", "group", "groups", "parameters", "figures"))}
    if isinstance(value, list):
        return [numbers(v) for v in value]
    return value


def reference(folder):
    """{"files": {path: sha256}, "summary": the numbers of summary.json's scenes and crush
    analysis} of a reference run folder."""
    folder = Path(folder)
    summary = json.loads((folder / "summary.json").read_text())
    return {"files": {name: sha256(folder / name) for name in REFERENCE_FILES},
            "summary": numbers({k: summary[k] for k in ("pack", "bond", "scenes",
                                                         "crush_analysis")})}


def lab_members(report):
    """The members' rows of a lab test's report (<test>.json), without timings."""
    return numbers(json.loads(Path(report).read_text())["members"])


def write(reference_folder, lab_folder):
    pinned = {"reference": reference(reference_folder),
              "labtests": {test: lab_members(Path(lab_folder) / test / name)
                           for test, name in LAB_TESTS.items()}}
    PINNED.write_text(json.dumps(pinned, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    write(*sys.argv[1:3])
