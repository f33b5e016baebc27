"""The numbers the analyses report, against values known by construction or counted by brute
force: a copy of the small scene's crush run whose per-step table and break log are replaced by
synthetic ones, analysed with the commands users run (stress-strain, fragments, breakmap)."""

import csv
import json
import shutil
from collections import deque

import numpy as np
import pytest

from bondgran.pipeline.runfolder import RunFolder
from helpers import bondgran

STEPS = 850                       # tests/small_scene.toml: crush.steps
E_SEAT, E_LINEAR, E_LATE = 0.5, 2.0, 0.5    # Pa: slopes of the synthetic stress-strain curve


def synthetic_stress(strain):
    """Seating (E_SEAT) to strain 0.05, linear (E_LINEAR) to 0.3, then stiffening less (E_LATE)
    to the peak at 0.6, then softening. The default fit band, 10-40 % of the peak stress before
    the peak (0.0675-0.27 Pa), lies inside the linear part (strain 0.071-0.1725)."""
    s1 = E_SEAT * 0.05
    s2 = s1 + E_LINEAR * 0.25
    s3 = s2 + E_LATE * 0.3
    return np.select([strain < 0.05, strain < 0.3, strain < 0.6],
                     [E_SEAT * strain, s1 + E_LINEAR * (strain - 0.05),
                      s2 + E_LATE * (strain - 0.3)],
                     s3 - 1.0 * (strain - 0.6))


@pytest.fixture
def synthetic_run(small_run, tmp_path):
    run = tmp_path / "crush"
    shutil.copytree(small_run / "crush", run)
    shutil.copytree(small_run / "bond", tmp_path / "bond")     # the run's data file
    return run


def write_table(run, columns):
    names = (run / "steps.dat").read_text().split("\n", 1)[0].split()
    rows = [" ".join(repr(float(columns[name][i])) if name != "step" else str(i)
                     for name in names) for i in range(STEPS + 1)]
    (run / "steps.dat").write_text(" ".join(names) + "\n" + "\n".join(rows) + "\n")


