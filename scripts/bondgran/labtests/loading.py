"""The reading of a uniaxial compression test, as rock mechanics reads one (ISRM's suggested
methods for the UCS test; what PFC's and YADE's users compute): numbers from the table of
inputs/ucs.in, no files (labtests.base runs the test and writes them).

Signs: compression positive. Stress = mean platen force / initial cross-section A0. Axial strain:
the platens' (H0 - H) / H0, and the sample's own, -strain_zz of compute bondgran/strain (the
homogeneous strain that best fits every sphere's displacement: what a gauge over the whole
sample reads, free of the platens' seating and contact springs); lateral strain
(strain_xx + strain_yy) / 2 of the same fit (> 0 when the sample widens).

  UCS       the largest stress of the test; a real peak when the test went on past it until the
            stress fell below stop_fraction of it, which stops the test before final_strain
            (the stop compares the platens' force at every step, the table samples it)
  E         tangent: the least-squares slope of stress against the sample's axial strain over
            the rows before the peak whose stress lies within 50 % +- half_window of the peak;
            secant: stress / axial strain where the stress first reaches 50 % of the peak
  nu        tangent: the slope of lateral against axial strain over the same rows; secant: their
            ratio at 50 % of the peak
  E_platens the tangent on the platens' strain, for comparison
  initial   E and nu as tangents over the rows with stress within 2-10 % of the peak: the
            sample's small-strain response, before contacts add to its bonds (compare with the
            affine bound of its bond network, affine.py)
  quasi-static   the loading branch (rows before the peak with stress >= 10 % of it): the 95th
            percentile of the unbalanced-force ratio (compute bondgran/balance) <=
            UNBALANCED_LIMIT and that of kinetic / elastic energy <= KINETIC_LIMIT (the 95th
            percentile, not the median or the maximum: it draws the line where the rate ladder
            does, doc/ucs.md; the maximum is one burst at a break and exceeds the limit at
            every rate)
  valid     the reading is one of a material (reading_checks): E > 0, nu within (-1, 0.5), a
            bond broken by the peak, a real peak, a sample that has not turned as a whole by
            more than TURN_LIMIT by the peak (the table's rotation column: the rotation of the
            best-fit deformation's polar decomposition, compute bondgran/strain; a tilted cube
            is no longer loaded along its axis); unconfined tests also need a single peak
            (no earlier maximum within EARLY_RANGE of the peak from which the stress fell by
            EARLY_FALL before it rose to the peak: a sample that yielded and then hardened, as
            strong grains make it, has no brittle strength); reading_problems says what failed
"""

import numpy as np

from ..errors import AnalysisError

HALF_WINDOW = 0.1           # the tangent's rows: stress within 50 % +- 10 % of the peak
INITIAL = (0.02, 0.1)       # the initial tangent's rows: stress within 2-10 % of the peak
LOADING_FROM = 0.1          # the loading branch of the quasi-static check: stress >= 10 % of it
UNBALANCED_LIMIT = 0.01     # YADE's usual threshold on the unbalanced-force ratio
KINETIC_LIMIT = 0.01        # kinetic / elastic energy
QUASI_STATIC_PERCENTILE = 95  # the statistic of the loading branch both limits apply to
TURN_LIMIT = 5.0            # degrees: the sample's (or disc's) turn by the peak
# an earlier peak: the stress fell by this fraction of a maximum within EARLY_RANGE of the peak,
# then rose to the peak (a sample that yielded, then hardened: not a brittle failure; a dip
# near a flat top, within 10 % of the peak, changes the strength little and passes)
EARLY_FALL = 0.1
EARLY_RANGE = (0.5, 0.9)


def curves(table, area):
    """(stress, platen strain, axial strain, lateral strain) of every row of a ucs.dat table
    (steptable.read) for a sample of initial cross-section `area`."""
    gap = table["z_top"] - table["z_bottom"]
    stress = 0.5 * (table["F_top"] + table["F_bottom"]) / area
    return (stress, (gap[0] - gap) / gap[0], -table["strain_zz"],
            0.5 * (table["strain_xx"] + table["strain_yy"]))


def _fit(x, y):
    slope, _ = np.polyfit(x, y, 1)
    return float(slope)


def _at_half(stress, strain, peak_row, level):
    """The strain where the stress first reaches `level` before the peak, interpolated between
    rows."""
    k = int(np.argmax(stress[:peak_row + 1] >= level))
    if k == 0:
        return float(strain[0])
    s0, s1 = stress[k - 1], stress[k]
    return float(strain[k - 1] + (level - s0) / (s1 - s0) * (strain[k] - strain[k - 1]))


