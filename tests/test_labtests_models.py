"""The two models in one lab-test script (inputs/ucs.in, material.model): the parallel model
without shear springs and friction is the central model, since nothing then turns a sphere and
the bonds' bending never engages."""

import numpy as np

from bondgran.engine import INPUTS, run_subprocess
from bondgran.formats import breaklog, steptable

# the break stretch of both: central's tension limit, parallel's sigma_t / k_n
K, STRENGTH = 1000.0, 0.003
SHARED = {"k": K, "skin": 0.002, "ghost": 0.014, "max_steps": 1500, "rows": 2000,
          "final_strain": 0.02}    # a row every two steps


def test_the_parallel_model_without_shear_or_friction_is_the_central_model(tmp_path, small_run):
    """Up to the first break the two tables agree to 1e-7 (the printed digits and the 1e-12
    shear springs), and the first break is the same bond at the same step: a tension break at
    the stretch sigma_t / k_n. (After it they differ: the parallel model's contact is free of
    stress where the bond was made, the central one pushes by the overlap at once.)"""
    data = small_run / "bond" / "bonded.data"
    runs = {"central": {"tension": STRENGTH / K, "compression": 1.0},
            "parallel": {"stiffness_ratio": 1e-12, "mu": 0.0, "tensile_strength": STRENGTH,
                         "cohesion": 1.0}}
    tables, logs = {}, {}
    for model, own in runs.items():
        out = tmp_path / model
        run_subprocess(INPUTS / "ucs.in", {**SHARED, **own, "model": model, "data": data,
                                           "out": out}, cwd=tmp_path, timeout=600)
        tables[model] = steptable.read(out / "ucs.dat")
        logs[model] = breaklog.read(out / "breaks.txt")
    central, parallel = tables["central"], tables["parallel"]
    first = int(logs["central"].column("step")[0])
    assert first == int(logs["parallel"].column("step")[0]) < SHARED["max_steps"]
    for name in ("atom1", "atom2", "kind"):
        assert logs["central"].column(name)[0] == logs["parallel"].column(name)[0], name
    assert logs["parallel"].column("kind")[0] == 1
    before = central["step"] < first
    assert before.sum() > 300
    np.testing.assert_array_equal(central["step"][before], parallel["step"][before])
    for column in ("F_top", "F_bottom", "strain_zz", "strain_xx", "kinetic", "potential",
                   "platen_work", "damping_energy"):
        scale = np.abs(central[column][before]).max()
        assert scale > 0, column
        np.testing.assert_allclose(parallel[column][before], central[column][before], rtol=0,
                                   atol=1e-7 * scale, err_msg=column)
    assert parallel["broken_shear"].max() == 0


def test_the_parallel_bonds_options_reach_the_bond_style(tmp_path, small_run):
    """material.in's friction_angle, compressive_strength and scatter, numbers or "off", become
    bond_coeff's options, and the run goes on (a friction angle stopped every run with
    'Invalid Boolean syntax': an if compared the number with "off"); the style takes off."""
    data = small_run / "bond" / "bonded.data"
    cases = {"all": ({"friction_angle": 30, "compressive_strength": 0.01, "scatter": 0.2,
                      "scatter_seed": 7},
                     "moment 1 friction 30 compression 0.01 scatter 0.2 7"),
             "none": ({}, "moment 1 friction off compression off")}
    for name, (options, expected) in cases.items():
        out = tmp_path / name
        proc = run_subprocess(INPUTS / "ucs.in", {**SHARED, "max_steps": 10, "model": "parallel",
                                                  "tensile_strength": STRENGTH,
                                                  "cohesion": STRENGTH, **options, "data": data,
                                                  "out": out}, log=tmp_path / f"{name}.log",
                              cwd=tmp_path, timeout=600)
        assert proc.returncode == 0 and steptable.read(out / "ucs.dat")["step"][-1] == 10
        coeff = [line for line in (tmp_path / f"{name}.log").read_text().splitlines()
                 if line.startswith("bond_coeff      * ") and "$" not in line]
        assert coeff and coeff[-1].rstrip().endswith(" " + expected), coeff
