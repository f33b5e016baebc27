"""Arguments the commands share, and what several commands start from."""

import argparse
from pathlib import Path

from ..engine import Runner
from ..formats.packs import LENGTH_UNITS
from ..formats.runinfo import output_folder
from ..pipeline import ensemble, stages


def add_scene_arguments(parser):
    """--config and --set of the commands that take scene parameters (__main__ loads them into
    args.params)."""
    parser.add_argument("--config", type=Path,
                        help="scene parameters, TOML or JSON (a summary.json works too); "
                             "see './bondgran params'")
    parser.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE", default=[],
                        help="override one parameter, e.g. --set crush.steps=800 (repeatable)")


def ranks_argument(text):
    """--np's value: a whole number of MPI ranks, at least 1 (0 or a negative count would run on
    1 rank, and a run begun so would later resume on another count)."""
    try:
        ranks = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number of MPI ranks") \
            from None
    if ranks < 1:
        raise argparse.ArgumentTypeError(f"{ranks}: the number of MPI ranks must be at least 1")
    return ranks


def add_np_argument(parser):
    """--np N of the commands that run LAMMPS in-process (the command line re-runs them under
    mpirun)."""
    parser.add_argument("--np", type=ranks_argument, default=1, metavar="N",
                        help="MPI ranks: re-runs this command under mpirun -np N (default 1)")


def lammps_command(commands, name, **kwargs):
    """A sub-command that runs LAMMPS on scene parameters: --config, --set, --np."""
    parser = commands.add_parser(name, **kwargs)
    add_scene_arguments(parser)
    add_np_argument(parser)
    return parser


def add_member_arguments(parser, count=ensemble.DEFAULT_MEMBERS):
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
    ensemble.check_count(args.members)
    groups = ensemble.Groups(args.ranks_per_member, live=not args.quiet)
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


def start_own_pack(args):
    """What the lab tests of a pack of one's own (--pack) start from: a Runner and their --out
    folder (made); labtests.ensembles.bond_pack bonds the pack there."""
    return Runner(screen=not args.quiet), output_folder(args.out)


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
