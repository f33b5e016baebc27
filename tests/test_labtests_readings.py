"""The readings of the direct tension, Brazilian and triaxial tests against tables with known
answers (labtests.tension, brazilian, triaxial, loading): the elastic disc's known means, the
Mohr-Coulomb envelope of known peaks, the failure plane of a known crack, the disc's solid
fraction."""

import math

import numpy as np
import pytest

from bondgran.labtests import brazilian, tension, triaxial
from bondgran.formats import breaklog, datafile
from bondgran import scene
from bondgran.labtests import loading as ua
from bondgran.errors import AnalysisError, SceneError


def loading(e, nu, peak, rows=400):
    """Strain and stress of a linear sample (stress = e x strain, lateral = nu x strain) that
    softens past its peak to 60 % of it."""
    strain_peak = peak / e
    strain = np.linspace(0.0, 1.5 * strain_peak, rows)
    stress = np.where(strain <= strain_peak, e * strain,
                      peak * (1.0 - 0.8 * (strain - strain_peak) / strain_peak))
    return strain, stress, nu * strain


def columns(names, rows):
    table = np.zeros(rows, dtype=[(n, float) for n in names.split()])
    table["step"] = np.arange(rows) * 10
    table["bonds"] = 100.0
    table["unbalanced"] = 0.004
    table["kinetic"], table["potential"] = 1e-6, 1.0
    return table


def tension_table(e=2.0, nu=0.2, peak=0.3):
    """A tension.dat table of the linear sample: area 1 m^2, height 1 m, the grips' strain
    0.6 x the gauge's (rigid grips)."""
    strain, stress, lateral = loading(e, nu, peak)
    table = columns("step time bonds broken_tension broken_compression F_top F_bottom z_top "
                    "z_bottom strain_xx strain_yy strain_zz unbalanced kinetic potential",
                    len(strain))
    table["F_top"] = table["F_bottom"] = stress
    table["z_top"], table["z_bottom"] = 1.0 + 0.3 * strain, -0.3 * strain
    table["strain_zz"] = strain
    table["strain_xx"] = table["strain_yy"] = -lateral
    table["broken_tension"] = np.where(strain > 0.8 * peak / e, 10.0, 0.0)
    return table


def test_the_reading_of_a_tension_test_with_known_answers():
    table = tension_table()
    values = ua.read_loading(*tension.curves(table, 1.0), table, 0.5, 0.5)
    assert values["peak_pa"] == pytest.approx(0.3, rel=1e-3)
    assert values["youngs_modulus_tangent_pa"] == pytest.approx(2.0, rel=1e-9)
    assert values["youngs_modulus_secant_pa"] == pytest.approx(2.0, rel=1e-9)
    assert values["poisson_ratio_tangent"] == pytest.approx(0.2, rel=1e-9)
    assert values["youngs_modulus_platens_pa"] == pytest.approx(2.0 / 0.6, rel=1e-9)
    assert values["strain_at_peak"] == pytest.approx(0.15, rel=1e-2)
    assert values["peak_is_real"]


def triaxial_table(sigma3=0.1, e=2.0, nu=0.3, peak=0.5, consolidation=0.02):
    """A triaxial.dat table: 5 consolidation rows, then the linear sample's loading with the
    deviator e x strain; the lateral walls hold sigma3 exactly on the area they span."""
    strain, deviator, lateral = loading(e, nu, peak)
    n = len(strain)
    table = columns("stage step time bonds broken_tension broken_compression F_xlo F_xhi F_ylo "
                    "F_yhi F_zlo F_zhi x_lo x_hi y_lo y_hi z_lo z_hi strain_xx strain_yy "
                    "strain_zz unbalanced kinetic potential", n + 5)
    table["stage"] = [1] * 5 + [2] * n
    axial = np.concatenate([np.linspace(0, consolidation, 5), consolidation + strain])
    widening = np.concatenate([np.linspace(0, -consolidation, 5), -consolidation + lateral])
    table["strain_zz"] = -axial
    table["strain_xx"] = table["strain_yy"] = widening
    side = 1.0 + widening
    height = 1.0 - axial
    table["x_lo"], table["x_hi"] = -0.5 * side, 0.5 * side
    table["y_lo"], table["y_hi"] = -0.5 * side, 0.5 * side
    table["z_lo"], table["z_hi"] = -0.5 * height, 0.5 * height
    for face in ("F_xlo", "F_xhi", "F_ylo", "F_yhi"):
        table[face] = sigma3 * side * height
    sigma1 = np.concatenate([np.full(5, sigma3), sigma3 + deviator])
    table["F_zlo"] = table["F_zhi"] = sigma1 * side * side
    table["broken_tension"][5:] = np.where(strain > 0.8 * peak / e, 10.0, 0.0)
    return table


