"""Statistics over an ensemble of packs: the pack-to-pack mean, standard deviation and
t-distribution 95 % intervals of an observable, curves on a common strain grid with their bands,
and variants of a test compared pack by pack in units of the pack-to-pack scatter."""

import math

import numpy as np

LEVEL = 0.95
GRID_POINTS = 201
GATE_SIGMA = 0.1     # a variant matches the reference if every observable is this close (in std)


def statistics(values, level=LEVEL):
    """Pack-to-pack statistics of one observable (None values, e.g. no break, are left out):
    n, mean, std (ddof 1), sem, the t-distribution interval of the mean (ci) and the
    prediction interval of one more pack (pi: mean +- t std sqrt(1 + 1/n)), at `level`."""
    from scipy import stats
    v = np.array([x for x in values if x is not None], dtype=float)
    n = len(v)
    out = {"n": n, "mean": float(v.mean()) if n else None, "std": None, "sem": None,
           "ci": None, "pi": None, "level": level}
    if n >= 2:
        std = float(v.std(ddof=1))
        t = float(stats.t.ppf(0.5 + level / 2, n - 1))
        half, predict = t * std / math.sqrt(n), t * std * math.sqrt(1 + 1 / n)
        out.update(std=std, sem=std / math.sqrt(n), t=t,
                   ci=[out["mean"] - half, out["mean"] + half],
                   pi=[out["mean"] - predict, out["mean"] + predict])
    return out


def strain_grid(observations, points=GRID_POINTS):
    """0 to the smallest final strain of the members: every member has a value everywhere."""
    top = min(float(o["curves"]["strain"][-1]) for o in observations)
    return np.linspace(0.0, top, points)


def curve_names(observation):
    """The curves of an observation: every key of its "curves" but the strain axes ("strain",
    and "<name>_strain" for a curve sampled at strains of its own)."""
    return [name for name in observation["curves"]
            if name != "strain" and not name.endswith("_strain")]


def curve_bands(observations, grid, level=LEVEL):
    """Each curve of the members (observations: dicts with "values" {name: number or None} and
    "curves" {"strain": x, name: y, ...}) interpolated onto `grid`: mean, std and the interval
    of the mean at each strain."""
    from scipy import stats
    n = len(observations)
    t = float(stats.t.ppf(0.5 + level / 2, n - 1)) if n >= 2 else math.nan
    bands = {}
    for name in curve_names(observations[0]):
        own = f"{name}_strain"
        x = own if own in observations[0]["curves"] else "strain"
        rows = np.array([np.interp(grid, o["curves"][x], o["curves"][name])
                         for o in observations])
        mean = rows.mean(axis=0)
        std = rows.std(axis=0, ddof=1) if n >= 2 else np.zeros_like(mean)
        half = t * std / math.sqrt(n)
        bands[name] = {"mean": mean, "std": std, "ci_lo": mean - half, "ci_hi": mean + half,
                       "members": rows}
    return bands


def summarise(observations, level=LEVEL):
    """statistics of every observable and the curve bands of a list of observations."""
    grid = strain_grid(observations)
    return {"statistics": {name: statistics([o["values"][name] for o in observations], level)
                           for name in observations[0]["values"]},
            "strain": grid, "curves": curve_bands(observations, grid, level)}


def compare(results, reference, gate):
    """Each variant's ensemble means against the reference variant's, pack by pack: for every
    observable the mean difference in units of the reference's pack-to-pack standard
    deviation (error_sigma), its standard error (the scatter of the paired differences / sqrt
    n, in sigma) and whether |error_sigma| < GATE_SIGMA for every observable named in `gate`;
    for every curve the rms over the strain grid of the mean difference over the rms of the
    reference std (curve_change_sigma)."""
    ref = results[reference]
    names = list(ref[0]["values"])
    ref_stats = {name: statistics([o["values"][name] for o in ref]) for name in names}
    grid = strain_grid([o for obs in results.values() for o in obs])
    ref_bands = curve_bands(ref, grid)
    rows = {}
    for label, obs in results.items():
        row = {"observables": {}, "curves": {}}
        for name in names:
            pairs = [(o["values"][name], r["values"][name]) for o, r in zip(obs, ref)
                     if o["values"][name] is not None and r["values"][name] is not None]
            sigma = ref_stats[name]["std"]
            mean = statistics([o["values"][name] for o in obs])["mean"]
            entry = {"mean": mean, "reference_mean": ref_stats[name]["mean"],
                     "sigma": sigma, "error_sigma": None, "error_se_sigma": None}
            diff = np.array([a - b for a, b in pairs])
            if pairs and sigma:
                entry["error_sigma"] = float(diff.mean() / sigma)
                if len(diff) >= 2:
                    entry["error_se_sigma"] = float(diff.std(ddof=1) / math.sqrt(len(diff))
                                                    / sigma)
            elif pairs and sigma == 0:      # every pack gives the same value, e.g. 1 fragment
                entry["error_sigma"] = 0.0 if not diff.any() else math.inf
            row["observables"][name] = entry
        bands = curve_bands(obs, grid)
        for name in bands:
            scale = float(np.sqrt(np.mean(ref_bands[name]["std"] ** 2)))
            change = float(np.sqrt(np.mean((bands[name]["mean"] - ref_bands[name]["mean"])
                                           ** 2)))
            row["curves"][name] = {"rms_change": change, "reference_rms_std": scale,
                                   "change_sigma": change / scale if scale else None}
        errors = [row["observables"][name]["error_sigma"] for name in gate]
        row["within_gate"] = all(e is not None and abs(e) < GATE_SIGMA for e in errors)
        row["wall_s_mean"] = float(np.mean([o["wall_s"] for o in obs]))
        rows[label] = row
    return {"reference": reference, "strain": grid, "variants": rows,
            "bands": {label: curve_bands(obs, grid) for label, obs in results.items()}}


def jsonable(value):
    """numpy arrays and numbers inside dicts/lists as lists and floats, for write_json."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value
