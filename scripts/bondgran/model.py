"""The material's one path from the scene to the input scripts: which model (the scene key
material.model, the file inputs/material_<model>.in that inputs/material.in includes), its
break limits as the bond style takes them, the -var values every script of a bonded sample
shares (one builder), and the ghost reach those values carry. The scripts' own defaults equal
scene.PARAMETERS' (tested); the results hold the parameters again, and the C++ styles check
what they are given."""

from .scene import PARAMETERS

# the models a scene can name, each an inputs/material_<model>.in (the scene's choices)
MODELS = tuple(PARAMETERS["material"]["model"][1].split("|"))


def break_limits(material):
    """The bond_coeff limits of the material: ("length", tension, compression) or ("strain",
    tension_strain, compression_strain)."""
    if material["tension_strain"] != "off":
        return "strain", material["tension_strain"], material["compression_strain"]
    return "length", material["tension"], material["compression"]


def limit_keys(material):
    """The material's active break-limit keys: lengths, or strains when they are given."""
    if material["tension_strain"] != "off":
        return "tension_strain", "compression_strain"
    return "tension", "compression"


def ghost_cutoff(material, dmax, d0, skin):
    """The ghost cut-off a run needs: the longest bond that has not broken yet (rest length at
    most dmax + d0, stretched to its tension limit) and twice the skin. Computed here once and
    handed to the script (-var ghost), whose bond style checks it against the bonds it has."""
    kind, tension, _ = break_limits(material)
    longest = dmax + d0
    reach = tension * longest if kind == "strain" else tension
    return longest + reach + 2 * skin


def variables(params, data, out, d0, geometry, skin):
    """The -var values every script of a bonded sample takes: the sample's data file and the
    output folder, the material (inputs/material.in: model, k, kc, kw, limits, tension,
    compression), the neighbour skin, the ghost cut-off for the longest bond (d0: the bond
    stage's gap, geometry: pipeline.geometry.pack_geometry of the data file) and the time-step
    check. Each script's caller adds its own loading."""
    mat = params["material"]
    limits, tension, compression = break_limits(mat)
    return {"data": data, "out": out, "model": mat["model"], "k": mat["k"], "kc": mat["kc"],
            "kw": mat["kw"], "limits": limits, "tension": tension, "compression": compression,
            "skin": skin, "ghost": f"{ghost_cutoff(mat, geometry['dmax'], d0, skin):.6g}",
            "dt_safety": params["run"]["dt_safety"]}
