"""The analysis commands of a compress run folder (stress-strain, fragments, breakmap) write their
CSV, JSON and figure."""

import json

import pytest

from bondgran.pipeline.runfolder import RunFolder
from helpers import bondgran


@pytest.mark.slow
def test_analysis_commands_write_csv_json_png(small_run, tmp_path):
    for command, files in (("stress-strain", ("stress_strain.csv", "stress_strain.json",
                                              "stress_strain.png")),
                           ("fragments", ("fragments.csv", "fragments.json", "fragments.png")),
                           ("breakmap", ("breaks.csv", "breakmap.json", "breakmap.png"))):
        bondgran(command, small_run / "crush", "--out", tmp_path)
        for name in files:
            assert (tmp_path / name).stat().st_size > 200, name
        data = json.loads((tmp_path / files[1]).read_text())
        assert data["parameters"]["crush"]["steps"] == 850          # re-runnable
    breaks = json.loads((tmp_path / "breakmap.json").read_text())
    table = RunFolder(small_run / "crush").steps
    assert breaks["tension"] == table["broken_tension"][-1]
    assert breaks["compression"] == table["broken_compression"][-1]
