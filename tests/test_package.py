"""The package's shape as users and maintainers depend on it: it installs and runs from a virtual
environment, importing it changes nothing, its import rules hold (the library never imports the
command line, no cycles, each subpackage imports only those below it, short import chains), the
input scripts run from any folder, and every family of tests has a test in the fast subset."""

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

from bondgran.engine import INPUTS, LAUNCHER, ROOT

PACKAGE = ROOT / "scripts" / "bondgran"
TESTS = Path(__file__).parent
# the floors of the package, from the bottom: a module imports only from its own floor and those
# below; "" is the root's modules but __main__ (errors, scene, engine, model: what every floor
# takes), __main__ the command line's entry
FLOORS = ("", "formats", "analyses", "pipeline", "labtests", "studies", "figures", "bench",
          "commands", "__main__")
# modules, __main__ included: __main__, a command, commands.common, pipeline.stages,
# formats.packs, formats.datafile, formats.files (main, a command, five library floors)
LONGEST_CHAIN = 7
# the families of tests, the word after test_ in a file's name: every subpackage, the root's
# modules, the C++ styles (through LAMMPS), the package's shape
FAMILIES = ("styles", "formats", "analyses", "pipeline", "labtests", "studies", "figures",
            "bench", "commands", "scene", "engine", "model", "package")


@pytest.mark.slow
def test_the_package_installs_into_a_venv_and_runs(tmp_path):
    """pip install -e . (no build isolation: offline) into a venv that sees Debian's packages
    gives the bondgran entry point and python -m bondgran, from any folder."""
    venv = tmp_path / "venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", str(venv)],
                   check=True)
    install = subprocess.run([str(venv / "bin" / "pip"), "install", "-q", "--no-build-isolation",
                              "-e", str(ROOT)], capture_output=True, text=True)
    assert install.returncode == 0, install.stdout + install.stderr
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "BONDGRAN_PROG")}
    entry = subprocess.run([str(venv / "bin" / "bondgran"), "params", "--set", "pack.N=12"],
                           capture_output=True, text=True, cwd=tmp_path, env=env)
    assert entry.returncode == 0, entry.stderr
    assert "N             = 12" in entry.stdout
    module = subprocess.run([str(venv / "bin" / "python"), "-m", "bondgran", "--help"],
                            capture_output=True, text=True, cwd=tmp_path, env=env)
    assert module.returncode == 0 and module.stdout.startswith("usage: bondgran"), module.stderr


def test_every_command_explains_itself():
    """'--help' of the command line and of each command (argparse formats help strings with %,
    a bare % in one breaks it)."""
    from bondgran.__main__ import build_parser
    parser = build_parser()
    commands = next(a for a in parser._actions if a.dest == "command").choices
    assert {"run", "ucs", "ucs-rates", "ensemble", "bench", "params"} <= set(commands)
    assert parser.format_help()
    for name, sub in commands.items():
        text = sub.format_help()
        # a description is printed as written: a doubled %% there shows as two
        assert text and "%%" not in text, name


def test_importing_the_package_has_no_side_effects():
    code = ("import os, sys; import bondgran; "
            "assert 'OMP_NUM_THREADS' not in os.environ, 'OMP_NUM_THREADS set'; "
            "assert 'numpy' not in sys.modules, 'numpy imported'")
    env = {k: v for k, v in os.environ.items() if k != "OMP_NUM_THREADS"}
    env["PYTHONPATH"] = str(ROOT / "scripts")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stderr


def import_graph():
    """{module: set of the package's modules it imports}, from the source (relative imports and
    `bondgran.` imports, anywhere in a file)."""
    graph = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        package = parts[:-1] if parts[-1] != "__init__" else parts[:-1]
        targets = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = list(package[:len(package) - node.level + 1])
                    prefix = base + (node.module.split(".") if node.module else [])
                elif node.module and node.module.startswith("bondgran"):
                    prefix = node.module.split(".")[1:]
                else:
                    continue
                for alias in node.names:
                    candidate = ".".join(prefix + [alias.name])
                    targets.add(candidate if (PACKAGE / (candidate.replace(".", "/") + ".py"))
                                .exists() else ".".join(prefix))
        graph[name] = {t for t in targets if t and t != name}
    return graph


