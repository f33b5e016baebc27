"""Geometry of a pack, in double precision: its spheres and extent as LAMMPS reads its data file,
its porosity in the cube, the surface gaps of its pairs, and the gap d0 whose bond rule gives a
target bond count (the bond stage's d0 = auto)."""

import math

import numpy as np

from ..engine import PREAMBLE
from ..errors import PackFormatError

GAP_CLASS_RATIO = 1.5         # size classes of gap_curve: radii within this factor


def gather_spheres(lmp):
    """Positions (N,3) and radii (N,) of all atoms, ordered by atom ID, on every rank. The arrays
    are views of the ctypes buffers gather_atoms fills (owned by Python, valid after the lammps
    object closes): a copy would add 32 MB at 10^6 spheres to the peak of the crush stage,
    which gathers while its LAMMPS still holds everything."""
    n = int(lmp.get_natoms())
    x = np.ctypeslib.as_array(lmp.gather_atoms("x", 1, 3), shape=(n * 3,)).reshape(n, 3)
    r = np.ctypeslib.as_array(lmp.gather_atoms("radius", 1, 1), shape=(n,))
    return x, r


def open_data(runner, data):
    """A lammps object that has read a pack or bonded data file (with its reference section)."""
    lmp = runner.lammps()
    lmp.commands_string(PREAMBLE + f"bondgran/read_data {data} nocoeff\n")
    return lmp


def pack_spheres(runner, data):
    """Positions and radii of a pack or bonded data file, read by LAMMPS itself."""
    lmp = open_data(runner, data)
    x, r = gather_spheres(lmp)
    lmp.close()
    if len(r) == 0:
        raise PackFormatError(f"{data}: the pack has no spheres")
    return x, r


def pack_geometry(runner, data):
    """Box around the spheres' surfaces (lower, upper corner) and the largest diameter of a
    pack or bonded data file."""
    x, r = pack_spheres(runner, data)
    lo, hi = extent(x, r)
    return {"lo": lo, "hi": hi, "dmax": float(2 * r.max())}


def extent(x, r):
    """(lower, upper corner) of the box around the spheres' surfaces, as lists."""
    return (x - r[:, None]).min(axis=0).tolist(), (x + r[:, None]).max(axis=0).tolist()


def inside_flats(x, r, side, flat_angle):
    """The spheres of a disc of diameter `side` centred at z = side / 2 that stay within its
    flats at R cos(alpha) either side of the centre (2 alpha = flat_angle, degrees)."""
    return np.abs(x[:, 2] - 0.5 * side) + r <= 0.5 * side * math.cos(math.radians(flat_angle) / 2)


def porosity_in_cube(x, r, side):
    """1 - (sphere volume inside [0, side]^3) / side^3; caps cut by one face are subtracted.
    The same bits on every machine: products rather than numpy's power (whose SIMD paths
    differ between CPUs in the last digit) and a correctly rounded sum (math.fsum)."""
    volume = 4.0 / 3.0 * math.pi * (r * r * r)
    for axis in range(3):
        for depth in (r - x[:, axis], x[:, axis] + r - side):   # cap height outside each face
            h = np.clip(depth, 0.0, 2 * r)
            volume -= math.pi * (h * h) * (3 * r - h) / 3.0
    return 1.0 - math.fsum(volume) / side**3


def gap_curve(x, r, gap_max):
    """Sorted surface gaps r_ij - r_i - r_j of all pairs with gap <= gap_max, in double
    precision: packs made elsewhere (GenGeo) have gaps of nanometres, which float32 distances
    (MDAnalysis's) turn into overlaps of that size."""
    if len(r) == 0:
        return np.empty(0)
    return np.sort(np.concatenate([gap for _, _, gap in close_pairs(x, r, gap_max)]))


def deepest_overlap(x, r):
    """The pair (i, j) (indices) of the deepest overlap r_i + r_j - r_ij > 0 and that overlap,
    or None if no two spheres overlap."""
    best = None
    for i, j, gap in close_pairs(x, r, 0.0):
        if gap.size and (best is None or gap.min() < -best[0]):
            k = int(np.argmin(gap))
            best = (float(-gap[k]), int(i[k]), int(j[k]))
    return best if best is not None and best[0] > 0.0 else None


