"""Theorem 1: the walk searches against independent checkers, the rebuilt Fig. 4, minimal violators."""

from itertools import combinations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tumcheck.camion import is_eulerian, violates_camion
from tumcheck.certificate import verify_certificate
from tumcheck.determinants import bareiss_determinant, exhaustive_tu
from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import constraint_matrix_b, constraint_matrix_d
from tumcheck.theorem1 import (
    b_hole_search,
    fans,
    minimal_violator,
    odd_hole_search,
    printed_table_facts,
    reconstruct_fig4,
    smallest_embedding,
    smallest_subdictionary,
    subdictionary_d,
    twisted_walk_types,
)

SQUARE = TriangleSpace((1, 1, 0), 2)
CUBE = TriangleSpace((1, 1, 1), 2)


def _is_hole(entries) -> bool:
    a = np.asarray(entries)
    return bool(np.all((a != 0).sum(axis=0) == 2) and np.all((a != 0).sum(axis=1) == 2))


# ------------------------------------------------------------ sub-dictionaries
def test_subdictionary_matrix_is_the_submatrix_of_the_space():
    full = constraint_matrix_d(CUBE).matrix.toarray()
    sub = subdictionary_d(CUBE, [0, 1, 5, 17, 40, 41])
    assert np.array_equal(sub.matrix.toarray(), full[np.ix_(sub.rows, sub.cols)])
    # Its quadrangles are exactly the space's quadrangles with both triangles chosen.
    quads = CUBE.quadrangles()
    chosen = set(sub.oriented.tolist())
    expected = [q for q in range(quads.size) if quads.plus[q] in chosen and quads.minus[q] in chosen]
    assert sub.quadrangle_index.tolist() == expected


def test_subdictionary_rejects_unknown_ids():
    with pytest.raises(InputError, match="oriented triangle id 64"):
        subdictionary_d(CUBE, [3, 64])


# ----------------------------------------------------------- abstract walks
def test_twisted_walks_need_four_triangles_and_a_bounce():
    assert [len(twisted_walk_types(t)) for t in (1, 2, 3)] == [0, 0, 0]
    assert twisted_walk_types(4, bounces=False) == []
    walks = twisted_walk_types(4)
    assert walks and all(any(a[0] == b[0] for a, b in zip(w, w[1:] + w[:1], strict=True)) for w in walks)


def test_twisted_cycles_of_five_distinct_triangles_are_five_vertex_moebius_strips():
    walks = twisted_walk_types(5, distinct=True, chordless=True)
    assert walks
    for w in walks:
        vertices = set().union(*(set(step[0]) for step in w))
        edges = {e for step in w for e in combinations(step[0], 2)}
        assert len(vertices) == 5 and len(edges) == 10  # all pairs: the 1-skeleton is K5
    assert twisted_walk_types(4, distinct=True) == []
    assert len(twisted_walk_types(5, distinct=True)) > len(walks)  # without the hole conditions, more types


# -------------------------------------------- walk search vs exhaustive search
def test_square_d_smallest_violator_agrees_with_exhaustive_search():
    walks = odd_hole_search(SQUARE)
    exhaustive = exhaustive_tu(constraint_matrix_d(SQUARE))
    assert walks.verdict == exhaustive.verdict == "NOT TU"
    assert walks.certificate.size == exhaustive.certificate.size == 9
    assert walks.certificate.determinant in (-2, 2)
    assert bareiss_determinant(walks.certificate.entries) == walks.certificate.determinant
    assert _is_hole(walks.certificate.entries)


@pytest.mark.parametrize(
    "space, matrix, drop",
    [
        (SQUARE, "D", True),
        (SQUARE, "B", False),
        (TriangleSpace((2, 2, 0), 2), "B", False),
        (TriangleSpace((2, 1, 0), 2), "D", True),
    ],
)
def test_tu_verdicts_agree_with_exhaustive_search(space, matrix, drop):
    labelled = constraint_matrix_d(space, drop) if matrix == "D" else constraint_matrix_b(space)
    walks = odd_hole_search(space, drop_flat_folds=drop) if matrix == "D" else b_hole_search(space)
    assert walks.verdict == "TU" and walks.proof
    assert exhaustive_tu(labelled, time_limit=60).verdict == "TU"


