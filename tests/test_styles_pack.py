"""The geometric packer (bondgran/pack, inputs/pack.in's default method): its pack has the
prescribed spheres, all inside the cube, the porosity their volume sets, overlaps below the
tolerance, enough near-contacts to bond 6.2 per sphere at a gap well below the sizes, and is
the same on 1, 2 and 4 ranks."""

import json
import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from bondgran.formats import datafile
from bondgran import scene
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


@pytest.mark.slow
def test_the_same_pack_for_1_2_and_4_ranks(packs):
    rows = {n: atoms_rows(path) for n, path in packs.items()}
    assert len(rows[1]) == N
    assert rows[2] == rows[1] and rows[4] == rows[1]


@pytest.mark.slow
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


DISC = {"side": 0.04, "thickness": 0.025, "N": 6703, "dmin": 0.001, "dmax": 0.005}


@pytest.fixture(scope="module")
def discs(tmp_path_factory):
    """A disc (D = 4 cm, t = 2.5 cm, the reference size law at half the sizes: porosity 0.35)
    packed on 1 and 2 ranks."""
    tmp = tmp_path_factory.mktemp("disc")
    sets = [a for key, value in DISC.items() for a in ("--set", f"pack.{key}={value}")]
    made = {}
    for nprocs in (1, 2):
        out = tmp / f"np{nprocs}"
        bondgran("--quiet", "pack", "--np", nprocs, *sets, "--set",
                 f"pack.tolerance={TOLERANCE}", "--out", out)
        made[nprocs] = out / "pack.data"
    return made


@pytest.mark.slow
def test_a_disc_is_packed_as_the_cube_is(discs):
    """pack.thickness > 0: every sphere inside the cylinder (axis y), the porosity the sizes
    set, overlaps below the tolerance, as many near-contacts per sphere as the cube's test asks,
    a solid fraction without a hole or a crowd away from the curved wall, and the same pack on
    1 and 2 ranks."""
    assert atoms_rows(discs[2]) == atoms_rows(discs[1])
    data = datafile.read(discs[1])
    x, r = data.positions, data.diameters / 2
    radius, t = DISC["side"] / 2, DISC["thickness"]
    rho = np.hypot(x[:, 0] - radius, x[:, 2] - radius)
    assert np.all(rho + r <= radius + 1e-15)
    assert np.all(x[:, 1] - r >= -1e-15) and np.all(x[:, 1] + r <= t + 1e-15)
    params = dict(scene.defaults()["pack"], **DISC)
    solid = np.sum(math.pi / 6 * (2 * r) ** 3)
    assert 1 - solid / (math.pi * radius ** 2 * t) == pytest.approx(
        scene.expected_porosity(params), abs=0.005)
    pairs = np.array(sorted(cKDTree(x).query_pairs(2 * r.max() + 2e-4)))
    gap = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1) - r[pairs].sum(axis=1)
    assert -gap.min() <= TOLERANCE
    n = len(r)
    assert 2 * np.sum(gap <= 1e-6) / n > 4.5
    assert 2 * np.sum(gap <= 0.15 * DISC["dmin"] / 2) / n > 6.2
    # the solid fraction of the spheres centred in rings one largest diameter wide, away from
    # the curved wall, within 0.05 of each other
    volume = math.pi / 6 * (2 * r) ** 3
    inner = np.arange(0.0, radius - DISC["dmax"], DISC["dmax"])
    fractions = [volume[(rho >= a) & (rho < a + DISC["dmax"])].sum()
                 / (math.pi * ((a + DISC["dmax"]) ** 2 - a ** 2) * t) for a in inner]
    assert max(fractions) - min(fractions) < 0.05, fractions
    assert "in a cylinder of diameter 0.04 and thickness 0.025 (axis y)" in \
        (discs[1].parent / "pack.log").read_text()
