"""The analyses of a compress run as MDAnalysis analyses (AnalysisBase: _prepare, _single_frame
per frame, _conclude; .run() fills .results): stress-strain, fragments, break map. They compute
numbers only; studies.reference writes their CSV and JSON, figures.runs draws them.

Each takes a pipeline.runfolder.RunFolder, analysed as RunFolder.universe() with the run's own
tables, or an MDAnalysis Universe whose frames carry ts.data["step"] (universe.load(data, dump)
or RunFolder.universe()) with what a Universe lacks given explicitly (the break log, the steps
table):

    from bondgran.pipeline.runfolder import RunFolder
    from bondgran.analyses.frames import Fragments
    fragments = Fragments(RunFolder("results/reference/crush")).run()
    fragments.results.largest        # largest fragment at each frame

(Its own module because importing MDAnalysis takes 0.4 s, which the command line only pays for
the commands that use it.)
"""

from collections import Counter

import numpy as np

from ..formats import datafile
from ..errors import AnalysisError
from .tables import first_break, fragment_labels
from ..formats.universe import mdanalysis

mdanalysis()        # before MDAnalysis's own import of xdrlib can print its warning
from MDAnalysis import Universe                      # noqa: E402
from MDAnalysis.analysis.base import AnalysisBase   # noqa: E402


class RunAnalysis(AnalysisBase):
    """An AnalysisBase over the frames of `source`, a RunFolder or a Universe."""

    def __init__(self, source, verbose=False):
        self.source_run = None if isinstance(source, Universe) else source
        self.universe = source.universe(bonds=False) if self.source_run else source
        super().__init__(self.universe.trajectory, verbose=verbose)

    def _from_run(self, value, name, read):
        """value if given, else read(the RunFolder); analysing a Universe, it must be given."""
        if value is not None:
            return value
        if self.source_run is None:
            raise AnalysisError(f"{type(self).__name__} of a Universe needs {name}")
        return read(self.source_run)

    def _step(self):
        return int(self._ts.data["step"])

    def _atom_index(self, ids):
        """Indices into the Universe's atoms of atom IDs (any shape)."""
        atom_ids = self.universe.atoms.ids
        order = np.argsort(atom_ids)
        return order[np.searchsorted(atom_ids, ids, sorter=order)]


class StressStrain(RunAnalysis):
    """Nominal axial stress (mean platen force / initial cross-section of the pack) against
    nominal strain (platen gap change / initial gap) from the steps table, with the apparent
    Young's modulus of a least-squares line over its linear part, and both at each frame.

    table: the steps table (RunFolder(folder).steps; columns step, bonds, F_top, F_bottom, z_top,
    z_bottom); area: the cross-section [m^2], for a RunFolder that of the pack before the run
    (run.json), for a Universe by default the x-y extent of the spheres (positions and radii)
    at the first frame analysed. fit = (strain_lo, strain_hi) of the modulus fit; default:
    where the stress lies between 10 % and 40 % of the peak, before the peak (above the
    platens' seating at the start, below the onset of breaking).

    results: area_m2, height_m, strain, stress, bonds_fraction (per step), fit_strain_range,
    fit_points, youngs_modulus_pa, fit_intercept_pa, peak_stress_pa, strain_at_peak,
    peak_is_last_step, stress_at_first_break_pa, strain_at_first_break; frame_steps,
    frame_strain, frame_stress (at each frame).
    """

    def __init__(self, source, table=None, area=None, fit=None, verbose=False):
        super().__init__(source, verbose)
        self._table = self._from_run(table, "table= (the steps table)", lambda run: run.steps)
        if area is None and self.source_run is not None:
            lo, hi = self.source_run.info["pack_lo"], self.source_run.info["pack_hi"]
            area = (hi[0] - lo[0]) * (hi[1] - lo[1])
        self._area = area
        self._fit = fit

    def _prepare(self):
        self.results.frame_steps = []

    def _single_frame(self):
        self.results.frame_steps.append(self._step())
        if self._area is None:
            atoms = self.universe.atoms
            if not hasattr(atoms, "radii"):
                raise AnalysisError("StressStrain of a Universe without radii needs area=")
            lo = (atoms.positions - atoms.radii[:, None]).min(axis=0).astype(float)
            hi = (atoms.positions + atoms.radii[:, None]).max(axis=0).astype(float)
            self._area = (hi[0] - lo[0]) * (hi[1] - lo[1])

    def _conclude(self):
        table, area, fit = self._table, self._area, self._fit
        gap = table["z_top"] - table["z_bottom"]
        strain = (gap[0] - gap) / gap[0]
        stress = 0.5 * (table["F_top"] + table["F_bottom"]) / area
        ipeak = int(np.argmax(stress))
        if fit is None:
            before = np.arange(ipeak + 1)
            band = before[(stress[before] >= 0.1 * stress[ipeak]) &
                          (stress[before] <= 0.4 * stress[ipeak])]
            fit = (float(strain[band[0]]), float(strain[band[-1]])) if band.size > 1 else \
                (0.0, 0.0)
        use = (strain >= fit[0]) & (strain <= fit[1])
        if use.sum() < 2:
            raise AnalysisError(f"the fit range of strain {fit[0]:.4g} to {fit[1]:.4g} holds "
                                f"{int(use.sum())} points; the run's strain goes from 0 to "
                                f"{strain.max():.4g} (use --fit LO HI inside it)")
        modulus, intercept = np.polyfit(strain[use], stress[use], 1)
        _, index = first_break(table)
        rows = np.searchsorted(table["step"], self.results.frame_steps)
        self.results.update({
            "area_m2": float(area), "height_m": float(gap[0]),
            "strain": strain, "stress": stress,
            "bonds_fraction": table["bonds"] / table["bonds"][0],
            "fit_strain_range": [float(fit[0]), float(fit[1])], "fit_points": int(use.sum()),
            "youngs_modulus_pa": float(modulus), "fit_intercept_pa": float(intercept),
            "peak_stress_pa": float(stress[ipeak]), "strain_at_peak": float(strain[ipeak]),
            "peak_is_last_step": bool(ipeak == len(stress) - 1),
            "stress_at_first_break_pa": None if index is None else float(stress[index]),
            "strain_at_first_break": None if index is None else float(strain[index]),
            "frame_steps": np.array(self.results.frame_steps, dtype=int),
            "frame_strain": strain[rows], "frame_stress": stress[rows],
        })