@settings(max_examples=25, deadline=None)
@given(ids=st.lists(st.integers(0, 63), min_size=1, max_size=9, unique=True), drop=st.booleans())
def test_walk_search_agrees_with_exhaustive_search_on_random_subdictionaries(ids, drop):
    sub = subdictionary_d(CUBE, ids, drop)
    walks = odd_hole_search(sub)
    exhaustive = exhaustive_tu(sub.matrix, time_limit=60)
    assert exhaustive.verdict in ("TU", "NOT TU")
    assert walks.verdict == exhaustive.verdict
    if walks.verdict == "NOT TU":
        assert walks.certificate.size == exhaustive.certificate.size


@settings(max_examples=10, deadline=None)
@given(
    shape=st.tuples(st.integers(1, 2), st.integers(1, 2), st.integers(0, 1)),
    k=st.integers(2, 3),
)
def test_b_walk_search_agrees_with_cmr(shape, k):
    from tumcheck.cmr import cmr_tu

    space = TriangleSpace(shape, k)
    walks = b_hole_search(space)
    oracle = cmr_tu(constraint_matrix_b(space), time_limit=60)
    assert walks.verdict == oracle.verdict
    if walks.verdict == "NOT TU":
        assert walks.certificate.size <= oracle.certificate.size


def test_cube_minimal_violators():
    rows = {
        (m, k, d): minimal_violator(m, (1, 1, 1), k, d)
        for m, k, d in [("D", 2, False), ("D", 2, True), ("D", 3, False), ("D", 3, True), ("B", 2, False)]
    }
    assert {key: row["size"] for key, row in rows.items()} == {
        ("D", 2, False): 9,
        ("D", 2, True): 11,
        ("D", 3, False): 9,
        ("D", 3, True): 11,
        ("B", 2, False): 6,
    }
    for row in rows.values():
        assert row["verdict"].stats["minimal"] and row["determinant"] in (-2, 2)
    assert minimal_violator("B", (1, 1, 1), 3)["size"] == 5


@pytest.mark.heavy
@pytest.mark.parametrize("matrix, k, drop", [("D", 2, False), ("D", 2, True), ("B", 2, False), ("B", 3, False)])
def test_cube_minimality_confirmed_by_exhaustive_search(matrix, k, drop):
    row = minimal_violator(matrix, (1, 1, 1), k, drop, confirm=True)
    assert row["exhaustive"]["confirms"], row["exhaustive"]


@pytest.mark.slow  # 10-20 minutes each on 2 cores: beyond CI's budget, run with -m slow
@pytest.mark.parametrize("drop", [False, True])
def test_cube_3_minimality_confirmed_by_exhaustive_search(drop):
    row = minimal_violator("D", (1, 1, 1), 3, drop, confirm=True)
    assert row["exhaustive"]["confirms"], row["exhaustive"]


# ---------------------------------------------------------------- Fig. 4
def test_printed_table_cannot_be_taken_literally():
    facts = printed_table_facts()
    assert facts["printed_size"] == (19, 25)
    assert facts["missing_rows"] == ["(T1, e2)"]
    assert facts["no_common_edge"] == ["T6,15"]
    assert "(T11, e2)" in facts["odd_rows"]
    # e1 puts T1 and T5 on one side, e2 and e3 join T9 to both: an odd number of same-side contacts.
    sides = facts["edges"]
    same = [
        sides["e1"]["fan_sides"]["T1"] == sides["e1"]["fan_sides"]["T5"],
        sides["e2"]["fan_sides"]["T1"] == sides["e2"]["fan_sides"]["T9"],
        sides["e3"]["fan_sides"]["T5"] == sides["e3"]["fan_sides"]["T9"],
    ]
    assert sum(same) == 1
    assert facts["entry_sum"] % 4 == 2


def test_fans_are_tetrahedron_faces_around_a_vertex():
    space = TriangleSpace((1, 1, 1), 2)
    tri = space.triangles
    for v, t1, t5, t9 in fans(space):
        faces = [set(tri[t].tolist()) for t in (t1, t5, t9)]
        assert all(v in f for f in faces)
        assert len(set().union(*faces)) == 4
        assert all(len(a & b) == 2 for a, b in combinations(faces, 2))


