"""Exact determinants and the minor searches, checked against the definition of total unimodularity."""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest
import scipy.io
import scipy.sparse as sp
import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from tumcheck.determinants import (
    SearchGraph,
    bareiss_determinant,
    entry_violation,
    exhaustive_tu,
    minor_search,
)
from tumcheck.errors import InputError
from tumcheck.matrices import build_matrix
from tumcheck.verdict import as_integer_matrix


# ------------------------------------------------------- brute-force reference
def all_minors(A: np.ndarray) -> dict[tuple[tuple[int, ...], tuple[int, ...]], int]:
    """Every minor of ``A`` by cofactor expansion along the first row (the definition; no elimination)."""
    A = np.asarray(A, dtype=object)
    m, n = A.shape
    minors: dict = {((), ()): 1}
    for k in range(1, min(m, n) + 1):
        for rows in itertools.combinations(range(m), k):
            rest = rows[1:]
            for cols in itertools.combinations(range(n), k):
                minors[rows, cols] = sum(
                    (-1) ** j * int(A[rows[0], c]) * minors[rest, cols[:j] + cols[j + 1 :]]
                    for j, c in enumerate(cols)
                    if A[rows[0], c]
                )
    return minors


def brute_force(A) -> tuple[bool, int | None]:
    """(is TU, order of a smallest square submatrix with determinant outside {-1, 0, 1})."""
    minors = all_minors(A)
    bad = [len(r) for (r, _), d in minors.items() if abs(d) > 1]
    return (not bad, min(bad) if bad else None)


def leibniz(M) -> int:
    """Determinant by the permutation expansion (Leibniz formula)."""
    n = len(M)
    total = 0
    for perm in itertools.permutations(range(n)):
        inversions = sum(perm[i] > perm[j] for i in range(n) for j in range(i + 1, n))
        term = (-1) ** inversions
        for i, p in enumerate(perm):
            term *= M[i][p]
        total += term
    return total


def assert_consistent(verdict, A):
    """A NOT TU certificate really is a submatrix of A with the stated determinant outside {-1, 0, 1}."""
    if verdict.verdict == "NOT TU":
        cert = verdict.certificate
        dense = np.asarray(A)
        sub = dense[np.ix_(cert.rows, cert.cols)]
        assert sub.tolist() == [list(r) for r in cert.entries]
        reference = leibniz(sub.tolist()) if cert.size <= 6 else int(sympy.Matrix(sub.tolist()).det())
        assert cert.determinant == reference
        assert abs(cert.determinant) > 1


ternary = st.integers(1, 7).flatmap(
    lambda m: st.integers(1, 7).flatmap(lambda n: arrays(np.int64, (m, n), elements=st.sampled_from([0, 1, -1, 0, 0])))
)


# ------------------------------------------------------------------ Bareiss
@settings(max_examples=200, deadline=None)
@given(st.integers(0, 8).flatmap(lambda n: arrays(np.int64, (n, n), elements=st.integers(-(10**6), 10**6))))
def test_bareiss_agrees_with_sympy(A):
    assert bareiss_determinant(A) == sympy.Matrix(A.tolist()).det()


def test_bareiss_pivoting_and_edge_cases():
    assert bareiss_determinant([]) == 1
    assert bareiss_determinant([[7]]) == 7
    assert bareiss_determinant([[0, 1], [1, 0]]) == -1  # needs a row swap
    assert bareiss_determinant([[0, 0, 1], [0, 1, 0], [1, 0, 0]]) == -1
    assert bareiss_determinant([[0, 1, 2], [0, 3, 4], [0, 5, 6]]) == 0  # zero column: no pivot
    assert bareiss_determinant([[1, 2], [2, 4]]) == 0
    big = [[2**80 + 1, 3**50], [5**40, 7**30]]
    assert bareiss_determinant(big) == big[0][0] * big[1][1] - big[0][1] * big[1][0]
    assert bareiss_determinant(np.array([[2.0, 1.0], [1.0, 1.0]])) == 1
    assert bareiss_determinant([[Fraction(4, 2), 0], [0, 1]]) == 2
    assert bareiss_determinant(sp.csr_array(np.eye(3, dtype=np.int64))) == 1


@pytest.mark.parametrize(
    "entries, words",
    [
        ([[1, 2], [3]], "row 1 has 1 entries, expected 2"),
        ([[1, 2, 3], [4, 5, 6]], "square"),
        ([[1, 0.5], [0, 1]], "entry (0, 1) = 0.5 is not an integer"),
        ([[1, "x"], [0, 1]], "entry (0, 1)"),
        (np.zeros((2, 2, 2)), "2-D"),
    ],
)
def test_bareiss_rejects_bad_input(entries, words):
    with pytest.raises(InputError, match=None) as info:
        bareiss_determinant(entries)
    assert words in str(info.value)


