"""Scene parameters: defaults of the reference scene, loading from TOML/JSON, validation.

Values are SI numbers, or strings with a unit of the right kind ("2 mm", "5 ms",
"1e-3 m/s^2"). A scene file holds any of the sections below; unknown sections or keys,
non-numbers, wrong units and wrong signs are refused with a message naming the key. The validated
parameters are written into every result's JSON, so a result can be re-run with
``--config that.json``.
"""

import json
import math
import re
import tomllib
from copy import deepcopy
from pathlib import Path

from .errors import SceneError

# units accepted in strings, by dimension, as factors to SI
UNITS = {
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6},
    "time": {"s": 1.0, "ms": 1e-3, "us": 1e-6},
    "acceleration": {"m/s^2": 1.0, "mm/s^2": 1e-3},
    "stiffness": {"N/m^3": 1.0},
    "density": {"kg/m^3": 1.0, "g/cm^3": 1000.0},
    "damping": {"N*s/m": 1.0, "kg/s": 1.0},
    "strain rate": {"1/s": 1.0, "1/ms": 1e3},
    "stress": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9},
    "angle": {"deg": 1.0},
    None: {},
}

# name: (default, kind, dimension, meaning). kind: "int+" > 0, "int0+" >= 0, "+" > 0,
# "0+" >= 0, "auto/0+" the string "auto" or >= 0, "auto/+" the string "auto" or > 0, "off/+" the string "off" or > 0, "a|b|c" one
# of these words ("a": the only one so far)
PARAMETERS = {
    "pack": {
        "method": ("geometric", "geometric|squeeze", None,
                   "geometric: bondgran/pack, fast and the same on any rank count; squeeze: "
                   "walls squeeze a loose cloud (slow, rank-dependent)"),
        "N": (3334, "int+", None, "number of spheres"),
        "seed": (20261213, "int+", None, "random seed of the pack"),
        "side": (0.05, "+", "length", "cube side [m] (a disc's diameter)"),
        "thickness": (0.0, "0+", "length", "0: the pack fills the cube; > 0: a disc (a cylinder "
                      "with its axis along y) of diameter pack.side and this thickness [m], as "
                      "the Brazilian test packs"),
        "flat_angle": (0.0, "0+", None, "a disc (pack.thickness > 0): two parallel flats at "
                       "the ends of its z diameter, each spanning this loading angle 2 alpha "
                       "[degrees] (a flattened Brazilian disc; the spheres reaching past them "
                       "are removed); 0: round"),
        "dmin": (0.002, "+", "length", "smallest diameter [m]"),
        "dmax": (0.01, "+", "length", "largest diameter [m]"),
        "q": (3.65, "+", None, "exponent of the number distribution n(d) ~ d^-q"),
        "density": (1000.0, "+", "density", "sphere density [kg/m^3]"),
        "tolerance": (1e-7, "+", "length", "geometric: largest overlap left in the pack [m]"),
        "gamma": (1e-4, "0+", "damping", "squeeze: viscous damping while packing [N s/m]"),
        "dt": (0.005, "+", "time", "squeeze: time step while packing [s]"),
        "t_squeeze": (15.0, "+", "time", "squeeze: time the walls take to reach the cube [s]"),
        "t_relax": (120.0, "0+", "time", "squeeze: time the pack relaxes between held walls [s]"),
    },
    "bond": {
        "d0": ("auto", "auto/0+", "length",
               "largest bonded surface gap [m]; auto: from bonds_per_sphere"),
        "bonds_per_sphere": (6.21, "+", None, "bonds per sphere that d0 = auto aims at (6.21: "
                             "10350 bonds for the reference 3334 spheres)"),
        "dp": (1e-4, "0+", "length", "largest allowed overlap [m]; deeper stops the set-up"),
        "range": (1.0, "+", None, "also bond every pair whose centres are at most range x (r_i "
                  "+ r_j) apart (YADE JCFPM's interaction range; 1: the gap rule alone)"),
        "grain_size": (0.0, "0+", "length", "> 0: grains of about this size [m], the Voronoi "
                       "cells of random seed points of this spacing; the bonds inside a grain "
                       "are bond type 2, material.grain_strength times as strong (clustered "
                       "grains, Potyondy & Cundall 2004; doc/model.md); 0: no grains"),
        "grain_seed": (1, "int+", None, "the grains' seed points' random seed"),
    },
    "material": {
        "model": ("central", "central|parallel", None, "the model (inputs/material_<model>.in; "
                  "doc/model.md): central: spheres that translate only, bonds and contacts that "
                  "push and pull along the centre line; parallel: rotating spheres, parallel "
                  "bonds that carry shear and bending, frictional contacts and platens"),
        "k": (1000.0, "+", "stiffness", "bond stiffness [N/m^3] (parallel: the normal stiffness "
              "per area k_n, PFC's pb_kn)"),
        "kc": (1000.0, "+", "stiffness", "contact stiffness [N/m^3] (parallel: normal, per area)"),
        "kw": (1000.0, "+", "stiffness", "platen stiffness [N/m^3] (parallel: normal, per area)"),
        "tension": (1e-3, "+", "length", "central: bond break limit on l - l0 [m]"),
        "compression": (1e-3, "+", "length", "central: bond break limit on l0 - l [m]"),
        "tension_strain": ("off", "off/+", None, "central: bond break limit on (l - l0) / l0 "
                           "instead of tension (off: tension is used); give both strains or "
                           "neither"),
        "compression_strain": ("off", "off/+", None, "central: bond break limit on (l0 - l) / "
                               "l0 instead of compression"),
        "stiffness_ratio": (0.4, "+", None, "parallel: k_s / k_n of the bonds, the contacts and "
                            "the platens (PFC's pb_ks / pb_kn)"),
        "bond_radius": (1.0, "+", None, "parallel: the bond's radius over the smaller sphere's "
                        "(lambda, PFC's pb_rmul)"),
        "tensile_strength": (0.003, "+", "stress", "parallel: the bond's tensile strength [Pa] "
                             "(PFC's pb_ten)"),
        "cohesion": (0.003, "+", "stress", "parallel: the bond's shear strength, its cohesion "
                     "with a friction angle [Pa] (PFC's pb_coh)"),
        "friction_angle": ("off", "off/+", "angle", "parallel: off: the peripheral-stress law "
                           "(PFC 4); an angle [deg]: Mohr-Coulomb shear with a tension cut-off "
                           "(PFC 5's pb_fa)"),
        "moment_factor": (1.0, "0+", None, "parallel: the moments' weight in the peripheral "
                          "stresses, in [0, 1] (PFC's pb_mcf)"),
        "compressive_strength": ("off", "off/+", "stress", "parallel: off: bonds do not break in "
                                 "compression; else the least normal stress they take [Pa]"),
        "scatter": (0.0, "0+", None, "parallel: the coefficient of variation of each bond's "
                    "strengths (normal; 0: none)"),
        "scatter_seed": (1, "int+", None, "parallel: the seed of the strengths' scatter"),
        "mu": (0.5, "0+", None, "parallel: the contacts' friction coefficient"),
        "mu_wall": (0.0, "0+", None, "parallel: the platens' friction coefficient (0: "
                    "lubricated platens)"),
        "mu_roll": (0.0, "0+", None, "parallel: the contacts' rolling resistance coefficient "
                    "mu_r: a rolling spring k_t A R*^2 whose moment is limited by mu_r R* F_n, "
                    "R* = r_i r_j / (r_i + r_j) (0: none); it stands in for the interlocking "
                    "of angular grains (doc/model.md)"),
        "grain_strength": (10.0, "+", None, "with bond.grain_size > 0: the bonds inside a "
                           "grain break at this multiple of the others' strengths (parallel) "
                           "or break limits (central)"),
    },
    "literal": {
        "accel": (0.001, "0+", "acceleration", "platen acceleration toward the centre [m/s^2]"),
        "dt": (1e-3, "+", "time", "time step [s]"),
        "steps": (100, "int+", None, "number of steps"),
        "skin": (5e-4, "+", "length", "neighbour skin [m]"),
    },
    "crush": {
        "accel": (0.001, "0+", "acceleration", "platen acceleration toward the centre [m/s^2]"),
        "dt": (5e-3, "+", "time", "time step [s]"),
        "steps": (1200, "int+", None, "number of steps"),
        "skin": (2e-3, "+", "length", "neighbour skin [m]; debris moves fast, a larger skin "
                 "rebuilds the lists less often"),
    },
    "ucs": {
        "rate": ("auto", "auto/+", "strain rate", "uniaxial compression: nominal strain rate of "
                 "the platens [1/s] (each moves at rate x H0 / 2); auto: the sample's own time, "
                 "its bonds' break strain over ucs.transits transits of its elastic wave "
                 "(labtests/pace.py, doc/ucs.md)"),
        "transits": ("auto", "auto/+", None, "every lab test with rate = auto: the transits of "
                     "the sample's elastic wave (its height over the P-wave speed of its bonds) "
                     "in which it strains by its bonds' break strain; auto: the model's, from "
                     "its rate ladder (doc/ucs.md)"),
        "ramp_strain": ("auto", "auto/0+", None, "every lab test: strain the platens reach "
                        "while their speed rises smoothly from rest; auto: the bonds' break "
                        "strain / 50"),
        "final_strain": ("auto", "auto/+", None, "uniaxial compression: stop at this platen "
                         "strain at the latest; auto: 20 break strains, at most 0.7"),
        "stop_fraction": (0.85, "0+", None, "uniaxial compression: stop once the stress has "
                          "fallen below this fraction of its peak after a bond broke (0: never; "
                          "past ~20 % of softening the debris compacts between the platens and "
                          "the stress rises again)"),
        "damping": (0.7, "0+", None, "uniaxial compression: local damping coefficient alpha "
                    "(fix bondgran/damping, PFC's default; 0: none, which is never "
                    "quasi-static once bonds break: doc/ucs.md)"),
        "dt_fraction": ("auto", "auto/+", None, "every lab test: time step as a fraction of "
                        "the critical time step estimate of the bonded sample; auto: the "
                        "model's, from its paired ensembles (central 0.25, parallel 0.5: E, "
                        "nu, UCS and the strain at the peak within 0.11 sigma of 0.25's in half "
                        "the steps; doc/ucs.md)"),
        "density_scaling": (1.0, "+", None, "every lab test: G > 1 scales the small spheres' "
                            "masses for a time step up to G times longer: a sphere of radius r "
                            "below min(r_max, G^2 r_min) weighs that radius / r times more "
                            "(PFC's density scaling; quasi-static tests only; the pace follows "
                            "the heavier sample: doc/ucs.md); 1: the true masses"),
        "dt_safety": (1.0, "+", None, "every lab test: stop if the time step exceeds this "
                      "fraction of the current critical time step estimate, which falls as "
                      "contacts form (the estimate is a lower bound of the stability limit; "
                      "run.dt_safety is the scenes')"),
        "rows": (2000, "int+", None, "uniaxial compression: rows of ucs.dat over a test to "
                 "final_strain"),
        "max_steps": (0, "int0+", None, "uniaxial compression: stop after this many steps at "
                      "the latest (0: no limit); for timing a test's first steps (bench --parts "
                      "ucs), not for properties"),
        "skin": (2e-3, "+", "length", "uniaxial compression: neighbour skin [m]"),
        "restart_every": (0, "int0+", None, "uniaxial compression: a restart file every this "
                          "many steps, from which './bondgran resume TEST_FOLDER' continues an "
                          "interrupted test to the same result (the sample then in a fixed box: "
                          "round-off apart from a test without; 0: none)"),
    },
    "tension": {
        "rate": ("auto", "auto/+", "strain rate", "direct tension: nominal strain rate of the "
                 "grips [1/s] (each moves at rate x H0 / 2; auto, the ramp, damping, time step "
                 "and skin as ucs.*'s)"),
        "grip": (0.2, "+", None, "direct tension: each grip holds the spheres within this "
                 "fraction of the height from its end"),
        "transits": ("auto", "auto/+", None, "direct tension with rate = auto: the transits "
                     "of the sample's elastic wave in which it strains by its bonds' break "
                     "strain (as ucs.transits for the other tests); auto: the model's for "
                     "tension, from its rate ladder (its peak comes at under one break strain: "
                     "doc/tension.md)"),
        "final_strain": ("auto", "auto/+", None, "direct tension: stop at this grip strain at "
                         "the latest; auto: 20 break strains, at most 0.5"),
        "stop_fraction": (0.5, "0+", None, "direct tension: stop once the stress has fallen "
                          "below this fraction of its peak after a bond broke (0: never)"),
        "rows": (2000, "int+", None, "direct tension: rows of tension.dat over a test to "
                 "final_strain"),
    },
    "brazilian": {
        "diameter": (0.1, "+", "length", "Brazilian test: the disc's diameter D [m] (its "
                     "spheres: the pack's size law at the pack's solid fraction)"),
        "thickness_ratio": (0.5, "+", None, "Brazilian test: the disc's thickness / D"),
        "flat_angle": (0.0, "0+", None, "Brazilian test: 0: a round disc between flat "
                       "platens (ISRM's BTS = 2F / (pi D t)); > 0: a flattened disc (Wang et "
                       "al. 2004), its flats each spanning this loading angle 2 alpha "
                       "[degrees], about 20 as users cut them (BTS = the centre's elastic "
                       "tension, 0.965 x 2F / (pi D t) at 20; doc/brazilian.md)"),
        "rate": ("auto", "auto/+", "strain rate", "Brazilian test: nominal strain rate of the "
                 "diameter [1/s] (each platen moves at rate x D / 2; auto, the ramp, damping, "
                 "time step and skin as ucs.*'s)"),
        "final_strain": ("auto", "auto/+", None, "Brazilian test: stop at this platen strain "
                         "at the latest; auto: 20 break strains, at most 0.4"),
        "stop_fraction": (0.5, "0+", None, "Brazilian test: stop once the load has fallen "
                          "below this fraction of its peak after a bond broke"),
        "centre_fraction": (0.15, "+", None, "Brazilian test: radius of the central region "
                            "whose stress is checked against the elastic solution / D"),
        "rows": (2000, "int+", None, "Brazilian test: rows of brazilian.dat over a test to "
                 "final_strain"),
    },
    "triaxial": {
        "relax": (1.0, "+", None, "triaxial: servo relaxation factor in (0, 1]: the share of "
                  "the force miss a lateral wall corrects each step (the axial rate, ramp, "
                  "damping, time step and skin are ucs.*'s)"),
        "servo_speed": (100.0, "+", None, "triaxial: the servo walls' speed limit, as a "
                        "multiple of the axial platens' speed"),
        "final_strain": ("auto", "auto/+", None, "triaxial: stop at this axial platen strain at "
                         "the latest; auto: 20 break strains, at most 0.6"),
        "stop_fraction": (0.85, "0+", None, "triaxial: stop once the deviator stress has "
                          "fallen below this fraction of its peak after a bond broke"),
        "consolidate_tolerance": (0.005, "+", None, "triaxial: consolidation ends once every "
                                  "wall's stress is within this fraction of sigma3 (and the "
                                  "unbalanced-force ratio below 0.01)"),
        "rows": (2000, "int+", None, "triaxial: rows of triaxial.dat's loading over a test to "
                 "final_strain"),
    },
    "run": {
        "restart_every": (0, "int0+", None, "write a restart file every this many steps (0: none)"),
        "dump_every": (0, "int0+", None, "snapshots every this many steps as well as at 10, 50, "
                       "75 and 100 % of the run (0: only those)"),
        "dt_safety": (0.5, "+", None, "largest allowed dt as a fraction of the critical time step"),
    },
}

