"""Meshes, pictures and mesh statistics of solved surfaces, and the exact self-intersection test."""

import itertools
import json

import meshio
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tumcheck.boundary import rectangle
from tumcheck.lattice import TriangleSpace
from tumcheck.solve import build_model, solve_lp
from tumcheck.surface import (
    SurfaceMesh,
    mesh_statistics,
    render_png,
    self_intersections,
    triangles_intersect,
    write_mesh,
)


def _oriented(space, *corners):
    return space.oriented_id(tuple(space.point_id(c) for c in corners))


def test_closed_tetrahedron_statistics():
    space = TriangleSpace((1, 1, 1), 2)
    o, x, y, z = (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)
    # Outward-oriented faces of the corner tetrahedron.
    faces = [_oriented(space, o, y, x), _oriented(space, o, x, z), _oriented(space, o, z, y), _oriented(space, x, y, z)]
    stats = mesh_statistics(SurfaceMesh.from_faces(space, faces))
    assert (stats.n_vertices, stats.n_edges, stats.n_faces) == (4, 6, 4)
    assert stats.euler_characteristic == 2 and stats.components == 1
    assert stats.boundary_edges == 0 and stats.non_manifold_edges == 0 and stats.self_intersections == 0


def test_two_separate_squares_are_two_components():
    space = TriangleSpace((3, 1, 0), 2)
    faces = [
        _oriented(space, (0, 0, 0), (1, 0, 0), (1, 1, 0)),
        _oriented(space, (0, 0, 0), (1, 1, 0), (0, 1, 0)),
        _oriented(space, (2, 0, 0), (3, 0, 0), (3, 1, 0)),
    ]
    stats = mesh_statistics(SurfaceMesh.from_faces(space, faces))
    assert stats.components == 2 and stats.euler_characteristic == 2
    assert stats.boundary_edges == 4 + 3


@pytest.mark.parametrize(
    "p, q, expected",
    [
        # q pierces p through its interior.
        ([(0, 0, 0), (4, 0, 0), (0, 4, 0)], [(1, 1, -1), (1, 1, 1), (3, 3, 5)], True),
        # Disjoint, parallel planes.
        ([(0, 0, 0), (4, 0, 0), (0, 4, 0)], [(0, 0, 1), (4, 0, 1), (0, 4, 1)], False),
        # Shared edge, not coplanar: proper.
        ([(0, 0, 0), (2, 0, 0), (0, 2, 0)], [(0, 0, 0), (2, 0, 0), (0, 0, 2)], False),
        # Shared edge, coplanar on the other side: proper.
        ([(0, 0, 0), (2, 0, 0), (0, 2, 0)], [(0, 0, 0), (2, 0, 0), (2, -2, 0)], False),
        # Shared edge, coplanar on the same side (folded flat): improper.
        ([(0, 0, 0), (2, 0, 0), (0, 2, 0)], [(0, 0, 0), (2, 0, 0), (1, 1, 0)], True),
        # Shared vertex only, touching there: proper.
        ([(0, 0, 0), (2, 0, 0), (0, 2, 0)], [(0, 0, 0), (-2, 0, 1), (0, -2, 1)], False),
        # Shared vertex, the other triangle runs through p's interior from there: improper.
        ([(0, 0, 0), (2, 0, 0), (0, 2, 0)], [(0, 0, 0), (2, 2, 1), (2, 2, -1)], True),
        # Shared vertex, coplanar, overlapping wedge: improper.
        ([(0, 0, 0), (4, 0, 0), (0, 4, 0)], [(0, 0, 0), (1, 3, 0), (3, 1, 0)], True),
        # Touching at a point that is not a shared vertex (q's vertex on p's edge): improper contact.
        ([(0, 0, 0), (4, 0, 0), (0, 4, 0)], [(2, 0, 0), (2, -2, 1), (2, -2, -1)], True),
        # Crossing edges of two triangles in one plane.
        ([(0, 0, 0), (4, 0, 0), (0, 4, 0)], [(3, 3, 0), (-1, 1, 0), (1, -1, 0)], True),
    ],
)
def test_triangles_intersect_cases(p, q, expected):
    p, q = np.array(p), np.array(q)
    assert triangles_intersect(p, q) is expected
    assert triangles_intersect(q, p) is expected


_coord = st.integers(-2, 2)
_point = st.tuples(_coord, _coord, _coord)


def _triangle(points):
    a, b, c = (np.array(v) for v in points)
    return np.any(np.cross(b - a, c - a) != 0)


@settings(max_examples=60, deadline=None)
@given(st.lists(_point, min_size=3, max_size=3, unique=True), st.lists(_point, min_size=3, max_size=3, unique=True))
def test_triangles_intersect_is_symmetric_and_order_free(p, q):
    if not (_triangle(p) and _triangle(q)):
        return
    p, q = np.array(p), np.array(q)
    expected = triangles_intersect(p, q)
    assert triangles_intersect(q, p) == expected
    for perm in itertools.islice(itertools.permutations(range(3)), 1, None, 2):
        assert triangles_intersect(p[list(perm)], q[::-1]) == expected
    # A translate far away never intersects; the triangle with itself always does.
    assert not triangles_intersect(p, q + np.array([10, 0, 0]))
    assert triangles_intersect(p, p.copy())