def test_the_reading_of_a_triaxial_test_with_known_answers():
    values = triaxial.analyse(triaxial_table(), 0.1, 0.85, 0.6)
    assert values["peak_deviator_pa"] == pytest.approx(0.5, rel=1e-3)
    assert values["sigma1_peak_pa"] == pytest.approx(0.6, rel=1e-3)
    assert values["youngs_modulus_tangent_pa"] == pytest.approx(2.0, rel=1e-9)
    assert values["poisson_ratio_tangent"] == pytest.approx(0.3, rel=1e-9)
    assert values["volumetric_strain_at_peak"] == pytest.approx(0.25 * (1 - 2 * 0.3), rel=1e-2)
    assert values["consolidation_axial_strain"] == pytest.approx(0.02, rel=1e-12)
    assert values["lateral_miss_max"] < 1e-12 and values["lateral_held"]
    missed = triaxial_table()
    missed["F_xhi"][200] *= 1.03        # one row 3 % off before the peak
    assert not triaxial.analyse(missed, 0.1, 0.85, 0.6)["lateral_held"]
    with pytest.raises(AnalysisError, match="no loading rows"):
        triaxial.analyse(triaxial_table()[:5], 0.1, 0.85, 0.6)


@pytest.mark.parametrize("phi, c", [(30.0, 0.1), (12.0, 0.25), (0.0, 0.2)])
def test_the_envelope_of_known_peaks_is_mohr_coulomb(phi, c):
    s = math.sin(math.radians(phi))
    m, sigma_c = (1 + s) / (1 - s), 2 * c * math.cos(math.radians(phi)) / (1 - s)
    sigma3 = np.array([0.025, 0.05, 0.1, 0.2])
    fit = triaxial.mohr_coulomb(sigma3, sigma_c + m * sigma3)
    assert fit["friction_angle_deg"] == pytest.approx(phi, abs=1e-9)
    assert fit["cohesion_pa"] == pytest.approx(c, rel=1e-9)
    assert fit["slope"] == pytest.approx(m, rel=1e-9)
    weaker = triaxial.mohr_coulomb(sigma3, 0.5 + 0.5 * sigma3)     # grows slower than sigma3
    assert weaker["friction_angle_deg"] is None and weaker["slope"] == pytest.approx(0.5)
    with pytest.raises(AnalysisError, match="two confinements"):
        triaxial.mohr_coulomb([0.1, 0.1], [0.5, 0.6])


def test_the_failure_plane_is_where_the_crossing_bonds_broke():
    """A column of 11 spheres 1 apart in z, bonded in a chain and to their second neighbours:
    the bonds across z = 5.5 broke, so does the plane between spheres 6 and 7."""
    ids = np.arange(1, 12)
    z = np.arange(11, dtype=float)
    bonds = np.array([(i, i + 1) for i in ids[:-1]] + [(i, i + 2) for i in ids[:-2]])
    data = datafile.DataFile(step=0, box=None, ids=ids, positions=np.c_[0 * z, 0 * z, z],
                             diameters=np.ones(11), densities=np.ones(11), bonds=bonds,
                             reference=None, types=None, molecules=None, velocities=None)
    broken = [(6, 7), (5, 7), (6, 8)]
    log = breaklog.BreakLog([(1, b, a, 1, 0, 0, 5.5, 1e-3, 0) for a, b in broken],
                            ("step", "atom1", "atom2", "kind", "x", "y", "z", "stretch",
                             "energy"), {"tension": 1, "compression": 2})
    plane, share, zs, shares = tension.failure_plane(data, log, (0, 1.0, 10.0, 10), 91)
    assert 5.0 < plane < 6.0 and share == 1.0
    assert shares[(zs > 6.0) & (zs < 7.0)].max() == pytest.approx(1 / 3)


def test_the_elastic_disc_means_obey_the_mean_value_property():
    """sigma_x + sigma_z of the plane elastic solution is harmonic, so its mean over any circle
    about the centre is its value there, (1 - 3) 2F / (pi D t): m_x - m_z = -2 at every radius;
    at the centre m_x = 1 (ISRM's 2F / (pi D t)) and m_z = 3; both fall off as the circle
    grows."""
    means = [brazilian.elastic_centre_means(c) for c in (0.01, 0.05, 0.15, 0.3)]
    for m_x, m_z in means:
        assert m_x - m_z == pytest.approx(-2.0, abs=2e-3)
    assert means[0] == pytest.approx((1.0, 3.0), abs=1e-3)
    assert means[3][0] < means[2][0] < means[1][0] < means[0][0]