# ------------------------------------------------------------- entry check
def test_entry_violation():
    cert = entry_violation(sp.csc_array(np.array([[0, 1, 0], [2, 0, -3]])))
    assert (cert.rows, cert.cols, cert.entries, cert.determinant) == ((1,), (0,), ((2,),), 2)
    assert entry_violation([[1, -1], [0, 1]]) is None
    verdict = exhaustive_tu([[1, 0], [0, -5]])
    assert verdict.verdict == "NOT TU" and verdict.certificate.determinant == -5
    assert verdict.message == "NOT TU: entry (1, 1) = -5 is outside {-1, 0, 1}"


# ------------------------------------------------- the full 3 x 3 sweep
def all_ternary_3x3() -> np.ndarray:
    return np.array(list(itertools.product([-1, 0, 1], repeat=9)), dtype=np.int64).reshape(-1, 3, 3)


def brute_force_3x3(stack: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """TU flag and smallest violating order of every 3 x 3 matrix in the stack, by the definition (exact ints)."""
    rows2 = list(itertools.combinations(range(3), 2))
    minors2 = np.stack(
        [
            stack[:, r0, c0] * stack[:, r1, c1] - stack[:, r0, c1] * stack[:, r1, c0]
            for (r0, r1) in rows2
            for (c0, c1) in rows2
        ],
        axis=1,
    )
    det3 = sum(
        (-1) ** sum(p[i] > p[j] for i in range(3) for j in range(i + 1, 3))
        * stack[:, 0, p[0]]
        * stack[:, 1, p[1]]
        * stack[:, 2, p[2]]
        for p in itertools.permutations(range(3))
    )
    bad2 = (np.abs(minors2) > 1).any(axis=1)
    bad3 = np.abs(det3) > 1
    order = np.where(bad2, 2, np.where(bad3, 3, 0))
    return order == 0, order


def test_all_ternary_3x3_matrices_against_brute_force():
    stack = all_ternary_3x3()
    assert len(stack) == 19_683
    is_tu, order = brute_force_3x3(stack)
    mismatches = []
    for A, tu, k in zip(stack, is_tu, order, strict=True):
        verdict = exhaustive_tu(A)
        if verdict.is_tu != bool(tu) or (not tu and verdict.certificate.size != k):
            mismatches.append((A.tolist(), verdict.verdict))
        elif not tu:
            cert = verdict.certificate
            assert cert.determinant == leibniz(A[np.ix_(cert.rows, cert.cols)].tolist())
    assert not mismatches, mismatches[:5]
    assert 0 < int(is_tu.sum()) < len(stack)


def test_the_two_brute_force_references_agree():
    stack = all_ternary_3x3()
    is_tu, order = brute_force_3x3(stack)
    for i in np.random.default_rng(2).choice(len(stack), 400, replace=False):
        tu, k = brute_force(stack[i])
        assert (tu, k or 0) == (bool(is_tu[i]), int(order[i]))


# ------------------------------------------------------ hypothesis sweeps
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ternary)
def test_exhaustive_tu_against_brute_force(A):
    tu, order = brute_force(A)
    verdict = exhaustive_tu(A)
    assert verdict.is_tu == tu
    assert_consistent(verdict, A)
    if not tu:
        assert verdict.certificate.size == order  # smallest first
        # A bound below the smallest violator gives UNDECIDED with that bound; at it, NOT TU.
        if order > 2:
            below = minor_search(A, order - 1)
            assert (below.verdict, below.max_size) == ("UNDECIDED", order - 1)
        assert minor_search(A, order).certificate.size == order


@pytest.mark.heavy
@settings(max_examples=3000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ternary)
def test_exhaustive_tu_against_brute_force_heavy(A):
    tu, _ = brute_force(A)
    verdict = exhaustive_tu(A)
    assert verdict.is_tu == tu
    assert_consistent(verdict, A)


