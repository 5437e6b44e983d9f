"""Energies: closed forms, invariances, an independent per-edge computation, and the icosphere table."""

import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import tumcheck.energy as energy
from tumcheck.energy import (
    QuadrangleGeometry,
    area_weights,
    general_weights,
    mesh_area,
    mesh_general_energy,
    mesh_geometry,
    mesh_willmore_energy,
    objective,
    pointwise_mean_curvature,
    polthier_mean_curvature,
    quadrangle_geometry,
    willmore_weights,
)
from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace


def icosphere(subdivisions: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit icosphere: the icosahedron, each triangle split into four ``subdivisions`` times, projected."""
    t = (1 + 5**0.5) / 2
    v = np.array(
        [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
         [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]],
        dtype=float,
    )  # fmt: skip
    f = np.array(
        [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
         [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
         [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    )  # fmt: skip
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    for _ in range(subdivisions):
        sides = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
        unique, inverse = np.unique(sides, axis=0, return_inverse=True)
        middle = v[unique].mean(axis=1)
        middle /= np.linalg.norm(middle, axis=1, keepdims=True)
        m = inverse.ravel().reshape(3, -1).T + len(v)
        v = np.vstack([v, middle])
        (a, b, c), (ab, bc, ca) = f.T, m.T
        f = np.concatenate([np.stack(x, axis=1) for x in ((a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca))])
    return v, f


def willmore_by_loop(vertices, faces):
    """Independent reference: per interior edge, the dihedral angle from the two in-plane conormals."""
    vertices = np.asarray(vertices, dtype=float)
    on_edge = {}
    for f, tri in enumerate(faces):
        for k in range(3):
            on_edge.setdefault(frozenset((tri[k], tri[(k + 1) % 3])), []).append((f, tri[(k + 2) % 3]))
    total = 0.0
    for edge, sides in on_edge.items():
        if len(sides) != 2:
            continue
        u, v = (vertices[i] for i in edge)
        e = v - u
        conormals, area = [], 0.0
        for _face, apex in sides:
            w = vertices[apex] - u
            c = w - (w @ e) / (e @ e) * e  # from the edge towards the apex, in the triangle's plane
            conormals.append(c / np.linalg.norm(c))
            area += 0.5 * np.linalg.norm(np.cross(e, w))
        theta = np.arccos(np.clip(conormals[0] @ conormals[1], -1, 1))  # interior dihedral angle
        total += 3 * (e @ e) / area * np.cos(theta / 2) ** 2
    return total


def hinge(angle):
    """Two unit right triangles on the edge (0,0,0)-(1,0,0), the second rotated by ``angle`` about it."""
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, np.cos(angle), np.sin(angle)]])
    return vertices, np.array([[0, 1, 2], [1, 0, 3]])


# ------------------------------------------------------------- closed forms
def test_right_angle_lattice_fold_is_exactly_three_halves():
    for spacing in (1.0, 0.1, 7.0):
        space = TriangleSpace(shape=(1, 1, 1), max_edge_sq=2, spacing=spacing)
        plus = space.oriented_id([space.point_id(p) for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0)]])
        minus = space.oriented_id([space.point_id(p) for p in [(1, 0, 0), (0, 0, 0), (0, 0, 1)]])
        quads = space.quadrangles()
        q = int(np.flatnonzero((quads.plus == plus) & (quads.minus == minus))[0])
        g = quadrangle_geometry(space, quads)
        assert g.cos_half_sq[q] == 0.5  # exact
        assert willmore_weights(space, quads)[q] == pytest.approx(1.5, abs=1e-12)
        assert np.allclose(g.bisecting_normal[q], np.array([0, 1, 1]) / np.sqrt(2))
        assert np.allclose(g.polthier[q], spacing * np.array([0, -0.5, -0.5]))
        assert np.allclose(g.pointwise[q], 3 * g.polthier[q] / spacing**2)


@pytest.mark.parametrize("angle", [np.pi / 2, np.pi / 3, 2.0, 3.0, np.pi])
def test_hinge_closed_form(angle):
    """Interior dihedral angle = the angle between the two half-planes; weight = 3 |e|^2 / A_e cos^2(angle / 2)."""
    vertices, faces = hinge(angle)
    expected = 3 * 1 / 1 * np.cos(angle / 2) ** 2
    assert mesh_willmore_energy(vertices, faces) == pytest.approx(expected, abs=1e-12)


def test_flat_patches_weigh_zero_and_flat_folds_the_maximum():
    space = TriangleSpace(shape=(3, 2, 0), max_edge_sq=5, spacing=0.3)
    quads = space.quadrangles()
    g = quadrangle_geometry(space, quads)
    folded = space.flat_fold_mask(quads)
    w = willmore_weights(space, quads)
    assert folded.any() and (~folded).any()
    assert np.all(w[~folded] == 0.0)  # exactly: integer normals
    assert np.allclose(w[folded], 3 * g.edge_length[folded] ** 2 / g.area_sum[folded])
    assert np.all(g.cos_half_sq[folded] == 1.0)
    assert np.array_equal(g.flat_fold, folded)
    assert np.all(np.isnan(g.bisecting_normal[folded]))
    assert np.allclose(polthier_mean_curvature(space, quads)[~folded], 0.0)


def test_bisecting_normal_is_nan_exactly_on_flat_folds():
    space = TriangleSpace(shape=(1, 1, 1), max_edge_sq=3)
    quads = space.quadrangles()
    g = quadrangle_geometry(space, quads)
    folded = space.flat_fold_mask(quads)
    nan_rows = np.isnan(g.bisecting_normal).any(axis=1)
    assert np.array_equal(nan_rows, folded)
    assert np.allclose(np.linalg.norm(g.bisecting_normal[~folded], axis=1), 1.0)
    # |H(e)|^2 = |e|^2 cos^2(theta/2), and H is along N_e with the sign of cos(theta/2).
    H = g.polthier
    assert np.allclose((H**2).sum(axis=1), g.edge_length**2 * g.cos_half_sq)
    along = np.einsum("ij,ij->i", H[~folded], g.bisecting_normal[~folded])
    assert np.allclose(along**2, (H[~folded] ** 2).sum(axis=1))


# ------------------------------------------------------------- invariances
def noisy_sphere(seed, subdivisions=2):
    rng = np.random.default_rng(seed)
    v, f = icosphere(subdivisions)
    return v * (1 + 0.1 * rng.standard_normal((len(v), 1))), f


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**31), st.floats(1e-3, 1e3))
def test_willmore_is_scale_and_rigid_motion_invariant(seed, scale):
    v, f = noisy_sphere(seed)
    base = mesh_willmore_energy(v, f)
    rotation, _ = np.linalg.qr(np.random.default_rng(seed + 1).standard_normal((3, 3)))
    rotation *= np.sign(np.linalg.det(rotation))
    moved = scale * v @ rotation.T + np.array([5.0, -2.0, 1.0])
    assert mesh_willmore_energy(moved, f) == pytest.approx(base, rel=1e-9)
    assert mesh_area(moved, f) == pytest.approx(scale**2 * mesh_area(v, f), rel=1e-9)


def test_lattice_weights_scale_with_spacing():
    coarse = TriangleSpace(shape=(2, 1, 1), max_edge_sq=5, spacing=1.0)
    fine = TriangleSpace(shape=(2, 1, 1), max_edge_sq=5, spacing=0.25)
    assert np.array_equal(willmore_weights(coarse), willmore_weights(fine))
    assert np.allclose(area_weights(fine), 0.25**2 * area_weights(coarse))
    assert np.allclose(pointwise_mean_curvature(fine), 4 * pointwise_mean_curvature(coarse))
    assert np.allclose(polthier_mean_curvature(fine), 0.25 * polthier_mean_curvature(coarse))


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 2**31))
def test_mesh_energy_equals_independent_per_edge_loop(seed):
    v, f = noisy_sphere(seed, subdivisions=1)
    assert mesh_willmore_energy(v, f) == pytest.approx(willmore_by_loop(v, f), rel=1e-10)


def test_polthier_vector_is_the_area_gradient_of_moving_the_edge():
    """H(e) is the derivative of A_T + A_S when both edge endpoints move together (eq. 3)."""
    rng = np.random.default_rng(3)
    for _ in range(5):
        v = rng.standard_normal((4, 3))
        f = np.array([[0, 1, 2], [1, 0, 3]])
        g = mesh_geometry(v, f)
        step = 1e-6
        gradient = []
        for axis in range(3):
            shift = np.zeros((4, 3))
            shift[[0, 1], axis] = step
            gradient.append((mesh_area(v + shift, f) - mesh_area(v - shift, f)) / (2 * step))
        assert np.allclose(g.polthier[0], gradient, atol=1e-6)


# -------------------------------------------------------- general energies
def test_general_energy_with_squared_pointwise_curvature_is_willmore():
    space = TriangleSpace(shape=(2, 1, 1), max_edge_sq=3, spacing=0.5)
    quads = space.quadrangles()
    tri, quad = general_weights(space, quads, lambda x, n, h: np.einsum("ij,ij->i", h, h))
    assert np.allclose(quad, willmore_weights(space, quads))
    assert np.all(tri == 0)
    # phi receives (n_quadrangles, 3) arrays; phi~ = triangle area gives the area weights.
    shapes = {}

    def phi(x, n, h):
        shapes.update(x=x.shape, n=n.shape, h=h.shape)
        return np.zeros(len(x))

    def triangle_area(T, N):
        assert T.shape == (space.n_oriented, 3, 3) and np.allclose(np.linalg.norm(N, axis=1), 1)
        return 0.5 * np.linalg.norm(np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0]), axis=1)

    tri, quad = general_weights(space, quads, phi, triangle_area)
    assert shapes == {"x": (quads.size, 3), "n": (quads.size, 3), "h": (quads.size, 3)}
    assert np.allclose(tri, area_weights(space))
    assert np.all(quad == 0)


def test_general_energy_position_dependence():
    """phi = x-coordinate of the edge midpoint: each weight is (A_e / 3) * x_e."""
    v, f = hinge(np.pi / 2)
    g = mesh_geometry(v, f)
    assert mesh_general_energy(v, f, lambda x, n, h: x[:, 0]) == pytest.approx(g.area_sum[0] / 3 * 0.5)


def test_general_energy_rejects_bad_phi():
    space = TriangleSpace(shape=(1, 1, 1), max_edge_sq=2)
    with pytest.raises(InputError, match=r"phi returned nan for quadrangle \d+ \{T\d+\[.*\] \| T\d+\[.*\]\}"):
        general_weights(space, None, lambda x, n, h: n[:, 0])  # NaN on flat folds
    with pytest.raises(InputError, match=r"phi must return one value per item, shape \(384,\)"):
        general_weights(space, None, lambda x, n, h: h)
    with pytest.raises(InputError, match=r"phi_triangle returned inf for triangle T0"):
        general_weights(space, None, lambda x, n, h: x[:, 0], lambda T, N: np.full(len(N), np.inf))


def test_objective_layout():
    space = TriangleSpace(shape=(1, 1, 1), max_edge_sq=2, spacing=2.0)
    quads = space.quadrangles(drop_flat_folds=True)
    n_tri = space.n_oriented
    w = objective(space, quads, "willmore")
    a = objective(space, quads, "area", area_weight=0.5)
    both = objective(space, quads, "willmore+area", area_weight=0.5)
    assert w.shape == a.shape == both.shape == (n_tri + quads.size,)
    assert np.all(w[:n_tri] == 0) and np.array_equal(w[n_tri:], willmore_weights(space, quads))
    assert np.allclose(a[:n_tri], 0.5 * area_weights(space)) and np.all(a[n_tri:] == 0)
    assert np.allclose(both, w + a)
    with pytest.raises(InputError, match="unknown energy 'elastic'"):
        objective(space, quads, "elastic")
    with pytest.raises(InputError, match="area_weight"):
        objective(space, quads, "area", area_weight=-1)


UNIT_CUBE = [  # two triangles per face, counter-clockwise seen from outside
    ((0, 0, 0), (0, 1, 0), (1, 1, 0)), ((0, 0, 0), (1, 1, 0), (1, 0, 0)),
    ((0, 0, 1), (1, 0, 1), (1, 1, 1)), ((0, 0, 1), (1, 1, 1), (0, 1, 1)),
    ((0, 0, 0), (1, 0, 0), (1, 0, 1)), ((0, 0, 0), (1, 0, 1), (0, 0, 1)),
    ((0, 1, 0), (0, 1, 1), (1, 1, 1)), ((0, 1, 0), (1, 1, 1), (1, 1, 0)),
    ((0, 0, 0), (0, 0, 1), (0, 1, 1)), ((0, 0, 0), (0, 1, 1), (0, 1, 0)),
    ((1, 0, 0), (1, 1, 0), (1, 1, 1)), ((1, 0, 0), (1, 1, 1), (1, 0, 1)),
]  # fmt: skip


def test_lattice_and_mesh_evaluations_agree_on_the_cube():
    """The objective on the cube surface's indicator equals its mesh energy: 12 right-angle edges of 1.5."""
    space = TriangleSpace(shape=(1, 1, 1), max_edge_sq=2)
    cube = np.array([space.oriented_id([space.point_id(p) for p in tri]) for tri in UNIT_CUBE])
    normals = space.integer_normals(cube)
    centres = space.points[space.oriented_vertices(cube)].mean(axis=1) - 0.5
    assert np.all(np.einsum("ij,ij->i", normals, centres) > 0)  # outward
    quads = space.quadrangles()
    chosen = np.zeros(space.n_oriented, dtype=bool)
    chosen[cube] = True
    pairs = chosen[quads.plus] & chosen[quads.minus]
    assert pairs.sum() == 18  # 12 cube edges + 6 face diagonals
    x = np.concatenate([chosen, pairs]).astype(float)
    lattice = objective(space, quads, "willmore") @ x
    mesh = mesh_willmore_energy(space.points, space.oriented_vertices(cube))
    assert lattice == pytest.approx(18.0, abs=1e-12)
    assert mesh == pytest.approx(lattice, abs=1e-12)
    assert objective(space, quads, "area") @ x == pytest.approx(6.0)


# ------------------------------------------------------------- mesh errors
@pytest.mark.parametrize(
    "vertices, faces, message",
    [
        (
            [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]],
            [[0, 1, 2], [1, 0, 3], [0, 1, 4]],
            r"edge \(0, 1\) lies on 3 faces \[0, 1, 2\]: the mesh is not a manifold",
        ),
        (
            [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
            [[0, 1, 2], [0, 1, 3]],
            r"faces 0 and 1 induce the same orientation on edge \(0, 1\)",
        ),
        ([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]], r"face 0 \[0, 1, 2\] is degenerate"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 3]], r"face 0 \[0, 1, 3\] refers to a vertex outside 0..2"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 1]], r"face 0 \[0, 1, 1\] repeats a vertex"),
        ([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]], r"vertices must have shape \(n, 3\)"),
        ([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]], [[0, 1, 2]], r"vertex 2 is not finite"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0.0, 1.0, 2.0]], r"faces must be integer vertex indices"),
    ],
)
def test_bad_meshes_are_named(vertices, faces, message):
    with pytest.raises(InputError, match=message) as info:
        mesh_willmore_energy(np.array(vertices, dtype=float), np.array(faces))
    assert "\n" not in str(info.value)


