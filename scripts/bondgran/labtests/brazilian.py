"""The Brazilian (diametral compression) test of a bonded disc: its disc (the scene's pack
statistics in a cylinder), inputs/brazilian.in on one disc, read back, on an ensemble of discs
(labtest).

Reading: the load F = the mean platen force; the splitting tensile strength BTS = 2 F_peak /
(pi D t) (ISRM's formula, from the elastic solution for a disc under two opposite point loads:
a uniform horizontal tension 2F / (pi D t) along the loaded diameter); the platen strain (D0 -
gap) / D0 at the peak and at the first break. The check of that solution: the mean stress of the
spheres in a central cylinder of radius c D (their virial), against the elastic solution's mean
over the same circle, sigma_x = m_x(c) 2F / (pi D t) and sigma_z = -m_z(c) 2F / (pi D t)
(elastic_centre_means: m_x = 0.91, m_z = 2.91 for c = 0.15; 1 and 3 at the centre), as the
median ratio over the rows before the first break with F >= 25 % of the load then."""

import math
from copy import deepcopy

import numpy as np

from . import base as labtest, loading, pace
from ..formats import breaklog, datafile
from .. import scene as scn
from ..errors import AnalysisError, PackFormatError

# the share of a sample's sphere centres outside the circle of its x-z extent that a disc can
# have (its edge's spheres stick out by less than a radius; a square's corners hold 21 %)
OUTSIDE_DISC = 0.05

TABLE = "brazilian.dat"
DISC = "disc.txt"
CHECK_FROM = 0.25       # the elastic check's rows: load >= 25 % of the load at the first break
FIRST_BREAKS = 10       # where the cracking began: the median distance of the first breaks

OBSERVABLES = {
    "bts_pa": "BTS = 2 F_peak / (pi D t), the splitting tensile strength [Pa]",
    "platen_strain_at_peak": "platen strain (D0 - gap) / D0 at the peak",
    "bts_at_first_break_pa": "2 F / (pi D t) at the first break [Pa]",
    "platen_strain_at_first_break": "platen strain at the first break",
    "centre_tension_ratio": "centre's horizontal stress / the elastic solution's, before the "
                            "first break",
    "centre_compression_ratio": "centre's vertical stress / the elastic solution's, before the "
                                "first break",
    "centre_tension_at_peak_pa": "centre's horizontal stress at the peak [Pa]",
    "first_breaks_distance": f"median distance of the first {FIRST_BREAKS} breaks from the "
                             "centre / the disc's radius",
    "breaks_in_centre_at_peak": "share of the breaks up to the peak in the central region",
    "broken_tension_at_peak": "bonds broken in tension at the peak",
    "broken_compression_at_peak": "bonds broken in compression at the peak",
}
DIAGNOSTICS = {
    **labtest.QUASI_STATIC,
    "peak_is_real": "the test went on past the peak to below brazilian.stop_fraction of it",
    "split_from_centre": "the cracking began in the central region (the first breaks' median "
                         "distance within its radius), as the BTS formula assumes (ISRM)",
}


def disc_params(params):
    """The parameters with the pack a disc of diameter brazilian.diameter and thickness
    brazilian.thickness_ratio x it, holding as many spheres as keep the scene's solid
    fraction (pack.N in pack.side^3), with the flats of brazilian.flat_angle (the pack stage
    removes the spheres past them: pipeline.stages.cut_flats)."""
    p = deepcopy(params)
    b, pk = p["brazilian"], p["pack"]
    diameter = b["diameter"]
    thickness = b["thickness_ratio"] * diameter
    volume = math.pi / 4 * diameter ** 2 * thickness
    pk["N"] = int(round(params["pack"]["N"] * volume / scn.pack_volume(params["pack"])))
    pk["side"], pk["thickness"], pk["flat_angle"] = diameter, thickness, b["flat_angle"]
    scn.validate(p)
    return p


