"""LAMMPS with the bondgran styles: the one way bondgran launches an input script.

A script runs either in this process (Debian's ``lammps`` Python module, only importable from
/usr/bin/python3, plus ``bondgran_register()`` from build/libbondgran.so; serially or on every
rank of an mpi4py communicator under mpirun) or as a subprocess of build/lmp_bondgran (the
``lmp`` command line; under mpirun -np N for N > 1, under /usr/bin/time for its peak memory if
asked). Both get their command line from ``lammps_args``.
"""

import contextlib
import copy
import ctypes
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .errors import EngineMissing


def _checkout():
    """The bondgran checkout this package belongs to: BONDGRAN_ROOT if set, else the folder two
    levels up from this file, where it lies in a checkout and in an editable install (pip
    install -e .); the build and the input scripts are found there."""
    root = os.environ.get("BONDGRAN_ROOT")
    return Path(root).resolve() if root else Path(__file__).resolve().parents[2]


ROOT = _checkout()
BUILD = Path(os.environ.get("BONDGRAN_BUILD", ROOT / "build"))
LIBRARY = BUILD / "libbondgran.so"
# the program the input scripts run with: lmp_bondgran, or another LAMMPS that has the styles
# (BONDGRAN_LAUNCHER=.cache/lammps-20250204/build/lmp with LAMMPS_PLUGIN_PATH=build-20250204:
# the test suite's script-level runs on a current LAMMPS; the in-process runs stay Debian's)
LAUNCHER = Path(os.environ.get("BONDGRAN_LAUNCHER", BUILD / "lmp_bondgran")).resolve()
INPUTS = ROOT / "inputs"
# the opening of every bondgran input script, before its box exists: SI units, spheres with
# bonds (the styles create their companions themselves: special bonds, reference positions)
PREAMBLE = """units si
atom_style hybrid sphere bond
atom_modify map array
"""
# ID of the reference-position store the styles create, also the name of its per-atom array
# (d2_<ID>), and its data-file section (lammps_src/bondgran_reference.h)
REFERENCE_FIX = "bgref"
MAXRSS = "bondgran-maxrss-kb"          # /usr/bin/time's line with a rank's peak memory


def _require_build():
    if not LIBRARY.exists() or not LAUNCHER.exists():
        raise EngineMissing(
            f"{LIBRARY} or {LAUNCHER} is missing: build with "
            "'cmake -S . -B build && cmake --build build' (or run scripts/setup.sh); a package "
            "installed away from its checkout finds it with BONDGRAN_ROOT=<checkout>")


def _declared(script, seen=()):
    """The -var names a script takes: its 'variable NAME index' lines, an optional one it asks
    about with is_defined(), and those of the companions it includes from ${inputs}/ (the
    material; a name in the path, e.g. ${model}, stands for each file it can be)."""
    script = Path(script)
    text = script.read_text()
    declared = set(re.findall(r"^\s*variable\s+(\S+)\s+index\b", text, re.M)
                   + re.findall(r"is_defined\(variable,\s*(\w+)\)", text))
    for name in re.findall(r"^\s*include\s+\$\{inputs\}/(\S+)", text, re.M):
        for companion in script.parent.glob(re.sub(r"\$\{\w+\}", "*", name)):
            if companion not in seen:
                declared |= _declared(companion, seen + (script,))
    return declared


def _check_declared(script, variables):
    """A -var the script does not declare would be ignored by LAMMPS without a word."""
    unknown = sorted(set(variables or {}) - _declared(script))
    if unknown:
        raise ValueError(f"{script} declares no 'variable NAME index' for -var "
                         f"{', '.join(unknown)}")


