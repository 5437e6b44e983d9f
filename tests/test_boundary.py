"""Boundaries and conormal constraints: surfaces built by hand satisfy D x = r' and B x = r; bad input is named."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tumcheck.boundary import (
    circle,
    from_curves,
    load_boundary,
    parallel_loops,
    parse_boundary,
    rectangle,
    rhs_b,
    rhs_d,
)
from tumcheck.energy import mesh_willmore_energy, objective
from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import constraint_matrix_b, constraint_matrix_d


# ------------------------------------------------------------------ helpers
def oriented_ids(space, triangles):
    """Oriented ids of triangles given as three lattice points each, in cyclic order."""
    return np.array([space.oriented_id([space.point_id(p) for p in tri]) for tri in triangles])


def surface_indicator(space, quads, surface):
    """x over D's columns: the surface's triangles, and for each of its interior edges the one adjacent pair."""
    chosen = np.zeros(space.n_oriented, dtype=bool)
    chosen[surface] = True
    pairs = chosen[quads.plus] & chosen[quads.minus]
    # Each edge of these surfaces carries at most one pair (embedded, consistently oriented).
    assert np.bincount(quads.edge[pairs], minlength=space.n_edges).max(initial=0) <= 1
    return np.concatenate([chosen, pairs]).astype(np.int64)


def check_surface(boundary, surface):
    """D x = r', B x = r, and J is part of the surface; returns x."""
    space = boundary.space
    D = constraint_matrix_d(space)
    x = surface_indicator(space, D.quadrangles, surface)
    assert set(boundary.fixed_triangles.tolist()) <= set(np.asarray(surface).tolist())
    assert np.array_equal(D.matrix @ x, rhs_d(boundary))
    B = constraint_matrix_b(space).matrix
    assert np.array_equal(B @ x[: space.n_oriented], rhs_b(boundary))
    return x


def kuhn_filling(cells, z, clockwise=False):
    """Triangles of unit squares (i, j) split along their (1, 1) diagonal, counter-clockwise seen from +z."""
    triangles = []
    for i, j in cells:
        a, b, c, d = (i, j, z), (i + 1, j, z), (i + 1, j + 1, z), (i, j + 1, z)
        triangles += [(a, b, c), (a, c, d)]
    return [t[::-1] for t in triangles] if clockwise else triangles


def walls(loop_xy, z_low, z_high):
    """A vertical band over a counter-clockwise loop.

    Per step p -> q and level k: triangles (p_k, q_k, p_k+1) and (q_k, q_k+1, p_k+1).
    """
    triangles = []
    for (px, py), (qx, qy) in zip(loop_xy, loop_xy[1:] + loop_xy[:1], strict=True):
        for k in range(z_low, z_high):
            p0, q0, p1, q1 = (px, py, k), (qx, qy, k), (px, py, k + 1), (qx, qy, k + 1)
            triangles += [(p0, q0, p1), (q0, q1, p1)]
    return triangles


def rectangle_loop(width, height, x0=0, y0=0):
    return (
        [(x0 + i, y0) for i in range(width)]
        + [(x0 + width, y0 + j) for j in range(height)]
        + [(x0 + width - i, y0 + height) for i in range(width)]
        + [(x0, y0 + height - j) for j in range(height)]
    )


# ------------------------------------------------ surfaces built by hand
def test_flat_square_with_inward_conormals_is_feasible_with_zero_energy():
    """Issue item 7: the flat 2x2 square, hand-triangulated, satisfies D x = r' and B x = r at energy 0."""
    space = TriangleSpace(shape=(2, 2, 1), max_edge_sq=2)
    boundary = rectangle(space, 2, 2, conormal="inward")
    by_hand = [
        ((0, 0, 0), (1, 0, 0), (1, 1, 0)),
        ((0, 0, 0), (1, 1, 0), (0, 1, 0)),
        ((1, 0, 0), (2, 0, 0), (2, 1, 0)),
        ((1, 0, 0), (2, 1, 0), (1, 1, 0)),
        ((0, 1, 0), (1, 1, 0), (1, 2, 0)),
        ((0, 1, 0), (1, 2, 0), (0, 2, 0)),
        ((1, 1, 0), (2, 1, 0), (2, 2, 0)),
        ((1, 1, 0), (2, 2, 0), (1, 2, 0)),
    ]
    surface = oriented_ids(space, by_hand)
    x = check_surface(boundary, surface)
    quads = space.quadrangles()
    assert x[space.n_oriented :].sum() == 8  # interior edges: 4 diagonals and 4 inner unit edges
    assert objective(space, quads, "willmore") @ x == 0.0
    assert objective(space, quads, "area") @ x == pytest.approx(4.0)
    # J: the corner triangles hold two segments each, the others one.
    assert boundary.fixed_triangles.size == 6
    assert np.array_equal(rhs_d(boundary).sum(), 8)