def test_the_flattened_discs_load_is_the_point_loads_in_the_limit_and_hondros_at_the_centre():
    """The load spread over the loading angle 2 alpha: as alpha -> 0 the circle means are
    Frocht's point-load ones; at the centre the closed forms of the superposition,
    (sin 2a - a) / sin a and (sin 2a + a) / sin a (tension, compression); the mean value
    property holds for it too (m_x - m_z is the centre's sum at every radius); the BTS factor
    at 20 degrees is 0.965, within Wang et al.'s 0.95-0.96."""
    for c in (0.05, 0.15, 0.3):
        assert brazilian.elastic_centre_means(c, 1e-4) == pytest.approx(
            brazilian.elastic_centre_means(c), rel=1e-9)
    a = math.radians(10)
    m_x, m_z = brazilian.elastic_centre_means(0.002, 20)
    assert m_x == pytest.approx((math.sin(2 * a) - a) / math.sin(a), rel=1e-4)
    assert m_z == pytest.approx((math.sin(2 * a) + a) / math.sin(a), rel=1e-4)
    for c in (0.05, 0.15, 0.3):
        x, z = brazilian.elastic_centre_means(c, 20)
        assert x - z == pytest.approx(m_x - m_z, abs=2e-3)
    assert brazilian.centre_tension_factor(20) == pytest.approx(0.9645, abs=1e-4)
    assert brazilian.centre_tension_factor(0) == 1.0


def disc_table(sxx_ratio=0.6, rows=300, first=200, peak_row=250):
    """A brazilian.dat table of a disc D = 2, t = 1 (2F / (pi D t) = F / pi): the load rises
    linearly, the first bond breaks at row `first`, the peak at `peak_row`, then the load falls;
    the centre's stresses are sxx_ratio and 1 times the elastic solution's means."""
    table = columns("step time bonds broken_tension broken_compression F_top F_bottom z_top "
                    "z_bottom sxx_centre szz_centre unbalanced kinetic potential", rows)
    k = np.arange(rows)
    load = np.where(k <= peak_row, 1e-3 * k, 1e-3 * peak_row * (1 - 0.02 * (k - peak_row)))
    table["F_top"] = table["F_bottom"] = load
    table["z_bottom"], table["z_top"] = 1e-3 * k, 2.0 - 1e-3 * k
    table["broken_tension"] = np.where(k >= first, k - first + 1, 0)
    m_x, m_z = brazilian.elastic_centre_means(0.15)
    table["sxx_centre"] = sxx_ratio * m_x * load / math.pi
    table["szz_centre"] = -m_z * load / math.pi
    return table


def test_the_reading_of_a_brazilian_test_with_known_answers():
    disc = (1.0, 1.0, 2.0, 1.0, 0.3, 100)
    v = brazilian.analyse(disc_table(), disc, 0.15, 0.5, 0.4)
    assert v["bts_pa"] == pytest.approx(0.25 / math.pi, rel=1e-12)
    assert v["bts_at_first_break_pa"] == pytest.approx(0.2 / math.pi, rel=1e-12)
    assert v["platen_strain_at_peak"] == pytest.approx(0.25, rel=1e-12)
    assert v["centre_tension_ratio"] == pytest.approx(0.6, rel=1e-12)
    assert v["centre_compression_ratio"] == pytest.approx(1.0, rel=1e-12)
    assert v["peak_is_real"] and v["broken_tension_at_peak"] == 51
    log = breaklog.BreakLog([(10 + i, 1, 2, 1, 1.0 + 0.01 * i, 0, 1.0, 1e-3, 0) for i in range(12)]
                            + [(400, 1, 2, 1, 1.0, 0, 1.95, 1e-3, 0)],
                            ("step", "atom1", "atom2", "kind", "x", "y", "z", "stretch",
                             "energy"), {"tension": 1, "compression": 2})
    where = brazilian.where_it_cracked(log, disc, 100)
    assert where["first_breaks_distance"] == pytest.approx(0.045, rel=1e-9)
    assert where["breaks_in_centre_at_peak"] == 1.0 and where["split_from_centre"]
    under_a_platen = breaklog.BreakLog(np.asarray(log) + [0, 0, 0, 0, 0, 0, 0.9, 0, 0],
                                       log.columns, log.kinds)
    far = brazilian.where_it_cracked(under_a_platen, disc, 500)
    assert far["first_breaks_distance"] > 0.9 and not far["split_from_centre"]
    assert far["breaks_in_centre_at_peak"] == 0.0


