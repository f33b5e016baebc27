"""VTK files for ParaView: './bondgran vtk RUN' read back with meshio against the dumps."""

import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from bondgran.pipeline.runfolder import RunFolder
from helpers import bondgran


@pytest.mark.slow
def test_vtk_files_hold_the_dumped_spheres_and_bonds(movie_run, tmp_path):
    run = RunFolder(movie_run)
    bondgran("vtk", movie_run, "--out", tmp_path)
    dt = float(run.info["variables"]["dt"])
    series = {}
    for kind in ("spheres", "bonds"):
        entries = ET.parse(tmp_path / f"{kind}.pvd").getroot().find("Collection")
        series[kind] = [(float(e.get("timestep")), e.get("file")) for e in entries]
        assert [t for t, _ in series[kind]] == [f.step * dt for f in run.dump_frames]
    for frame, (_, spheres), (_, bonds) in zip(run.dump_frames, series["spheres"],
                                               series["bonds"]):
        mesh = meshio.read(tmp_path / spheres)
        np.testing.assert_array_equal(mesh.points, frame.vectors("x", "y", "z"))
        np.testing.assert_array_equal(mesh.cells_dict["vertex"].ravel(), np.arange(417))
        data = mesh.point_data
        np.testing.assert_array_equal(data["id"], frame.columns["id"])
        np.testing.assert_array_equal(data["radius"], frame.columns["radius"])
        np.testing.assert_array_equal(data["velocity"], frame.vectors("vx", "vy", "vz"))
        np.testing.assert_array_equal(data["force"], frame.vectors("fx", "fy", "fz"))
        np.testing.assert_array_equal(data["intact_bonds"], frame.columns["c_nbonds"])
        lines = meshio.read(tmp_path / bonds)
        rows = run.bond_states[frame.step]
        ids = lines.point_data["id"]
        np.testing.assert_array_equal(ids[lines.cells_dict["line"]], rows[:, :2])
        for i, name in enumerate(("rest_length", "length", "stretch", "force")):
            np.testing.assert_array_equal(lines.cell_data[name][0], rows[:, 2 + i])
    assert len(run.bond_states[run.dump_frames[-1].step]) < 1100      # broken bonds are gone
