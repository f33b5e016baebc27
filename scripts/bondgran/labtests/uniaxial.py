"""The uniaxial (unconfined) compression test of a bonded sample: inputs/ucs.in on one pack (TEST
for base.run_test, on an ensemble: labtests.ensembles), read back and analysed (observe; the
reading itself is labtests.loading). Its rate ladder is studies.rates.

A test folder holds ucs.dat (a row every few steps), breaks.txt, the final snap.lammpstrj and
bonds.dump, ucs.log and test.json (the parameters, the -var values, the sample's bounds and
cross-section, the wall time, the ranks)."""

import numpy as np

from . import base as labtest, loading, pace
from .. import model
from ..analyses import affine
from ..engine import INPUTS
from ..formats import datafile

TABLE = "ucs.dat"
SCRIPT = INPUTS / "ucs.in"

# what a user reads off the test: name -> meaning (unit)
OBSERVABLES = {
    "youngs_modulus_tangent_pa": "E, tangent at 50 % of the peak (sample strain; the E to "
                                 "report, ISRM's) [Pa]",
    "youngs_modulus_secant_pa": "E, secant at 50 % of the peak [Pa]",
    "poisson_ratio_tangent": "Poisson's ratio, tangent at 50 % of the peak",
    "poisson_ratio_secant": "Poisson's ratio, secant at 50 % of the peak",
    "ucs_pa": "UCS, the peak stress [Pa]",
    "strain_at_peak": "axial strain of the sample at the peak",
    "youngs_modulus_platens_pa": "E, tangent at 50 % of the peak, platen strain [Pa]",
    "youngs_modulus_initial_pa": "E, tangent at 2-10 % of the peak [Pa]",
    "poisson_ratio_initial": "Poisson's ratio, tangent at 2-10 % of the peak",
    "youngs_modulus_affine_pa": "E_aff, the affine (Voigt) bound of the bond network [Pa]",
    "poisson_ratio_affine": "nu_aff of the affine bound",
    "platen_strain_at_first_break": "platen strain at the first break",
    "broken_tension_at_peak": "bonds broken in tension at the peak",
    "broken_compression_at_peak": "bonds broken in compression at the peak",
}
# how quasi-static the test ran (not material properties)
DIAGNOSTICS = {
    **labtest.QUASI_STATIC,
    "peak_is_real": "the test went on past the peak to below ucs.stop_fraction of it",
}


def test_variables(params, data, out, d0, geometry, loading_pace):
    """The -var values of ucs.in for the sample in `data` (geometry:
    pipeline.geometry.pack_geometry; loading_pace: pace.resolve)."""
    own = params["ucs"]
    return {**labtest.loading_variables(params, data, out, d0, geometry, loading_pace),
            "stop_fraction": own["stop_fraction"], "rows": own["rows"],
            "max_steps": own["max_steps"], "restart_every": own["restart_every"]}


def read_test(folder):
    """(info, table) of a test folder."""
    return labtest.read_test(folder, TABLE)


def observe(folder):
    """The numbers (loading.analyse) and curves of one test folder, as the ensemble
    statistics take them: {"values", "curves", "wall_s"}; curves against the sample's axial
    strain up to the peak's row and a little past it."""
    info, table = read_test(folder)
    values = loading.analyse(table, info["area_m2"], info["var_values"]["stop_fraction"],
                             float(info["var_values"]["final_strain"]))
    e_aff, nu_aff = affine.of_bonded_data(datafile.read(info["data_file"]),
                                          *model.bond_springs(info["var_values"]))
    values.update(youngs_modulus_affine_pa=e_aff, poisson_ratio_affine=nu_aff)
    stress, platen, axial, lateral = loading.curves(table, info["area_m2"])
    rising = np.maximum.accumulate(axial)      # the statistics' grid needs a rising strain
    return {"values": values,
            "curves": {"strain": rising, "stress_pa": stress, "lateral": lateral,
                       "intact_fraction": table["bonds"] / table["bonds"][0]},
            "platen_strain": platen,
            "unbalanced": table["unbalanced"], "wall_s": info["wall_time_s"], "dt": info["dt"]}


def _describe(o):
    v = o["values"]
    return (f"UCS {v['ucs_pa']:.4g} Pa at strain {v['strain_at_peak']:.3g}"
            + ("" if v["peak_is_real"] else " (no peak: stopped at final_strain)")
            + f", E {v['youngs_modulus_tangent_pa']:.4g} Pa, nu {v['poisson_ratio_tangent']:.3g}, "
            f"unbalanced p95 {v['unbalanced_loading_p95']:.2g}, {v['steps']} steps in "
            f"{o['wall_s']:.1f} s")


TEST = labtest.LabTest(
    name="uniaxial compression", report="ucs", script=SCRIPT.name, table=TABLE,
    variables=test_variables,
    loading=lambda params, data: pace.resolve(params, "ucs", data),
    observe=observe, describe=_describe, observables=OBSERVABLES,
    diagnostics=DIAGNOSTICS)


def write_report(out, params, observations, extra):
    """ucs.json and members.csv (labtest.write_report); returns the report."""
    return labtest.write_report(TEST, out, params, observations, extra, "strain_at_peak")
