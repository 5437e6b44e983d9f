"""Reference counts and structural properties of the triangle spaces and of B and D."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import build_matrix, constraint_matrix_b, constraint_matrix_d


@pytest.mark.parametrize(
    "shape, max_edge_sq, oriented, edges, b_shape, d_shape, d_flat_shape",
    [
        ((1, 1, 1), 2, 64, 24, (24, 64), (192, 448), (192, 304)),
        ((1, 1, 1), 3, 112, 28, (28, 112), (336, 1120), None),
    ],
)
def test_reference_counts(shape, max_edge_sq, oriented, edges, b_shape, d_shape, d_flat_shape):
    space = TriangleSpace(shape=shape, max_edge_sq=max_edge_sq)
    assert space.n_oriented == oriented
    assert space.n_edges == edges
    assert constraint_matrix_b(space).shape == b_shape
    assert constraint_matrix_d(space).shape == d_shape
    if d_flat_shape:
        assert constraint_matrix_d(space, drop_flat_folds=True).shape == d_flat_shape


def test_brute_force_triangle_enumeration_agrees():
    """The vectorized generator equals the definition applied to all point triples."""
    from itertools import combinations

    space = TriangleSpace(shape=(2, 1, 1), max_edge_sq=5)
    pts = space.points
    expected = []
    for a, b, c in combinations(range(space.n_points), 3):
        pa, pb, pc = pts[a], pts[b], pts[c]
        sq = [((pa - pb) ** 2).sum(), ((pb - pc) ** 2).sum(), ((pa - pc) ** 2).sum()]
        if max(sq) <= 5 and np.any(np.cross(pb - pa, pc - pa) != 0):
            expected.append((a, b, c))
    assert [tuple(t) for t in space.triangles] == expected


def test_plane_and_empty_spaces():
    plane = TriangleSpace(shape=(2, 2, 0), max_edge_sq=2)
    assert np.all(plane.points[:, 2] == 0)
    assert plane.n_triangles == 16
    empty = TriangleSpace(shape=(1, 1, 0), max_edge_sq=1)
    assert empty.n_triangles == 0
    assert constraint_matrix_d(empty).shape == (0, 0)


@pytest.mark.parametrize("bad", [dict(shape=(1, 1)), dict(shape=(1, -1, 1)), dict(max_edge_sq=0)])
def test_bad_parameters_are_named(bad):
    kwargs = dict(shape=(1, 1, 1), max_edge_sq=2) | bad
    with pytest.raises(ValueError, match="shape|max_edge_sq"):
        TriangleSpace(**kwargs)


def test_doubled_b_is_b_with_negated_copies():
    space = TriangleSpace(shape=(1, 1, 1), max_edge_sq=2)
    single = constraint_matrix_b(space).matrix.toarray()
    doubled = constraint_matrix_b(space, doubled=True).matrix.toarray()
    assert np.array_equal(doubled[0::2], single)
    assert np.array_equal(doubled[1::2], -single)


def test_b_times_d_relation_boundary_of_triangle():
    """Each B column is the boundary of its triangle: the three sides, signs summing to 1."""
    space = TriangleSpace(shape=(1, 1, 1), max_edge_sq=3)
    B = constraint_matrix_b(space).matrix.toarray()
    assert np.all(np.abs(B).sum(axis=0) == 3)
    assert np.all(B.sum(axis=0) == np.where(np.arange(space.n_oriented) % 2 == 0, 1, -1))


spaces = st.builds(
    TriangleSpace,
    shape=st.tuples(st.integers(0, 2), st.integers(0, 2), st.integers(0, 2)),
    max_edge_sq=st.integers(1, 6),
)


@settings(max_examples=40, deadline=None)
@given(spaces, st.booleans())
def test_d_column_structure(space, drop_flat_folds):
    D = constraint_matrix_d(space, drop_flat_folds=drop_flat_folds)
    dense_cols = D.matrix.tocsc()
    n_tri = space.n_oriented
    counts = np.diff(dense_cols.indptr)
    sums = np.asarray(dense_cols.sum(axis=0)).ravel()
    assert np.all(counts[:n_tri] == 3) and np.all(sums[:n_tri] == 3)
    assert np.all(counts[n_tri:] == 2) and np.all(sums[n_tri:] == -2)
    k = space.edge_triangle_counts().astype(np.int64)
    if not drop_flat_folds:
        assert D.quadrangles.size == int((k**2).sum())
    # Each quadrangle joins opposite orientations of one edge, at that edge's flag rows.
    quads = D.quadrangles
    signs = space.side_signs()
    assert np.all(signs[quads.plus, quads.plus_side] == 1)
    assert np.all(signs[quads.minus, quads.minus_side] == -1)
    assert np.all(space.triangle_edges[quads.plus // 2, quads.plus_side] == quads.edge)
    assert np.all(space.triangle_edges[quads.minus // 2, quads.minus_side] == quads.edge)


@settings(max_examples=40, deadline=None)
@given(spaces, st.data())
def test_canonical_ids_round_trip(space, data):
    if space.n_triangles == 0:
        return
    oriented = data.draw(st.integers(0, space.n_oriented - 1))
    vertices = space.oriented_vertices(oriented)
    assert space.oriented_id(vertices) == oriented
    rotated = np.roll(vertices, data.draw(st.integers(0, 2)))
    assert space.oriented_id(rotated) == oriented
    for k in range(3):
        edge = space.triangle_edges[oriented // 2, k]
        u, v = space.edges[edge]
        assert space.edge_id(v, u) == edge
        assert u < v and {u, v} <= set(vertices.tolist())
    point = data.draw(st.integers(0, space.n_points - 1))
    assert space.point_id(space.points[point]) == point


def test_missing_triangle_and_edge_are_named():
    space = TriangleSpace(shape=(1, 1, 1), max_edge_sq=1)
    with pytest.raises(KeyError, match="not in the dictionary"):
        space.triangle_id((0, 1, 2))
    with pytest.raises(KeyError, match="not an edge"):
        space.edge_id(0, 7)


def test_build_matrix_rejects_unknown_kind():
    with pytest.raises(ValueError, match="unknown matrix 'C'"):
        build_matrix((1, 1, 1), 2, "C")


def test_cli_build_writes_matrix_market(tmp_path, capsys):
    import scipy.io

    from tumcheck.cli import main

    out = tmp_path / "D.mtx"
    assert main(["build", "--shape", "1", "1", "1", "--max-edge-sq", "2", "--drop-flat-folds", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "D: 192 x 304" in printed
    assert scipy.io.mmread(out).shape == (192, 304)
    assert not (tmp_path / "D.mtx.labels.json").exists()  # labels come from the provenance in the header


def test_cli_bad_input_is_one_line(capsys):
    from tumcheck.cli import main

    assert main(["build", "--shape", "1", "1", "1", "--max-edge-sq", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "max_edge_sq" in err


def test_oriented_ids_agree_with_oriented_id_on_every_rotation_and_reversal():
    space = TriangleSpace(shape=(2, 1, 1), max_edge_sq=5)
    vertices = space.oriented_vertices()
    for rotation in ([0, 1, 2], [1, 2, 0], [2, 0, 1]):
        assert space.oriented_ids(vertices[:, rotation]).tolist() == list(range(space.n_oriented))
    reversed_ids = space.oriented_ids(vertices[:, [0, 2, 1]])
    assert reversed_ids.tolist() == [space.oriented_id(v) for v in vertices[:, [0, 2, 1]]]
    assert np.array_equal(reversed_ids, np.arange(space.n_oriented) ^ 1)
    # Three collinear points and a repeated vertex are no triangles; neither is anything in an empty dictionary.
    collinear = [space.point_id((0, 0, 0)), space.point_id((1, 0, 0)), space.point_id((2, 0, 0))]
    assert space.oriented_ids([collinear, [0, 1, 1]]).tolist() == [-1, -1]
    assert TriangleSpace(shape=(1, 1, 0), max_edge_sq=1).oriented_ids([[0, 1, 2]]).tolist() == [-1]
