"""dump bondgran/custom and bondgran/local write the files LAMMPS's dump custom and dump local
write of the same quantities, byte for byte, on 1 and 2 ranks, with a chunk of fewer rows than
the frame (7: the 417 spheres and ~1300 bonds of the small pack take many chunks, sorted windows
of 7 IDs on 2 ranks)."""

import json

import pytest

from bondgran.engine import run_subprocess
from lmpscripts import fails_with, preamble, styles

FIELDS = "id type x y z radius vx vy vz fx fy fz c_nb"
BONDS = " ".join(f"c_bl[{k}]" for k in range(1, 7))


def script(data, ghost, chunk=7):
    """The small pack bonded, shaken apart a little (random velocities, bonds breaking), dumped
    at steps 0, 40, 80 by LAMMPS's styles (ref_*) and by the bondgran styles (new_*)."""
    dumps = ""
    for name, fields, sort in (("sorted", FIELDS, "sort id"), ("unsorted", "id x c_nb", ""),
                               ("thermo", "id v_speed", "sort id"),
                               ("region", "id x vx", "sort id region half thresh vx > 0")):
        dumps += f"""
dump ref_{name} all custom 40 ref_{name}.txt {fields}
dump_modify ref_{name} {sort} format float %.17g
dump new_{name} all bondgran/custom 40 new_{name}.txt {fields}
dump_modify new_{name} {sort} format float %.17g chunk {chunk}
"""
    # printf's own formats (RowText's snprintf path) and a string column (LAMMPS's own writer)
    for name, fields, modify in (("formats", "id type x vx c_nb",
                                  "format float %14.6e format int %7d"),
                                 ("element", "id element x", "element Si format float %.17g")):
        dumps += f"""
dump ref_{name} all custom 40 ref_{name}.txt {fields}
dump_modify ref_{name} sort id {modify}
dump new_{name} all bondgran/custom 40 new_{name}.txt {fields}
dump_modify new_{name} sort id {modify} chunk {chunk}
"""
    return preamble() + f"""
bondgran/read_data {data} nocoeff
""" + styles(ghost=ghost) + f"""
compute nb all bondgran/bonds/atom
compute bl all bondgran/bond/local
variable speed atom sqrt(vx*vx+vy*vy+vz*vz)
region half block INF INF INF INF INF INF
velocity all create 3e14 4928459 dist gaussian loop geom
{dumps}
dump ref_bonds all local 40 ref_bonds.txt {BONDS}
dump_modify ref_bonds format float %.17g
dump new_bonds all bondgran/local 40 new_bonds.txt {BONDS}
dump_modify new_bonds format float %.17g chunk {chunk}
dump ref_bonds_formats all local 40 ref_bonds_formats.txt {BONDS}
dump_modify ref_bonds_formats format float %.6g format 1 %10.1f
dump new_bonds_formats all bondgran/local 40 new_bonds_formats.txt {BONDS}
dump_modify new_bonds_formats format float %.6g format 1 %10.1f chunk {chunk}
dump new_bonds_big all bondgran/local 40 new_bonds_big.txt {BONDS}
dump_modify new_bonds_big format float %.17g
dump ref_bonds_after all local 40 ref_bonds_after.txt {BONDS}
dump_modify ref_bonds_after format float %.17g
fix move all nve
fix bounce all wall/reflect xlo EDGE xhi EDGE ylo EDGE yhi EDGE zlo EDGE zhi EDGE
timestep 1e-3
run 80
"""


@pytest.fixture(scope="module")
def pack(small_run):
    variables = json.loads((small_run / "crush" / "run.json").read_text())["variables"]
    return small_run / "bond" / "bonded.data", float(variables["ghost"])


@pytest.mark.slow
@pytest.mark.parametrize("nprocs", [1, 2])
def test_same_files_as_dump_custom_and_dump_local(tmp_path, pack, nprocs):
    data, ghost = pack
    path = tmp_path / "in.dumps"
    path.write_text(script(data, ghost))
    proc = run_subprocess(path, nprocs=nprocs, cwd=tmp_path, check=False, timeout=300)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    for name in ("sorted", "unsorted", "thermo", "region", "formats", "element", "bonds",
                 "bonds_formats"):
        ref = (tmp_path / f"ref_{name}.txt").read_bytes()
        assert ref.count(b"ITEM: TIMESTEP") == 3
        assert (tmp_path / f"new_{name}.txt").read_bytes() == ref, name
    # the default chunk; and dump local of the compute after bondgran/local used it (anew, whole)
    for name in ("new_bonds_big", "ref_bonds_after"):
        assert (tmp_path / f"{name}.txt").read_bytes() == (tmp_path / "ref_bonds.txt").read_bytes()
    # the frames hold more rows than a chunk, and the bonds changed between them
    frames = (tmp_path / "ref_bonds.txt").read_text().split("ITEM: TIMESTEP")[1:]
    counts = [int(f.split("\n")[3]) for f in frames]
    assert min(counts) > 100 and counts[0] > counts[-1]


@pytest.mark.slow
@pytest.mark.parametrize("line, message", [
    ("dump d all bondgran/local 10 d.txt c_bl[1] index",
     "Dump bondgran/local column index is not a compute's"),
    ("compute pl all property/local batom1\n"
     "dump d all bondgran/local 10 d.txt c_pl", "Dump bondgran/local needs compute bondgran/bond/local"),
    ("dump d all bondgran/custom 10 d.txt id x\ndump_modify d chunk 0",
     "Dump_modify chunk 0 out of range"),
    ("dump d all bondgran/custom 10 d.txt id x\ndump_modify d sort 2",
     "Dump bondgran/custom sorts on atom IDs only"),
    ("dump d all bondgran/custom 10 d.txt id x\ndump_modify d buffer yes",
     "Dump_modify buffer yes not allowed for this style"),
])
def test_refused_settings(tmp_path, pack, line, message):
    data, ghost = pack
    fails_with(tmp_path, preamble() + f"bondgran/read_data {data} nocoeff\n" + styles(ghost=ghost)
               + "compute bl all bondgran/bond/local\n" + line + "\nrun 0\n", message)