def analyse(table, area, stop_fraction, final_strain):
    """The test's numbers (see the module's notes) from a ucs.dat table; stop_fraction and
    final_strain: the test's (it stopped before final_strain only past a real peak)."""
    values = read_loading(*curves(table, area), table, stop_fraction, final_strain)
    values["ucs_pa"] = values.pop("peak_pa")
    return values


def read_loading(stress, platen, axial, lateral, table, stop_fraction, final_strain,
                 confined=False):
    """The numbers of a loading to past a peak (the module's notes; the peak as peak_pa) from
    its curves, each counted positive in the test's own sense (compression or tension), and
    the table's columns bonds, broken_tension, broken_compression, unbalanced, kinetic,
    potential and step; tension.py and triaxial.py read theirs with it too (a confined test
    may harden: no check for an earlier peak)."""
    if len(table) < 5:
        raise AnalysisError(f"the test's table has {len(table)} rows; it needs at least 5 (a "
                            "test cut short by ucs.max_steps gives no properties)")
    peak_row = int(np.argmax(stress))
    peak = float(stress[peak_row])
    if not peak > 0:
        raise AnalysisError("the test never loaded the sample (the largest stress is 0)")
    before = np.arange(peak_row + 1)
    window = before[np.abs(stress[before] / peak - 0.5) <= HALF_WINDOW]
    if window.size < 3:
        raise AnalysisError(f"only {window.size} rows before the peak lie within 50 % +- "
                            f"{100 * HALF_WINDOW:.0f} % of it: the table is too coarse (raise "
                            "the test's rows: ucs.rows, tension.rows, triaxial.rows)")
    initial = before[(stress[before] >= INITIAL[0] * peak) & (stress[before] <= INITIAL[1] * peak)]
    half = 0.5 * peak
    axial_half = _at_half(stress, axial, peak_row, half)
    lateral_half = float(np.interp(axial_half, axial[before], lateral[before]))
    first = np.nonzero(broken_bonds(table) > 0)[0]
    past_peak = bool(stop_fraction > 0 and platen[-1] < final_strain * (1 - 1e-9)
                     and peak_row < len(stress) - 1)
    rotation = rotation_at(table, peak_row)
    early = None if confined else early_peak(stress, peak_row)
    return {
        "peak_pa": peak, "peak_is_real": past_peak,
        "strain_at_peak": float(axial[peak_row]), "platen_strain_at_peak": float(platen[peak_row]),
        "youngs_modulus_tangent_pa": _fit(axial[window], stress[window]),
        "youngs_modulus_secant_pa": half / axial_half if axial_half > 0 else None,
        "poisson_ratio_tangent": _fit(axial[window], lateral[window]),
        "poisson_ratio_secant": lateral_half / axial_half if axial_half > 0 else None,
        "youngs_modulus_platens_pa": _fit(platen[window], stress[window]),
        "youngs_modulus_initial_pa": _fit(axial[initial], stress[initial])
        if initial.size >= 3 else None,
        "poisson_ratio_initial": _fit(axial[initial], lateral[initial])
        if initial.size >= 3 else None,
        "fit_rows": int(window.size),
        "fit_stress_range_pa": [float(stress[window].min()), float(stress[window].max())],
        "platen_strain_at_first_break": float(platen[first[0]]) if first.size else None,
        "stress_at_first_break_pa": float(stress[first[0]]) if first.size else None,
        **break_counts(table, peak_row),
        "intact_fraction_final": float(table["bonds"][-1] / table["bonds"][0]),
        "platen_strain_final": float(platen[-1]),
        **quasi_static_check(table, stress, peak_row),
        "steps": int(table["step"][-1]),
        "rotation_at_peak_deg": rotation,
        "early_peak_fraction": None if early is None else float(stress[early] / peak),
        "strain_at_early_peak": None if early is None else float(axial[early]),
    } | reading_checks(int(broken_bonds(table)[peak_row]), past_peak,
                       _fit(axial[window], stress[window]), _fit(axial[window], lateral[window]),
                       rotation, () if early is None else (
                           f"the stress peaked first at {stress[early] / peak:.2f} of its "
                           f"largest (strain {axial[early]:.3g}), fell by more than "
                           f"{EARLY_FALL:.0%} and rose again to the peak at strain "
                           f"{axial[peak_row]:.3g}: the sample yielded, then hardened",))


