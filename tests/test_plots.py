"""The snapshot figures draw only the spheres that show (plots.shown_discs)."""

import io

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection

from bondgran import plots


def random_discs(n=3000, seed=3):
    """Discs of radii 1-5 (most small, as in the packs) in a 60 x 60 square, drawn in index
    order: 13 deep (their areas over the square's)."""
    rng = np.random.default_rng(seed)
    return (rng.uniform(0, 60, n), rng.uniform(0, 60, n),
            1.0 / (1.0 - rng.uniform(0, 0.8, n)))


def test_a_hidden_disc_lies_wholly_under_later_ones():
    x, z, r = random_discs()
    shown = plots.shown_discs(x, z, r, 0.4, block=100)
    assert 0.1 * len(x) < shown.sum() < 0.6 * len(x)     # most are hidden (1134 shown)
    assert shown[-1]                                    # the last one drawn is in front
    for i in np.nonzero(~shown)[0]:
        # points on 8 rings out to the rim, none outside every later disc
        angle = np.linspace(0, 2 * np.pi, 64, endpoint=False)
        ring = np.linspace(0, 1, 9)[:, None] * r[i]
        px, pz = (x[i] + ring * np.cos(angle)).ravel(), (z[i] + ring * np.sin(angle)).ravel()
        later = np.arange(i + 1, len(x))
        later = later[np.hypot(x[later] - x[i], z[later] - z[i]) < r[later] + r[i]]
        covered = ((px[:, None] - x[later]) ** 2 + (pz[:, None] - z[later]) ** 2
                   <= r[later] ** 2).any(axis=1)
        assert covered.all(), i


def test_a_disc_that_peeks_out_is_shown():
    """A small disc under a large one is hidden; moved until it peeks out by 2 % of the grid
    spacing, it is shown; a disc drawn last is shown whatever lies behind it."""
    x, z, r = np.array([0.0, 0.0, 0.0]), np.array([0.0, 0.0, 0.0]), np.array([1.0, 3.0, 0.5])
    assert plots.shown_discs(x, z, r, 0.1, block=1).tolist() == [False, True, True]
    x[0] = 2.0 + 0.002                  # its rim at 3.002, the large disc's at 3.0
    assert plots.shown_discs(x, z, r, 0.1, block=1).tolist() == [True, True, True]


def render(x, z, r):
    fig, ax = plt.subplots(figsize=(3, 3), dpi=100)
    colours = np.random.default_rng(1).uniform(0.1, 0.9, (len(x), 3))
    ax.add_collection(EllipseCollection(2 * r, 2 * r, np.zeros(len(r)), units="xy",
                                        offsets=np.column_stack([x, z]),
                                        offset_transform=ax.transData, facecolors=colours,
                                        edgecolors="none"))
    ax.set_xlim(-5, 65)
    ax.set_ylim(-5, 65)
    ax.set_aspect("equal")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="rgba")
    plt.close(fig)
    return np.frombuffer(buffer.getvalue(), np.uint8).astype(int)


def test_the_shown_discs_draw_the_picture_of_all_discs():
    """Left out, the hidden discs change at most a few rim pixels by a few levels of 255
    (they can show through the antialiased edges where two later discs meet; here none do)."""
    x, z, r = random_discs()
    all_discs = render(x, z, r)
    shown = plots.shown_discs(x, z, r, 0.4, block=100)
    # the discs left out are moved off the picture: each disc keeps its colour
    diff = np.abs(render(np.where(shown, x, 1e9), z, r) - all_discs)
    assert (diff > 0).mean() < 1e-3 and diff.max() <= 8
    # what the comparison can tell: leaving out every other disc changes 23 % of the pixels
    every_other = np.arange(len(x)) % 2 == 0
    assert (np.abs(render(np.where(every_other, x, 1e9), z, r) - all_discs) > 0).mean() > 0.1