@settings(max_examples=100, deadline=None)
@given(ternary)
def test_smallest_violators_are_eulerian_with_determinant_two(A):
    """The lemma behind the pruning, checked on brute-force minors."""
    minors = all_minors(A)
    sizes = [len(r) for (r, _), d in minors.items() if abs(d) > 1]
    if not sizes:
        return
    smallest = min(sizes)
    for (rows, cols), d in minors.items():
        if len(rows) == smallest and abs(d) > 1:
            sub = np.asarray(A)[np.ix_(rows, cols)]
            assert abs(d) == 2
            assert not (sub.sum(axis=0) % 2).any() and not (sub.sum(axis=1) % 2).any()
            assert sub.sum() % 4 == 2


@settings(max_examples=100, deadline=None)
@given(ternary, st.integers(0, 2**32 - 1))
def test_random_search_is_sound_and_reproducible(A, seed):
    verdict = minor_search(A, 7, method="random", seed=seed, tries=30)
    assert_consistent(verdict, A)
    if brute_force(A)[0]:
        assert verdict.verdict in ("UNDECIDED", "TU")
        if verdict.verdict == "TU":  # only when nothing survives the reductions
            assert "2-core of the row/column graph is empty" in verdict.proof
    again = minor_search(A, 7, method="random", seed=seed, tries=30)
    assert (again.verdict, again.certificate) == (verdict.verdict, verdict.certificate)


# ------------------------------------------------------------ known matrices
def cycle_incidence(n: int) -> np.ndarray:
    """Vertex/edge incidence matrix of the undirected cycle on n vertices."""
    A = np.zeros((n, n), dtype=np.int64)
    for i in range(n):
        A[i, i] = A[(i + 1) % n, i] = 1
    return A


@pytest.mark.parametrize("n", [3, 5, 7, 9])
def test_odd_cycle_is_not_tu(n):
    verdict = exhaustive_tu(cycle_incidence(n))
    assert verdict.verdict == "NOT TU"
    assert verdict.certificate.size == n and verdict.certificate.determinant == 2
    random = minor_search(cycle_incidence(n), n, method="random", seed=3)
    assert random.verdict == "NOT TU" and random.certificate.determinant == 2
    assert minor_search(cycle_incidence(n), n - 1).verdict == "UNDECIDED"


@pytest.mark.parametrize("n", [4, 6, 8])
def test_even_cycle_is_tu(n):
    assert exhaustive_tu(cycle_incidence(n)).verdict == "TU"


def test_network_matrix_is_tu():
    """The node/arc incidence matrix of a directed graph is TU (Schrijver, Thm 19.3 ex.)."""
    rng = np.random.default_rng(5)
    arcs = [(u, v) for u in range(6) for v in range(6) if u != v and rng.random() < 0.4]
    A = np.zeros((6, len(arcs)), dtype=np.int64)
    for j, (u, v) in enumerate(arcs):
        A[u, j], A[v, j] = 1, -1
    verdict = exhaustive_tu(A)
    assert verdict.verdict == "TU", verdict.message
    assert "every square submatrix" in verdict.message and verdict.proof
    assert brute_force(A)[0]


def test_interval_matrix_is_tu_and_an_odd_cycle_inside_breaks_it():
    """Consecutive ones in every column: an interval matrix, TU (Schrijver, Sec. 19.4)."""
    A = np.array([[1, 1, 0, 0], [1, 1, 1, 0], [0, 1, 1, 1], [0, 0, 1, 1], [0, 0, 0, 1]])
    assert exhaustive_tu(A).verdict == "TU"
    A[0, 3] = 1  # column 3 now has a gap at row 1
    verdict = exhaustive_tu(A)
    assert verdict.verdict == "NOT TU" and verdict.certificate.size == 3 == brute_force(A)[1]
    assert_consistent(verdict, A)


def test_unit_cube_d_is_not_tu():
    """D of the unit cube (max_edge_sq=2): the seeded random search finds a verified 9 x 9 violator."""
    D = build_matrix((1, 1, 1), 2, "D")
    verdict = minor_search(D, 9, method="random", seed=0, tries=400)
    assert verdict.verdict == "NOT TU", verdict.message
    cert = verdict.certificate
    dense = D.submatrix(cert.rows, cert.cols)
    assert sympy.Matrix(dense).det() == cert.determinant and abs(cert.determinant) == 2
    # and no violator of order <= 5 exists (exhaustive, complete for that bound)
    small = minor_search(D, 5)
    assert (small.verdict, small.max_size) == ("UNDECIDED", 5)


@pytest.mark.heavy
def test_unit_cube_d_smallest_violator_is_9_by_9():
    """Exhaustively: no violating minor of order <= 8 in D of the unit cube, and a 9 x 9 one."""
    D = build_matrix((1, 1, 1), 2, "D")
    verdict = minor_search(D, 9)
    assert verdict.verdict == "NOT TU" and verdict.certificate.size == 9
    assert verdict.stats["complete_up_to"] == 8
    assert sympy.Matrix(D.submatrix(verdict.certificate.rows, verdict.certificate.cols)).det() in (2, -2)