def test_flat_filling_with_the_other_diagonal_misses_the_conormal_triangles():
    """The rule picks Kuhn triangles; a filling along the (1, -1) diagonals does not contain J, so it is excluded."""
    space = TriangleSpace(shape=(1, 1, 0), max_edge_sq=2)
    boundary = rectangle(space, 1, 1)
    other = oriented_ids(space, [((0, 0, 0), (1, 0, 0), (0, 1, 0)), ((1, 0, 0), (1, 1, 0), (0, 1, 0))])
    D = constraint_matrix_d(space)
    x = surface_indicator(space, D.quadrangles, other)
    assert not np.array_equal(D.matrix @ x, rhs_d(boundary))
    assert np.array_equal(constraint_matrix_b(space).matrix @ x[: space.n_oriented], rhs_b(boundary))


@settings(max_examples=15, deadline=None)
@given(st.integers(1, 3), st.integers(1, 3), st.integers(0, 1), st.integers(0, 1), st.integers(0, 1))
def test_rectangle_flat_filling_feasible(width, height, x0, y0, z):
    space = TriangleSpace(shape=(x0 + width, y0 + height, 1), max_edge_sq=2)
    boundary = rectangle(space, width, height, origin=(x0, y0, z))
    cells = [(x0 + i, y0 + j) for i in range(width) for j in range(height)]
    x = check_surface(boundary, oriented_ids(space, kuhn_filling(cells, z)))
    assert objective(space, space.quadrangles()) @ x == 0.0
    assert boundary.n_segments == 2 * (width + height)


@pytest.mark.parametrize("radius, center", [(1, (2, 2, 0)), (2, (2, 2, 0)), (2.5, (3, 3, 0)), (2.9, (3.2, 2.7, 0))])
def test_circle_flat_filling_feasible(radius, center):
    space = TriangleSpace(shape=(6, 6, 0), max_edge_sq=2)
    boundary = circle(space, radius, center)
    cx, cy, z = center
    cells = [(i, j) for i in range(6) for j in range(6) if (i + 0.5 - cx) ** 2 + (j + 0.5 - cy) ** 2 <= radius**2]
    x = check_surface(boundary, oriented_ids(space, kuhn_filling(cells, z)))
    assert objective(space, space.quadrangles()) @ x == 0.0
    # The curve is a closed staircase of unit steps around these squares.
    pts = space.points[boundary.segment_points]
    assert np.all(np.abs(pts[:, 1] - pts[:, 0]).sum(axis=1) == 1)
    assert boundary.n_segments == 4 * len(cells) - 2 * sum(
        ((i + 1, j) in cells) + ((i, j + 1) in cells) for i, j in cells
    )


def test_open_box_with_up_conormals_is_feasible_with_closed_form_energy():
    """Walls of height 1 over a W x H rectangle plus a flat lid: right-angle folds on the rim and at the corners.

    Each of the 2 (W + H) rim edges and the 4 vertical corner edges joins two triangles of area 1/2 at a right
    angle: weight 3 * 1 / 1 * 1/2 = 1.5, so the energy is 3 (W + H) + 6.
    """
    width, height = 2, 3
    space = TriangleSpace(shape=(width, height, 1), max_edge_sq=2)
    boundary = rectangle(space, width, height, conormal="up")
    loop = rectangle_loop(width, height)
    lid = kuhn_filling([(i, j) for i in range(width) for j in range(height)], 1)
    box = walls(loop, 0, 1) + lid
    surface = oriented_ids(space, box)
    x = check_surface(boundary, surface)
    energy = objective(space, space.quadrangles(), "willmore") @ x
    assert energy == pytest.approx(3 * (width + height) + 6, abs=1e-12)
    assert mesh_willmore_energy(space.points, space.oriented_vertices(surface)) == pytest.approx(energy)
    # J triangles are vertical with their third vertex above the plane.
    normals = space.integer_normals(boundary.conormal_triangles)
    assert np.all(normals[:, 2] == 0)
    assert np.all(space.points[space.oriented_vertices(boundary.conormal_triangles)][:, :, 2].max(axis=1) == 1)


