"""What every laboratory test of a bonded sample shares (uniaxial.py, tension.py, brazilian.py,
triaxial.py): its input script run on one bonded pack into a folder with its table and
test.json, read back, one CSV row per member and the statistics with 95 % intervals of every
observable, and the report (<name>.json, members.csv); labtests.ensembles runs a test on the
packs of an ensemble, figures.studies draws what a report holds.

A test is a LabTest: its input script and table, the -var values it takes from the scene's
parameters, how one folder is read (observe) and described in a progress line, and the
observables and diagnostics it reports."""

import contextlib
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from . import loading, progress
from .. import model
from ..analyses import statistics as st
from ..engine import INPUTS
from ..errors import AnalysisError
from ..formats import datafile, runinfo, steptable
from ..formats.files import write_json, write_rows
from ..formats.runinfo import TEST_INFO, output_folder
from ..pipeline import geometry as geo

# what a test runs with, written before it starts and removed once test.json is written
TEST_START = "test_start.json"
# fewer packs give no interval (a t interval on one degree of freedom is 12.7 std wide)
MIN_INTERVAL = 3
# the report's key for "every member's flag held"
FLAG_KEYS = {"quasi_static": "all_quasi_static", "peak_is_real": "all_real_peaks",
             "valid": "all_valid"}


# what makes a reading a material's (loading.reading_checks)
VALID_CHECKS = ("a bond broken by the peak, a real peak, E > 0 and nu within (-1, 0.5) where the "
                f"test reads them, a turn by the peak of at most {loading.TURN_LIMIT:g} degrees, "
                "unconfined: no earlier peak below 90 % of it the stress fell from by "
                f"{loading.EARLY_FALL:.0%}")
# how quasi-static a test ran and whether its reading is a material's (not material
# properties), for every test; each adds its own peak_is_real and what else it checks
QUASI_STATIC = {
    "unbalanced_loading_median": "median unbalanced-force ratio on the loading branch",
    "kinetic_over_elastic_loading_median": "median kinetic / elastic energy on the loading "
                                           "branch",
    "unbalanced_loading_p95": "95th percentile of the unbalanced-force ratio on the loading "
                              "branch",
    "kinetic_over_elastic_loading_p95": "95th percentile of kinetic / elastic energy on the "
                                        "loading branch",
    "quasi_static": f"the loading branch met unbalanced <= {loading.UNBALANCED_LIMIT} and "
                    f"kinetic/elastic <= {loading.KINETIC_LIMIT} (95th percentiles)",
    "rotation_at_peak_deg": "the sample's turn as a whole by the peak [degrees]: the rotation "
                            "of its best-fit deformation",
    "valid": f"the reading is a material's: {VALID_CHECKS} (reading_problems: what failed)",
}


def loading_variables(params, data, out, d0, geometry, loading_pace):
    """The -var values every test's script shares: the sample, the material and the ghost
    cut-off for the longest bond (model.variables with ucs.skin), its rate, ramp and final
    strain (loading_pace: pace.resolve) and the quasi-static settings of ucs.* (damping, time
    step and its check, which replaces run.dt_safety). Each test adds its stops and rows."""
    u = params["ucs"]
    return {**model.variables(params, data, out, d0, geometry, u["skin"]),
            "rate": repr(loading_pace["rate"]), "ramp_strain": repr(loading_pace["ramp_strain"]),
            "final_strain": repr(loading_pace["final_strain"]), "damping": u["damping"],
            "dt_fraction": model.dt_fraction(params), "dt_safety": u["dt_safety"],
            "density_scaling": u["density_scaling"]}


@dataclass(frozen=True)
class LabTest:
    name: str              # "uniaxial compression"
    report: str            # the report's name: <report>.json and <report>.png
    script: str            # its input script in inputs/
    table: str             # the table it writes
    variables: Callable    # (params, data, out, d0, geometry, pace) -> {-var name: value}
    loading: Callable      # (params, data) -> its rate, ramp and final strain (pace.resolve)
    observe: Callable      # folder -> {"values", "curves", ...}
    describe: Callable     # observation -> progress line
    observables: dict      # name -> meaning (unit): what a user reads off the test
    diagnostics: dict      # name -> meaning: how quasi-static it ran (booleans included)
    load_is_stress: bool = True   # its progress line shows force / cross-section (else force)

    @property
    def path(self):
        return INPUTS / self.script