def test_time_limit_gives_undecided_with_the_bound_reached():
    D = build_matrix((1, 1, 1), 2, "D")
    verdict = exhaustive_tu(D, time_limit=0.0)
    assert verdict.verdict == "UNDECIDED" and verdict.stats["timed_out"]
    assert verdict.max_size == verdict.stats["complete_up_to"] < 9
    assert f"UNDECIDED up to size {verdict.max_size}" in verdict.message


# -------------------------------------------------------------- reductions
def test_sparse_and_dense_reductions_agree():
    """A block-diagonal matrix large enough for the sparse path: TU iff every block is TU."""
    rng = np.random.default_rng(11)
    blocks = [rng.choice([-1, 0, 0, 1], size=(4, 4)) for _ in range(30)]
    blocks += [blocks[0], -blocks[1]]  # parallel copies
    big = sp.block_diag(blocks, format="csc")
    perm_r, perm_c = rng.permutation(big.shape[0]), rng.permutation(big.shape[1])
    big = sp.csc_array(big[perm_r][:, perm_c])
    assert big.shape[0] * big.shape[1] > 4096
    expected = all(brute_force(b)[0] for b in blocks)
    verdict = exhaustive_tu(big)
    assert verdict.is_tu == expected
    assert_consistent(verdict, big.toarray())
    assert (big.data == 0).any()  # the caller's matrix keeps its stored zeros: coercion works on a copy
    graph = SearchGraph.from_matrix(as_integer_matrix(big))
    assert graph.reductions["parallel_rows"] >= 4 and graph.reductions["parallel_cols"] >= 4


@settings(max_examples=60, deadline=None)
@given(ternary)
def test_large_block_search_agrees(A):
    """The root-by-root search used for large blocks gives the same answers as the one-mask search."""
    import tumcheck.determinants.squares as squares  # eulerian_squares reads the limit there

    expected = exhaustive_tu(A)
    limit = squares._BITMASK_LIMIT
    squares._BITMASK_LIMIT = 0
    try:
        balls = exhaustive_tu(A)
    finally:
        squares._BITMASK_LIMIT = limit
    assert balls.verdict == expected.verdict
    assert balls.stats.get("tested_by_size") == expected.stats.get("tested_by_size")
    assert_consistent(balls, A)


def test_progress_bar_runs(capsys):
    verdict = exhaustive_tu(cycle_incidence(6), progress=True)
    assert verdict.verdict == "TU"
    assert minor_search(cycle_incidence(5), 5, method="random", seed=0, progress=True).verdict == "NOT TU"


def test_reductions_keep_the_answer():
    A = np.array([[1, 1, 0, 0], [0, 1, 1, 0], [1, 0, 1, 0], [0, 0, 0, 0], [-1, -1, 0, 0]])
    graph = SearchGraph.from_matrix(sp.csc_array(A))
    assert graph.reductions == {
        "zero_rows": 1,
        "zero_cols": 1,
        "parallel_rows": 1,
        "parallel_cols": 0,
        "outside_2_core": 0,
        "components": 1,
    }
    verdict = exhaustive_tu(A)
    assert verdict.verdict == "NOT TU" and verdict.certificate.rows == (0, 1, 2)


# ---------------------------------------------------------------- input
def test_empty_matrix_is_tu():
    for empty in (np.zeros((0, 3), dtype=int), np.zeros((2, 0), dtype=int)):
        verdict = exhaustive_tu(empty)
        assert verdict.verdict == "TU" and "empty" in verdict.proof
    assert exhaustive_tu(np.zeros((3, 3), dtype=int)).verdict == "TU"


def test_matrix_market_and_labelled_input(tmp_path):
    path = tmp_path / "c5.mtx"
    scipy.io.mmwrite(path, sp.coo_matrix(cycle_incidence(5)), field="integer")
    assert exhaustive_tu(path).certificate.determinant == 2
    assert exhaustive_tu(str(path)).verdict == "NOT TU"
    labelled = build_matrix((1, 1, 0), 2, "B")
    assert exhaustive_tu(labelled).is_tu == exhaustive_tu(labelled.matrix.toarray()).is_tu