@pytest.mark.slow
def test_stress_strain_of_a_curve_known_by_construction(synthetic_run, tmp_path):
    info = RunFolder(synthetic_run).info
    lo, hi = np.array(info["pack_lo"]), np.array(info["pack_hi"])
    area = (hi[0] - lo[0]) * (hi[1] - lo[1])
    height = 0.02
    step = np.arange(STEPS + 1)
    strain = 0.8 * step / STEPS
    stress = synthetic_stress(strain)
    bonds = np.where(step <= 400, 1100, 1100 - (step - 400))
    columns = {name: np.zeros(STEPS + 1) for name in RunFolder(synthetic_run).steps.dtype.names}
    columns.update(bonds=bonds, F_top=stress * area, F_bottom=stress * area,
                   z_bottom=0.5 * height * strain, z_top=height - 0.5 * height * strain)
    write_table(synthetic_run, columns)

    out = tmp_path / "out"
    bondgran("stress-strain", synthetic_run, "--out", out)
    result = json.loads((out / "stress_strain.json").read_text())
    assert result["area_m2"] == pytest.approx(area, rel=1e-12)
    assert result["height_m"] == pytest.approx(height, rel=1e-12)
    peak = synthetic_stress(np.array(0.6))
    band = (stress >= 0.1 * peak) & (stress <= 0.4 * peak) & (strain <= 0.6)
    assert result["fit_strain_range"] == pytest.approx([strain[band][0], strain[band][-1]])
    assert result["youngs_modulus_pa"] == pytest.approx(E_LINEAR, rel=1e-6)
    assert result["peak_stress_pa"] == pytest.approx(peak, rel=1e-3)
    assert result["strain_at_peak"] == pytest.approx(0.6, abs=0.8 / STEPS)
    assert not result["peak_is_last_step"]
    assert result["strain_at_first_break"] == pytest.approx(strain[401], rel=1e-9)
    assert result["stress_at_first_break_pa"] == pytest.approx(stress[401], rel=1e-9)
    with open(out / "stress_strain.csv") as handle:
        table = np.array([[float(v) for v in row] for row in list(csv.reader(handle))[1:]])
    np.testing.assert_allclose(table[:, 0], strain, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(table[:, 1], stress, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(table[:, 2], bonds / 1100, rtol=1e-9)


def data_bonds(data):
    """(n, 2) atom-ID pairs of the Bonds section of a data file, read by hand."""
    lines = data.read_text().splitlines()
    start = lines.index("Bonds") + 2
    rows = []
    for line in lines[start:]:
        if not line.strip():
            break
        rows.append([int(v) for v in line.split()[2:4]])
    return np.array(rows)


def components(natoms, pairs):
    """Sizes (descending) of the connected components, by breadth-first search."""
    neighbours = [[] for _ in range(natoms + 1)]
    for a, b in pairs:
        neighbours[a].append(b)
        neighbours[b].append(a)
    seen, sizes = [False] * (natoms + 1), []
    for start in range(1, natoms + 1):
        if seen[start]:
            continue
        seen[start], queue, size = True, deque([start]), 0
        while queue:
            atom = queue.popleft()
            size += 1
            for other in neighbours[atom]:
                if not seen[other]:
                    seen[other] = True
                    queue.append(other)
        sizes.append(size)
    return sorted(sizes, reverse=True)


@pytest.mark.slow
def test_fragments_and_break_map_of_a_known_break_log(synthetic_run, small_run, tmp_path):
    """A break log that cuts every bond across the pack's middle plane at step 300 and every
    bond of the spheres with the three lowest IDs at step 600: fragments against a
    breadth-first search over the data file's bonds, counts against the log."""
    bonds = data_bonds(small_run / "bond" / "bonded.data")
    x = np.loadtxt(small_run / "pack" / "spheres.csv", delimiter=",", skiprows=1)
    natoms, middle = len(x), np.median(x[:, 1])
    side = x[:, 1] > middle
    cut = side[bonds[:, 0] - 1] != side[bonds[:, 1] - 1]
    loner = np.isin(bonds, [1, 2, 3]).any(axis=1) & ~cut
    assert cut.sum() > 10 and loner.sum() > 3
    rows = [(300, a, b, 1) for a, b in bonds[cut]] + [(600, a, b, 2) for a, b in bonds[loner]]
    rows.sort(key=lambda row: (row[0], row[1], row[2]))
    (synthetic_run / "breaks.txt").write_text(
        "# bond breaks: step atom1 atom2 kind(1=tension,2=compression) x y z stretch(l-l0) "
        "energy\n" +
        "".join(f"{s} {a} {b} {k} 0 0 0 0 0\n" for s, a, b, k in rows))

    out = tmp_path / "out"
    bondgran("fragments", synthetic_run, "--out", out)
    bondgran("breakmap", synthetic_run, "--out", out)
    expected = {}
    for step in (0, 299, 300, 599, 600, STEPS):
        gone = {(a, b) for s, a, b, _ in rows if s <= step}
        expected[step] = components(natoms, [p for p in map(tuple, bonds) if p not in gone])
    with open(out / "fragments.csv") as handle:
        curve = {int(row["step"]): row for row in csv.DictReader(handle)}
    for step in set(curve) & set(expected):
        sizes = expected[step]
        assert int(curve[step]["fragments"]) == len(sizes), step
        assert int(curve[step]["largest"]) == sizes[0], step
        assert int(curve[step]["fragments_2_or_more"]) == sum(s > 1 for s in sizes), step
    assert set(curve) >= {0, STEPS}
    dumped = json.loads((out / "fragments.json").read_text())["dumped"]
    for step, found in dumped.items():
        gone = {(a, b) for s, a, b, _ in rows if s <= int(step)}
        assert found["sizes"] == components(natoms, [p for p in map(tuple, bonds)
                                                     if p not in gone]), step
    # the analysis's own per-frame counts: pieces of two or more spheres leave the loose ones
    # out, which the last frame has (the three lowest IDs)
    from bondgran.analyses.frames import Fragments
    from bondgran.pipeline.runfolder import RunFolder
    result = Fragments(RunFolder(synthetic_run)).run().results
    for step, n2, n in zip(result.steps, result.fragments_2_or_more, result.fragments):
        gone = {(a, b) for s, a, b, _ in rows if s <= int(step)}
        sizes = components(natoms, [p for p in map(tuple, bonds) if p not in gone])
        assert (n2, n) == (sum(size > 1 for size in sizes), len(sizes)), step
    assert result.fragments_2_or_more[-1] < result.fragments[-1]
    counts = json.loads((out / "breakmap.json").read_text())
    assert counts["breaks"] == len(rows)
    assert counts["tension"] == int(cut.sum()) and counts["compression"] == int(loner.sum())
    assert counts["first_step"] == 300 and counts["last_step"] == 600
