"""Outputs open in users' tools as written: every kind of data file the project writes in
MDAnalysis (atoms, radii, bonds, fragments), a run as Universe(data, dump) frame by frame, and
MDAnalysis imported without its DeprecationWarning."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from bondgran.formats import datafile, dumpfile, universe
from bondgran.analyses.tables import fragments
from bondgran.formats.datafile import REFERENCE_SECTION
from bondgran.engine import ROOT
from bondgran.pipeline.runfolder import RunFolder
from helpers import SMALL_PACK, bondgran, small_pack, write_geo
from lmpscripts import preamble, run as run_steps, runs_ok, styles

MDA = universe.mdanalysis()

def mid_run(data, ghost, z0, z1):
    """A script: part of a crush of the bonded pack `data` (the crush scene's platens for 650
    steps; the small scene's first break is near step 450), then write_data: the reference
    positions are those at bonding, no longer the positions."""
    return (preamble("m m f") + f"bondgran/read_data {data} nocoeff\n" + styles(ghost=ghost)
            + f"fix platens all wall/bondgran 1000 zlo {z0} 0 0.001 zhi {z1} 0 0.001\n"
            + run_steps(steps=650, dt=5e-3) + "write_data mid.data nocoeff\n")


def section(path, name, columns):
    """The rows of a data-file section as floats (none if the file lacks it), read
    independently of bondgran.io."""
    lines = path.read_text().splitlines()
    starts = [i for i, line in enumerate(lines) if line.split("#")[0].strip() == name]
    rows = []
    if not starts:
        return np.zeros((0, columns))
    start = starts[0]
    for line in lines[start + 2:]:
        if not line.strip():
            break
        rows.append(line.split()[:columns])
    return np.array(rows, dtype=float).reshape(-1, columns)


@pytest.fixture(scope="module")
def data_files(small_run, tmp_path_factory):
    """One data file of each kind the project writes: {kind: path}."""
    tmp = tmp_path_factory.mktemp("datafiles")
    x, r = small_pack(small_run)
    (tmp / "zero.csv").write_text("id,x,y,z,r\n" + "".join(
        f"{i},{p[0]!r},{p[1]!r},{p[2]!r},{ri!r}\n" for i, (p, ri) in enumerate(zip(x, r))))
    # the small scene bonds overlaps up to its bond.dp of 0.2 mm
    bondgran("import", tmp / "zero.csv", tmp / "csv.data", "--dp", 2e-4)
    bonds = datafile.read(small_run / "bond" / "bonded.data").bonds
    write_geo(tmp / "pack.geo", x, r, bonds - 1)
    bondgran("import", tmp / "pack.geo", tmp / "geo.data", "--unit", "mm", "--bonds", "file")
    crush = json.loads((small_run / "crush" / "run.json").read_text())["variables"]
    runs_ok(tmp, mid_run(small_run / "bond" / "bonded.data", float(crush["ghost"]),
                         crush["z0"], crush["z1"]))
    return {"pack": small_run / "pack" / "pack.data", "bonded": small_run / "bond" /
            "bonded.data", "csv": tmp / "csv.data", "geo": tmp / "geo.data",
            "midrun": tmp / "mid.data"}


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["pack", "bonded", "csv", "geo", "midrun"])
def test_every_data_file_opens_in_mdanalysis(data_files, kind):
    """Plain MDAnalysis (given the atom style) and universe.load read the atoms, positions,
    bonds and fragments the file holds; universe.load adds the radii and masses."""
    path = data_files[kind]
    atoms = section(path, "Atoms", 8)
    atoms = atoms[np.argsort(atoms[:, 0])]
    bonds = section(path, "Bonds", 4)[:, 2:].astype(int)
    plain = MDA.Universe(str(path), atom_style=universe.ATOM_STYLE)
    u = universe.load(path)
    for opened in (plain, u):
        assert len(opened.atoms) == len(atoms) == 417
        np.testing.assert_array_equal(opened.atoms.ids, atoms[:, 0])
        np.testing.assert_allclose(opened.atoms.positions, atoms[:, 2:5], rtol=0, atol=4e-9)
        assert len(opened.bonds) == len(bonds)
        pairs = {tuple(sorted(p)) for p in opened.atoms.ids[opened.bonds.indices].tolist()}
        assert pairs == {tuple(sorted(p)) for p in bonds.tolist()}
        assert sorted(len(f) for f in opened.atoms.fragments) == \
            sorted(fragments(bonds, len(atoms)).tolist())
    np.testing.assert_array_equal(u.atoms.radii, atoms[:, 5] / 2)
    np.testing.assert_allclose(u.atoms.masses, atoms[:, 6] * np.pi / 6 * atoms[:, 5] ** 3,
                               rtol=1e-6)
    # universe.load makes the topology from numpy: the same as MDAnalysis's parser makes
    for attribute in ("types", "resids", "resnums", "segids"):
        np.testing.assert_array_equal(getattr(u.atoms, attribute),
                                      getattr(plain.atoms, attribute))
    np.testing.assert_array_equal(u.dimensions, plain.dimensions)
    # velocities in m/s as in the file (MDAnalysis's DATA reader converts them as if in A/fs,
    # which leaves them 1000 times smaller)
    velocities = section(path, "Velocities", 4)
    velocities = velocities[np.argsort(velocities[:, 0]), 1:]
    assert u.trajectory.ts.has_velocities == plain.trajectory.ts.has_velocities == \
        (len(velocities) > 0)
    if len(velocities):
        np.testing.assert_allclose(u.atoms.velocities, velocities, rtol=1e-6, atol=1e-30)
        np.testing.assert_allclose(plain.atoms.velocities, velocities / 1000, rtol=1e-5,
                                   atol=1e-30)
    without = universe.load(path, bonds=False)
    assert not hasattr(without, "bonds") and len(without.atoms) == 417
    if kind in ("bonded", "geo", "midrun"):
        assert len(bonds) > 900 and len(u.atoms.fragments) < 10


@pytest.mark.slow
def test_a_mid_run_data_file_keeps_the_reference_positions_exact(data_files):
    """Mid-run, the reference positions (those at bonding) differ from the positions; the
    file keeps them at full precision in the section MDAnalysis skips, with the bonds left."""
    bonded = datafile.read(data_files["bonded"])
    mid = datafile.read(data_files["midrun"])
    assert mid.step == 650 and len(mid.bonds) < len(bonded.bonds)
    np.testing.assert_array_equal(mid.reference, bonded.reference)
    np.testing.assert_allclose(bonded.reference, bonded.positions, rtol=0, atol=1e-17)
    assert np.abs(mid.positions - mid.reference).max() > 1e-3
    assert REFERENCE_SECTION in data_files["midrun"].read_text()
    u = universe.load(data_files["midrun"])
    assert u.trajectory.ts.data["step"] == 650
    np.testing.assert_allclose(u.atoms.positions, mid.positions, rtol=0, atol=4e-9)


@pytest.mark.slow
def test_a_run_opens_as_a_universe_frame_by_frame(movie_run):
    """Universe(data, dump): per frame the positions of the dump (read independently), the
    intact bonds of bonds.dump agree with the c_nbonds column and are a subset of the initial
    bonds; the last frame is the final state (spheres.csv)."""
    run = RunFolder(movie_run)
    info = json.loads((movie_run / "run.json").read_text())
    assert info["variables"]["dump_every"] == "100"         # kept for resume
    u = MDA.Universe(str(run.data_file), str(movie_run / "snap.lammpstrj"),
                     topology_format="DATA", format="LAMMPSDUMP", atom_style=universe.ATOM_STYLE)
    ours = run.universe()
    initial = {tuple(sorted(p)) for p in ours.atoms.ids[ours.bonds.indices].tolist()}
    frames = (movie_run / "snap.lammpstrj").read_text().split("ITEM: TIMESTEP\n")[1:]
    assert len(frames) == u.trajectory.n_frames == ours.trajectory.n_frames == 12
    steps, counts = [], []
    for text, ts, mine in zip(frames, u.trajectory, ours.trajectory):
        lines = text.splitlines()
        rows = np.array([line.split() for line in lines[8:]], dtype=float)
        rows = rows[np.argsort(rows[:, 0])]
        lo = np.array([lines[4 + axis].split()[0] for axis in range(3)], dtype=float)
        # MDAnalysis 2.4.2 shifts by the box's lower corner; universe.load undoes that
        np.testing.assert_allclose(ts.positions + lo, rows[:, 2:5], rtol=0, atol=1e-8)
        np.testing.assert_allclose(mine.positions, rows[:, 2:5], rtol=0, atol=4e-9)
        np.testing.assert_allclose(mine.velocities, rows[:, 6:9], rtol=1e-6, atol=0)
        np.testing.assert_allclose(mine.forces, rows[:, 9:12], rtol=1e-6, atol=0)
        np.testing.assert_array_equal(mine.data["nbonds"], rows[:, 12])
        assert mine.data["step"] == int(lines[0])
        pairs = mine.data["bonds"]
        per_sphere = np.bincount(pairs.ravel(), minlength=len(rows) + 1)[1:]
        np.testing.assert_array_equal(per_sphere, rows[:, 12])
        assert {tuple(sorted(p)) for p in pairs.tolist()} <= initial
        steps.append(mine.data["step"])
        counts.append(len(pairs))
    assert steps == sorted(steps) and 100 in steps and 850 in steps
    assert counts[0] == len(initial) and counts[-1] < counts[0] / 2       # bonds broke
    final = np.loadtxt(movie_run / "spheres.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(ours.atoms.positions, final[:, 1:4], rtol=0, atol=4e-9)
    np.testing.assert_array_equal(ours.atoms.radii, final[:, 4])


@pytest.mark.slow
def test_a_data_file_read_in_part_gives_the_sections_asked_for(data_files):
    """read_data(path, sections): those sections as a full read gives them, the others as if
    the file had none."""
    whole = datafile.read(data_files["midrun"])
    bonds = datafile.read(data_files["midrun"], ("Bonds",))
    np.testing.assert_array_equal(bonds.bonds, whole.bonds)
    assert len(whole.bonds) > 900 and len(bonds.ids) == 0 and bonds.reference is None
    atoms = datafile.read(data_files["midrun"], ("Atoms",))
    np.testing.assert_array_equal(atoms.positions, whole.positions)
    assert len(atoms.bonds) == 0 and atoms.velocities is None and atoms.step == whole.step


@pytest.mark.slow
def test_frames_parsed_when_used_are_the_frames_of_the_dump(movie_run):
    """dumpfile.DumpFrames (a frame parsed when it is asked for, in any order) holds the frames
    read_dump reads one after the other."""
    path = movie_run / "snap.lammpstrj"
    frames, lazy = dumpfile.read(path), dumpfile.DumpFrames(path)
    assert len(lazy) == len(frames) == 12 and lazy.steps == [f.step for f in frames]
    for i in (11, 0, 5, 5, -1):
        mine, theirs = lazy[i], frames[i]
        assert mine.step == theirs.step and mine.columns.keys() == theirs.columns.keys()
        np.testing.assert_array_equal(mine.lo, theirs.lo)
        for name, column in theirs.columns.items():
            np.testing.assert_array_equal(mine.columns[name], column)
    with pytest.raises(IndexError):
        lazy[12]
    some = lazy.read(3, ("id", "z", "x"))               # only these columns, sorted by id
    assert list(some.columns) == ["id", "z", "x"]
    np.testing.assert_array_equal(some.vectors("x", "z"), frames[3].vectors("x", "z"))


def test_the_rows_of_a_dump_come_sorted_by_id(tmp_path):
    """A dump of several ranks holds each rank's atoms in turn; its frames come sorted by id
    (the columns of a row stay together), as do those of one rank."""
    head = "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff ff\n" + \
        "0 1\n0 1\n0 1\nITEM: ATOMS id x c_nbonds\n"
    (tmp_path / "dump").write_text(head + "2 0.2 5\n3 0.3 6\n1 0.1 4\n" +
                                   head.replace("\n7\n", "\n8\n") + "1 0.1 4\n2 0.2 5\n3 0.3 6\n")
    for frame in dumpfile.DumpFrames(tmp_path / "dump"):
        np.testing.assert_array_equal(frame.vectors("id", "x", "c_nbonds"),
                                      [[1, 0.1, 4], [2, 0.2, 5], [3, 0.3, 6]])


@pytest.mark.slow
def test_a_large_run_read_frame_by_frame_gives_the_same_universe(movie_run, monkeypatch):
    """A trajectory above universe.IN_MEMORY_BYTES is read by MDAnalysis's dump reader, a frame
    each visit; its frames are those of the one read into memory."""
    run = RunFolder(movie_run)
    in_memory = universe.load(run.data_file, movie_run / "snap.lammpstrj", run.bond_frames)
    monkeypatch.setattr(universe, "IN_MEMORY_BYTES", 0)
    from_file = universe.load(run.data_file, movie_run / "snap.lammpstrj", run.bond_frames)
    assert type(from_file.trajectory) is not type(in_memory.trajectory)
    assert from_file.trajectory.n_frames == in_memory.trajectory.n_frames == 12
    for mine, theirs in zip(from_file.trajectory, in_memory.trajectory):
        assert mine.data["step"] == theirs.data["step"] and mine.time == theirs.time
        np.testing.assert_array_equal(mine.positions, theirs.positions)
        np.testing.assert_allclose(mine.velocities, theirs.velocities, rtol=1e-6)
        np.testing.assert_array_equal(mine.data["nbonds"], theirs.data["nbonds"])
        np.testing.assert_array_equal(mine.data["bonds"], theirs.data["bonds"])


def test_mdanalysis_is_imported_without_its_deprecation_warning():
    code = "from bondgran.formats import universe; universe.mdanalysis(); import MDAnalysis"
    proc = subprocess.run([sys.executable, "-W", "default", "-c", code], capture_output=True,
                          text=True, cwd=ROOT, env={"PYTHONPATH": str(ROOT / "scripts")})
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr


def test_gathered_spheres_outlive_their_lammps_object():
    """geometry.pack_spheres hands back views of the buffers gather_atoms filled, not of LAMMPS's
    own arrays: after its lammps object has closed and another has taken the freed memory, they
    still hold the data file's positions and radii, in atom-ID order."""
    from bondgran.pipeline import geometry
    from bondgran.engine import Runner
    x, r = geometry.pack_spheres(Runner(screen=False), SMALL_PACK)
    geometry.open_data(Runner(screen=False), SMALL_PACK).close()
    pack = datafile.read(SMALL_PACK)       # sorted by ID
    np.testing.assert_array_equal(x, pack.positions)
    np.testing.assert_array_equal(2 * r, pack.diameters)


OVITO_CHECK = """
import sys
from ovito.io import import_file
data = import_file(sys.argv[1], atom_style="hybrid", atom_substyles=("sphere", "bond"))
frame = data.compute()
snap = import_file(sys.argv[2])
print(frame.particles.count, frame.particles.bonds.count, "Radius" in frame.particles.keys(),
      snap.source.num_frames, "Radius" in snap.compute(0).particles.keys())
"""


@pytest.mark.slow
def test_ovito_opens_the_data_files_and_the_dumps(small_run):
    """OVITO (the PyPI module 'ovito', 3.17 checked) reads a bonded data file given its atom style
    (particles with Radius, the bonds; the reference section comes last) and the snapshot dump.
    The module lives in a virtual environment of its own: OVITO_PYTHON names its interpreter
    (default: this one); the test is skipped where none has it."""
    python = os.environ.get("OVITO_PYTHON", sys.executable)
    if subprocess.run([python, "-c", "import ovito"], capture_output=True).returncode != 0:
        pytest.skip("no OVITO Python module (pip install ovito in a venv, set OVITO_PYTHON)")
    data = small_run / "bond" / "bonded.data"
    proc = subprocess.run([python, "-c", OVITO_CHECK, str(data),
                           str(small_run / "crush" / "snap.lammpstrj")],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    atoms, bonds, radius, frames, dump_radius = proc.stdout.split()
    expected = datafile.read(data)
    assert int(atoms) == len(expected.ids) and int(bonds) == len(expected.bonds)
    assert radius == dump_radius == "True" and int(frames) == 4
