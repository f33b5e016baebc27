"""import: a pack made elsewhere (a sphere CSV or a GenGeo .geo file) as a data file."""

from pathlib import Path

from .. import scene
from ..formats import packs
from ..pipeline import stages
from .common import add_pack_arguments

DP = scene.defaults()["bond"]["dp"]


def register(commands):
    imp = commands.add_parser(
        "import", help="convert a CSV id,x,y,z,r or a GenGeo .geo pack to a data file",
        description="Reads a pack made elsewhere, checks every row and writes a LAMMPS data "
                    "file that 'bond', 'compress' and 'run --pack' accept. CSV: id,x,y,z,r "
                    "rows after that header line, in metres unless --unit says otherwise. "
                    "GenGeo .geo (LSMGeometry): the 'Simple' particles x y z r id tag and, with "
                    "--bonds file, the BeginConnect pairs as bonds; the file has no unit, so "
                    "--unit is required. Ids numbered from 0 (GenGeo, ESyS-Particle; a CSV "
                    "whose first row has id 0) are shifted by 1. Checks: the header, five "
                    "numbers a row, unique positive ids, finite coordinates, positive radii, "
                    "radii up to 0.1 m when no --unit is given (larger ones ask for it), and, "
                    "for the gap rule, no two spheres overlapping deeper than --dp (the bond "
                    "stage's limit).")
    imp.add_argument("pack", type=Path, help="input: a .csv or a .geo file")
    imp.add_argument("data", type=Path, help="output data file")
    add_pack_arguments(imp, bonds=True)
    imp.add_argument("--density", type=float, default=1000.0, help="kg/m^3 (default 1000)")
    imp.add_argument("--dp", type=float, default=DP,
                     help="largest overlap of two spheres [m] the bond stage will bond: give "
                          f"the bond.dp you will bond with (default {DP:g}, the scene's)")
    imp.set_defaults(func=cmd_import)


def cmd_import(args):
    pack = packs.read_pack(args.pack, args.unit, args.bonds)
    if args.bonds == "gap":
        stages.check_overlaps(pack, args.pack, args.dp, "--dp ")
    packs.import_pack(pack, args.pack, args.data, args.density, args.bonds)
    print(f"{len(pack.ids)} spheres from {args.pack} -> {args.data}" + packs.describe(pack))
    if args.bonds == "file":
        d0 = packs.longest_bond_gap(pack)
        print(f"{len(pack.bonds)} bonds from the file; the longest gap is {d0:.3g} m: "
              f"compress with --d0 {d0:.3g}")
