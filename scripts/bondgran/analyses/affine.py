"""Independent checks of E and Poisson's ratio: the affine (uniform-strain) stiffness of a bond
network, and a lattice with a known answer.

Affine stiffness. If every bond of a network of central springs (stiffness K, length l, unit
vector n) strains with the sample, the elastic tensor is

    C_ijkl = (1 / V) sum_bonds K l^2 n_i n_j n_k n_l

(Voigt's bound for a network; an isotropic network gives nu = 1/4). Bonds that also resist
shear (the parallel model's, tangential stiffness K_s) add

    C_ijkl += (1 / V) sum_bonds K_s l^2 (sym(delta_ik n_j n_l) - n_i n_j n_k n_l)

(the tangential part of the affine relative displacement; sym over i <-> j and k <-> l), and an
isotropic network then gives nu = (K - K_s) / (4 K + K_s). A real packing relaxes
non-affinely, so its measured E lies below E_aff; in a Bravais lattice such as FCC every sphere
sits at a centre of symmetry, the affine field is the equilibrium, and the bound is the answer:
FCC with nearest-neighbour springs K and cubic lattice constant a has C11 = 2K/a,
C12 = C44 = K/a, so along [100] E = 4K/(3a) and nu = 1/3."""

import math

import numpy as np

VOIGT = ((0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1))


def stiffness_tensor(positions, radii, bonds, k, volume, ks=0.0, bond_radius=1.0):
    """The 6x6 Voigt matrix of C_ijkl of bonds (n, 2) (indices into positions and radii) of
    normal stiffness k and tangential stiffness ks per area (the model's k: K = k A, A = pi
    (bond_radius r_min)^2) in a sample of volume V."""
    i, j = bonds[:, 0], bonds[:, 1]
    d = positions[j] - positions[i]
    length = np.linalg.norm(d, axis=1)
    n = d / length[:, None]
    area = math.pi * (bond_radius * np.minimum(radii[i], radii[j])) ** 2
    weight = k * area * length ** 2 / volume
    shear = ks * area * length ** 2 / volume
    eye = np.eye(3)
    c = np.empty((6, 6))
    for a, (p, q) in enumerate(VOIGT):
        for b, (r, s) in enumerate(VOIGT):
            nnnn = n[:, p] * n[:, q] * n[:, r] * n[:, s]
            c[a, b] = np.sum(weight * nnnn)
            if ks:
                sym = 0.25 * (eye[p, r] * n[:, q] * n[:, s] + eye[p, s] * n[:, q] * n[:, r]
                              + eye[q, r] * n[:, p] * n[:, s] + eye[q, s] * n[:, p] * n[:, r])
                c[a, b] += np.sum(shear * (sym - nnnn))
    return c


def moduli(c, axis=2):
    """(E, nu) of a uniaxial stress along `axis` for the Voigt matrix c: E = 1/S_aa and nu the
    mean of -S_ba/S_aa over the two lateral axes b (S = c^-1)."""
    s = np.linalg.inv(c)
    lateral = [b for b in range(3) if b != axis]
    return float(1.0 / s[axis, axis]), float(np.mean([-s[b, axis] / s[axis, axis]
                                                      for b in lateral]))


def fcc_block(cells, radius):
    """An FCC block of cells^3 cubic cells of touching spheres of `radius` (lattice constant
    a = 2 sqrt(2) radius), every site with 0 <= x, y, z <= cells a: (positions (N, 3), a)."""
    a = 2.0 * math.sqrt(2.0) * radius
    sites = [(i, j, k) for i in range(2 * cells + 1) for j in range(2 * cells + 1)
             for k in range(2 * cells + 1) if (i + j + k) % 2 == 0]
    return 0.5 * a * np.array(sites, dtype=float), a


def fcc_answer(k, radius):
    """(E, nu) along [100] of the FCC of touching spheres of `radius` with the model's bonds
    between nearest neighbours: K = k pi r^2, E = 4K/(3a), nu = 1/3."""
    a = 2.0 * math.sqrt(2.0) * radius
    spring = k * math.pi * radius ** 2
    return 4.0 * spring / (3.0 * a), 1.0 / 3.0


def of_bonded_data(data, k, ks=0.0, bond_radius=1.0):
    """(E_aff, nu_aff) along z of the bonds of a bonded data file (datafile.DataFile) at its
    reference positions, in the volume of the box around the spheres' surfaces; k, ks,
    bond_radius: the model's bond springs (model.bond_springs)."""
    return moduli(bonded_stiffness(data, k, ks, bond_radius))