def test_open_mesh_boundary_edges_carry_no_quadrangle():
    v, f = hinge(1.0)
    g = mesh_geometry(v, f)
    assert g.size == 1 and isinstance(g, QuadrangleGeometry)
    assert np.allclose(g.face_area, [0.5, 0.5])


# ------------------------------------------------------------------ spheres
def documented_icosphere_table():
    rows = re.findall(r"^(\d)\s+(\d+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)$", energy.__doc__, flags=re.M)
    assert len(rows) >= 6
    return [tuple(float(x) for x in row) for row in rows]


def test_documented_icosphere_table_is_reproduced():
    for k, faces, value, per_4pi, per_16pi in documented_icosphere_table():
        v, f = icosphere(int(k))
        assert len(f) == faces
        measured = mesh_willmore_energy(v, f)
        # The table prints rounded values: each must be within half a unit of its last digit.
        assert abs(measured - value) <= 0.5e-4 + 1e-12
        assert abs(measured / (4 * np.pi) - per_4pi) <= 0.5e-5 + 1e-12
        assert abs(measured / (16 * np.pi) - per_16pi) <= 0.5e-6 + 1e-12


def test_icosphere_energy_approaches_a_quarter_of_16_pi():
    """On a fine icosphere H_pw(e) is close to 1/R (the normal curvature across e), so eq. (5) is near 4 pi."""
    v, f = icosphere(4)
    g = mesh_geometry(v, f)
    radial = np.einsum("ij,ij->i", g.pointwise, g.midpoint / np.linalg.norm(g.midpoint, axis=1, keepdims=True))
    assert np.all(radial > 0)  # outward normals: the area gradient points outward
    assert np.median(np.linalg.norm(g.pointwise, axis=1)) == pytest.approx(1.0, rel=0.05)
    assert mesh_willmore_energy(v, f) == pytest.approx(4 * np.pi, rel=0.02)
    assert mesh_area(v, f) == pytest.approx(4 * np.pi, rel=2e-3)  # inscribed: slightly less