def longest_chain(graph):
    memo = {}

    def depth(module, seen=()):
        if module in seen:
            raise AssertionError(f"import cycle through {' -> '.join(seen + (module,))}")
        if module not in memo:
            memo[module] = 1 + max((depth(t, seen + (module,)) for t in graph.get(module, ())
                                    if t in graph), default=0)
        return memo[module]

    return max(graph, key=depth), max(depth(m) for m in graph)


def floor(module):
    """The index in FLOORS of a module's subpackage ("" for the root's modules)."""
    if module == "__main__":
        return FLOORS.index("__main__")
    head = module.split(".")[0]
    return FLOORS.index(head if head in FLOORS else "")


def test_the_library_imports_downward_and_never_a_command():
    graph = import_graph()
    assert {"__main__", "commands.scenes", "pipeline.stages", "pipeline.runfolder",
            "studies.crush", "errors", "model"} <= set(graph)
    for module, targets in graph.items():
        if module.startswith("commands") or module == "__main__":
            continue
        assert not any(t.startswith("commands") or t == "__main__" for t in targets), \
            f"library module {module} imports the command line: {sorted(targets)}"
    top, length = longest_chain(graph)         # raises on a cycle
    assert length <= LONGEST_CHAIN, f"{top} heads an import chain of {length} modules"


def test_each_subpackage_imports_only_those_below_it():
    graph = import_graph()
    assert {m.split(".")[0] for m in graph if "." in m} <= set(FLOORS), \
        "a subpackage that FLOORS does not place"
    upward = sorted(f"{module} -> {target}" for module, targets in graph.items()
                    for target in targets if floor(target) > floor(module))
    assert not upward, upward


def test_the_errors_and_the_result_files_stand_on_nothing():
    """errors.py and formats/files.py import nothing of the package: every module can take
    them."""
    graph = import_graph()
    assert graph["errors"] == set() and graph["formats.files"] == set()


def test_an_input_script_runs_from_any_folder(tmp_path):
    """As LAMMPS's examples do: no -var pointing at the repository."""
    proc = subprocess.run([str(LAUNCHER), "-in", str(INPUTS / "dimer.in"), "-var", "steps", "20",
                           "-var", "out", "dimer.dat", "-log", "none"], cwd=tmp_path,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert len((tmp_path / "dimer.dat").read_text().splitlines()) == 22
    assert Path(tmp_path).resolve() != ROOT


def fast_tests():
    """{family: the test functions -m "not slow" runs}: neither marked slow nor skipped by a
    decorator, in a module without a slow pytestmark."""
    fast = {}
    for path in sorted(TESTS.glob("test_*.py")):
        tree = ast.parse(path.read_text())
        module_slow = any(isinstance(node, ast.Assign) and "slow" in ast.unparse(node.value)
                          and any(getattr(t, "id", "") == "pytestmark" for t in node.targets)
                          for node in tree.body)
        for node in tree.body:
            if isinstance(node, ast.FunctionDef) and node.name.startswith("test_") and not \
                    module_slow and not any(word in ast.unparse(d) for d in node.decorator_list
                                            for word in ("mark.slow", "skip")):
                fast.setdefault(path.stem.split("_")[1], []).append(node.name)
    return fast


def test_every_family_has_a_test_in_the_fast_subset():
    subpackages = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists()}
    assert subpackages <= set(FAMILIES), f"a subpackage without a family: {subpackages}"
    fast = fast_tests()
    assert not set(FAMILIES) - set(fast), f"families without a fast test: " \
                                          f"{sorted(set(FAMILIES) - set(fast))}"
