"""The analysis commands of a compress run folder (stress-strain, fragments, breakmap) write their
CSV, JSON and figure."""

import json
import shutil

import pytest

from bondgran import engine
from bondgran.engine import INPUTS
from bondgran.errors import AnalysisError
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


@pytest.mark.slow
def test_a_folder_made_by_compress_in_alone_is_analysed_as_the_drivers(small_run, tmp_path):
    """compress.in run without ./bondgran, from the folder above its output with paths relative
    to it, writes its own record (script_vars.txt) and no run.json; stress-strain, fragments
    and breakmap read it and give the driver's folder's numbers."""
    driven = small_run / "crush"
    info = json.loads((driven / "run.json").read_text())
    shutil.copy(RunFolder(driven).data_file, tmp_path / "mine.data")
    variables = {**info["variables"], "data": "mine.data", "out": "alone/crush"}
    engine.run_subprocess(INPUTS / "compress.in", variables, cwd=tmp_path,
                          log=tmp_path / "alone.log")
    alone = tmp_path / "alone" / "crush"
    assert not (alone / "run.json").exists() and not (alone / "spheres.csv").exists()
    assert (alone / "steps.dat").read_bytes() == (driven / "steps.dat").read_bytes()
    for command, report in (("stress-strain", "stress_strain.json"),
                            ("fragments", "fragments.json"), ("breakmap", "breakmap.json")):
        numbers = {}
        for name, folder in (("driven", driven), ("alone", alone)):
            bondgran(command, folder, "--out", tmp_path / name)
            numbers[name] = json.loads((tmp_path / name / report).read_text())
            numbers[name].pop("parameters")
        assert numbers["alone"] == numbers["driven"], command
    (alone / "script_vars.txt").unlink()
    with pytest.raises(AnalysisError, match="holds no finished compress run"):
        RunFolder(alone).info
