"""The size-aware pair search (lammps_src/bondgran_cells.h) against a brute-force test of all
pairs, on points that have what LAMMPS gives it: polydisperse radii over several size levels,
periodic images sharing a key, ghosts that do not search, a sphere given twice (one sphere, no
pair), pairs at exactly the cut-off, and partner lists (bonds) that leave pairs out. A missed,
doubled or wrongly reported pair fails it."""

import subprocess

import numpy as np
import pytest

from bondgran.engine import ROOT

DRIVER = r"""
#include "bondgran_cells.h"
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>
int main(int argc, char **argv) {
  int n, nsearch, nlisted; double margin;
  if (argc < 4 || scanf("%d %d %d %lf", &n, &nsearch, &nlisted, &margin) != 4) return 1;
  std::vector<double> x(3 * n), r(n); std::vector<long long> key(n);
  for (int i = 0; i < n; i++)
    if (scanf("%lf %lf %lf %lf %lld", &x[3*i], &x[3*i+1], &x[3*i+2], &r[i], &key[i]) != 5) return 1;
  std::vector<std::vector<long long>> lists(nlisted);
  for (int i = 0; i < nlisted; i++) {
    int count; if (scanf("%d", &count) != 1) return 1;
    lists[i].resize(count);
    for (long long &k : lists[i]) if (scanf("%lld", &k) != 1) return 1;
  }
  LAMMPS_NS::BondgranCells::PairSearch search(atof(argv[1]), atof(argv[2]), atof(argv[3]));
  search.build(n, nsearch, x.data(), r.data(), key.data(), margin);
  auto print = [&](int i, int j, double rsq, long long kj) {
    printf("%d %d %.17g %lld\n", i, j, rsq, kj); };
  const std::string order = argc == 5 ? argv[4] : "binned";
  auto partners = [&](int i, int &count) {
    count = (int) lists[i].size();
    return lists[i].data(); };
  // the lists as 32-bit integers (LAMMPS's tagint), the keys as given
  std::vector<std::vector<int>> lists32(nlisted);
  for (int i = 0; i < nlisted; i++) lists32[i].assign(lists[i].begin(), lists[i].end());
  auto partners32 = [&](int i, int &count) {
    count = (int) lists32[i].size();
    return (const int *) lists32[i].data(); };
  if (order == "twice")    // a listed traversal first, then the plain one on the same search
    search.for_each_pair_by_index([](int, int, double, long long) {}, nlisted, partners);
  if (order == "by_index" || order == "twice") search.for_each_pair_by_index(print);
  else if (order == "by_index_listed") search.for_each_pair_by_index(print, nlisted, partners);
  else if (order == "by_index_listed32")
    search.for_each_pair_by_index(print, nlisted, partners32);
  else search.for_each_pair(print);
  printf("levels %d\n", search.levels());
}
"""


@pytest.fixture(scope="module")
def driver(tmp_path_factory):
    folder = tmp_path_factory.mktemp("pair_search")
    (folder / "driver.cpp").write_text(DRIVER)
    exe = folder / "driver"
    subprocess.run(["g++", "-O2", "-std=c++11", f"-I{ROOT / 'lammps_src'}",
                    str(folder / "driver.cpp"), str(ROOT / "lammps_src" / "bondgran_cells.cpp"),
                    "-o", str(exe)], check=True)
    return exe