@pytest.mark.parametrize("space, drop, size", [(SQUARE, False, 9), (CUBE, True, 11)])
def test_reconstruction_is_a_camion_violation_through_the_fan(space, drop, size):
    config = reconstruct_fig4(space, drop_flat_folds=drop)
    cert = config.certificate
    assert config.size == size
    d = constraint_matrix_d(space, drop)
    assert is_eulerian(d, cert.rows, cert.cols) and violates_camion(d, cert.rows, cert.cols)
    assert cert.total % 4 == 2 and cert.determinant in (-2, 2)
    # The paper's pattern: ... -> T5 -e3- T9 -e2- T1 -> ..., re-entering T5 through e1.
    t1, t5, t9 = config.fan
    walk = config.hole.walk
    te = space.triangle_edges
    assert [w[0] for w in walk[:3]] == [t5, t9, t1]
    e1, e2, e3 = config.fan_edges
    assert te[t5 // 2, walk[0][1]] == e1 and te[t5 // 2, walk[0][2]] == e3 and te[t9 // 2, walk[1][2]] == e2
    assert {config.labels[t] for t in config.fan} == {"T1", "T5", "T9"}
    assert config.row_name(cert.rows[0]) == "(T5, e1)"


def test_smallest_embeddings():
    config, log = smallest_embedding()
    assert tuple(config.space.shape) == (1, 1, 0) and config.space.max_edge_sq == 2
    found = next(i for i, e in enumerate(log) if e["result"].startswith("configuration"))
    assert all(entry["result"] == "no triangles" for entry in log[:found])
    config, log = smallest_embedding(drop_flat_folds=True)
    assert tuple(config.space.shape) == (1, 1, 1) and config.space.max_edge_sq == 2
    tried = [e for e in log if e["result"] != "no triangles"]
    assert all("D is TU" in e["result"] for e in tried if e is not log[-1] and e["points"] < 8)


def test_paper_configuration_alone_is_tu():
    from tumcheck.theorem1 import fan_configuration_verdict

    config = reconstruct_fig4(SQUARE)
    assert fan_configuration_verdict(config).verdict == "TU"


# -------------------------------------------------------- sub-dictionaries
def test_smallest_subdictionaries():
    flat = smallest_subdictionary(SQUARE)
    assert flat["size"] == 5 and flat["optimal"] and flat["subsets_tu"]
    no_folds = smallest_subdictionary(CUBE, drop_flat_folds=True)
    assert no_folds["size"] == 6 and no_folds["optimal"] and no_folds["subsets_tu"]


def test_no_four_triangles_of_the_square_have_d_non_tu():
    """Independent of the walk theory: every 4-triangle sub-dictionary of the square is TU (exhaustive)."""
    for ids in combinations(range(SQUARE.n_oriented), 4):
        assert exhaustive_tu(subdictionary_d(SQUARE, ids).matrix).verdict == "TU", ids
    five = [exhaustive_tu(subdictionary_d(SQUARE, ids).matrix).verdict for ids in combinations(range(8), 5)]
    assert "NOT TU" in five


# ------------------------------------------------------------- reproduction
def test_reproduce_theorem1_writes_verified_certificates(tmp_path):
    from tumcheck.cli import main

    assert main(["reproduce", "theorem1", "--out", str(tmp_path), "--no-progress"]) == 0
    text = (tmp_path / "theorem1.md").read_text()
    assert "cannot be the matrix of the proof" in text
    certs = sorted((tmp_path / "certificates").glob("*.json"))
    assert len(certs) == 10
    for path in certs:
        check = verify_certificate(path)
        assert check.ok, (path, check.reasons)
    for png in ("fig4.png", "fig4-no-flat-folds.png", "subdictionary.png", "subdictionary-no-flat-folds.png"):
        assert (tmp_path / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "(T5, e1)" in text and "**-2**" in text


@pytest.mark.parametrize("k, verdict", [(2, "TU"), (5, "NOT TU")])
def test_planar_d_without_flat_folds_depends_on_the_space(k, verdict):
    """Theorem 1 (b): a folded Moebius strip fits into the plane once max_edge_sq allows it."""
    result = odd_hole_search(TriangleSpace((2, 2, 0), k), drop_flat_folds=True)
    assert result.verdict == verdict
    if verdict == "NOT TU":
        assert result.certificate.size == 11


@pytest.mark.parametrize("matrix, k, drop", [("D", 2, False), ("D", 2, True), ("B", 2, False), ("B", 3, False)])
def test_no_hole_search_beats_the_proven_minimum(matrix, k, drop):
    """The generic hole search of tumcheck.holes never finds a violator smaller than the walk search's minimum."""
    from tumcheck.holes import find_unbalanced_hole

    labelled = constraint_matrix_d(CUBE if k == 2 else TriangleSpace((1, 1, 1), k), drop)
    if matrix == "B":
        labelled = constraint_matrix_b(TriangleSpace((1, 1, 1), k))
    theirs = find_unbalanced_hole(labelled, time_limit=60)
    ours = minimal_violator(matrix, (1, 1, 1), k, drop)
    assert theirs.verdict == "NOT TU"
    assert theirs.certificate.size >= ours["size"]