def test_down_conormals_point_below():
    space = TriangleSpace(shape=(2, 2, 2), max_edge_sq=2)
    boundary = rectangle(space, 2, 2, origin=(0, 0, 1), conormal="down")
    z = space.points[space.oriented_vertices(boundary.conormal_triangles)][:, :, 2]
    assert np.all(z.min(axis=1) == 0) and np.all(z.max(axis=1) == 1)
    assert np.all(space.integer_normals(boundary.conormal_triangles)[:, 2] == 0)


def test_outward_conormals_lie_outside():
    space = TriangleSpace(shape=(3, 3, 0), max_edge_sq=2)
    boundary = rectangle(space, 1, 1, origin=(1, 1, 0), conormal="outward")
    corners = space.points[space.oriented_vertices(boundary.conormal_triangles)]
    centroid = corners.mean(axis=1)
    assert np.all(np.any((centroid[:, :2] < 1) | (centroid[:, :2] > 2), axis=1))
    # Oriented to induce the (counter-clockwise) boundary: normals point down.
    assert np.all(space.integer_normals(boundary.conormal_triangles)[:, 2] < 0)


def test_parallel_loops_admit_the_tube_and_two_facing_disks():
    width, height = 2, 1
    space = TriangleSpace(shape=(width, height, 2), max_edge_sq=2)
    loop = rectangle_loop(width, height)
    tube_boundary = parallel_loops(space, width, height, 0, 2, conormal="toward")
    tube = oriented_ids(space, walls(loop, 0, 2))
    x = check_surface(tube_boundary, tube)
    # Only the 4 vertical corner edges fold (right angles, 2 levels each): 8 * 1.5.
    assert objective(space, space.quadrangles()) @ x == pytest.approx(12.0)

    disk_boundary = parallel_loops(space, width, height, 0, 2, conormal="inward")
    cells = [(i, j) for i in range(width) for j in range(height)]
    disks = oriented_ids(space, kuhn_filling(cells, 0) + kuhn_filling(cells, 2, clockwise=True))
    x = check_surface(disk_boundary, disks)
    assert objective(space, space.quadrangles()) @ x == 0.0
    assert np.array_equal(rhs_b(tube_boundary), rhs_b(disk_boundary))