def points(seed, newton, n=600, margin=5e-4):
    """n spheres (600 by default) of radii 1-5 mm (n(r) ~ r^-3) in a 4 cm box with periodic
    images of those near the x faces (same key, shifted by the box), one sphere given twice, a
    pair at the cut-off; bond lists of nearby pairs, one of them not the same both ways; the
    search margin. As pair bondgran/contact calls it: with newton on, the last fifth and the
    images are ghosts that do not search, and some ghosts have lists; with newton off every
    point searches and only the first four fifths have lists, so a ghost that reports a pair is
    tested by the other's list."""
    rng = np.random.default_rng(seed)
    side = 0.04
    u = rng.random(n)
    r = (1e-3 ** -2 - u * (1e-3 ** -2 - 5e-3 ** -2)) ** -0.5
    x = rng.random((n, 3)) * side
    x[1] = x[0]                        # a second copy of sphere 0: one sphere, no pair
    r[1] = r[0]
    x[3] = x[2] + [r[2] + r[3] + margin, 0, 0]     # at the cut-off, to round-off
    key = np.arange(n) + 1
    key[1] = key[0]
    images = np.nonzero(x[:, 0] < 0.008)[0]
    x = np.vstack([x, x[images] + [side, 0, 0]])
    r = np.concatenate([r, r[images]])
    key = np.concatenate([key, key[images]])
    nsearch, nlisted = (4 * n // 5, 13 * n // 15) if newton else (len(r), 4 * n // 5)
    d = np.sqrt(((x[:, None] - x[None]) ** 2).sum(axis=2))
    gap = d - r[:, None] - r[None]
    # bonds: pairs with a gap below 0.3 mm, a random half of them
    bonded = set()
    for i in range(n):
        for j in np.nonzero((gap[i, :n] < 3e-4) & (np.arange(n) > i))[0]:
            if key[i] != key[j] and rng.random() < 0.5:
                bonded.add((key[i], key[j]))
                bonded.add((key[j], key[i]))
    lists = [[kj for (ki, kj) in sorted(bonded) if ki == key[i]] for i in range(nlisted)]
    # a listed sphere with an empty list, on the list of a smaller one it touches: its own
    # (empty) list decides, so the pair stays
    i, j = next((i, j) for i in range(min(nlisted, nsearch))
                for j in np.nonzero(gap[i, :nlisted] < 3e-4)[0] if r[i] > r[j] and key[i] != key[j])
    lists[i] = []
    if key[i] not in lists[j]:
        lists[j].append(key[i])
    return x, r, key, nsearch, nlisted, margin, lists


def run(driver, cells, x, r, key, nsearch, nlisted, margin, lists, order="binned"):
    lines = [f"{len(r)} {nsearch} {nlisted} {margin!r}"]
    lines += [f"{p[0]!r} {p[1]!r} {p[2]!r} {ri!r} {k}" for p, ri, k in zip(x, r, key)]
    lines += [" ".join(map(str, [len(keys), *keys])) for keys in lists]
    args = [str(driver), *map(str, cells), order]
    out = subprocess.run(args, input="\n".join(lines) + "\n",
                         capture_output=True, text=True, check=True).stdout.split("\n")
    rows = [line.split() for line in out if line and not line.startswith("levels")]
    levels = int(out[-2].split()[1])
    return [(int(i), int(j), float(rsq), int(kj)) for i, j, rsq, kj in rows], levels


def expected(x, r, key, nsearch, nlisted, margin, lists):
    """Every pair by brute force, each from its larger sphere (r, key, z, y, x), if that one
    searches and neither list that applies holds the other's key."""
    n = len(r)
    d = x[:, None, :] - x[None, :, :]
    rsq = d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2]
    cut = r[:, None] + r[None, :] + margin
    # rank in the reporting order; equal ranks for equal (r, key, z, y, x)
    order = np.lexsort((x[:, 0], x[:, 1], x[:, 2], key, r))
    rank = np.empty(n, dtype=int)
    for k, i in enumerate(order):
        previous = order[k - 1] if k else None
        same = previous is not None and r[i] == r[previous] and key[i] == key[previous] and \
            np.array_equal(x[i], x[previous])
        rank[i] = rank[previous] if same else k
    holds = np.zeros((n, n), dtype=bool)      # holds[i, j]: i's list has j's key
    for i in range(nlisted):
        holds[i] = np.isin(key, lists[i])
    has_list = np.arange(n) < nlisted
    left_out = np.where(has_list[:, None], holds, holds.T)
    keep = (rsq < cut * cut) & (rank[:, None] > rank[None, :]) & ~left_out
    keep[nsearch:] = False
    return set(zip(*map(list, np.nonzero(keep))))