def early_peak(stress, peak_row):
    """The row of the first maximum before the peak within EARLY_RANGE of it from which the
    stress fell by EARLY_FALL of that maximum before it rose to the peak; None if none."""
    before = stress[:peak_row + 1]
    running = np.maximum.accumulate(before)
    lo, hi = EARLY_RANGE
    fell = ((running >= lo * stress[peak_row]) & (running <= hi * stress[peak_row])
            & (before <= (1 - EARLY_FALL) * running))
    if not fell.any():
        return None
    first = int(np.argmax(fell))
    return int(np.argmax(before[:first + 1]))


def rotation_at(table, row):
    """The sample's turn [degrees] at `row` (the table's rotation column), None for a table
    written before it had one."""
    return float(table["rotation"][row]) if "rotation" in table.dtype.names else None


def reading_checks(broken_at_peak, peak_is_real, youngs_modulus=None, poisson_ratio=None,
                   rotation=None, more=()):
    """Whether a test's reading is a material's (a bonded sample that deformed elastically and
    then failed): {"valid": bool, "reading_problems": the reasons, "; "-joined, "" if none}.
    A strength needs a bond broken by the peak and a peak the test went past; an isotropic
    elastic solid has E > 0 and nu in (-1, 0.5) (each checked where the test reads it); a
    sample loaded along its axis has not turned by more than TURN_LIMIT degrees by the peak
    (`rotation`, where the table has it); `more`: the test's own problems."""
    problems = []
    if youngs_modulus is not None and not youngs_modulus > 0:
        problems.append(f"E = {youngs_modulus:.4g} Pa is not positive")
    if poisson_ratio is not None and not -1.0 < poisson_ratio < 0.5:
        problems.append(f"nu = {poisson_ratio:.4g} lies outside (-1, 0.5)")
    if broken_at_peak == 0:
        problems.append("no bond broke by the peak")
    if not peak_is_real:
        problems.append("no real peak (the test stopped at final_strain or before softening)")
    if rotation is not None and not rotation <= TURN_LIMIT:
        problems.append(f"the sample turned {rotation:.3g} deg by the peak (more than "
                        f"{TURN_LIMIT:g}: it tilted or tipped, so the load no longer acts "
                        "along its axis)")
    problems += list(more)
    return {"valid": not problems, "reading_problems": "; ".join(problems)}


BREAK_KINDS = ("tension", "compression", "shear")


def broken_bonds(table):
    """The bonds broken so far at each row: the sum of the table's broken_<kind> columns (a
    table written before the parallel model has no broken_shear)."""
    return sum(table[f"broken_{kind}"] for kind in BREAK_KINDS
               if f"broken_{kind}" in table.dtype.names)


def break_counts(table, row):
    """broken_<kind>_at_peak (at `row`) and broken_<kind>_final of each kind the table has."""
    counts = {}
    for kind in BREAK_KINDS:
        if f"broken_{kind}" in table.dtype.names:
            counts[f"broken_{kind}_at_peak"] = int(table[f"broken_{kind}"][row])
            counts[f"broken_{kind}_final"] = int(table[f"broken_{kind}"][-1])
    return counts


def quasi_static_check(table, load, peak_row):
    """The quasi-static criterion of a test's loading branch (the rows up to peak_row whose load,
    a stress or a force, is >= LOADING_FROM of the peak's): the medians, 95th percentiles and
    largest values of the unbalanced-force ratio and of kinetic / elastic energy (numpy's
    linear interpolation between the rows), and whether the 95th percentiles meet
    UNBALANCED_LIMIT and KINETIC_LIMIT. Every lab test reads its quasi-statics here."""
    before = np.arange(peak_row + 1)
    loading = before[load[before] >= LOADING_FROM * load[peak_row]]
    unbalanced = table["unbalanced"][loading]
    kinetic = table["kinetic"][loading] / np.maximum(table["potential"][loading], 1e-300)
    unbalanced_p95 = float(np.percentile(unbalanced, QUASI_STATIC_PERCENTILE))
    kinetic_p95 = float(np.percentile(kinetic, QUASI_STATIC_PERCENTILE))
    return {"unbalanced_loading_median": float(np.median(unbalanced)),
            "unbalanced_loading_p95": unbalanced_p95,
            "unbalanced_loading_max": float(unbalanced.max()),
            "kinetic_over_elastic_loading_median": float(np.median(kinetic)),
            "kinetic_over_elastic_loading_p95": kinetic_p95,
            "kinetic_over_elastic_loading_max": float(kinetic.max()),
            "quasi_static": bool(unbalanced_p95 <= UNBALANCED_LIMIT
                                 and kinetic_p95 <= KINETIC_LIMIT)}