# ucs.dt_fraction = auto: each model's lab-test time step, a fraction of the critical time step
# estimate, from paired ensembles at 0.25 and 0.5 (doc/ucs.md): the parallel model's readings
# move by at most 0.11 sigma in half the steps; the central model's chaotic flat peak moved by up
# to 0.68 +- 0.53 sigma on 4 packs, not resolved, so it keeps 0.25 (model.dt_fraction resolves
# it; here so that validate checks the fraction a test will take)
DT_FRACTION = {"central": 0.25, "parallel": 0.5}

SCENES = ("literal", "crush")


def to_toml(params, header=""):
    """A parameter set as a TOML scene file (each key with its meaning), which --config
    reads back; `header` lines go first as comments."""
    lines = [f"# {line}" for line in header.splitlines()]
    for section, keys in PARAMETERS.items():
        lines.append(f"[{section}]")
        for key, (_default, _kind, _dim, meaning) in keys.items():
            value = params[section][key]
            text = f'"{value}"' if isinstance(value, str) else repr(value)
            lines.append(f"{key:13s} = {text:14s} # {meaning}")
    return "\n".join(lines) + "\n"


def si_unit(section, key):
    """The SI unit of a parameter ("" for a number without one): si_unit("material",
    "tensile_strength") -> "Pa"."""
    dimension = PARAMETERS[section][key][2]
    return next((unit for unit, factor in UNITS[dimension].items() if factor == 1.0), "")


