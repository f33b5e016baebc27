"""The direct tension test of a bonded sample: inputs/tension.in on one pack, read back (the
loading's numbers with loading.read_loading, counted positive in tension) and where
the sample broke, on an ensemble of packs (labtest).

Stress = the mean pull of the gauge on the two grips / the sample's initial cross-section.
Axial strain: the gauge's own, strain_zz of compute bondgran/strain over the spheres between the
grips (an extensometer on the gauge: the grips are rigid, so the grips' strain, their gap's
change over H0, is about (1 - 2 grip) times it before the peak); lateral strain
-(strain_xx + strain_yy) / 2 of the same fit (> 0 when the gauge narrows).

Where it broke: for planes across the gauge, the share of the bonds crossing each plane (at
their reference positions) that broke by the end of the test; the failure plane is the one with
the largest share. It lies at a grip when it is within one largest diameter of a grip's face:
the strength is then that of the sample with its grips (as a dog-bone's that breaks at its
shoulder), and the test says so."""

import numpy as np

from . import base as labtest, loading, pace
from .. import model
from ..analyses import affine
from ..formats import breaklog, datafile
from ..engine import INPUTS

TABLE = "tension.dat"
GRIPS = "grips.txt"
PLANES = 200          # failure-plane candidates across the gauge

OBSERVABLES = {
    "tensile_strength_pa": "tensile strength, the peak pull / cross-section [Pa]",
    "youngs_modulus_tangent_pa": "E in tension, tangent at 50 % of the peak (gauge strain) [Pa]",
    "youngs_modulus_secant_pa": "E in tension, secant at 50 % of the peak [Pa]",
    "poisson_ratio_tangent": "Poisson's ratio in tension, tangent at 50 % of the peak",
    "strain_at_peak": "axial strain of the gauge at the peak",
    "youngs_modulus_affine_pa": "E_aff, the affine (Voigt) bound of the bond network [Pa]",
    "failure_plane_fraction": "failure plane's height in the gauge (0: bottom grip, 1: top)",
    "broken_fraction_at_failure_plane": "share of the bonds across the failure plane broken",
    "broken_tension_at_peak": "bonds broken in tension at the peak",
    "broken_compression_at_peak": "bonds broken in compression at the peak",
}
DIAGNOSTICS = {
    **labtest.QUASI_STATIC,
    "peak_is_real": "the test went on past the peak to below tension.stop_fraction of it",
    "broke_in_gauge": "the failure plane lies more than one largest diameter from both grips",
}


def test_variables(params, data, out, d0, geometry, loading_pace):
    """The -var values of tension.in (the quasi-static settings shared with ucs.in: ramp,
    damping, time step, skin)."""
    own = params["tension"]
    return {**labtest.loading_variables(params, data, out, d0, geometry, loading_pace),
            "grip": own["grip"], "stop_fraction": own["stop_fraction"], "rows": own["rows"]}


def curves(table, area):
    """(stress, grip strain, axial strain, lateral strain) of a tension.dat table, positive in
    tension (the lateral strain when the gauge narrows)."""
    gap = table["z_top"] - table["z_bottom"]
    stress = 0.5 * (table["F_top"] + table["F_bottom"]) / area
    return (stress, (gap - gap[0]) / gap[0], table["strain_zz"],
            -0.5 * (table["strain_xx"] + table["strain_yy"]))


def failure_plane(data, breaks, grips, planes=PLANES):
    """(plane's z, its share of broken bonds, z of each plane, each plane's share): the bonds
    across planes (the plane with the largest share, and of those the most bonds, is the
    failure plane) between the grip faces grips = (z0, bottom grip face, top grip face, z1), at
    their reference positions (data: datafile.DataFile), and which of them broke (breaks:
    breaklog.BreakLog)."""
    reference = data.reference if data.reference is not None else data.positions
    z_of = dict(zip(data.ids.tolist(), reference[:, 2]))
    a = np.array([z_of[i] for i in data.bonds[:, 0]])
    b = np.array([z_of[i] for i in data.bonds[:, 1]])
    lo, hi = np.minimum(a, b), np.maximum(a, b)

    def keys(first, second):       # one integer per unordered pair of atom IDs
        first, second = np.asarray(first, dtype=np.int64), np.asarray(second, dtype=np.int64)
        return np.minimum(first, second) * (1 << 32) + np.maximum(first, second)

    is_broken = np.isin(keys(data.bonds[:, 0], data.bonds[:, 1]),
                        keys(breaks.column("atom1"), breaks.column("atom2")))
    zs = np.linspace(grips[1], grips[2], planes)
    crossing = [(lo < z) & (hi > z) for z in zs]
    count = np.array([c.sum() for c in crossing])
    share = np.array([is_broken[c].mean() if n else 0.0 for c, n in zip(crossing, count)])
    k = int(np.lexsort((count, share))[-1])      # the largest share; of those, the most bonds
    return float(zs[k]), float(share[k]), zs, share


def observe(folder):
    """The numbers and curves of one test folder (as uniaxial.observe) with where it broke."""
    info, table = labtest.read_test(folder, TABLE)
    values = loading.read_loading(*curves(table, info["area_m2"]), table,
                                  info["var_values"]["stop_fraction"],
                                  float(info["var_values"]["final_strain"]))
    values["tensile_strength_pa"] = values.pop("peak_pa")
    data = datafile.read(info["data_file"])
    values["youngs_modulus_affine_pa"] = affine.of_bonded_data(
        data, *model.bond_springs(info["var_values"]))[0]
    grips = np.loadtxt(f"{folder}/{GRIPS}")
    z, share, _, _ = failure_plane(data, breaklog.read(f"{folder}/breaks.txt"), grips)
    dmax = float(data.diameters.max())
    values.update(failure_plane_z_m=z,
                  failure_plane_fraction=(z - grips[1]) / (grips[2] - grips[1]),
                  broken_fraction_at_failure_plane=share,
                  broke_in_gauge=bool(z - grips[1] > dmax and grips[2] - z > dmax))
    stress, _, axial, lateral = curves(table, info["area_m2"])
    return {"values": values,
            "curves": {"strain": np.maximum.accumulate(axial), "stress_pa": stress,
                       "lateral": lateral, "intact_fraction": table["bonds"] / table["bonds"][0]},
            "unbalanced": table["unbalanced"], "wall_s": info["wall_time_s"], "dt": info["dt"]}


def _describe(o):
    v = o["values"]
    return (f"tensile strength {v['tensile_strength_pa']:.4g} Pa at strain "
            f"{v['strain_at_peak']:.3g}"
            + ("" if v["peak_is_real"] else " (no peak: stopped at final_strain)")
            + f", E {v['youngs_modulus_tangent_pa']:.4g} Pa, broke at "
            f"{v['failure_plane_fraction']:.2f} of the gauge"
            + ("" if v["broke_in_gauge"] else " (AT A GRIP)")
            + f", unbalanced p95 {v['unbalanced_loading_p95']:.2g}, {v['steps']} steps in "
            f"{o['wall_s']:.1f} s")


TEST = labtest.LabTest(
    name="direct tension", report="tension", script="tension.in", table=TABLE,
    variables=test_variables,
    loading=lambda params, data: pace.resolve(params, "tension", data),
    observe=observe, describe=_describe, observables=OBSERVABLES,
    diagnostics=DIAGNOSTICS)
SCRIPT = INPUTS / TEST.script