def close_pairs(x, r, gap_max):
    """(i, j, gap) arrays, i < j, of the pairs with surface gap <= gap_max, block by block.
    Candidate pairs from scipy's k-d trees, one per size class (radii within a factor
    GAP_CLASS_RATIO), searched class pair by class pair with the cut-off of their largest
    radii: one cut-off of 2 r_max + gap_max for all pairs gives ~150 candidates per sphere in a
    small-dominated pack (6 kB per sphere of memory at 10^6 spheres), the class pairs ~10."""
    from scipy.spatial import cKDTree
    if len(r) == 0:
        return
    bins = max(1, math.ceil(math.log(r.max() / r.min()) / math.log(GAP_CLASS_RATIO)))
    label = np.minimum((np.log(r / r.min()) / math.log(GAP_CLASS_RATIO)).astype(int), bins - 1)
    classes = [np.flatnonzero(label == c) for c in range(bins)]
    classes = [(ids, cKDTree(x[ids]), r[ids].max()) for ids in classes if ids.size]
    for a, (ids_a, tree_a, r_a) in enumerate(classes):
        for ids_b, tree_b, r_b in classes[a:]:
            cutoff = r_a + r_b + gap_max
            if ids_b is ids_a:
                pairs = tree_a.query_pairs(cutoff, output_type="ndarray")
                i, j = ids_a[pairs[:, 0]], ids_a[pairs[:, 1]]
            else:
                hits = tree_a.sparse_distance_matrix(tree_b, cutoff, output_type="ndarray")
                i, j = ids_a[hits["i"]], ids_b[hits["j"]]
            # the lower index first, as for one tree: the same gap to the last bit
            i, j = np.minimum(i, j), np.maximum(i, j)
            gap = np.linalg.norm(x[i] - x[j], axis=1) - r[i] - r[j]
            near = gap <= gap_max
            yield i[near], j[near], gap[near]


def target_bonds(bond_params, spheres):
    """The bond count d0 = auto aims at: bond.bonds_per_sphere x spheres / 2."""
    return max(1, round(bond_params["bonds_per_sphere"] * spheres / 2))


def choose_d0(gaps, target, dp):
    """d0, to 2 significant digits, whose bond count (gap in [-dp, d0]) is nearest the target.
    Deeper overlaps are left to the bond stage, which stops with the offending pair."""
    gaps = gaps[gaps >= -dp]
    if target >= gaps.size:
        return float(max(gaps[-1], 0.0)) if gaps.size else 0.0
    exact = 0.5 * (gaps[target - 1] + gaps[target])
    if exact <= 0:
        return 0.0
    scale = 10.0 ** (math.floor(math.log10(exact)) - 1)
    candidates = [scale * math.floor(exact / scale), scale * math.ceil(exact / scale)]
    counts = [int(np.searchsorted(gaps, c, side="right")) for c in candidates]
    return min(zip(candidates, counts), key=lambda cc: abs(cc[1] - target))[0]


def bond_statistics(gaps, d0, dp, nbonds, spheres):
    """bond.json's numbers: the bonds, the pack's overlaps and the gap rule's bond count
    against d0 (gaps = gap_curve of the pack)."""
    return dict(bond_counts(d0, dp, nbonds, spheres), **gap_statistics(gaps, d0, dp))


def bond_counts(d0, dp, nbonds, spheres):
    """bond.json's numbers of the bonds made."""
    return {"d0": d0, "dp": dp, "bonds": nbonds, "mean_bonds_per_sphere": 2.0 * nbonds / spheres}


def gap_statistics(gaps, d0, dp):
    """bond.json's numbers of the pack: its overlaps and the gap rule's bond count against d0
    (gaps = gap_curve of the pack)."""
    grid = np.array(sorted({*np.round(np.linspace(0, 1e-3, 41), 12), d0}))
    return {
        "max_overlap": float(max(0.0, -gaps[0])) if gaps.size else 0.0,
        "contacts_overlapping": int(np.sum(gaps < 0)),
        "bonds_vs_d0": {"d0": grid.tolist(),
                        "bonds": [int(np.sum((gaps <= g) & (gaps >= -dp))) for g in grid]},
    }
