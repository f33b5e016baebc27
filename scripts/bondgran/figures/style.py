"""The look of every figure, in one place: sizes that fit a journal column, fonts, line widths,
the colours of the kinds of break, no offset notation, SI prefixes for small quantities, and the
output format and resolution (./bondgran --figure-format png|pdf|svg --dpi N).

Importing this module does not load matplotlib (the command line sets the format before any
figure is drawn); apply() does, once, when figures.runs or figures.studies is loaded."""

import math
from pathlib import Path

FORMATS = ("png", "pdf", "svg")
# a journal's column and page widths [inch]: 89 mm and 183 mm (Elsevier, Springer, AIP alike)
COLUMN, PAGE = 3.5, 7.2
FONT_PT = 8
# the kinds of break, the same in every figure (Okabe-Ito vermillion, blue and bluish green:
# colour-blind safe); shear only where bonds broke in shear (the parallel model's bond)
KIND_COLOURS = {"tension": "#D55E00", "compression": "#0072B2", "shear": "#009E73"}
CYCLE = ["#000000", "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"]

_settings = {"format": "png", "dpi": 300}


def configure(fmt="png", dpi=300):
    """The format (png, pdf or svg) and the resolution of raster output [dots per inch] of
    every figure written from now on."""
    if fmt not in FORMATS:
        raise ValueError(f"figure format {fmt!r}: one of {', '.join(FORMATS)}")
    if not (isinstance(dpi, int) and 50 <= dpi <= 1200):
        raise ValueError(f"figure dpi {dpi!r}: an integer from 50 to 1200")
    _settings.update(format=fmt, dpi=dpi)


def suffix():
    return _settings["format"]


def name(stem):
    """A figure's file name in the configured format: name("ucs") -> "ucs.png"."""
    return f"{stem}.{_settings['format']}"


def apply():
    """matplotlib's settings for every figure of the project (called by the drawing modules)."""
    import matplotlib
    matplotlib.use("Agg")
    matplotlib.rcParams.update({
        "font.size": FONT_PT, "axes.titlesize": FONT_PT + 1, "axes.labelsize": FONT_PT,
        "legend.fontsize": FONT_PT - 1, "xtick.labelsize": FONT_PT - 1,
        "ytick.labelsize": FONT_PT - 1, "lines.linewidth": 1.0, "axes.linewidth": 0.6,
        "axes.prop_cycle": matplotlib.cycler(color=CYCLE),
        "axes.formatter.useoffset": False, "axes.formatter.limits": (-4, 5),
        "legend.framealpha": 0.85, "legend.frameon": True, "savefig.bbox": "tight",
        "pdf.fonttype": 42, "svg.fonttype": "none", "image.cmap": "viridis",
    })


def size(columns=1, aspect=0.75, rows=1):
    """(width, height) [inch] of a figure one or two columns wide, each row of panels aspect x
    the width of one column tall."""
    width = COLUMN if columns == 1 else PAGE
    return width, rows * aspect * COLUMN


def save(fig, path):
    """Writes the figure as `path` with the configured format's suffix and closes it; returns
    the path written."""
    import matplotlib.pyplot as plt
    path = Path(path).with_suffix("." + _settings["format"])
    fig.savefig(path, dpi=_settings["dpi"])
    plt.close(fig)
    return path


PREFIXES = ((1e-12, "p"), (1e-9, "n"), (1e-6, "µ"), (1e-3, "m"), (1.0, ""), (1e3, "k"),
            (1e6, "M"), (1e9, "G"), (1e12, "T"))


def prefixed(values, unit):
    """(factor, label unit) that show `values` in `unit` with the SI prefix that puts their
    largest magnitude in [1, 1000): prefixed([2e-6], "N") -> (1e6, "µN")."""
    import numpy as np
    top = float(np.nanmax(np.abs(values))) if np.size(values) else 0.0
    if not top > 0 or not math.isfinite(top):
        return 1.0, unit
    for scale, prefix in PREFIXES:
        if top < 1000 * scale:
            return 1.0 / scale, prefix + unit
    return 1.0 / PREFIXES[-1][0], PREFIXES[-1][1] + unit


def si(value, unit, digits=3):
    """value with its SI prefix, for titles and legends: si(3e7, "Pa") -> "30 MPa"."""
    factor, shown = prefixed([value], unit)
    return f"{value * factor:.{digits}g} {shown}"