@settings(max_examples=60, deadline=None)
@given(st.lists(_point, min_size=3, max_size=3, unique=True), st.lists(_point, min_size=3, max_size=3, unique=True))
def test_intersection_agrees_with_dense_sampling_when_sampling_finds_a_point(p, q):
    """Any point of a rational grid on p outside the shared face that lies in q (exactly) forces a True."""
    from fractions import Fraction

    if not (_triangle(p) and _triangle(q)):
        return
    P, Q = np.array(p), np.array(q)
    own = [k for k in range(3) if tuple(p[k]) not in set(q)]
    n = 4
    found = False
    for i in range(n + 1):
        for j in range(n + 1 - i):
            a = [Fraction(i, n), Fraction(j, n), Fraction(n - i - j, n)]
            if sum(a[k] for k in own) == 0:
                continue  # in the shared vertex or edge
            point = [sum(a[k] * int(P[k][d]) for k in range(3)) for d in range(3)]
            found = found or _in_triangle(point, Q)
    if found:
        assert triangles_intersect(P, Q)


def _in_triangle(point, tri):
    """Exact point-in-triangle test (coplanarity + barycentric signs)."""
    from fractions import Fraction

    a, b, c = ([Fraction(int(x)) for x in v] for v in tri)

    def sub(u, v):
        return [x - y for x, y in zip(u, v, strict=True)]

    def cross(u, v):
        return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]

    def dot(u, v):
        return sum(x * y for x, y in zip(u, v, strict=True))

    n = cross(sub(b, a), sub(c, a))
    if dot(n, sub(point, a)) != 0:
        return False
    signs = [dot(n, cross(sub(v, u), sub(point, u))) for u, v in ((a, b), (b, c), (c, a))]
    return all(s >= 0 for s in signs) or all(s <= 0 for s in signs)


def test_self_intersections_of_a_mesh():
    space = TriangleSpace((2, 2, 2), 3)
    a = _oriented(space, (0, 0, 1), (1, 0, 1), (0, 1, 1))
    b = _oriented(space, (0, 0, 0), (1, 1, 1), (0, 0, 1))  # shares (0,0,1) with a, then runs through a's interior
    c = _oriented(space, (0, 0, 1), (0, 1, 1), (1, 0, 1))  # a reversed: overlaps a completely
    d = _oriented(space, (2, 2, 2), (2, 1, 2), (1, 2, 2))  # far away
    e = _oriented(space, (1, 0, 1), (2, 0, 1), (1, 1, 1))  # coplanar with a, shares a vertex with a and b: proper
    assert self_intersections(space, [a, b, c, d, e]) == [(0, 1), (0, 2), (1, 2)]
    stats = mesh_statistics(SurfaceMesh.from_faces(space, [a, b, c, d, e]))
    assert stats.self_intersections == 3 and stats.intersecting_pairs == [(0, 1), (0, 2), (1, 2)]


@pytest.fixture(scope="module")
def solved_flat_square():
    space = TriangleSpace((2, 2, 1), 2)
    model = build_model(space, rectangle(space, 2, 2, conormal="inward"))
    return solve_lp(model)


def test_mesh_of_the_flat_square(solved_flat_square):
    mesh = SurfaceMesh.from_result(solved_flat_square)
    stats = mesh_statistics(mesh)
    assert stats.n_faces == 8 and stats.n_vertices == 9
    assert stats.euler_characteristic == 1 and stats.components == 1  # a disc
    assert stats.boundary_matches is True and stats.boundary_edges == 8
    assert stats.self_intersections == 0 and stats.non_manifold_edges == 0
    assert not mesh.fractional.any()
    assert "equals the prescribed boundary" in str(stats)


def test_write_and_read_back_meshes(solved_flat_square, tmp_path):
    mesh = SurfaceMesh.from_result(solved_flat_square)
    for suffix in (".obj", ".ply"):
        path = write_mesh(mesh, tmp_path / f"square{suffix}")
        back = meshio.read(path)
        assert len(back.points) == 9
        faces = back.cells_dict["triangle"]
        assert faces.shape == (8, 3)
        assert np.allclose(back.points[faces], mesh.coordinates[mesh.local_faces])
        values = json.loads(path.with_name(path.name + ".values.json").read_text())
        assert [v["exact"] for v in values] == ["1"] * 8
    with pytest.raises(ValueError, match="must end in .obj or .ply"):
        write_mesh(mesh, tmp_path / "square.stl")


def test_png_with_fractional_faces(tmp_path):
    space = TriangleSpace((1, 1, 1), 2)
    faces = [_oriented(space, (0, 0, 0), (1, 0, 0), (1, 1, 0)), _oriented(space, (0, 0, 0), (1, 0, 0), (0, 0, 1))]
    mesh = SurfaceMesh.from_faces(space, faces, values=[1.0, 0.5])
    assert mesh.fractional.tolist() == [False, True]
    path = render_png(mesh, tmp_path / "m.png", title="test")
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