class Fragments(RunAnalysis):
    """Fragments of the intact-bond graph (connected components; a sphere without intact bonds
    is a fragment of 1) at each frame and at `steps`. The intact bonds at a step are the
    Universe's bonds (for a RunFolder, those of the data file it started from) less the bonds the
    break log lists up to that step: bonds never reform.

    breaks: the break log (breaklog.read(breaks.txt)); steps: where results.curve is
    evaluated, default 101 steps from 0 to the last frame's step.

    results: steps, sizes (descending sizes at each frame), fragments, fragments_2_or_more,
    largest (at each frame), curve ({step: sizes}).
    """

    def __init__(self, source, breaks=None, steps=None, verbose=False):
        super().__init__(source, verbose)
        self._breaks = self._from_run(breaks, "breaks= (the break log)", lambda run: run.breaks)
        self._steps = steps

    def _prepare(self):
        natoms = len(self.universe.atoms)
        key = lambda pairs: np.minimum(pairs[:, 0], pairs[:, 1]) * (natoms + 1) + \
            np.maximum(pairs[:, 0], pairs[:, 1])
        # a RunFolder's Universe has no bonds (RunFolder.universe): they come from its data file
        self._initial = self._atom_index(
            datafile.read(self.source_run.data_file, ("Bonds",)).bonds) \
            if self.source_run else self.universe.bonds.indices.reshape(-1, 2)
        self._initial_keys = key(self._initial)
        broken = self._atom_index(_atoms(self._breaks))
        self._broken_keys = key(broken)
        self._broken_steps = self._breaks.column("step")
        # the bonds of the graph that break, each at its first break (latest first): adding
        # them back one by one rebuilds the graph of every earlier step
        known = np.isin(self._broken_keys, self._initial_keys)
        order = np.lexsort((self._broken_steps[known], self._broken_keys[known]))
        keys = self._broken_keys[known][order]
        first = np.ones(len(keys), dtype=bool)
        first[1:] = keys[1:] != keys[:-1]
        kept = np.nonzero(known)[0][order][first]
        latest_first = kept[np.argsort(-self._broken_steps[kept], kind="stable")]
        self._readded = broken[latest_first]
        self._readded_steps = self._broken_steps[latest_first]
        self.results.steps, self.results.sizes = [], []

    def _sizes_at_steps(self, steps):
        """{step: fragment sizes (descending)} for each of `steps`, from one component search,
        that of the graph at the latest of them: the graph at an earlier step is that graph
        plus the bonds broken after it (bonds never reform), added back latest first by a
        union-find over the fragments (one search, not one per step: 105 searches over 3 x 10^6
        bonds took 47 s at 10^6 spheres)."""
        steps = sorted({int(step) for step in steps}, reverse=True)
        gone = self._broken_keys[self._broken_steps <= steps[0]]
        intact = self._initial[~np.isin(self._initial_keys, gone)]
        labels = fragment_labels(intact, len(self.universe.atoms), first=0)
        size = np.bincount(labels)
        parent = np.arange(len(size))
        count = Counter(size.tolist())

        def root(f):
            while parent[f] != f:
                parent[f] = parent[parent[f]]
                f = parent[f]
            return f

        sizes, k = {}, 0
        for step in steps:
            while k < len(self._readded_steps) and self._readded_steps[k] > step:
                a, b = root(labels[self._readded[k, 0]]), root(labels[self._readded[k, 1]])
                if a != b:
                    for f in (a, b):
                        count[size[f]] -= 1
                    a, b = (a, b) if size[a] >= size[b] else (b, a)
                    parent[b] = a
                    size[a] += size[b]
                    count[size[a]] += 1
                k += 1
            present = sorted((s for s, n in count.items() if n > 0), reverse=True)
            sizes[step] = np.repeat(np.array(present, dtype=np.int64),
                                    [count[s] for s in present])
        return sizes

    def _single_frame(self):
        self.results.steps.append(self._step())

    def _conclude(self):
        r = self.results
        r.steps = np.array(r.steps, dtype=int)
        steps = self._steps
        if steps is None:
            steps = np.unique(np.linspace(0, r.steps[-1], 101).astype(int))
        at = self._sizes_at_steps([*r.steps, *steps])
        r.sizes = [at[int(step)] for step in r.steps]
        r.fragments = np.array([len(s) for s in r.sizes])
        r.fragments_2_or_more = np.array([int((s > 1).sum()) for s in r.sizes])
        r.largest = np.array([int(s[0]) for s in r.sizes])
        r.curve = {int(step): at[int(step)] for step in steps}


