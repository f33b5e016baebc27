"""The project's styles against a current LAMMPS's own, in that same build: inputs/bench.in on a
bonded pack (a frozen pack, lists rebuilt every 10 steps) with -var styles bondgran (the plugin),
builtin (pair gran/hooke + bond harmonic), bpm (bond bpm/spring + pair bpm/spring) and bpmgran
(bond bpm/spring + pair gran/hooke/history), on 1 and 2 ranks, the variants interleaved repeat by
repeat; prints each variant's loop time per atom-step (min, median) and the project's time over
each other's (min over min, median of the repeat-by-repeat ratios).

    /usr/bin/python3 scripts/bench_current_lammps.py LMP PLUGIN_DIR DATA [--repeats 6] [--steps 200]

e.g. LMP = .cache/lammps-20250204/build/lmp, PLUGIN_DIR = build-20250204, DATA = a bonded data
file ('./bondgran bench' writes 100k- and 1M-sphere ones: pack_5x3x2.data, pack_10x10x3.data)."""

import argparse
import os
import re
import statistics
import subprocess
from pathlib import Path

LOOP = re.compile(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")
ROOT = Path(__file__).resolve().parent.parent
VARIANTS = ("bondgran", "builtin", "bpm", "bpmgran")


def loop_ns(lmp, plugins, data, styles, steps, ranks):
    """ns per atom-step of one run's loop."""
    command = [str(lmp), "-in", str(ROOT / "inputs" / "bench.in"), "-var", "data", str(data),
               "-var", "styles", styles, "-var", "steps", str(steps), "-log", "none"]
    if ranks > 1:
        command = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + command
    env = dict(os.environ, LAMMPS_PLUGIN_PATH=str(plugins), OMP_NUM_THREADS="1")
    out = subprocess.run(command, env=env, capture_output=True, text=True, check=True).stdout
    loop, _, nsteps, atoms = LOOP.findall(out)[-1]
    return 1e9 * float(loop) / (int(nsteps) * int(atoms))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("lmp", type=Path)
    parser.add_argument("plugins", type=Path)
    parser.add_argument("data", type=Path)
    parser.add_argument("--repeats", type=int, default=6)
    parser.add_argument("--steps", type=int, default=200)
    args = parser.parse_args()
    times = {(v, r): [] for r in (1, 2) for v in VARIANTS}
    for k in range(args.repeats):
        for ranks in (1, 2):
            for variant in VARIANTS:
                times[(variant, ranks)].append(loop_ns(args.lmp, args.plugins, args.data,
                                                       variant, args.steps, ranks))
        print(f"repeat {k + 1} of {args.repeats} done", flush=True)
    for ranks in (1, 2):
        for variant in VARIANTS:
            t = times[(variant, ranks)]
            print(f"{ranks} rank(s) {variant:9s}: {min(t):7.1f} / {statistics.median(t):7.1f} "
                  "ns per atom-step (min / median)")
        for other in VARIANTS[1:]:
            ours, theirs = times[("bondgran", ranks)], times[(other, ranks)]
            paired = statistics.median(a / b for a, b in zip(ours, theirs))
            print(f"{ranks} rank(s) bondgran / {other}: {min(ours) / min(theirs):.3f} / "
                  f"{paired:.3f} (min / paired median)")
    for variant in VARIANTS:
        one, two = times[(variant, 1)], times[(variant, 2)]
        # ns per atom-step of the wall clock: the speed-up is the ratio
        print(f"2-rank speed-up {variant}: "
              f"{statistics.median(a / b for a, b in zip(one, two)):.2f} (paired median)")


if __name__ == "__main__":
    main()