def run_test(test, runner, params, data, d0, out, extra=None):
    """test's input script on the bonded sample `data` (its bond stage's gap d0) into out/;
    extra: further -var values. Returns the test's info (also out/test.json, written once the
    run has ended: a folder without it holds no finished test). Until then out/TEST_START
    holds what the test runs with, from which labtests.checkpoints resumes it."""
    out = output_folder(out)
    if runner.root:     # an earlier run's would vouch for this run's tables if it fails
        for stale in (TEST_INFO, runinfo.SCRIPT_VARS):
            (out / stale).unlink(missing_ok=True)
        remove_checkpoints(out)
    runner.barrier()
    geometry = geo.pack_geometry(runner, data)
    lo, hi = geometry["lo"], geometry["hi"]
    loading_pace = test.loading(params, data)
    variables = {**test.variables(params, data, out, d0, geometry, loading_pace), **(extra or {})}
    info = {"test": test.name, "parameters": params, **runinfo.var_fields(variables),
            "data_file": str(Path(data).resolve()), **sample_size(lo, hi),
            "ranks": runner.size, "pace": loading_pace}
    if runner.root:
        runinfo.write(out / TEST_START, info)
    runner.barrier()
    return finish_test(test, runner, out, info, variables, f"{Path(test.script).stem}.log")


def finish_test(test, runner, out, info, variables, log, tidy=None):
    """Runs the test's script with `variables` into out/ (its progress line at a terminal),
    then (after tidy(), on rank 0) writes test.json (`info` with the time step and the wall
    time) and removes the checkpoints and the start record: the test is done."""
    with live_line(test, runner, out, info["pace"], variables, info):
        lmp, wall = runner.script(test.script, variables, out / log)
    dt = lmp.extract_global("dt")
    lmp.close()
    info = {**info, "dt": dt, "wall_time_s": wall}
    if runner.root:
        if tidy:
            tidy()
        runinfo.write(out / TEST_INFO, info)
        remove_checkpoints(out)
    runner.barrier()
    return info


def remove_checkpoints(out):
    """A test's start record and restart files: an earlier run's before a test, its own once it
    has finished."""
    (out / TEST_START).unlink(missing_ok=True)
    for restart in out.glob("restart.*"):
        restart.unlink()


def live_line(test, runner, out, loading_pace, variables, size):
    """The test's updating progress line (labtests.progress) where the runner shows one (the
    terminal of world rank 0, not --quiet), else nothing."""
    if not runner.live:
        return contextlib.nullcontext()
    area = size["area_m2"] if test.load_is_stress else None
    return progress.Watch(
        out / test.table,
        lambda names: progress.Estimate(names, loading_pace, variables["stop_fraction"], area),
        f"[bondgran] {test.report}: ", sys.stdout)


def sample_size(lo, hi):
    """test.json's sample: its extent (pack_lo, pack_hi) and the initial cross-section and
    height that the readers divide by."""
    return {"pack_lo": lo, "pack_hi": hi, "area_m2": (hi[0] - lo[0]) * (hi[1] - lo[1]),
            "height_m": hi[2] - lo[2]}


def read_test(folder, table):
    """(info, table) of a test folder: test.json with its var_values (runinfo.read) and the
    test's table; a folder made by the input script alone has no test.json, and its info comes
    from the script's own record (script_info)."""
    folder = Path(folder)
    if (folder / TEST_INFO).exists():
        info = runinfo.read(folder / TEST_INFO)
    elif (folder / runinfo.SCRIPT_VARS).exists():
        info = script_info(folder / runinfo.SCRIPT_VARS)
    else:
        raise AnalysisError(f"{folder} holds no finished test: neither {TEST_INFO} (written by "
                            f"./bondgran) nor {runinfo.SCRIPT_VARS} (by the input script once "
                            "the test has ended)")
    return info, steptable.read(folder / table)