def lammps_args(variables=None, log=None, screen=None):
    """Command-line arguments in lmp syntax: -var name value ..., -log, -screen FILE (None:
    stdout). Every run gets -var inputs INPUTS, the folder its scripts include their companions
    from (inputs/material.in): lmp_bondgran defines it as the -in script's folder itself, but
    an in-process run and another LAMMPS (BONDGRAN_LAUNCHER) do not."""
    args = ["-nocite", "-log", str(log) if log else "none"]
    if screen:
        args += ["-screen", str(screen)]
    for name, value in {"inputs": INPUTS, **(variables or {})}.items():
        args += ["-var", name, str(value)]
    return args


# glibc's mallopt parameter, and the value: its default, made fixed
M_MMAP_THRESHOLD, MMAP_THRESHOLD = -3, 128 * 1024


def fix_mmap_threshold():
    """Makes glibc allocate every block of 128 kB and more with mmap, so that freeing it gives
    the memory back. By default the threshold rises to the largest block freed (up to 32 MB):
    after the first lammps object of a run closes, the per-atom arrays of the next one come from
    the heap, where the freed ones of the last one stay behind as holes. At 10^6 spheres the
    crush stage comes after the bond stage's lammps objects and one that reads the bonded data
    file for the pack's bounds: 'run' peaked at 976 MiB, 944 MiB with the fixed threshold (one
    run each), in the same time."""
    try:
        libc = ctypes.CDLL("libc.so.6")
    except OSError:      # not glibc: its allocator has its own policy
        return
    libc.mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD)


def new_lammps(variables=None, log=None, screen=True, comm=None):
    """A lammps object with the bondgran styles registered.

    ``comm`` is an mpi4py communicator when running under mpirun; None runs on MPI_COMM_WORLD
    (serially when started without mpirun).
    """
    _require_build()
    fix_mmap_threshold()
    try:
        from lammps import lammps
    except ImportError as exc:
        raise EngineMissing(
            f"the lammps Python module is not importable from {sys.executable}; "
            "use /usr/bin/python3 (Debian's python3-lammps)") from exc
    library = ctypes.CDLL(str(LIBRARY))
    quiet = None if screen else _quiet_screen(comm.Get_rank() if comm else 0)
    lmp = lammps(cmdargs=lammps_args(variables, log, quiet), comm=comm)
    library.bondgran_register(ctypes.c_void_p(lmp.lmp.value))
    return lmp


_QUIET_SCREEN = []
# prints LAMMPS's error lines, each with the "Last command" line that follows it
ERROR_FILTER = ["sed", "-nu", "/ERROR/{p;n;/^Last command:/p}"]
# where the filter prints them: stderr (the tests set the stderr their session started with,
# which pytest's output capture does not hide when LAMMPS ends the process)
ERRORS_FD = 2


def _quiet_screen(rank):
    """The -screen argument without screen output (--quiet). On rank 0 the screen is a pipe to
    a filter process that prints only the ERROR lines to stderr: Debian's LAMMPS has no C++
    exceptions, and an error ends the process inside the library (exit, or MPI_Abort for
    error->one), past any handling of the Python driver; the filter reads to the end of the pipe
    whichever way the process ends. Ranks above 0 keep stdout, to which LAMMPS writes only
    their own errors and warnings (with a -screen argument they would have no screen at all)."""
    if rank > 0:
        return None
    if not _QUIET_SCREEN:
        read, write = os.pipe()
        subprocess.Popen(ERROR_FILTER, stdin=read, stdout=ERRORS_FD,
                         start_new_session=True)    # outlives a process group killed by mpirun
        os.close(read)
        _QUIET_SCREEN.append(f"/proc/self/fd/{write}")
    return _QUIET_SCREEN[0]


def run_in_process(script, variables=None, log=None, screen=True, comm=None):
    """Runs an input script in this process; returns the lammps object, still open, so that
    the caller can read the final state (and close it)."""
    _check_declared(script, variables)
    lmp = new_lammps(variables, log, screen, comm)
    lmp.file(str(script))
    return lmp