class BreakMap(RunAnalysis):
    """Where and when bonds broke: the break log (per broken bond: step, atom IDs, kind
    1 = tension / 2 = compression, bond midpoint x y z, stretch, energy), counted by kind
    overall, at every step and at each frame, and per sphere at each frame.

    breaks: the break log (breaklog.read(breaks.txt)).

    results: breaks, counts (breaks, tension, compression, first_step, last_step),
    cumulative ({step, tension, compression} at every step from 0 to the last frame's);
    steps, tension, compression (broken so far at each frame), per_sphere ((frames, atoms):
    bonds each sphere has lost so far).
    """

    def __init__(self, source, breaks=None, verbose=False):
        super().__init__(source, verbose)
        self._breaks = self._from_run(breaks, "breaks= (the break log)", lambda run: run.breaks)

    def _prepare(self):
        self._atoms = self._atom_index(_atoms(self._breaks))
        for name in ("steps", "tension", "compression", "per_sphere"):
            self.results[name] = []

    def _single_frame(self):
        step = self._step()
        log = self._breaks
        so_far = log.column("step") <= step
        kinds = log.column("kind")[so_far]
        self.results.steps.append(step)
        for kind in ("tension", "compression"):
            self.results[kind].append(int((kinds == log.kinds[kind]).sum()))
        self.results.per_sphere.append(np.bincount(self._atoms[so_far].ravel(),
                                                   minlength=len(self.universe.atoms)))

    def _conclude(self):
        r, breaks = self.results, self._breaks
        for name in ("steps", "tension", "compression", "per_sphere"):
            r[name] = np.array(r[name], dtype=int)
        r.breaks = breaks
        step = breaks.column("step")
        r.counts = {"breaks": int(len(breaks)),
                    **{kind: len(breaks.of_kind(kind)) for kind in ("tension", "compression")},
                    "first_step": int(step[0]) if len(breaks) else None,
                    "last_step": int(step[-1]) if len(breaks) else None}
        steps = np.arange(int(r.steps[-1]) + 1)
        r.cumulative = {"step": steps} | {
            kind: np.searchsorted(np.sort(breaks.of_kind(kind).column("step")), steps,
                                  side="right")
            for kind in ("tension", "compression")}


def _atoms(log):
    """(n, 2) atom IDs of the breaks of a break log."""
    return np.column_stack([log.column("atom1"), log.column("atom2")]).astype(np.int64)
