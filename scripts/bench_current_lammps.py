"""The project's styles against a current LAMMPS's own, in that same build: inputs/bench.in on a
bonded pack (a frozen pack, lists rebuilt every 10 steps) with -var styles bondgran (the plugin),
builtin (pair gran/hooke + bond harmonic), bpm (bond bpm/spring + pair bpm/spring) and bpmgran
(bond bpm/spring + pair gran/hooke/history) for the simplest model, parallel (the second model:
bond bondgran/parallel + pair bondgran/friction) and bpmrot (bond bpm/rotational + pair granular
hooke with linear_history friction, on the same pack written in atom_style bpm/sphere), on 1
and 2 ranks, the variants interleaved repeat by repeat; prints each variant's loop time per
atom-step (min, median) and the project's time over each other's (min over min, median of the
repeat-by-repeat ratios): bondgran over the first three, parallel over bpmrot.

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
VARIANTS = ("bondgran", "builtin", "bpm", "bpmgran", "parallel", "bpmrot")
# each comparison: ours, theirs
PAIRS = (("bondgran", "builtin"), ("bondgran", "bpm"), ("bondgran", "bpmgran"),
         ("parallel", "bpmrot"))


def bpm_sphere_copy(data, out):
    """The bonded data file `data` (atom_style hybrid sphere bond) in atom_style bpm/sphere
    (Atoms: id molecule type diameter density x y z), without the sections that style's
    read_data does not take (the reference positions, the orientations, coefficients)."""
    lines, section = [], None
    for line in open(data):
        text = line.split("#")[0].strip()
        if text and not (text[0].isdigit() or text[0] in "+-."):
            section = text
            if section in ("Bond Reference Positions", "Bond Orientations", "Pair Coeffs",
                           "Bond Coeffs", "Masses"):
                section = "left out"
                continue
            lines.append("Atoms # bpm/sphere\n" if section.startswith("Atoms") else line)
            continue
        if section == "left out":
            continue
        if section and section.startswith("Atoms") and text:
            i, t, x, y, z, d, rho, mol = text.split()[:8]
            lines.append(f"{i} {mol} {t} {d} {rho} {x} {y} {z}\n")
            continue
        lines.append(line)
    Path(out).write_text("".join(lines))
    return out


def loop_ns(lmp, plugins, data, styles, steps, ranks, bpm_data):
    """ns per atom-step of one run's loop."""
    command = [str(lmp), "-in", str(ROOT / "inputs" / "bench.in"), "-var", "data", str(data),
               "-var", "styles", styles, "-var", "steps", str(steps), "-var", "bpm_data",
               str(bpm_data), "-log", "none"]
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
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=VARIANTS)
    args = parser.parse_args()
    variants = args.variants
    bpm_data = bpm_sphere_copy(args.data, args.data.with_suffix(".bpm_sphere.data")) \
        if "bpmrot" in variants else "none"
    times = {(v, r): [] for r in (1, 2) for v in variants}
    for k in range(args.repeats):
        for ranks in (1, 2):
            for variant in variants:
                times[(variant, ranks)].append(loop_ns(args.lmp, args.plugins, args.data,
                                                       variant, args.steps, ranks, bpm_data))
        print(f"repeat {k + 1} of {args.repeats} done", flush=True)
    for ranks in (1, 2):
        for variant in variants:
            t = times[(variant, ranks)]
            print(f"{ranks} rank(s) {variant:9s}: {min(t):7.1f} / {statistics.median(t):7.1f} "
                  "ns per atom-step (min / median)")
        for mine, other in PAIRS:
            if mine not in variants or other not in variants:
                continue
            ours, theirs = times[(mine, ranks)], times[(other, ranks)]
            paired = statistics.median(a / b for a, b in zip(ours, theirs))
            print(f"{ranks} rank(s) {mine} / {other}: {min(ours) / min(theirs):.3f} / "
                  f"{paired:.3f} (min / paired median)")
    for variant in variants:
        one, two = times[(variant, 1)], times[(variant, 2)]
        # ns per atom-step of the wall clock: the speed-up is the ratio
        print(f"2-rank speed-up {variant}: "
              f"{statistics.median(a / b for a, b in zip(one, two)):.2f} (paired median)")


if __name__ == "__main__":
    main()