# (level_ratio, row_fraction, x_fraction): the defaults; cells far finer than the search
# reach, where a search box one sphere too short shows; coarse cells and levels
CELLS = [(1.5, 1.4, 0.25), (1.5, 0.3, 0.05), (2.5, 3.0, 1.0)]


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.parametrize("newton", [True, False])
@pytest.mark.parametrize("cells", CELLS)
@pytest.mark.parametrize("order", ["binned", "by_index_listed"])
def test_the_search_finds_exactly_the_pairs_of_a_brute_force_test(driver, seed, newton, cells,
                                                                  order):
    """Every pair once, from its larger sphere; with the partner lists (by index, as pair
    bondgran/contact uses them) less the pairs they leave out."""
    case = points(seed, newton)
    x, key, lists = case[0], case[2], case[-1]
    found, levels = run(driver, cells, *case, order=order)
    pairs = [(i, j) for i, j, _, _ in found]
    listed = order == "by_index_listed"
    want = expected(*case[:4], case[4] if listed else 0, case[5], lists if listed else [])
    assert levels >= 2 and len(want) > 250
    if listed:
        assert len(expected(*case[:4], 0, case[5], [])) > len(want) + 50, "lists leave out few"
    assert len(pairs) == len(set(pairs)), "a pair visited twice"
    assert set(pairs) == want
    # the pairs of one searcher come one after the other; rsq and key_j as documented
    reporters = [i for i, _ in pairs]
    runs = [i for k, i in enumerate(reporters) if k == 0 or reporters[k - 1] != i]
    assert len(runs) == len(set(runs))
    for i, j, rsq, kj in found:
        d = x[i] - x[j]
        assert rsq == d[0] * d[0] + d[1] * d[1] + d[2] * d[2] and kj == key[j]


@pytest.mark.slow
@pytest.mark.parametrize("newton", [True, False])
@pytest.mark.parametrize("cells", CELLS[:2])
def test_by_index_gives_the_same_pairs_sorted_by_the_reporting_index(driver, newton, cells):
    """for_each_pair_by_index (pair bondgran/contact's contact list, which the force loop walks
    in that order) gives for_each_pair's pairs, each searcher's in the same order, with the
    searchers in index order; the partner lists only leave pairs out, in that same order."""
    case = points(3, newton)
    binned, _ = run(driver, cells, *case)
    by_index, _ = run(driver, cells, *case, order="by_index")
    reporters = [i for i, _, _, _ in by_index]
    assert reporters == sorted(reporters) and len(set(reporters)) > 100
    assert by_index == sorted(binned, key=lambda pair: pair[0])     # a stable sort
    listed, _ = run(driver, cells, *case, order="by_index_listed")
    kept = expected(*case)
    assert listed == [pair for pair in by_index if (pair[0], pair[1]) in kept]
    assert len(listed) < len(by_index) - 50
    # a listed traversal leaves the search as it was: the next one finds every pair again
    assert run(driver, cells, *case, order="twice")[0] == by_index


def test_32_bit_lists_leave_out_only_their_own_keys(driver):
    """Lists of 32-bit keys (LAMMPS's tagint) against 64-bit keys: the same pairs as 64-bit
    lists, and a key beyond 32 bits whose low 32 bits are on a list (it would match once
    truncated) is on no list: its pair stays."""
    x, r, key, nsearch, nlisted, margin, lists = points(4, True)
    args = (x, r, key, nsearch, nlisted, margin, lists)
    want, _ = run(driver, CELLS[0], *args, order="by_index_listed")
    assert run(driver, CELLS[0], *args, order="by_index_listed32")[0] == want
    # a searcher s, a key q on its list, and a smaller sphere p within reach of s, not on it
    reported = {(i, j) for i, j, _, _ in want}
    s, p = next((i, j) for i, j in sorted(reported)
                if lists[i] and np.count_nonzero(key == key[j]) == 1)
    q = lists[s][0]
    key = key.copy()
    key[p] = q + 2 ** 32
    found, _ = run(driver, CELLS[0], x, r, key, nsearch, nlisted, margin, lists,
                   order="by_index_listed32")
    assert (s, p) in {(i, j) for i, j, _, _ in found}


@pytest.mark.slow
@pytest.mark.parametrize("order", ["binned", "by_index_listed"])
def test_dense_points_fill_the_hit_buffer_and_still_give_every_pair(driver, order):
    """1200 spheres with a 1 cm margin: a searcher has far more pairs than the 64 hits the
    search gathers before it visits them, so the buffer is flushed mid-row."""
    case = points(5, True, n=1200, margin=1e-2)
    found, _ = run(driver, CELLS[0], *case, order=order)
    pairs = [(i, j) for i, j, _, _ in found]
    listed = order == "by_index_listed"
    assert len(pairs) == len(set(pairs))
    assert set(pairs) == expected(*case[:4], case[4] if listed else 0, case[5],
                                  case[-1] if listed else [])
    assert np.bincount([i for i, _ in pairs]).max() > 2 * 64