def test_the_disc_keeps_the_scene_solid_fraction():
    p = brazilian.disc_params(scene.load(None, []))
    pk = p["pack"]
    assert (pk["side"], pk["thickness"]) == (0.1, 0.05)
    assert scene.expected_porosity(pk) == pytest.approx(
        scene.expected_porosity(scene.defaults()["pack"]), abs=1e-4)
    with pytest.raises(SceneError, match="no thicker than"):
        brazilian.disc_params(scene.load(None, ["brazilian.diameter=0.03"]))


# what a review of the suite found unguarded (issue 36): each would have let a planted bug through

def uniaxial_table(axial, stress, lateral, kinetic=1e-6):
    """A ucs.dat table (area 1 m^2, height 1 m) of given curves, bonds breaking from 80 % of the
    strain at the peak on."""
    table = columns("step time bonds broken_tension broken_compression F_top F_bottom z_top "
                    "z_bottom strain_xx strain_yy strain_zz unbalanced kinetic potential",
                    len(axial))
    peak_strain = axial[np.argmax(stress)]
    table["broken_tension"] = np.where(axial > 0.8 * peak_strain, 10.0, 0.0)
    table["bonds"] = 100.0 - table["broken_tension"]
    table["F_top"] = table["F_bottom"] = stress
    table["z_bottom"], table["z_top"] = 0.5 * axial, 1.0 - 0.5 * axial
    table["strain_zz"] = -axial
    table["strain_xx"] = table["strain_yy"] = lateral
    table["kinetic"] = kinetic
    return table


def test_kinetic_energy_alone_can_make_a_test_not_quasi_static():
    """Unbalanced ratio 0.004 (within its limit) but kinetic / elastic 0.05: not quasi-static
    (a limit raised from 0.01 to 0.1 passes every table whose kinetic energy is 1e-6)."""
    strain, stress, lateral = loading(2.0, 0.25, 0.5)
    assert ua.analyse(uniaxial_table(strain, stress, lateral), 1.0, 0.85, 0.7)["quasi_static"]
    moving = uniaxial_table(strain, stress, lateral, kinetic=0.05)
    assert not ua.analyse(moving, 1.0, 0.85, 0.7)["quasi_static"]
    assert ua.KINETIC_LIMIT == 0.01


def test_the_tangent_takes_no_row_past_the_peak():
    """A curve that softens after its peak to 0.3 of it crosses 50 % +- 10 % of the peak again on
    the way down: those rows are not the elastic branch, and E and nu stay the linear part's."""
    e, nu, peak = 2.0, 0.25, 0.5
    top = peak / e
    axial = np.linspace(0.0, 3.0 * top, 900)
    stress = np.where(axial <= top, e * axial, np.maximum(peak * (1 - (axial - top) / top),
                                                           0.3 * peak))
    values = ua.analyse(uniaxial_table(axial, stress, nu * axial), 1.0, 0.0, 10.0)
    assert values["youngs_modulus_tangent_pa"] == pytest.approx(e, rel=1e-9)
    assert values["poisson_ratio_tangent"] == pytest.approx(nu, rel=1e-9)


def test_the_tangent_is_the_least_squares_slope_over_its_window():
    """A curved pre-peak branch, stress = s (1 - (1 - x)^2) with x the strain over the strain at
    the peak: the tangent is the least-squares slope of the rows within 40-60 % of the peak, as
    computed here, not the slope at the window's centre or at its ends."""
    s, top, rows = 0.5, 0.25, 4001
    axial = np.linspace(0.0, 1.5 * top, rows)
    x = axial / top
    stress = np.where(x <= 1, s * (1 - (1 - x) ** 2), s * (1 - 0.5 * (x - 1)))
    values = ua.analyse(uniaxial_table(axial, stress, 0.2 * axial), 1.0, 0.85, 10.0)
    window = (axial <= top) & (stress >= 0.4 * s) & (stress <= 0.6 * s)
    expected = np.polyfit(axial[window], stress[window], 1)[0]
    assert values["youngs_modulus_tangent_pa"] == pytest.approx(expected, rel=1e-9)
    centre = 2 * s / top * math.sqrt(0.5)      # the slope where the stress is s / 2
    assert abs(expected - centre) > 1e-3 * centre       # the two differ: the test tells them apart