def elastic_centre_means(fraction, flat_angle=0.0, points=801):
    """(m_x, m_z): the elastic solution's mean horizontal stress over the central circle of
    radius fraction x D, in units of 2F / (pi D t), and its mean vertical compression
    (tension positive). A round disc (flat_angle 0): two opposite point loads F, Frocht's
    closed form. A flattened one: the load F spread as a uniform radial pressure over the arc
    of the loading angle 2 alpha = flat_angle degrees at each end (Hondros's load), the
    superposition of the point-load solutions along the diameters of that arc
    (distributed_load_stress)."""
    a = fraction * 2.0                                     # the disc's radius is 1
    g = np.linspace(-a, a, points)
    x, z = np.meshgrid(g, g)
    inside = x ** 2 + z ** 2 <= a * a
    x, z = x[inside], z[inside]
    unit = 2 / (np.pi * 2.0)                               # 2F / (pi D t) with F = t = 1, D = 2
    if flat_angle > 0:
        sx, sz = distributed_load_stress(x, z, math.radians(flat_angle) / 2)
        return float(sx.mean() / unit), float(-sz.mean() / unit)
    r1, r2 = x ** 2 + (1 - z) ** 2, x ** 2 + (1 + z) ** 2
    sx = -(2 / np.pi) * (x ** 2 * (1 - z) / r1 ** 2 + x ** 2 * (1 + z) / r2 ** 2 - 0.5)
    sz = -(2 / np.pi) * ((1 - z) ** 3 / r1 ** 2 + (1 + z) ** 3 / r2 ** 2 - 0.5)
    return float(sx.mean() / unit), float(-sz.mean() / unit)


def distributed_load_stress(x, z, alpha, nodes=64):
    """(sigma_xx, sigma_zz) at the points (x, z) of the unit disc (R = 1, t = 1) whose ends of
    the z diameter carry a uniform radial pressure over the arcs |phi| <= alpha of vertical
    resultant 1: each pair of opposite radial loads dP on a diameter at phi is two Flamant
    fields (-(2 dP / pi) (v . d) / |v|^4 v v from each load point) plus an isotropic tension
    dP / pi (Gauss-Legendre over phi)."""
    phi, weight = np.polynomial.legendre.leggauss(nodes)
    phi, weight = alpha * phi, alpha * weight / (2 * math.sin(alpha))   # sum w cos(phi) = 1
    sxx, szz = np.zeros_like(x), np.zeros_like(x)
    for angle, w in zip(phi, weight):
        ax, az = math.sin(angle), math.cos(angle)
        for end in (1.0, -1.0):
            vx, vz = x - end * ax, z - end * az
            along = -(vx * ax + vz * az) * end           # v . d, d = -end (ax, az)
            coefficient = -(2 / np.pi) * w * along / (vx * vx + vz * vz) ** 2
            sxx += coefficient * vx * vx
            szz += coefficient * vz * vz
        sxx += w / np.pi
        szz += w / np.pi
    return sxx, szz


def centre_tension_factor(flat_angle):
    """The elastic horizontal tension at the disc's centre in units of 2F / (pi D t): 1 for
    point loads (ISRM's BTS), (sin 2 alpha - alpha) / sin alpha for Hondros's load over the
    loading angle 2 alpha (0.965 at 20 degrees; Wang et al. 2004 give 0.95-0.96 for their
    flattened disc at 2 alpha = 20 degrees)."""
    if flat_angle <= 0:
        return 1.0
    alpha = math.radians(flat_angle) / 2
    return (math.sin(2 * alpha) - alpha) / math.sin(alpha)


def check_disc(data, geometry, flat_angle=0.0):
    """Refuses a sample that is not a disc with its axis along y (a cube's pack tested between
    the platens is a uniaxial test, whose numbers would pass for a Brazilian one)."""
    lo, hi = geometry["lo"], geometry["hi"]
    x = datafile.read(data, sections=("Atoms",)).positions
    diameter, width = hi[2] - lo[2], hi[0] - lo[0]
    if flat_angle > 0:             # its flats cut its height to D cos(alpha)
        diameter /= math.cos(math.radians(flat_angle) / 2)
    centre = 0.5 * (lo[0] + hi[0]), 0.5 * (lo[2] + hi[2])
    outside = float(np.mean(np.hypot(x[:, 0] - centre[0], x[:, 2] - centre[1]) > 0.5 * diameter))
    if outside > OUTSIDE_DISC or abs(width - diameter) > 0.05 * diameter:
        raise PackFormatError(
            f"{data}: not a disc with its axis along y: {100 * outside:.0f} % of its spheres lie "
            f"outside the circle of its x-z extent ({width:.4g} x {diameter:.4g} m); the "
            "Brazilian test loads a disc (a pack with pack.thickness > 0, as the brazilian "
            "command makes without --pack)")


