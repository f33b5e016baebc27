"""The benchmark's reading of its runs (bench.loop_sections, bench_crush.summarise) and its
tables (bench_record), on made-up runs with known answers; the runs themselves are benchmarks,
not tests."""

import pytest

from bondgran.bench import frozen, users, record
from bondgran import scene as scn

LOG = """Loop time of 0.5 on 1 procs for 10 steps with 100 atoms
Pair    | 9.0  | 9.0  | 9.0  |   0.0 | 1.0
Loop time of 2.0 on 1 procs for 1000 steps with 100 atoms

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 1.0        | 1.25       | 1.5        |   0.0 | 62.5
Bond    | 0.25       | 0.5        | 0.75       |   0.0 | 25.0
Output  | 0.125      | 0.125      | 0.125      |   0.0 |  6.2
"""


def test_the_sections_are_the_last_loops_averages():
    assert frozen.loop_sections(LOG) == {"Pair": 1.25, "Bond": 0.5, "Output": 0.125}


def crush_run(loop_s, steps, atoms, total_s, ranks, bonds_final=40):
    return {"spheres": atoms, "ranks": ranks, "porosity": 0.35, "bonds": 100,
            "bonds_final": bonds_final, "first_break_step": 7, "pack_s": 1.0, "bond_s": 0.5,
            "crush_s": loop_s + 0.1, "analyses_s": 2.0, "total_s": total_s,
            "maxrss_mb": [100.0, 50.0 * ranks],
            "crush_loop": {"loop_s": loop_s, "steps": steps, "atoms": atoms,
                           "sections": {"Pair": loop_s / 2}}}


def frozen_run(loop_s, steps=100, atoms=1000):
    return {"loop_s": loop_s, "steps": steps, "atoms": atoms}


def test_crush_summary_pairs_each_crush_with_the_frozen_runs_after_it():
    # two repeats; ns per atom-step: crush 1 rank 2000 / 1000 / 1e3 steps ... chosen so that the
    # ratios are round numbers
    one = [crush_run(3.0, 1000, 1000, 30.0, 1), crush_run(4.0, 1000, 1000, 36.0, 1)]
    two = [crush_run(2.0, 1000, 1000, 20.0, 2), crush_run(2.5, 1000, 1000, 24.0, 2)]
    frozen = [{"bondgran/np1": frozen_run(0.2), "bondgran/np2": frozen_run(0.1),
               "builtin/np1": frozen_run(0.6), "builtin/np2": frozen_run(0.4)},
              {"bondgran/np1": frozen_run(0.25), "bondgran/np2": frozen_run(0.2),
               "builtin/np1": frozen_run(0.6), "builtin/np2": frozen_run(0.5)}]
    params = scn.defaults()
    entry = users.summarise(params, {"np1": one, "np2": two, "frozen": frozen})
    loop = entry["loop"]
    # crush 3000 / 4000 ns per atom-step against frozen 2000 / 2500
    assert loop["crush_over_frozen"]["all"] == pytest.approx([1.5, 1.6])
    assert loop["speedup_crush"]["all"] == pytest.approx([1.5, 1.6])
    assert loop["speedup_total"]["all"] == pytest.approx([1.5, 1.5])
    assert loop["speedup_frozen_bondgran"]["all"] == pytest.approx([2.0, 1.25])
    assert loop["speedup_frozen_builtin"]["all"] == pytest.approx([1.5, 1.2])
    assert loop["frozen_ns"]["bondgran/np1"]["min"] == pytest.approx(2000.0)
    row = entry["rows"]["np1"]
    assert row["crush_ns"]["median"] == pytest.approx(3500.0)
    assert row["bonds_broken"] == 60 and row["repeats"] == 2 and row["steps"] == 1000
    assert entry["rows"]["np2"]["maxrss_mb"] == 100.0
    travel, _ = scn.platen_travel(params["crush"])
    assert entry["strain"] == pytest.approx(2 * travel / params["pack"]["side"])
    tables = "\n".join(record.crush_tables({"1000": entry}))
    assert "| 1000 | 3000.0 / 3500.0 | 2000.0 / 2250.0 | 1.50 / 1.55 |" in tables


def ucs_row(spheres, steps, test_s, max_steps=0):
    return {"spheres": spheres, "ranks": 2, "max_steps": max_steps, "pack_s": 10.0,
            "bond_and_report_s": 5.0, "test_s": test_s, "total_s": 15.0 + test_s,
            "steps": steps, "loop_s": test_s, "loop_ns": 50.0, "maxrss_mb": 100.0,
            "bytes_per_sphere": 1000.0, "youngs_modulus_tangent_pa": 1.7,
            "poisson_ratio_tangent": 0.33, "ucs_pa": 0.6, "quasi_static": True,
            "peak_is_real": True}


def test_a_stopped_uniaxial_test_is_projected_over_the_whole_tests_steps():
    rows = {"100/np2": ucs_row(100, 90000, 600.0),
            "1000/np2": ucs_row(1000, 3000, 60.0, max_steps=3000)}
    text = "\n".join(record.ucs_table(rows))
    # 15 s of pack, bonds and report, and 60 s for 3000 of 90000 steps: 15 + 1800
    assert "| 1000 | 2 | first 3000 | 10 | 5 | 60 | **1815 projected** (the test at 90000 " \
           "steps)" in text
    assert "| 100 | 2 | 90000 | 10 | 5 | 600 | 615 |" in text
    # a test that ended before its cap is whole
    rows["1000/np2"]["steps"] = 2500
    assert "projected" not in "\n".join(record.ucs_table(rows))
