"""The geometric packer (bondgran/pack, inputs/pack.in's default method): its pack has the
prescribed spheres, all inside the cube, the porosity their volume sets, overlaps below the
tolerance, enough near-contacts to bond 6.2 per sphere at a gap well below the sizes, and is
the same on 1, 2 and 4 ranks."""

import json
import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from bondgran import datafile, scene
from helpers import bondgran

N, SIDE = 3334, 0.05          # the reference pack: porosity 0.351
TOLERANCE = 2e-8              # tighter than the default (1e-7): the keyword is not ignored


@pytest.fixture(scope="module")
def packs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("packer")
    made = {}
    for nprocs in (1, 2, 4):
        out = tmp / f"np{nprocs}"
        bondgran("--quiet", "pack", "--np", nprocs, "--set", f"pack.tolerance={TOLERANCE}",
                 "--out", out)
        made[nprocs] = out / "pack.data"
    return made


def atoms_rows(path):
    """The Atoms section's rows, ordered by atom ID (write_data lists each rank's atoms in
    turn)."""
    lines = path.read_text().splitlines()
    start = lines.index("Atoms # hybrid") + 2
    rows = []
    for line in lines[start:]:
        if not line.strip():
            break
        rows.append(line)
    return sorted(rows, key=lambda row: int(row.split()[0]))


def test_the_same_pack_for_1_2_and_4_ranks(packs):
    rows = {n: atoms_rows(path) for n, path in packs.items()}
    assert len(rows[1]) == N
    assert rows[2] == rows[1] and rows[4] == rows[1]


def test_statistics_of_the_pack(packs):
    data = datafile.read(packs[1])
    x, r = data.positions, data.diameters / 2
    params = scene.defaults()["pack"]
    # the prescribed diameters: the golden-ratio quantiles of n(d) ~ d^-q, by atom ID
    e = 1 - params["q"]
    u = (data.ids * 0.6180339887498949) % 1.0
    d = (params["dmin"] ** e + u * (params["dmax"] ** e - params["dmin"] ** e)) ** (1 / e)
    np.testing.assert_allclose(2 * r, d, rtol=1e-12)
    # every sphere inside the cube: the porosity in it is the one the sizes set
    assert np.all(x - r[:, None] >= -1e-15) and np.all(x + r[:, None] <= SIDE + 1e-15)
    porosity = 1 - np.sum(math.pi / 6 * (2 * r) ** 3) / SIDE**3
    assert porosity == pytest.approx(scene.expected_porosity(dict(params, N=N, side=SIDE)),
                                     abs=0.005)
    # overlaps (brute force over the pairs a k-d tree finds) below the tolerance
    pairs = np.array(sorted(cKDTree(x).query_pairs(2 * r.max() + 2e-4)))
    gap = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1) - r[pairs].sum(axis=1)
    assert -gap.min() <= TOLERANCE
    assert TOLERANCE < scene.defaults()["pack"]["tolerance"]
    assert json.loads((packs[1].parent / "pack.json").read_text())["tolerance"] == TOLERANCE
    assert f"(tolerance {TOLERANCE:.3g})" in (packs[1].parent / "pack.log").read_text()
    # near-contacts: the target 6.2 bonds per sphere (10350) within a gap of 15 % of the
    # smallest radius
    per_sphere = lambda d0: 2 * np.sum(gap <= d0) / N
    assert per_sphere(1e-6) > 4.5
    assert per_sphere(1.5e-4) > 6.2
