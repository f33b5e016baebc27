"""The benchmark record: the Markdown tables of a bench result (bench.json), which
'./bondgran bench' writes into results/bench/bench.md and into its part of doc/performance.md."""

from pathlib import Path

from ..formats.files import write_text

# the configurations the tables name (bench.py runs them)
STANDARD = "bin, rebuild every 10 steps"
NEVER = "bin, rebuild when needed (never)"
RANK_CONFIGS = ("1 rank", "2 ranks", "half, 1 rank", "two halves at once")

# doc/performance.md: the part between these lines is the last bench run's, the rest the record
BEGIN = "<!-- bondgran bench: the tables of the last run, written by './bondgran bench' -->"
END = "<!-- bondgran bench: end of the tables -->"


def _min_median(value, digits=2):
    return f"{value['min']:.{digits}f} / {value['median']:.{digits}f}"


# how the pair-list builds alone are measured, for the texts of both parts that report them
LIST_BUILD_METHOD = ("repeat by repeat; bondgran's contact list in \"Pair\", rebuilding every "
                     "10 steps less never; LAMMPS's size-binned build (neighbor bin), the "
                     "built-ins' \"Neigh\" less bondgran's, which holds the same bond list and "
                     "no pair list")


def markdown(result):
    """The Markdown tables of a bench result."""
    lines = []
    for key in [k for k in result if k.startswith("styles_")]:
        label, part = key.split("_", 1)[1], result[key]
        runs = part["runs"]
        lines += [f"Styles, {label} spheres ({runs[f'bondgran/{STANDARD}']['steps']} steps; "
                  f"ns per atom-step, min / median of {part['repeats']}; ratio bondgran / "
                  "built-in paired repeat by repeat, min / median):", "",
                  "| neighbour lists | bondgran | built-in | ratio | bondgran Pair/Bond/Neigh/"
                  "Comm/Modify [s] | built-in Pair/Bond/Neigh/Comm/Modify [s] |",
                  "|---|---|---|---|---|---|"]
        for ns, ratio in part["ratio"].items():
            ours, theirs = runs[f"bondgran/{ns}"], runs[f"builtin/{ns}"]
            parts = lambda r: "/".join(f"{r['sections'][s]:.3f}" for s in
                                       ("Pair", "Bond", "Neigh", "Comm", "Modify"))
            speed = lambda r: f"{r['ns_per_atom_step_min']:.1f} / {r['ns_per_atom_step']:.1f}"
            lines.append(f"| {ns} | {speed(ours)} | {speed(theirs)} | {_min_median(ratio)} | "
                         f"{parts(ours)} | {parts(theirs)} |")
        det, sp = part["detection"], part["speedup_2_ranks"]
        of_minima = {styles: runs[f"{styles}/{STANDARD}"]["loop_s_min"] /
                     runs[f"{styles}/{STANDARD}, 2 ranks"]["loop_s_min"]
                     for styles in ("bondgran", "builtin")}
        lines += ["", f"2-rank speed-up ({STANDARD}; ratio of the minima, and paired min / "
                      f"median): bondgran {of_minima['bondgran']:.2f} "
                      f"({_min_median(sp['bondgran'])}), built-in {of_minima['builtin']:.2f} "
                      f"({_min_median(sp['builtin'])}). "
                      "Contact detection (loop time rebuilding every 10 steps less never, "
                      f"medians): bondgran {det['bondgran']['seconds']:.3f} s = "
                      f"{100 * det['bondgran']['share']:.0f} % of its step, built-in "
                      f"{det['builtin']['seconds']:.3f} s = {100 * det['builtin']['share']:.0f}"
                      f" %; {det['cheaper']:.1f}x cheaper."]
        if "list_build" in part:
            lb = part["list_build"]
            lines += [f"The pair-list builds alone ({LIST_BUILD_METHOD}; medians): bondgran "
                      f"{1e3 * lb['bondgran_s']:.1f} ms a build ({100 * lb['share']:.0f} % of "
                      f"its step), LAMMPS {1e3 * lb['lammps_s']:.1f} ms, "
                      f"{_min_median(lb['cheaper'], 1)}x cheaper (min / median); bondgran's "
                      f"\"Neigh\" is {100 * lb['neigh_share']:.0f} % of its step."]
        lines.append("")
    if "builds" in result:
        lines += ["The pair-list builds alone, 1 rank, lists rebuilt every 10 steps "
                  f"({LIST_BUILD_METHOD}; ms a build, medians of {result['builds_repeats']}):",
                  "",
                  "| spheres | builds | bondgran | LAMMPS | cheaper, min / median | "
                  "bondgran's list, share of its step | bondgran's \"Neigh\", share |",
                  "|---|---|---|---|---|---|---|"]
        for label, lb in result["builds"].items():
            lines.append(f"| {result['builds_atoms'][label]} | {lb['builds']} | "
                         f"{1e3 * lb['bondgran_s']:.2f} | {1e3 * lb['lammps_s']:.2f} | "
                         f"{_min_median(lb['cheaper'], 1)} | {100 * lb['share']:.0f} % | "
                         f"{100 * lb['neigh_share']:.0f} % |")
        lines.append("")
    if "sizes" in result:
        sz = result["sizes"]
        lines += ["Sizes x ranks, bondgran styles, lists rebuilt every 10 steps (ns per "
                  f"atom-step, min / median of {sz['repeats']}; speed-up paired; peak resident "
                  "memory per rank):", "",
                  "| spheres | steps | 1 rank | 2 ranks | speed-up, ratio of the minima | "
                  "speed-up, paired min / median | MB/rank, 1 rank | MB/rank, 2 ranks |",
                  "|---|---|---|---|---|---|---|---|"]
        for label, n in sz["atoms"].items():
            one, two = sz["runs"][f"{label}/np1"], sz["runs"][f"{label}/np2"]
            speed = lambda r: f"{r['ns_per_atom_step_min']:.1f} / {r['ns_per_atom_step']:.1f}"
            lines.append(f"| {n} | {one['steps']} | {speed(one)} | {speed(two)} | "
                         f"{one['loop_s_min'] / two['loop_s_min']:.2f} | "
                         f"{_min_median(sz['speedup_2_ranks'][label])} | "
                         f"{one['maxrss_mb_max']:.0f} | {two['maxrss_mb_max']:.0f} |")
        lines.append("")
    if "ranks" in result:
        rk = result["ranks"]
        lines += [f"Where the 2-rank time goes, {rk['atoms']} spheres ({rk['copies']} copies; "
                  f"{STANDARD}; loop time [s], min / median of {rk['repeats']}; ratios paired "
                  "repeat by repeat, min / median). The half: half the copies, alone on 1 "
                  "rank, and twice at once as two independent 1-rank runs (the slower counts):",
                  "", "| styles | 1 rank | 2 ranks | half, 1 rank | two halves at once | "
                  "2-rank speed-up | ceiling: 1 rank / two halves at once | decomposition: "
                  "2 ranks / two halves at once | cores: two halves at once / one alone | "
                  "halving: 1 rank / half | 2 ranks, Comm [s] |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for styles, row in rk.items():
            if styles not in ("bondgran", "builtin"):
                continue
            loop = lambda name: (f"{row['runs'][name]['loop_s_min']:.3f} / "
                                 f"{row['runs'][name]['loop_s']:.3f}")
            lines.append(f"| {styles} | " + " | ".join(loop(n) for n in RANK_CONFIGS) + " | "
                         + " | ".join(_min_median(row[k]) for k in
                                      ("speedup", "ceiling", "decomposition", "cores",
                                       "halving"))
                         + f" | {row['runs']['2 ranks']['sections']['Comm']:.3f} |")
        lines.append("")
    if "endtoend" in result:
        lines += ["End to end, `bondgran run --scenes crush` (pack, bond, crush scene of "
                  "1200 steps, analyses and figures; seconds, min / median; peak resident "
                  "memory of the largest rank, whole process):", "",
                  "| spheres | ranks | runs | pack | bond | crush | analyses | total | "
                  "speed-up of the total, paired | MB/rank | bytes/sphere | bonds | "
                  "intact at end |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for row in sorted(result["endtoend"].values(),
                          key=lambda r: (r["spheres"], r["ranks"])):
            t = lambda k: _min_median(row[k], 1)
            lines.append(f"| {row['spheres']} | {row['ranks']} | {row['repeats']} | "
                         f"{t('pack_s')} | {t('bond_s')} | {t('crush_s')} | {t('analyses_s')} | "
                         f"{t('total_s')} | "
                         f"{_min_median(row['speedup_total']) if 'speedup_total' in row else ''}"
                         f" | {row['maxrss_mb']:.0f} | "
                         f"{row['bytes_per_sphere']:.0f} | {row['bonds']} | "
                         f"{row['bonds_final']} |")
        lines.append("")
    if "crush" in result:
        lines += crush_tables(result["crush"])
    if "ucs" in result:
        lines += ucs_table(result["ucs"])
    if "outputs" in result:
        lines += ["Cost of the optional outputs, crush scene, 1 rank (loop time, min / median; "
                  "relative to all outputs, paired):", "",
                  "| outputs | loop [s] | relative |", "|---|---|---|"]
        for name, row in result["outputs"].items():
            lines.append(f"| {name} | {row['loop_s_min']:.3f} / {row['loop_s']:.3f} | "
                         f"{_min_median(row['relative'], 3)} |")
        lines.append("")
    return "\n".join(lines) + "\n"


def crush_tables(crush):
    """The crush part's two tables: end to end, and the loop against the frozen step."""
    entries = sorted(crush.values(), key=lambda e: e["rows"]["np1"]["spheres"])
    strain = 100 * entries[0]["strain"]
    lines = ["The crush end to end, `bondgran run --scenes crush` on the size-scaled schedule "
             f"(platens at a L0/L for steps L/L0: every size to the nominal strain {strain:.0f} "
             "%, at the same platen speed per side; pack, bond, crush, analyses and figures; "
             "seconds, min / median; peak resident memory of the largest rank, whole process; "
             "2-rank speed-up of the total, paired):", "",
             "| spheres | ranks | runs | steps | pack | bond | crush | analyses | total | "
             "speed-up | MB/rank | bytes/sphere | bonds | broken |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for entry in entries:
        for key in ("np1", "np2"):
            row = entry["rows"][key]
            t = lambda k: _min_median(row[k], 1)
            speedup = _min_median(entry["loop"]["speedup_total"]) if key == "np2" else ""
            lines.append(f"| {row['spheres']} | {row['ranks']} | {row['repeats']} | "
                         f"{row['steps']} | {t('pack_s')} | {t('bond_s')} | {t('crush_s')} | "
                         f"{t('analyses_s')} | {t('total_s')} | {speedup} | "
                         f"{row['maxrss_mb']:.0f} | {row['bytes_per_sphere']:.0f} | "
                         f"{row['bonds']} | {row['bonds_broken']} |")
    lines += ["", "The crush loop with its default outputs against the frozen step "
                  "(`inputs/bench.in` on the same bonded pack right after each 1-rank crush, "
                  "lists rebuilt every 10 steps; ns per atom-step, min / median; ratios and "
                  "speed-ups paired repeat by repeat, min / median):", "",
              "| spheres | crush, 1 rank | frozen, 1 rank | crush / frozen | crush, 2 ranks | "
              "2-rank speed-up: crush | frozen, ours | frozen, built-ins | "
              "crush Pair/Bond/Neigh/Output/Modify [s] |",
              "|---|---|---|---|---|---|---|---|---|"]
    for entry in entries:
        one, two, loop = entry["rows"]["np1"], entry["rows"]["np2"], entry["loop"]
        ns = lambda v: _min_median(v, 1)
        parts = "/".join(f"{one['crush_sections'].get(s, 0.0):.2f}"
                         for s in ("Pair", "Bond", "Neigh", "Output", "Modify"))
        lines.append(f"| {one['spheres']} | {ns(one['crush_ns'])} | "
                     f"{ns(loop['frozen_ns']['bondgran/np1'])} | "
                     f"{_min_median(loop['crush_over_frozen'])} | {ns(two['crush_ns'])} | "
                     f"{_min_median(loop['speedup_crush'])} | "
                     f"{_min_median(loop['speedup_frozen_bondgran'])} | "
                     f"{_min_median(loop['speedup_frozen_builtin'])} | {parts} |")
    return lines + [""]


def ucs_table(ucs):
    """The ucs part: one uniaxial test end to end per size; a test stopped at --ucs-max-steps
    times its first steps, and its row projects the whole test at that cost per step over the
    steps of the largest whole test measured (marked as projected)."""
    rows = sorted(ucs.values(), key=lambda r: (r["spheres"], r["ranks"]))
    whole = [r for r in rows if not r["max_steps"] or r["steps"] < r["max_steps"]]
    lines = ["One uniaxial test end to end (`bondgran pack`, then `bondgran ucs --pack`: its "
             "bonds, the test at the reference strain rate with local damping, its report; "
             "seconds; peak resident memory of the largest rank, whole process). E, ν and UCS "
             "are the one pack's, a check that the test ran through, not properties: those "
             "come with their 95 % intervals from `bondgran ucs` on an ensemble "
             "(doc/ucs.md):", "",
             "| spheres | ranks | steps | pack | bonds, report | test | total | test ns/atom-step"
             " | MB/rank | bytes/sphere | E [Pa] | ν | UCS [Pa] | quasi-static, past the peak |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        head = (f"| {r['spheres']} | {r['ranks']} | "
                f"{r['steps'] if r in whole else 'first %d' % r['steps']} | {r['pack_s']:.0f} | "
                f"{r['bond_and_report_s']:.0f} | {r['test_s']:.0f} | ")
        tail = (f" | {r['loop_ns']:.1f} | {r['maxrss_mb']:.0f} | {r['bytes_per_sphere']:.0f} | ")
        if r in whole:
            lines.append(head + f"{r['total_s']:.0f}" + tail +
                         f"{r['youngs_modulus_tangent_pa']:.3f} | "
                         f"{r['poisson_ratio_tangent']:.3f} | {r['ucs_pa']:.3f} | "
                         f"{'yes' if r['quasi_static'] else 'no'}, "
                         f"{'yes' if r['peak_is_real'] else 'no'} |")
            continue
        steps = max(w["steps"] for w in whole) if whole else None
        total = (f"**{r['total_s'] + r['test_s'] * (steps / r['steps'] - 1):.0f} projected** "
                 f"(the test at {steps} steps)" if steps else f"{r['total_s']:.0f} (stopped)")
        lines.append(head + total + tail + "stopped | | | |")
    return lines + [""]


def update_record(path, tables, when):
    """Puts `tables` (markdown()) between BEGIN and END in the record at `path` (made with just
    them if missing), headed by `when` (the run's date, commit, machine); the rest of the file
    is left as it is."""
    path = Path(path)
    block = f"{BEGIN}\n\n{when}\n\n{tables.rstrip()}\n\n{END}"
    text = path.read_text() if path.exists() else ""
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        text = head + block + rest.split(END, 1)[1]
    else:
        text = (text.rstrip() + "\n\n" if text else "# Performance\n\n") + block + "\n"
    write_text(path, text)