def defaults():
    return {sec: {key: spec[0] for key, spec in keys.items()} for sec, keys in PARAMETERS.items()}


def _number(where, value, dimension):
    """A number, or a string "<number> [unit]" with a unit of `dimension`, in SI."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise SceneError(f"{where} = {value!r}: expected a number")
    if not isinstance(value, str):
        return float(value)
    match = re.fullmatch(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S*)\s*", value)
    if not match:
        raise SceneError(f"{where} = {value!r}: expected a number")
    number = float(match.group(1))
    unit = match.group(2)
    if not unit:
        return number
    known = UNITS[dimension]
    if unit not in known:
        kind = f"a unit of {dimension}" if dimension else "a unit (it is a pure number)"
        raise SceneError(f"{where} = {value!r}: '{unit}' is not {kind}"
                         + (f"; use {', '.join(known)}" if known else ""))
    return number * known[unit]


def _coerce(section, key, value):
    _, kind, dimension, _ = PARAMETERS[section][key]
    where = f"{section}.{key}"
    if kind.startswith("auto/") and value == "auto" or kind == "off/+" and value == "off":
        return value
    if kind.replace("|", "").isalpha():       # one of these words
        if value not in kind.split("|"):
            raise SceneError(f"{where} = {value!r}: expected one of {kind.replace('|', ', ')}")
        return value
    number = _number(where, value, dimension)
    if not math.isfinite(number):
        raise SceneError(f"{where} = {value!r}: must be finite")
    if kind.startswith("int"):
        if number != int(number):
            raise SceneError(f"{where} = {value!r}: expected an integer")
        number = int(number)
    if kind in ("+", "int+", "off/+", "auto/+") and number <= 0:
        raise SceneError(f"{where} = {value!r}: must be > 0")
    if kind in ("0+", "int0+", "auto/0+") and number < 0:
        raise SceneError(f"{where} = {value!r}: must be >= 0")
    return number


def merge(params, overrides):
    """overrides: {section: {key: value}}; returns a new, validated parameter set."""
    out = deepcopy(params)
    for section, keys in overrides.items():
        if section not in PARAMETERS:
            raise SceneError(f"unknown section [{section}]; known: {', '.join(PARAMETERS)}")
        if not isinstance(keys, dict):
            raise SceneError(f"[{section}] must be a table of key = value")
        for key, value in keys.items():
            if key not in PARAMETERS[section]:
                raise SceneError(f"unknown key {section}.{key}; known in [{section}]: "
                                 f"{', '.join(PARAMETERS[section])}")
            out[section][key] = _coerce(section, key, value)
    validate(out)
    return out


def parse_set(items):
    """--set section.key=value items -> overrides dict (values are validated by merge)."""
    overrides = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        section, dot, key = name.strip().partition(".")
        if not sep or not dot:
            raise SceneError(f"--set {item!r}: expected section.key=value, e.g. crush.steps=800")
        overrides.setdefault(section, {})[key] = value.strip()
    return overrides


def load(path=None, sets=None):
    """Defaults, then the scene file (TOML or JSON; a result JSON's "parameters" also works),
    then --set overrides."""
    params = defaults()
    if path is not None:
        path = Path(path)
        if path.suffix not in (".toml", ".json"):
            kind = path.suffix or "a file without an extension"
            raise SceneError(f"{path}: a scene file is TOML (.toml) or JSON (.json; a result "
                             f"JSON such as summary.json works), not {kind}")
        text = path.read_text()
        try:
            data = tomllib.loads(text) if path.suffix == ".toml" else json.loads(text)
        except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
            raise SceneError(f"{path}: not valid {path.suffix[1:].upper()}: {exc}") from None
        data = data.get("parameters", data)
        params = merge(params, data)
    return merge(params, parse_set(sets))


def validate(p):
    """Cross-parameter checks (single values are checked when they are read)."""
    pk = p["pack"]
    if pk["dmin"] >= pk["dmax"]:
        raise SceneError(f"pack.dmin = {pk['dmin']} must be below pack.dmax = {pk['dmax']}")
    if pk["dmax"] >= pk["side"] / 2:
        raise SceneError(f"pack.dmax = {pk['dmax']} must be well below half the cube side "
                         f"{pk['side']}")
    if pk["thickness"] > 0:
        if pk["thickness"] > pk["side"] or pk["dmax"] >= pk["thickness"] / 2:
            raise SceneError(f"pack.thickness = {pk['thickness']}: a disc must be no thicker than "
                             f"its diameter pack.side = {pk['side']} and at least twice "
                             f"pack.dmax = {pk['dmax']}")
        if pk["method"] != "geometric":
            raise SceneError("pack.thickness > 0 (a disc) needs pack.method = geometric: the "
                             "squeeze packs cubes")
    if pk["q"] == 1.0:
        raise SceneError("pack.q = 1 is not supported (the quantile function needs q != 1)")
    porosity = expected_porosity(pk)
    if porosity <= 0:
        raise SceneError(f"pack: {pk['N']} spheres of d in [{pk['dmin']}, {pk['dmax']}] m, "
                         f"n(d) ~ d^-{pk['q']} hold {1 - porosity:.3g} times the "
                         + (f"cube of side {pk['side']} m" if pk["thickness"] == 0 else
                            f"disc of diameter {pk['side']} m and thickness {pk['thickness']} m")
                         + ": lower pack.N or pack.dmax, or raise pack.side")
    # Limits that break bonds at t = 0: rest lengths are the initial centre distances, so every
    # bond starts at l - l0 = 0 and any positive limit holds at t = 0 (limits are checked > 0
    # above; the C++ style refuses bonds that start beyond their limits, e.g. with a rest length
    # from another configuration).
    mat = p["material"]
    if mat["moment_factor"] > 1.0:
        raise SceneError(f"material.moment_factor = {mat['moment_factor']}: the moments' weight "
                         "must be in [0, 1]")
    if mat["scatter"] >= 1.0:
        raise SceneError(f"material.scatter = {mat['scatter']}: the strengths' coefficient of "
                         "variation must be below 1")
    if mat["friction_angle"] != "off" and mat["friction_angle"] >= 90.0:
        raise SceneError(f"material.friction_angle = {mat['friction_angle']}: an angle below 90 "
                         "degrees")
    if p["bond"]["range"] < 1.0:
        raise SceneError(f"bond.range = {p['bond']['range']}: a multiple of r_i + r_j of at "
                         "least 1")
    if p["bond"]["grain_size"] == 0 and mat["grain_strength"] != PARAMETERS["material"][
            "grain_strength"][0]:
        raise SceneError(f"material.grain_strength = {mat['grain_strength']} acts on the bonds "
                         "inside grains, and bond.grain_size = 0 makes none: set "
                         "bond.grain_size (e.g. 0.01 m for grains of about 1 cm) or leave "
                         "grain_strength out")
    if (mat["tension_strain"] == "off") != (mat["compression_strain"] == "off"):
        raise SceneError("material.tension_strain and material.compression_strain: give both "
                         "break limits as strains, or neither")
    dt_fraction = p["ucs"]["dt_fraction"]
    if dt_fraction == "auto":
        dt_fraction = DT_FRACTION[p["material"]["model"]]
    if dt_fraction >= p["ucs"]["dt_safety"]:
        raise SceneError(f"ucs.dt_fraction = {p['ucs']['dt_fraction']}"
                         + (f" ({dt_fraction} for the {p['material']['model']} model)"
                            if p["ucs"]["dt_fraction"] == "auto" else "") + " is not below "
                         f"ucs.dt_safety = {p['ucs']['dt_safety']}: the time-step check would "
                         "stop the lab test as soon as its contacts stiffen the sample; lower "
                         "ucs.dt_fraction or raise ucs.dt_safety")
    if p["ucs"]["density_scaling"] < 1.0:
        raise SceneError(f"ucs.density_scaling = {p['ucs']['density_scaling']}: the time-step "
                         "gain sought, at least 1 (1: the true masses)")
    if p["ucs"]["damping"] >= 1.0:
        raise SceneError(f"ucs.damping = {p['ucs']['damping']}: local damping must be below 1 "
                         "(at 1 it would reverse the force)")
    for section in ("pack", "brazilian"):
        if p[section]["flat_angle"] >= 60.0:
            raise SceneError(f"{section}.flat_angle = {p[section]['flat_angle']}: a loading "
                             "angle below 60 degrees (about 20 as users cut the flats)")
    if pk["flat_angle"] > 0 and pk["thickness"] == 0:
        raise SceneError("pack.flat_angle > 0 cuts the flats of a disc: it needs "
                         "pack.thickness > 0 (the brazilian command sets both from "
                         "brazilian.flat_angle)")
    if p["brazilian"]["thickness_ratio"] > 1.0 or p["brazilian"]["centre_fraction"] >= 0.5:
        raise SceneError("brazilian.thickness_ratio must be at most 1 and "
                         "brazilian.centre_fraction below 0.5 (a region inside the disc)")
    for section in ("ucs", "tension", "triaxial", "brazilian"):
        if p[section]["stop_fraction"] >= 1.0:
            raise SceneError(f"{section}.stop_fraction = {p[section]['stop_fraction']}: must be "
                             "below 1 (a fraction of the peak stress)")
    if p["triaxial"]["relax"] > 1.0:
        raise SceneError(f"triaxial.relax = {p['triaxial']['relax']}: the servo's relaxation "
                         "factor must be in (0, 1] (above 1 it overshoots the target)")
    if p["tension"]["grip"] >= 0.4:
        raise SceneError(f"tension.grip = {p['tension']['grip']}: two grips of this share of "
                         "the height leave a gauge of less than 20 % of it; keep it below 0.4")


def mean_d3(pack):
    """Mean d^3 of the power-law number distribution n(d) ~ d^-q on [dmin, dmax]."""
    a, b, q = pack["dmin"], pack["dmax"], pack["q"]

    def moment(n):
        e = n + 1 - q
        return (b**e - a**e) / e if e != 0 else math.log(b / a)

    return moment(3) / moment(0)


def pack_volume(pack):
    """The volume the pack fills: the cube, or the disc of diameter side and its thickness."""
    if pack["thickness"] > 0:
        return math.pi / 4.0 * pack["side"] ** 2 * pack["thickness"]
    return pack["side"] ** 3


def sample_volume(pack):
    """The volume of the sample the pack becomes: pack_volume, less a flattened disc's two
    circular segments of half-angle alpha (R^2 (alpha - sin alpha cos alpha) t each)."""
    if pack["flat_angle"] > 0:       # a disc's (validate refuses flats on a cube)
        alpha, radius = math.radians(pack["flat_angle"]) / 2, pack["side"] / 2
        segment = radius ** 2 * (alpha - math.sin(alpha) * math.cos(alpha))
        return pack_volume(pack) - 2 * segment * pack["thickness"]
    return pack_volume(pack)


def expected_porosity(pack):
    return 1.0 - pack["N"] * math.pi / 6.0 * mean_d3(pack) / pack_volume(pack)


def platen_travel(scene):
    """Distance each platen moves, and its final speed, for a scene dict (accel, dt, steps)."""
    t = scene["steps"] * scene["dt"]
    return 0.5 * scene["accel"] * t * t, scene["accel"] * t


def dump_steps(steps):
    """Snapshot steps: 10 %, 50 %, 75 % and 100 % of the run (10/50/75/100 for 100 steps)."""
    return [max(1, round(steps * f)) for f in (0.1, 0.5, 0.75, 1.0)]