def run_subprocess(script, variables=None, nprocs=1, log=None, cwd=None, check=True,
                   timeout=None, peak_memory=False):
    """Runs an input script with lmp_bondgran (under mpirun if nprocs > 1; each rank under
    /usr/bin/time if peak_memory, see peak_memory_mb).

    Returns the CompletedProcess; with check=True a failed run raises RuntimeError carrying
    LAMMPS's own error message. One rank runs without mpirun (an MPI singleton): the same
    program, but an error exit takes 0.3 s instead of mpirun's 2 s clean-up.
    """
    return run_subprocesses(script, variables, 1, nprocs, log, cwd, check, timeout,
                            peak_memory)[0]


def run_subprocesses(script, variables=None, copies=1, nprocs=1, log=None, cwd=None,
                     check=True, timeout=None, peak_memory=False):
    """run_subprocess for `copies` independent runs of the same command started at once
    (the benchmarks measure how much runs on the machine's cores slow each other); a list of
    CompletedProcess, one per run. timeout (s) bounds them all together; on a timeout or an
    interrupt every run is killed with all its processes (mpirun's ranks, /usr/bin/time's
    child) and subprocess.TimeoutExpired or the interrupt is raised."""
    if log and copies > 1:
        raise ValueError("run_subprocesses: copies run at once cannot share one log file")
    _require_build()
    _check_declared(script, variables)
    cmd = mpirun_prefix(nprocs) if nprocs > 1 else []
    if peak_memory:
        cmd += ["/usr/bin/time", "-f", f"{MAXRSS} %M"]
    cmd += [str(LAUNCHER), "-in", str(script)] + lammps_args(variables, log)
    deadline = None if timeout is None else time.monotonic() + timeout
    done = []
    # the output goes to files, which never fill up as a pipe does while another run is read;
    # each run is a process group of its own, so that a kill reaches all its processes
    with contextlib.ExitStack() as files:
        outputs = [(files.enter_context(tempfile.TemporaryFile("w+")),
                    files.enter_context(tempfile.TemporaryFile("w+"))) for _ in range(copies)]
        procs = [subprocess.Popen(cmd, cwd=cwd, env=subprocess_env(), stdout=out, stderr=err,
                                  text=True, start_new_session=True) for out, err in outputs]
        try:
            for proc in procs:
                proc.wait(timeout=None if deadline is None
                          else max(0.0, deadline - time.monotonic()))
        finally:
            for proc in procs:
                if proc.poll() is None:
                    with contextlib.suppress(ProcessLookupError):    # it ended meanwhile
                        os.killpg(proc.pid, signal.SIGKILL)
                    proc.wait()
        for proc, (out, err) in zip(procs, outputs):
            out.seek(0)
            err.seek(0)
            done.append(subprocess.CompletedProcess(cmd, proc.returncode, out.read(), err.read()))
    for proc in done:
        if check and proc.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}):\n"
                               f"{error_message(proc.stdout + proc.stderr)}")
    return done


def peak_memory_mb(proc):
    """Peak resident memory of each rank [MB] of a run_subprocess(..., peak_memory=True)."""
    return [int(kb) / 1024 for kb in re.findall(rf"{MAXRSS} (\d+)", proc.stderr)]


