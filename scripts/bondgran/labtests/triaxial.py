"""The confined (triaxial) compression test of a bonded sample: inputs/triaxial.in on one pack
at a confining stress sigma3 (consolidation by six servo walls, then axial loading with the
four lateral walls still servos), read back, on an ensemble of packs at several confinements,
and the strength envelope (Mohr-Coulomb) of the peaks.

Reading (the loading stage's rows; compression positive; stresses on the current area the walls
span, as a triaxial cell's are): sigma1 = the mean axial platen force / the lateral walls'
cross-section, the deviator q = sigma1 - sigma3, axial strain -(strain_zz - its value when the
loading began) of the sample's best-fit strain (consolidation strain excluded), lateral strain
the same for (strain_xx + strain_yy) / 2; E and nu as tangents (and secants) of q at 50 % of its
peak (loading.read_loading); the lateral walls' largest stress miss |sigma/sigma3 - 1|
up to the peak and over the whole loading.

Envelope: sigma1_peak = sigma_c + m sigma3, least squares over the confinements of each pack:
the friction angle phi = asin((m - 1) / (m + 1)) and the cohesion c = sigma_c (1 - sin phi) /
(2 cos phi); their statistics over packs. In this frictionless model the angle comes only from
the bond network and the contacts' repulsion (no contact friction)."""

import math
from pathlib import Path

import numpy as np

from . import base as labtest, loading, pace
from ..analyses import statistics as st
from ..errors import AnalysisError
from ..formats.files import write_json, write_rows

TABLE = "triaxial.dat"
CONFINEMENTS = (0.025, 0.05, 0.1)     # Pa: the default sigma3, 4-16 % of the reference UCS
LATERAL_LIMIT = 0.02                  # the servo's aim: lateral stress within 2 % of sigma3

OBSERVABLES = {
    "sigma1_peak_pa": "sigma1 at the peak of the deviator [Pa]",
    "peak_deviator_pa": "peak deviator stress sigma1 - sigma3 [Pa]",
    "youngs_modulus_tangent_pa": "E, tangent of the deviator at 50 % of its peak [Pa]",
    "poisson_ratio_tangent": "Poisson's ratio, tangent at 50 % of the peak",
    "strain_at_peak": "axial strain (from the start of loading) at the peak",
    "volumetric_strain_at_peak": "volumetric strain at the peak (contraction > 0)",
    "consolidation_axial_strain": "axial strain of the consolidation to sigma3",
}
DIAGNOSTICS = {
    "lateral_miss_to_peak": "largest |sigma_lateral / sigma3 - 1| of the rows up to the peak",
    "lateral_miss_max": "largest |sigma_lateral / sigma3 - 1| over the loading",
    "lateral_held": f"the lateral stress stayed within {LATERAL_LIMIT:.0%} of sigma3 up to the "
                    "peak",
    **labtest.QUASI_STATIC,
    "peak_is_real": "the test went on past the peak to below triaxial.stop_fraction of it",
}
ENVELOPE = {
    "cohesion_pa": "cohesion c of the Mohr-Coulomb envelope [Pa]",
    "friction_angle_deg": "friction angle phi of the envelope [deg]",
    "sigma_c_pa": "the envelope's intercept sigma1 at sigma3 = 0 [Pa]",
    "slope": "the envelope's slope m = d sigma1 / d sigma3",
}


def test_variables(params, data, out, d0, geometry, loading_pace):
    """The -var values of triaxial.in but sigma3 (the axial rate, ramp, damping, time step
    and skin are ucs.*'s)."""
    own = params["triaxial"]
    return {**labtest.loading_variables(params, data, out, d0, geometry, loading_pace),
            "stop_fraction": own["stop_fraction"], "relax": own["relax"],
            "servo_speed": own["servo_speed"],
            "consolidate_tolerance": own["consolidate_tolerance"], "rows": own["rows"]}