def test_variables(params, data, out, d0, geometry, loading_pace):
    """The -var values of brazilian.in (the damping, time step and skin are ucs.*'s), for a
    disc (check_disc)."""
    own = params["brazilian"]
    check_disc(data, geometry, own["flat_angle"])
    return {**labtest.loading_variables(params, data, out, d0, geometry, loading_pace),
            "stop_fraction": own["stop_fraction"], "centre_fraction": own["centre_fraction"],
            "flat_angle": own["flat_angle"], "rows": own["rows"]}


def load_units(load, diameter, thickness, flat_angle):
    """(2F / (pi D t), the BTS) at each row of the load F: the BTS is the centre's elastic
    tension, ISRM's 2F / (pi D t) for a round disc, centre_tension_factor x it for a
    flattened one."""
    unit = 2 * load / (math.pi * diameter * thickness)
    return unit, (centre_tension_factor(flat_angle) * unit if flat_angle > 0 else unit)


def analyse(table, disc, centre_fraction, stop_fraction, final_strain, flat_angle=0.0):
    """The test's numbers (the module's notes) from a brazilian.dat table and the disc's
    (centre x, centre z, D, t, central radius, its spheres); flat_angle: a flattened disc's
    loading angle [degrees] (0: round), whose BTS is the centre's elastic tension at the peak
    load, centre_tension_factor x 2 F_peak / (pi D t)."""
    if len(table) < 5:
        raise AnalysisError(f"the test's table has {len(table)} rows; it needs at least 5")
    diameter, thickness = disc[2], disc[3]
    load = 0.5 * (table["F_top"] + table["F_bottom"])
    unit, bts = load_units(load, diameter, thickness, flat_angle)
    gap = table["z_top"] - table["z_bottom"]
    platen = (gap[0] - gap) / gap[0]
    k = int(np.argmax(load))
    if not load[k] > 0:
        raise AnalysisError("the platens never loaded the disc (the largest load is 0)")
    first = np.nonzero(loading.broken_bonds(table) > 0)[0]
    end = first[0] if first.size else len(table)
    rows = np.arange(end)
    rows = rows[load[rows] >= CHECK_FROM * load[end - 1]] if end else rows
    if rows.size < 3:
        raise AnalysisError(f"only {rows.size} rows load the disc before its first break: the "
                            "table is too coarse (raise brazilian.rows)")
    m_x, m_z = elastic_centre_means(centre_fraction, flat_angle)
    return {
        "bts_pa": float(bts[k]), "peak_load_n": float(load[k]),
        "platen_strain_at_peak": float(platen[k]),
        "bts_at_first_break_pa": float(bts[first[0]]) if first.size else None,
        "platen_strain_at_first_break": float(platen[first[0]]) if first.size else None,
        "centre_tension_ratio": float(np.median(table["sxx_centre"][rows] / (m_x * unit[rows]))),
        "centre_compression_ratio": float(np.median(-table["szz_centre"][rows]
                                                    / (m_z * unit[rows]))),
        "centre_tension_at_peak_pa": float(table["sxx_centre"][k]),
        "elastic_centre_means": [m_x, m_z], "diameter_m": diameter, "thickness_m": thickness,
        "centre_spheres": int(disc[5]),
        **loading.break_counts(table, k),
        **loading.quasi_static_check(table, load, k),
        "peak_is_real": bool(stop_fraction > 0 and platen[-1] < final_strain * (1 - 1e-9)
                             and k < len(table) - 1),
        "steps": int(table["step"][-1]),
    }