def test_rhs_vectors_match_segments():
    space = TriangleSpace(shape=(3, 3, 1), max_edge_sq=3)
    boundary = rectangle(space, 3, 2, conormal="up")
    r = rhs_b(boundary)
    assert np.count_nonzero(r) == boundary.n_segments
    u, v = space.edges[boundary.segment_edges].T
    start, end = boundary.segment_points.T
    assert np.array_equal(r[boundary.segment_edges], np.where((u == start) & (v == end), 1, -1))
    r_prime = rhs_d(boundary)
    assert r_prime.sum() == boundary.n_segments
    flags = 3 * boundary.conormal_triangles + boundary.conormal_sides
    assert np.array_equal(
        space.triangle_edges[boundary.conormal_triangles // 2, boundary.conormal_sides], boundary.segment_edges
    )
    # Each conormal triangle induces its segment's direction.
    assert np.array_equal(
        space.side_signs(boundary.conormal_triangles)[np.arange(len(flags)), boundary.conormal_sides],
        boundary.segment_signs,
    )


def test_json_round_trip_with_listed_triangles(tmp_path):
    space = TriangleSpace(shape=(2, 2, 1), max_edge_sq=2)
    chosen = rectangle(space, 2, 1, conormal="up")
    curve = [space.points[p].tolist() for p in chosen.curves[0]]
    triangles = [space.points[space.oriented_vertices(t)].tolist() for t in chosen.conormal_triangles]
    path = tmp_path / "b.json"
    path.write_text(json.dumps({"name": "listed", "curves": [curve + curve[:1]], "conormal_triangles": [triangles]}))
    loaded = load_boundary(space, path)
    assert loaded.conormal == "given" and loaded.name == "listed"
    assert np.array_equal(loaded.conormal_triangles, chosen.conormal_triangles)
    assert np.array_equal(loaded.conormal_sides, chosen.conormal_sides)
    assert np.array_equal(loaded.segment_edges, chosen.segment_edges)
    keyword = tmp_path / "k.json"
    keyword.write_text(json.dumps({"curves": [curve + curve[:1]], "conormal": "up"}))
    assert np.array_equal(parse_boundary(space, str(keyword)).conormal_triangles, chosen.conormal_triangles)
    assert parse_boundary(space, str(keyword), "inward").conormal == "inward"


def test_parse_boundary_specs():
    space = TriangleSpace(shape=(4, 4, 2), max_edge_sq=2)
    rect = parse_boundary(space, "rect:4x4")
    assert rect.name == "rect:4x4+0+0@0" and rect.n_segments == 16
    moved = parse_boundary(space, "rect:2x2+1+1@2", "down")
    assert moved.name == "rect:2x2+1+1@2" and moved.conormal == "down"
    assert set(space.points[moved.curves[0]][:, 2].tolist()) == {2}
    round_one = parse_boundary(space, "circle:2")
    assert round_one.name == "circle:2+2+2@0"
    loops = parse_boundary(space, "loops:2x2@0:2", "toward")
    assert len(loops.curves) == 2 and loops.n_segments == 16


# -------------------------------------------------------------- bad input
SPACE = TriangleSpace(shape=(2, 2, 1), max_edge_sq=2)
SQUARE = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 0)]


@pytest.mark.parametrize(
    "curves, kwargs, message",
    [
        (
            [[(0, 0, 0), (2, 0, 0), (2, 1, 0), (0, 1, 0), (0, 0, 0)]],
            {},
            r"curve 0 segment 0 \(0,0,0\)->\(2,0,0\) is not an edge of the dictionary .*squared length 4",
        ),
        ([[(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]], {}, r"curve 0 does not close: it starts at \(0,0,0\)"),
        ([[(0, 0, 0), (1, 0, 0), (1, 3, 0), (0, 0, 0)]], {}, r"curve 0 point 2 \(1,3,0\) is outside the box"),
        (
            [SQUARE, [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1), (0, 0, 1)]],
            {"conormal": "up"},
            r"no dictionary triangle gives curve 1 segment 0 \(0,0,1\)->\(1,0,1\) the conormal 'up'",
        ),
        ([SQUARE], {"conormal": "down"}, r"curve 0 segment 0 .* the conormal 'down'"),
        ([SQUARE, SQUARE[::-1]], {}, r"curve 1 segment 0 \(0,0,0\)->\(0,1,0\) uses the same edge as curve 0 segment 3"),
        ([[(0, 0, 0), (1, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 0)]], {}, r"curve 0 segment 1 .* has zero length"),
        ([[(0, 0, 0), (1, 0, 0), (0, 0, 0)]], {}, r"curve 0 has 2 segments"),
        ([[(0, 0, 0), (1, 0.5, 0), (0, 1, 0), (0, 0, 0)]], {}, r"curve 0 point 1 .* is not an integer lattice point"),
        ([[(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 0)]], {}, r"curve 0 is not horizontal"),
        ([SQUARE], {"conormal": "sideways"}, r"unknown conormal 'sideways'"),
        ([SQUARE], {"conormal": "toward"}, r"curve 0 lies at the middle height"),
        ([[(0, 0, 0), (1, 1, 0), (0, 0, 1)]], {}, r"does not close"),
    ],
)
def test_bad_curves_are_named(curves, kwargs, message):
    with pytest.raises(InputError, match=message) as info:
        from_curves(SPACE, curves, **kwargs)
    assert "\n" not in str(info.value)


def test_segment_without_triangle_is_not_an_edge():
    line = TriangleSpace(shape=(3, 0, 0), max_edge_sq=2)
    with pytest.raises(InputError, match="is not an edge of the dictionary .*no dictionary triangle has it"):
        from_curves(line, [[(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 0, 0)]])