def bonded_stiffness(data, k, ks=0.0, bond_radius=1.0):
    """The Voigt matrix (stiffness_tensor) of the bonds of a bonded data file, as
    of_bonded_data takes it."""
    reference = data.reference if data.reference is not None else data.positions
    radii = data.diameters / 2
    lo = (reference - radii[:, None]).min(axis=0)
    hi = (reference + radii[:, None]).max(axis=0)
    index = np.searchsorted(data.ids, data.bonds)
    return stiffness_tensor(reference, radii, index, k, float(np.prod(hi - lo)), ks, bond_radius)


def fcc_top_area(cells, radius):
    """The cross-section the top layer of an FCC block carries: a^2 / 2 per sphere of the layer,
    ((2 cells + 1)^2 + 1) / 2 spheres."""
    a = 2.0 * math.sqrt(2.0) * radius
    return ((2 * cells + 1) ** 2 + 1) / 2 * a * a / 2


def best_fit_strain(reference, displacement):
    """The symmetric part of the displacement gradient G that best fits u = G (X - <X>) + c (the
    fit of compute bondgran/strain): (3, 3)."""
    x = reference - reference.mean(axis=0)
    u = displacement - displacement.mean(axis=0)
    g = np.linalg.solve(x.T @ x, x.T @ u).T
    return 0.5 * (g + g.T)


def static_block(positions, radius, k, kw, strain=1e-3, area=None):
    """The static, linear response of a block of equal spheres bonded to their nearest neighbours
    (at the smallest centre distance), squeezed along z by two frictionless platens (springs
    kw pi r^2 on the spheres of the top and bottom layers, normal to the platens) that close
    in by `strain` of the block's height: solved directly (scipy's sparse solver), as the
    exact quasi-static answer a dynamic test of the same block should reach. Returns
    (stress, best-fit strain (3, 3)) with stress = the platens' force / area (default
    fcc_top_area: a^2 / 2 per sphere of the top layer; the ucs command divides by the spheres'
    extent, area_m2 of its test.json)."""
    from scipy.sparse import coo_matrix, identity
    from scipy.sparse.linalg import spsolve
    from scipy.spatial import cKDTree
    n = len(positions)
    pairs = cKDTree(positions).query_pairs(2 * radius * (1 + 1e-9), output_type="ndarray")
    d = positions[pairs[:, 1]] - positions[pairs[:, 0]]
    unit = d / np.linalg.norm(d, axis=1)[:, None]
    spring = k * math.pi * radius ** 2
    # the 3x3 blocks of each bond: +K e e^T on (i, i) and (j, j), -K e e^T on (i, j) and (j, i)
    block = spring * unit[:, :, None] * unit[:, None, :]
    p, q = np.meshgrid(np.arange(3), np.arange(3), indexing="ij")
    rows, cols, vals = [], [], []
    for a, b, sign in ((0, 0, 1), (1, 1, 1), (0, 1, -1), (1, 0, -1)):
        rows.append((3 * pairs[:, a, None, None] + p).ravel())
        cols.append((3 * pairs[:, b, None, None] + q).ravel())
        vals.append((sign * block).ravel())
    z = positions[:, 2]
    height = z.max() - z.min()
    wall = kw * math.pi * radius ** 2
    force = np.zeros(3 * n)
    # each platen moves in by half the strain; its spring pushes the layer it touches
    for layer, shift in ((np.isclose(z, z.min()), 0.5), (np.isclose(z, z.max()), -0.5)):
        touching = 3 * np.flatnonzero(layer) + 2
        rows.append(touching)
        cols.append(touching)
        vals.append(np.full(len(touching), wall))
        force[touching] += wall * shift * strain * height
    stiffness = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                           shape=(3 * n, 3 * n)).tocsc()
    # the lateral rigid motions the frictionless platens leave free: held by a spring 1e-12
    # times a bond's, which a symmetric load does not move
    u = spsolve(stiffness + 1e-12 * spring * identity(3 * n, format="csc"), force)
    u = u.reshape(n, 3)
    top = np.isclose(z, z.max())
    load = wall * (0.5 * strain * height + u[top, 2]).sum()     # the top platen's force
    if area is None:
        area = fcc_top_area(round(height / (2.0 * math.sqrt(2.0) * radius)), radius)
    return load / area, best_fit_strain(positions, u)