def subprocess_env():
    """The environment for a child mpirun or launcher: without the variables OpenMPI puts into a
    process that has initialised MPI (e.g. as a singleton through the lammps module), with
    which a child mpirun exits silently with status 1."""
    keep = ("OMPI_ALLOW_RUN_AS_ROOT", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM")
    env = {k: v for k, v in os.environ.items()
           if k in keep or not k.startswith(("OMPI_", "PMIX_", "OPAL_", "ORTE_"))}
    env["OMP_NUM_THREADS"] = "1"
    return env


def mpirun_prefix(nprocs):
    """mpirun -np N, with the root flags OpenMPI wants when running as root."""
    mpirun = shutil.which("mpirun")
    if mpirun is None:
        raise EngineMissing("mpirun not found: install openmpi-bin (scripts/setup.sh)")
    cmd = [mpirun]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd + ["--oversubscribe", "-np", str(nprocs)]


def relaunch_under_mpirun(nprocs):
    """Re-runs this very command line (python3 -m bondgran ..., without --np) under mpirun -np
    N, replacing this process: what --np N does."""
    argv, skip = [], False
    for arg in sys.argv[1:]:
        if skip:
            skip = False
        elif arg == "--np":
            skip = True
        elif not arg.startswith("--np="):
            argv.append(arg)
    command = mpirun_prefix(nprocs) + [sys.executable, "-m", "bondgran"] + argv
    env = dict(subprocess_env(), PYTHONPATH=os.pathsep.join(filter(None, [
        str(Path(__file__).resolve().parents[1]), os.environ.get("PYTHONPATH")])))
    if sys.stdout.isatty():     # mpirun pipes rank 0's output to this terminal
        env[ON_TERMINAL] = "1"
    os.execvpe(command[0], command, env)


def error_message(output):
    """The ERROR lines LAMMPS printed, or the output's tail if there are none."""
    lines = [line for line in output.splitlines() if "ERROR" in line]
    return "\n".join(lines) if lines else "\n".join(output.splitlines()[-15:])


# set by relaunch_under_mpirun for ranks whose output mpirun passes on to a terminal
ON_TERMINAL = "BONDGRAN_ON_TERMINAL"


def on_terminal():
    """Whether this process's output reaches a terminal (directly, or through mpirun)."""
    return sys.stdout.isatty() or os.environ.get(ON_TERMINAL) == "1"


def world_rank():
    """This process's rank in MPI_COMM_WORLD (0 without mpi4py)."""
    try:
        from mpi4py import MPI
    except ImportError:
        return 0
    return MPI.COMM_WORLD.Get_rank()


class Runner:
    """In-process LAMMPS runs on all ranks of one communicator, reporting on its rank 0:
    serially, or under ``mpirun -np N /usr/bin/python3 -m bondgran ...`` (mpi4py), where rank 0
    alone writes JSON, CSV and figures. ``comm``: an mpi4py communicator, default
    MPI.COMM_WORLD (an ensemble gives each of its groups of ranks its own: pipeline.ensemble)."""

    def __init__(self, screen=True, comm=None):
        if comm is None:
            try:
                from mpi4py import MPI
                comm = MPI.COMM_WORLD
            except ImportError:      # serial use without mpi4py
                pass
        self.comm = comm
        self.rank = self.comm.Get_rank() if self.comm else 0
        self.size = self.comm.Get_size() if self.comm else 1
        self.screen = screen
        self.progress = True
        self.show_live = screen     # an ensemble's runners keep LAMMPS quiet yet show the line
        self.t0 = time.perf_counter()

    @property
    def root(self):
        return self.rank == 0

    @property
    def live(self):
        """Whether this runner shows updating progress lines: not --quiet (show_live), world
        rank 0 (an ensemble's other groups stay silent), a terminal."""
        return self.show_live and world_rank() == 0 and on_terminal()

    def quiet(self):
        """This runner without progress lines: for stages run many times over, whose caller
        reports one line per run instead."""
        other = copy.copy(self)
        other.progress = False
        return other

    def say(self, message):
        if self.root and self.progress:
            # at a terminal, over a progress line (labtests.progress) another rank may be showing
            clear = "\r\033[K" if on_terminal() else ""
            print(f"{clear}[bondgran {time.perf_counter() - self.t0:7.1f} s] {message}",
                  flush=True)

    def barrier(self):
        if self.comm:
            self.comm.Barrier()

    def lammps(self):
        """An empty lammps object on this communicator, for commands sent from Python."""
        return new_lammps(screen=self.screen, comm=self.comm)

    def script(self, name, variables, log):
        """Runs inputs/<name> with -var values; returns (lammps object still open, wall time)."""
        start = time.perf_counter()
        lmp = run_in_process(INPUTS / name, variables, log, self.screen, self.comm)
        return lmp, time.perf_counter() - start