def loading_rows(table):
    """The rows of the axial loading (stage 2) of a triaxial.dat table."""
    rows = table[table["stage"] == 2]
    if len(rows) == 0:
        raise AnalysisError("the triaxial table has no loading rows (stage 2): the test stopped "
                            "during its consolidation")
    return rows


def curves(rows, sigma3):
    """(deviator, platen strain, axial strain, lateral strain, volumetric strain, lateral miss)
    of the loading rows; compression positive."""
    gx, gy = rows["x_hi"] - rows["x_lo"], rows["y_hi"] - rows["y_lo"]
    gz = rows["z_hi"] - rows["z_lo"]
    sigma1 = 0.5 * (rows["F_zlo"] + rows["F_zhi"]) / (gx * gy)
    lateral_stress = np.array([rows["F_xlo"] / (gy * gz), rows["F_xhi"] / (gy * gz),
                               rows["F_ylo"] / (gx * gz), rows["F_yhi"] / (gx * gz)])
    miss = np.abs(lateral_stress / sigma3 - 1).max(axis=0)
    axial = -(rows["strain_zz"] - rows["strain_zz"][0])
    lateral = 0.5 * ((rows["strain_xx"] - rows["strain_xx"][0])
                     + (rows["strain_yy"] - rows["strain_yy"][0]))
    return (sigma1 - sigma3, (gz[0] - gz) / gz[0], axial, lateral, axial - 2 * lateral, miss)


def analyse(table, sigma3, stop_fraction, final_strain):
    """The test's numbers (the module's notes) from a triaxial.dat table."""
    rows = loading_rows(table)
    deviator, platen, axial, lateral, volumetric, miss = curves(rows, sigma3)
    values = loading.read_loading(deviator, platen, axial, lateral, rows, stop_fraction,
                                  final_strain, confined=True)
    peak = values.pop("peak_pa")
    k = int(np.argmax(deviator))
    values.update(sigma3_pa=sigma3, peak_deviator_pa=peak, sigma1_peak_pa=peak + sigma3,
                  volumetric_strain_at_peak=float(volumetric[k]),
                  consolidation_axial_strain=float(-rows["strain_zz"][0]),
                  lateral_miss_to_peak=float(miss[:k + 1].max()),
                  lateral_miss_max=float(miss.max()),
                  lateral_held=bool(miss[:k + 1].max() <= LATERAL_LIMIT))
    return values


def observe(folder):
    """The numbers and curves of one test folder (as uniaxial.observe)."""
    info, table = labtest.read_test(folder, TABLE)
    v = info["var_values"]
    sigma3 = v["sigma3"]
    values = analyse(table, sigma3, v["stop_fraction"], float(v["final_strain"]))
    consolidation = np.atleast_1d(np.loadtxt(Path(folder) / "consolidation.txt"))
    values.update(consolidation_steps=int(consolidation[0]),
                  consolidation_miss=float(consolidation[1]),
                  consolidation_broken=int(consolidation[3]))
    rows = loading_rows(table)
    deviator, _, axial, lateral, volumetric, miss = curves(rows, sigma3)
    return {"values": values,
            "curves": {"strain": np.maximum.accumulate(axial), "deviator_pa": deviator,
                       "lateral": lateral, "volumetric": volumetric, "lateral_miss": miss},
            "unbalanced": rows["unbalanced"], "wall_s": info["wall_time_s"], "dt": info["dt"]}


def _describe(o):
    v = o["values"]
    return (f"sigma3 {v['sigma3_pa']:.4g} Pa: sigma1 at the peak {v['sigma1_peak_pa']:.4g} Pa at "
            f"strain {v['strain_at_peak']:.3g}"
            + ("" if v["peak_is_real"] else " (no drop past the peak before final_strain)")
            + f", E {v['youngs_modulus_tangent_pa']:.4g} Pa, lateral stress within "
            f"{v['lateral_miss_to_peak']:.2%} of sigma3 to the peak, {v['steps']} steps in "
            f"{o['wall_s']:.1f} s")