@pytest.mark.parametrize(
    "bad, words",
    [
        ([[1, 0.5], [0, 1]], "entry (0, 1) = 0.5 is not an integer"),
        (np.zeros((2, 2, 2)), "must be 2-D"),
        ([[1, 0], [1]], "not rectangular"),
        ([["a", "b"]], "must be numbers"),
    ],
)
def test_input_errors_name_the_problem(bad, words):
    with pytest.raises(InputError) as info:
        exhaustive_tu(bad)
    assert words in str(info.value)


def test_malformed_and_missing_files(tmp_path):
    path = tmp_path / "broken.mtx"
    path.write_text("%%MatrixMarket matrix coordinate integer general\n3 3 2\n1 1 1\nnot numbers\n")
    with pytest.raises(InputError, match="is not valid Matrix Market"):
        exhaustive_tu(path)
    with pytest.raises(InputError, match="does not exist"):
        minor_search(tmp_path / "absent.mtx", 3)


def test_bad_parameters():
    with pytest.raises(InputError, match="max_size=0 must be a positive integer"):
        minor_search([[1]], 0)
    with pytest.raises(InputError, match="unknown method 'bogus'"):
        minor_search([[1]], 2, method="bogus")
    with pytest.raises(InputError, match="tries=-1"):
        minor_search([[1]], 2, method="random", tries=-1)


def test_search_is_iterative_deep_orders_need_no_recursion():
    """Order k puts 2k nodes on the search path; a recursive search would overflow a tight stack."""
    import inspect
    import sys

    n = 151  # odd cycle: the only violator is the whole 151 x 151 matrix
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(len(inspect.stack()) + 120)  # far below the 2 * 151 frames a recursion would need
    try:
        verdict = exhaustive_tu(cycle_incidence(n))
    finally:
        sys.setrecursionlimit(limit)
    assert verdict.verdict == "NOT TU" and verdict.certificate.size == n and abs(verdict.certificate.determinant) == 2


@pytest.mark.heavy
@pytest.mark.parametrize("n, signed", [(497, False), (501, True)])
def test_cycle_matrices_of_497_rows_and_more(n, signed):
    A = cycle_incidence(n)
    if signed:
        A[0, 0] = -1  # one -1: entry sum 2n - 2, a multiple of 4 for n = 501, so the cycle is balanced (TU)
    verdict = exhaustive_tu(A)
    expected_tu = (A.sum() % 4) == 0
    assert verdict.is_tu == expected_tu


def test_refusal_names_the_largest_component():
    from tumcheck.determinants import EXHAUSTIVE_MAX_VERTICES, exhaustive_refusal

    assert exhaustive_refusal(cycle_incidence(9)) is None
    big = cycle_incidence(EXHAUSTIVE_MAX_VERTICES)  # 2 * limit rows + columns in one component
    message = exhaustive_refusal(big)
    assert f"{EXHAUSTIVE_MAX_VERTICES} rows and {EXHAUSTIVE_MAX_VERTICES} columns" in message
    assert exhaustive_refusal([[2] + [0] * 99] * 100) is None  # decided by its entry, no search needed


@settings(max_examples=200, deadline=None)
@given(st.integers(2, 12), st.integers(0, 2**32 - 1), st.booleans())
def test_hole_determinant_agrees_with_bareiss(k, seed, general):
    from tumcheck.determinants import hole_determinant

    rng = np.random.default_rng(seed)
    A = np.zeros((k, k), dtype=np.int64)
    values = [-3, -2, -1, 1, 2, 3] if general else [-1, 1]
    for i in range(k):
        A[i, i] = rng.choice(values)
        A[(i + 1) % k, i] = rng.choice(values)
    A = A[rng.permutation(k)][:, rng.permutation(k)]
    assert hole_determinant(A) == bareiss_determinant(A)
    two = np.zeros((2 * k, 2 * k), dtype=np.int64)  # two disjoint holes: not a hole
    two[:k, :k] = A
    two[k:, k:] = A
    assert hole_determinant(two) is None


def test_clock_counts_candidates_not_only_search_nodes():
    """Order 2 of a dense block yields many candidates per search node; the time limit must stop them too."""
    from tumcheck.determinants import search_exhaustive
    from tumcheck.determinants.clock import _CLOCK_EVERY

    A = np.tril(np.ones((40, 40), dtype=np.int64))  # distinct rows and columns, hundreds of 2 x 2 all-ones squares
    graph = SearchGraph.from_matrix(as_integer_matrix(A))
    outcome = search_exhaustive(graph, 2, lambda *_: False, time_limit=0.0)
    assert outcome.timed_out and 0 < outcome.tested <= _CLOCK_EVERY