def where_it_cracked(log, disc, peak_step):
    """Where the breaks lie in the disc's plane (x-z): the first breaks' median distance from
    the centre over the disc's radius, the share of the breaks up to the peak step within the
    central region, and whether the cracking began there."""
    distance = np.hypot(log.column("x") - disc[0], log.column("z") - disc[1]) / (0.5 * disc[2])
    central = disc[4] / (0.5 * disc[2])
    if len(log) == 0:
        return {"first_breaks_distance": None, "breaks_in_centre_at_peak": None,
                "split_from_centre": False}
    first = float(np.median(distance[:FIRST_BREAKS]))
    upto = log.column("step") <= peak_step
    share = float(np.mean(distance[upto] <= central)) if upto.any() else None
    return {"first_breaks_distance": first, "breaks_in_centre_at_peak": share,
            "split_from_centre": bool(first <= central)}


def observe(folder):
    """The numbers and curves of one test folder, with its breaks for the crack pattern."""
    info, table = labtest.read_test(folder, TABLE)
    v = info["var_values"]
    disc = np.loadtxt(f"{folder}/{DISC}")
    flat_angle = float(v.get("flat_angle", 0.0))     # a folder from before flattened discs
    values = analyse(table, disc, v["centre_fraction"], v["stop_fraction"],
                     float(v["final_strain"]), flat_angle)
    load = 0.5 * (table["F_top"] + table["F_bottom"])
    unit, bts = load_units(load, disc[2], disc[3], flat_angle)
    gap = table["z_top"] - table["z_bottom"]
    m_x, m_z = values["elastic_centre_means"]
    log = breaklog.read(f"{folder}/breaks.txt")
    peak_row = int(np.argmax(load))
    values.update(where_it_cracked(log, disc, int(table["step"][peak_row])))
    values["rotation_at_peak_deg"] = loading.rotation_at(table, peak_row)
    values.update(loading.reading_checks(
        int(loading.broken_bonds(table)[peak_row]), values["peak_is_real"],
        rotation=values["rotation_at_peak_deg"],
        more=() if values["split_from_centre"] else
        ("the cracking began away from the centre: BTS = 2F/(pi D t) assumes a central split",)))
    return {"values": values,
            "curves": {"strain": np.maximum.accumulate((gap[0] - gap) / gap[0]),
                       "stress_pa": bts, "intact_fraction": table["bonds"] / table["bonds"][0]},
            "centre": {"elastic_x_pa": m_x * unit, "sxx_pa": table["sxx_centre"],
                       "elastic_z_pa": m_z * unit, "szz_pa": -table["szz_centre"],
                       "before_first_break": loading.broken_bonds(table) == 0},
            "breaks": {"x": log.column("x") - disc[0], "z": log.column("z") - disc[1],
                       "kind": log.column("kind").astype(int)},
            "disc": disc.tolist(),
            "unbalanced": table["unbalanced"], "wall_s": info["wall_time_s"], "dt": info["dt"]}


def _describe(o):
    v = o["values"]
    return (f"BTS {v['bts_pa']:.4g} Pa at platen strain {v['platen_strain_at_peak']:.3g}"
            + ("" if v["peak_is_real"] else " (no drop past the peak before final_strain)")
            + f", centre tension {v['centre_tension_ratio']:.2f} x the elastic solution's, "
            + ("split from the centre, " if v["split_from_centre"] else
               f"cracking began at {v['first_breaks_distance']:.2f} R (NOT a central split), ")
            + f"unbalanced p95 {v['unbalanced_loading_p95']:.2g}, {v['steps']} steps in "
            f"{o['wall_s']:.1f} s")


TEST = labtest.LabTest(
    name="Brazilian disc", report="brazilian", script="brazilian.in", table=TABLE,
    variables=test_variables,
    loading=lambda params, data: pace.resolve(params, "brazilian", data),
    observe=observe, describe=_describe, observables=OBSERVABLES,
    diagnostics=DIAGNOSTICS, load_is_stress=False)