def test_the_tension_stress_is_the_mean_of_both_grips():
    """A pull of 0.8 F at the bottom grip and F at the top: the stress is their mean, 0.9 F / A,
    not one grip's."""
    table = tension_table()
    table["F_bottom"] = 0.8 * table["F_top"]
    values = ua.read_loading(*tension.curves(table, 1.0), table, 0.5, 0.5)
    assert values["peak_pa"] == pytest.approx(0.9 * 0.3, rel=1e-3)
    assert values["youngs_modulus_tangent_pa"] == pytest.approx(0.9 * 2.0, rel=1e-9)


def test_the_triaxial_stresses_take_the_area_the_walls_span():
    """Unequal wall gaps (x 1.2 times as wide as the table's, y 0.8): sigma1 = F_z / (g_x g_y)
    and each lateral stress on its own face (g_y g_z for x, g_x g_z for y), so walls that hold
    sigma3 on those areas read no miss and sigma1 its own value."""
    table = triaxial_table()
    square = (table["x_hi"] - table["x_lo"]) * (table["y_hi"] - table["y_lo"])
    sigma1 = table["F_zlo"] / square
    gx, gy = 1.2 * (table["x_hi"] - table["x_lo"]), 0.8 * (table["y_hi"] - table["y_lo"])
    gz = table["z_hi"] - table["z_lo"]
    table["x_lo"], table["x_hi"] = -0.5 * gx, 0.5 * gx
    table["y_lo"], table["y_hi"] = -0.5 * gy, 0.5 * gy
    table["F_zlo"] = table["F_zhi"] = sigma1 * gx * gy
    for face, area in (("F_xlo", gy * gz), ("F_xhi", gy * gz), ("F_ylo", gx * gz),
                       ("F_yhi", gx * gz)):
        table[face] = 0.1 * area
    values = triaxial.analyse(table, 0.1, 0.85, 0.6)
    assert values["sigma1_peak_pa"] == pytest.approx(0.6, rel=1e-3)
    assert values["lateral_miss_max"] < 1e-12


def two_peaks(fall):
    """A linear rise to 0.6 Pa at strain 0.3, a fall by `fall` of it, a hardening rise to the
    peak 1 Pa at strain 1.0, then softening to 0.6 of it (E = 2 below 0.3)."""
    axial = np.linspace(0.0, 1.5, 1501)
    low = 0.6 * (1 - fall)
    stress = np.interp(axial, [0.0, 0.3, 0.4, 1.0, 1.5], [0.0, 0.6, low, 1.0, 0.6])
    return axial, stress


@pytest.mark.parametrize("confined", [False, True])
def test_a_second_hardening_peak_is_not_a_brittle_strength(confined):
    """A first maximum at 0.6 of the peak and a fall by 15 % of it before the stress hardens to
    the peak: an unconfined test's reading is NOT valid, and says where the first peak was; a
    fall by 5 % passes, and a confined (triaxial) test may harden."""
    axial, stress = two_peaks(0.15)
    table = uniaxial_table(axial, stress, 0.2 * axial)
    values = ua.read_loading(*ua.curves(table, 1.0), table, 0.7, 10.0, confined=confined)
    assert values["peak_pa"] == pytest.approx(1.0)
    if confined:
        assert values["valid"] and values["early_peak_fraction"] is None
        return
    assert values["early_peak_fraction"] == pytest.approx(0.6)
    assert values["strain_at_early_peak"] == pytest.approx(0.3)
    assert not values["valid"]
    assert values["reading_problems"] == (
        "the stress peaked first at 0.60 of its largest (strain 0.3), fell by more than 10% and "
        "rose again to the peak at strain 1: the sample yielded, then hardened")
    axial, stress = two_peaks(0.05)
    table = uniaxial_table(axial, stress, 0.2 * axial)
    values = ua.read_loading(*ua.curves(table, 1.0), table, 0.7, 10.0)
    assert values["valid"] and values["early_peak_fraction"] is None


def test_a_dip_near_a_flat_top_passes():
    """A first maximum at 0.95 of the peak, a fall by 15 % of it, then the peak: the strength
    differs by 5 % from the first maximum's, and the reading stays valid (the central model's
    flat tops dip so)."""
    axial = np.linspace(0.0, 1.5, 1501)
    stress = np.interp(axial, [0.0, 0.3, 0.4, 1.0, 1.5], [0.0, 0.95, 0.8, 1.0, 0.6])
    table = uniaxial_table(axial, stress, 0.2 * axial)
    values = ua.read_loading(*ua.curves(table, 1.0), table, 0.7, 10.0)
    assert values["valid"] and values["early_peak_fraction"] is None