def listed(*triangles_per_segment):
    return {"conormal_triangles": [list(triangles_per_segment)]}


GOOD = [
    [(0, 0, 0), (1, 0, 0), (1, 1, 0)],
    [(1, 0, 0), (1, 1, 0), (0, 0, 0)],
    [(1, 1, 0), (0, 1, 0), (0, 0, 0)],
    [(0, 1, 0), (0, 0, 0), (1, 1, 0)],
]


@pytest.mark.parametrize(
    "triangles, message",
    [
        (
            [[(0, 0, 0), (1, 0, 0), (0, 2, 0)], *GOOD[1:]],
            r"conormal triangle of curve 0 segment 0 \(0,0,0\)->\(1,0,0\), \(0,0,0\)->\(1,0,0\)->\(0,2,0\), "
            r"is not in the dictionary",
        ),
        (
            [GOOD[0], [(1, 1, 0), (1, 0, 0), (0, 0, 0)], *GOOD[2:]],
            r"conormal triangle of curve 0 segment 1 \(1,0,0\)->\(1,1,0\), .* has the wrong orientation: "
            r"it runs \(1,1,0\)->\(1,0,0\)",
        ),
        ([GOOD[0], GOOD[2], *GOOD[2:]], r"conormal triangle of curve 0 segment 1 .* does not contain the segment"),
        ([[(0, 0, 0), (1, 0, 0), (1, 3, 0)], *GOOD[1:]], r"has point \(1,3,0\) outside the box"),
        (GOOD[:3], r"lists 3 triangles for 4 segments"),
        ([[(0, 0, 0), (1, 0, 0)], *GOOD[1:]], r"must have 3 points"),
    ],
)
def test_bad_conormal_triangles_are_named(triangles, message):
    with pytest.raises(InputError, match=message) as info:
        from_curves(SPACE, [SQUARE], **listed(*triangles))
    assert "\n" not in str(info.value)


def test_listed_conormal_triangles_accepted():
    boundary = from_curves(SPACE, [SQUARE], **listed(*GOOD))
    assert boundary.conormal == "given"
    assert np.array_equal(boundary.conormal_triangles, rectangle(SPACE, 1, 1).conormal_triangles)


@pytest.mark.parametrize(
    "content, message",
    [
        ("{not json", r"is not valid JSON"),
        ("[1, 2]", r"must hold a JSON object"),
        ('{"curve": []}', r"unknown key 'curve'"),
        ('{"name": "x"}', r"needs a 'curves' list"),
        (json.dumps({"curves": [SQUARE], "conormal": "up", "conormal_triangles": [GOOD]}), r"gives both"),
        (json.dumps({"curves": [SQUARE[:-1]]}), r"b\.json: curve 0 does not close"),
        (json.dumps({"curves": [SQUARE], "conormal": "up"}), r"b\.json: no dictionary triangle gives curve 0"),
    ],
)
def test_bad_json_files_are_named(tmp_path, content, message):
    path = tmp_path / "b.json"
    path.write_text(content)
    with pytest.raises(InputError, match=message) as info:
        load_boundary(TriangleSpace(shape=(2, 2, 0), max_edge_sq=2), path)
    assert "\n" not in str(info.value)


def test_json_file_errors_outside_the_content(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        load_boundary(SPACE, tmp_path / "missing.json")
    path = tmp_path / "b.json"
    path.write_text(json.dumps({"curves": [SQUARE], "conormal_triangles": [GOOD]}))
    with pytest.raises(InputError, match="lists its conormal triangles; conormal='up' cannot apply"):
        parse_boundary(SPACE, str(path), "up")


@pytest.mark.parametrize(
    "spec, message",
    [
        ("square:2", r"unknown boundary spec 'square:2'"),
        ("rect:0x2", r"width=0 must be a positive integer"),
        ("rect:4x4", r"curve 0 point 3 \(3,0,0\) is outside the box"),
        ("circle:0.2", r"contains no unit-square centre"),
        ("circle:2", r"outside the box"),
        ("loops:1x1@1:0", r"z_low=1 must be below z_high=0"),
        ("loops:1x1@0:3", r"outside the box"),
    ],
)
def test_bad_specs_are_named(spec, message):
    with pytest.raises(InputError, match=message):
        parse_boundary(SPACE, spec)