def script_info(path):
    """What test.json holds that the readers take, from a script's record (runinfo.SCRIPT_VARS):
    the -var values, the data file, the time step and the sample's initial extent from the
    data file (as run_test computes it); the wall time is not recorded (None)."""
    variables, data_file = runinfo.read_script_record(path)
    data = datafile.read(data_file)
    return {"test": variables["test"], **runinfo.var_fields(variables),
            "data_file": str(data_file),
            **sample_size(*geo.extent(data.positions, 0.5 * data.diameters)),
            "dt": float(variables["dt"]), "wall_time_s": None}


def member_rows(observations):
    """One CSV row per member: seed, group, times and every number of its test."""
    return [{"member": i, "seed": o["seed"], "group": o["group"], "setup_s": o["setup_s"],
             "test_s": o["wall_s"], **o["values"]} for i, o in enumerate(observations)]


def properties(test, observations, peak_strain):
    """The statistics (mean, std, 95 % intervals) of every observable and numeric diagnostic,
    whether every test was quasi-static and went past a real peak, and the mean curves with
    their bands on a strain grid up to the smallest value of the observable peak_strain."""
    flags = [n for n in test.diagnostics if isinstance(observations[0]["values"][n], bool)]
    stats = {name: st.statistics([o["values"][name] for o in observations])
             for name in {**test.observables, **test.diagnostics} if name not in flags}
    top = min(o["values"][peak_strain] for o in observations)
    grid = np.linspace(0.0, top, st.GRID_POINTS)
    return {"statistics": stats, "strain": grid, "curves": st.curve_bands(observations, grid),
            **{FLAG_KEYS.get(name, f"all_{name}"): all(o["values"][name] for o in observations)
               for name in flags}}


def write_report(test, out, params, observations, extra, peak_strain):
    """<report>.json (parameters, every member's numbers, the statistics, the mean curves) and
    members.csv; returns the report (what figures.studies draws with the observations)."""
    props = properties(test, observations, peak_strain)
    report = {"test": test.name, "parameters": params, **extra,
              "members": member_rows(observations),
              **{k: v for k, v in props.items() if k not in ("curves", "strain")},
              "quasi_static_criterion": test.diagnostics.get("quasi_static"),
              "strain": props["strain"],
              "curves": {name: {k: v for k, v in band.items() if k != "members"}
                         for name, band in props["curves"].items()}}
    write_json(Path(out) / f"{test.report}.json", st.jsonable(report))
    write_rows(Path(out) / "members.csv", member_rows(observations))
    return report


def say_properties(world, test, report):
    """The report's observables, one line each: mean +- std (95 % of the mean lo .. hi; no
    interval from fewer than MIN_INTERVAL packs), then the readings that are not valid, or that
    every one is."""
    for name, meaning in test.observables.items():
        s = report["statistics"][name]
        if s["mean"] is None:       # e.g. no bond broke
            world.say(f"{test.report}: {meaning}: none")
            continue
        if s["n"] < MIN_INTERVAL:
            spread = f" (n = {s['n']}: no interval from fewer than {MIN_INTERVAL} packs)"
        else:
            spread = (f" +- {s['std']:.2g} (95 % of the mean {s['ci'][0]:.4g} .. "
                      f"{s['ci'][1]:.4g})" if s["ci"] else "")
        world.say(f"{test.report}: {meaning}: {s['mean']:.4g}{spread}")
    problems = invalid_readings(report)
    for problem in problems:
        world.say(f"{test.report}: NOT valid: {problem}")
    if not problems:
        world.say(f"{test.report}: every reading valid ({VALID_CHECKS})")


def invalid_readings(report):
    """'member k: its reasons' (with its sigma3 in a triaxial report) for each member whose
    reading is not valid."""
    return [(f"sigma3 {m['sigma3_pa']:g} Pa, " if "sigma3_pa" in m else "")
            + f"member {m.get('member', k)}: {m['reading_problems']}"
            for k, m in enumerate(report["members"]) if not m.get("valid", True)]
