"""VTK files of a compress run for ParaView, written with meshio (Debian's python3-meshio):
per snapshot frame spheres_<step>.vtu (one vertex per sphere: id, radius, velocity, force,
intact_bonds) and bonds_<step>.vtu (one line per intact bond between the spheres' centres:
rest_length, length, stretch, force), and the series spheres.pvd and bonds.pvd (time in s)."""

from xml.sax.saxutils import quoteattr

import numpy as np

from .files import write_text
from .runinfo import BOND_COLUMNS, BOND_DUMP, output_folder

SPHERES, BONDS = "spheres", "bonds"


def write_run(run, out):
    """The VTK files of a RunFolder into out/; returns the number of frames."""
    import meshio           # 0.2 s to import: only for this command
    out = output_folder(out)
    dt = run.dt
    bonds = run.bond_states if (run.folder / BOND_DUMP).exists() else {}
    series = {SPHERES: [], BONDS: []}
    for frame in run.dump_frames:
        ids = frame.columns["id"].astype(np.int64)
        points = frame.vectors("x", "y", "z")
        name = f"{SPHERES}_{frame.step:09d}.vtu"
        meshio.write(out / name, meshio.Mesh(
            points, [("vertex", np.arange(len(ids)).reshape(-1, 1))],
            point_data={"id": ids, "radius": frame.columns["radius"],
                        "velocity": frame.vectors("vx", "vy", "vz"),
                        "force": frame.vectors("fx", "fy", "fz"),
                        "intact_bonds": frame.columns["c_nbonds"].astype(np.int64)}))
        series[SPHERES].append((frame.step * dt, name))
        if frame.step in bonds:
            rows = bonds[frame.step]
            lines = np.searchsorted(ids, rows[:, :2].astype(np.int64))  # ids are sorted
            name = f"{BONDS}_{frame.step:09d}.vtu"
            meshio.write(out / name, meshio.Mesh(
                points, [("line", lines.reshape(-1, 2))], point_data={"id": ids},
                cell_data={column: [rows[:, 2 + i]] for i, column in enumerate(BOND_COLUMNS)}))
            series[BONDS].append((frame.step * dt, name))
    for kind, entries in series.items():
        write_pvd(out / f"{kind}.pvd", entries)
    return len(run.dump_frames)


def write_pvd(path, entries):
    """A ParaView collection (time series) of [(time, file name)]."""
    rows = "".join(f'    <DataSet timestep="{time!r}" part="0" file={quoteattr(name)}/>\n'
                   for time, name in entries)
    write_text(path, '<?xml version="1.0"?>\n'
                     '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
                     f"  <Collection>\n{rows}  </Collection>\n</VTKFile>\n")
