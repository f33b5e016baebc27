"""Arguments the commands share, and what several commands start from."""

from pathlib import Path

from .. import labtest, members, stages
from ..engine import Runner
from ..packfiles import LENGTH_UNITS
from ..results import output_folder


def add_scene_arguments(parser):
    """--config and --set of the commands that take scene parameters (__main__ loads them into
    args.params)."""
    parser.add_argument("--config", type=Path,
                        help="scene parameters, TOML or JSON (a summary.json works too); "
                             "see './bondgran params'")
    parser.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE", default=[],
                        help="override one parameter, e.g. --set crush.steps=800 (repeatable)")


def add_np_argument(parser):
    """--np N of the commands that run LAMMPS in-process (the command line re-runs them under
    mpirun)."""
    parser.add_argument("--np", type=int, default=1, metavar="N",
                        help="MPI ranks: re-runs this command under mpirun -np N (default 1)")


def lammps_command(commands, name, **kwargs):
    """A sub-command that runs LAMMPS on scene parameters: --config, --set, --np."""
    parser = commands.add_parser(name, **kwargs)
    add_scene_arguments(parser)
    add_np_argument(parser)
    return parser


def add_member_arguments(parser, count=members.DEFAULT_MEMBERS):
    """--members K and --ranks-per-member R of the commands that run ensembles."""
    parser.add_argument("--members", type=int, default=count, metavar="K",
                        help=f"packs in the ensemble, seeds pack.seed .. pack.seed + K - 1 "
                             f"(default {count})")
    parser.add_argument("--ranks-per-member", type=int, default=1, metavar="R",
                        help="MPI ranks of each member's LAMMPS runs; the --np ranks make "
                             "np/R groups that share out the members (default 1)")


def start_groups(args):
    """What the ensemble commands start from: --members checked, the Groups of
    --ranks-per-member ranks, the --out folder made."""
    members.check_count(args.members)
    groups = members.Groups(args.ranks_per_member)
    if groups.world.root:
        output_folder(args.out)
    groups.world.barrier()
    return groups


def add_source_arguments(parser, out):
    """--from (a 'run' folder whose bonded pack is used) and --out of the report commands."""
    parser.add_argument("--from", dest="source", type=Path, default=Path("results/reference"),
                        help="a 'run' folder whose bonded pack is used (default "
                             "results/reference)")
    parser.add_argument("--out", type=Path, default=Path(out), help=f"output folder ({out})")


def start_report(args):
    """What the report commands start from: a Runner, their --out folder (made) and the
    bonded pack of their --from folder (data file, d0)."""
    data = args.source / "bond" / "bonded.data"
    if not data.exists():
        raise FileNotFoundError(f"{data} not found; run './bondgran run --out {args.source}' "
                                "first")
    output_folder(args.out)
    return Runner(screen=not args.quiet), args.out, data, stages.read_d0(args.source / "bond")


def add_pack_arguments(parser, bonds):
    """--unit (and --bonds) of the commands that read a pack file."""
    parser.add_argument("--unit", choices=LENGTH_UNITS,
                        help="length unit of the pack file (CSV default m; required for .geo)")
    if bonds:
        parser.add_argument("--bonds", choices=("gap", "file"), default="gap",
                            help="gap: no bonds in the pack, the bond stage's gap rule makes "
                                 "them (default); file: a .geo file's connections are the "
                                 "bonds (rest length = distance in the file)")


def add_own_pack_arguments(parser):
    """--pack (a pack of one's own instead of an ensemble) and --unit of the lab tests."""
    parser.add_argument("--pack", type=Path,
                        help="test this pack instead of an ensemble: a CSV id,x,y,z,r (m), a "
                             "GenGeo .geo file (with --unit) or a data file (atom_style hybrid "
                             "sphere bond without bonds); the gap rule of the bond stage "
                             "bonds it")
    add_pack_arguments(parser, bonds=False)


def bond_own_pack(args):
    """The pack of --pack bonded by the gap rule in --out: (runner, bonded data file, d0)."""
    runner = Runner(screen=not args.quiet)
    out = output_folder(args.out)
    data, _, _ = stages.prepare_pack(runner, args.params, out, args.pack, args.unit)
    bond = stages.run_bond(runner, args.params, data, out / "bond")
    return runner, out / "bond" / "bonded.data", bond["d0"]


def own_pack_test(args, test, folder="test", extra=None):
    """A lab test (labtest.LabTest) of one given pack: its bonds by the gap rule, then the test
    in --out/<folder>; (runner, [the observation]) on world rank 0 ([None] elsewhere)."""
    runner, data, d0 = bond_own_pack(args)
    labtest.run_test(test, runner, args.params, data, d0, args.out / folder, extra)
    if not runner.root:
        return runner, [None]
    o = test.observe(args.out / folder)
    o.update(seed=None, group=0, setup_s=0.0)
    return runner, [o]


def add_restart_every_argument(parser):
    # __main__ loads it into the parameters as run.restart_every
    parser.add_argument("--restart-every", type=int, metavar="N",
                        help="write restart files every N steps (same as --set "
                             "run.restart_every=N)")


def add_dump_every_argument(parser):
    # __main__ loads it into the parameters as run.dump_every
    parser.add_argument("--dump-every", type=int, metavar="N",
                        help="snapshots (snap.lammpstrj, bonds.dump) every N steps as well, "
                             "for movies (same as --set run.dump_every=N)")
