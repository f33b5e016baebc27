"""The command line's arguments: --np takes a rank count of at least 1 for every command that
runs LAMMPS (a 0 or a negative count ran on 1 rank, and its run later resumed on another)."""

import pytest

from bondgran.__main__ import build_parser
from helpers import bondgran


def np_commands(parser):
    commands = next(a for a in parser._actions if a.dest == "command").choices
    return {name: sub for name, sub in commands.items()
            if any(a.dest == "np" for a in sub._actions)}


@pytest.mark.parametrize("count", ["0", "-1", "two"])
def test_np_refuses_a_count_below_one_for_every_command(count, capsys):
    parser = build_parser()
    found = np_commands(parser)
    assert {"run", "ucs", "tension", "resume", "calibrate", "ensemble"} <= set(found)
    for name in found:
        args = [name] + (["somewhere"] if name in ("bond", "compress", "resume") else [])
        with pytest.raises(SystemExit):
            parser.parse_args(args + ["--np", count])
        error = capsys.readouterr().err
        assert f"argument --np: {count!r}" in error or f"argument --np: {count}:" in error, error
    assert "the number of MPI ranks must be at least 1" in error or \
        "is not a whole number of MPI ranks" in error


def test_np_refusal_is_one_line_of_the_command_line():
    proc = bondgran("ucs", "--np", "0", check=False)
    assert proc.returncode == 2
    assert "argument --np: 0: the number of MPI ranks must be at least 1" in proc.stderr