def mohr_coulomb(sigma3, sigma1):
    """The envelope sigma1 = sigma_c + m sigma3 fitted to peaks (least squares): {cohesion_pa,
    friction_angle_deg, sigma_c_pa, slope}."""
    sigma3, sigma1 = np.asarray(sigma3, float), np.asarray(sigma1, float)
    if len(np.unique(sigma3)) < 2:
        raise AnalysisError("the envelope needs peaks at two confinements at least")
    m, sigma_c = np.polyfit(sigma3, sigma1, 1)
    if m < 1:
        return {"cohesion_pa": None, "friction_angle_deg": None, "sigma_c_pa": float(sigma_c),
                "slope": float(m)}     # no Coulomb angle: the strength grows slower than sigma3
    phi = math.asin((m - 1) / (m + 1))
    return {"cohesion_pa": float(sigma_c * (1 - math.sin(phi)) / (2 * math.cos(phi))),
            "friction_angle_deg": math.degrees(phi), "sigma_c_pa": float(sigma_c),
            "slope": float(m)}


def label(sigma3):
    return f"sigma3_{sigma3:g}"


TEST = labtest.LabTest(
    name="triaxial compression", report="triaxial", script="triaxial.in", table=TABLE,
    variables=test_variables,
    loading=lambda params, data: pace.resolve(params, "triaxial", data),
    observe=observe, describe=_describe, observables=OBSERVABLES,
    diagnostics=DIAGNOSTICS)


def variants(params, confinements):
    """The test at each confinement, for labtests.ensembles.run_members: ({label: parameters},
    {label: its -var sigma3})."""
    return ({label(s): params for s in confinements},
            {label(s): {"sigma3": repr(float(s))} for s in confinements})


def by_confinement(results, confinements):
    """run_members' {label: observations} as {sigma3: [observation of each member]}."""
    return {s: results[label(s)] for s in confinements}


def properties(results):
    """{sigma3: base.properties of its members} (the statistics and mean curves the report and
    the figure take)."""
    return {s: labtest.properties(TEST, results[s], "strain_at_peak") for s in sorted(results)}


def envelopes(results):
    """Each member's envelope over its confinements, and their statistics: (per member,
    {name: statistics})."""
    confinements = sorted(results)
    count = len(results[confinements[0]])
    per_member = [mohr_coulomb(confinements, [results[s][i]["values"]["sigma1_peak_pa"]
                                              for s in confinements]) for i in range(count)]
    return per_member, {name: st.statistics([e[name] for e in per_member]) for name in ENVELOPE}


def write_report(out, params, results, extra):
    """triaxial.json (per confinement the statistics of every observable and diagnostic, the
    envelope of each member and its statistics, the pooled envelope), members.csv (a row per
    member and confinement); returns the report (figures.studies.triaxial draws it with
    properties(results))."""
    per_member, envelope = envelopes(results)
    confinements = sorted(results)
    props = properties(results)
    pooled = mohr_coulomb([s for s in confinements for _ in results[s]],
                          [o["values"]["sigma1_peak_pa"] for s in confinements
                           for o in results[s]])
    rows = [{"sigma3_pa": s, **row} for s in confinements
            for row in labtest.member_rows(results[s])]
    report = {"test": TEST.name, "parameters": params, **extra, "confinements_pa": confinements,
              "by_confinement": {f"{s:g}": {k: v for k, v in props[s].items()
                                            if k not in ("curves", "strain")}
                                 for s in confinements},
              "envelope": envelope, "envelope_per_member": per_member,
              "envelope_pooled": pooled, "members": rows,
              "all_lateral_held": all(props[s]["all_lateral_held"] for s in confinements),
              "all_quasi_static": all(props[s]["all_quasi_static"] for s in confinements),
              "all_valid": all(props[s]["all_valid"] for s in confinements)}
    write_json(Path(out) / "triaxial.json", st.jsonable(report))
    write_rows(Path(out) / "members.csv", rows)
    return report
