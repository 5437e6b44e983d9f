"""Camion's criterion and the Eulerian submatrix search, against brute force."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import scipy.sparse as sp
import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_determinants import brute_force, cycle_incidence, ternary

from tumcheck.camion import _violating_minor_inside, eulerian_search, is_eulerian, violates_camion
from tumcheck.determinants import exhaustive_tu, submatrix_certificate
from tumcheck.errors import InputError
from tumcheck.matrices import build_matrix
from tumcheck.verdict import as_integer_matrix


def brute_force_camion(A) -> int | None:
    """Order of a smallest Eulerian square submatrix with entry sum not divisible by 4 (by enumeration)."""
    A = np.asarray(A)
    m, n = A.shape
    for k in range(1, min(m, n) + 1):
        for rows in itertools.combinations(range(m), k):
            for cols in itertools.combinations(range(n), k):
                sub = A[np.ix_(rows, cols)]
                if not (sub.sum(axis=0) % 2).any() and not (sub.sum(axis=1) % 2).any() and sub.sum() % 4:
                    return k
    return None


def assert_valid(verdict, A):
    """The certificate and the reported Eulerian violator really are what the verdict says."""
    A = np.asarray(A)
    if verdict.verdict != "NOT TU":
        return
    cert = verdict.certificate
    sub = A[np.ix_(cert.rows, cert.cols)]
    assert sub.tolist() == [list(r) for r in cert.entries]
    assert cert.determinant == sympy.Matrix(sub.tolist()).det() and abs(cert.determinant) > 1
    if cert.size > 1:
        eul = verdict.stats["eulerian_submatrix"]
        assert A[np.ix_(eul["rows"], eul["cols"])].tolist() == eul["entries"]
        assert violates_camion(A, eul["rows"], eul["cols"])
        assert eul["determinant"] == sympy.Matrix(eul["entries"]).det()
        assert set(cert.rows) <= set(eul["rows"]) and set(cert.cols) <= set(eul["cols"])


# ------------------------------------------------------------ the predicates
def test_is_eulerian_and_violates_camion():
    A = np.array([[1, 1, 0], [1, -1, 1], [0, 1, 1]])
    assert is_eulerian(A, [0, 1], [0, 1])
    assert violates_camion(A, [0, 1], [0, 1])  # sum 2
    assert not is_eulerian(A, [0, 1, 2], [0, 1, 2])
    assert not is_eulerian(A, [0, 2], [1])  # its column sum is 2 but both row sums are 1
    assert not violates_camion(A, [0, 1], [0, 1, 2])  # not square
    assert is_eulerian(A, [], [])
    assert not violates_camion([[1, 1], [1, 1]], [0, 1], [0, 1])  # sum 4
    assert violates_camion(sp.csc_array(cycle_incidence(5)), range(5), range(5))  # sum 10


@pytest.mark.parametrize(
    "rows, cols, words",
    [
        ([0, 3], [0], "row index 3 is out of range for 3 rows"),
        ([0], [0, 0], "column index 0 is repeated"),
        ([0.5], [0], "row index 0.5 is not an integer"),
        ([-1], [0], "row index -1 is out of range"),
    ],
)
def test_index_errors(rows, cols, words):
    with pytest.raises(InputError) as info:
        is_eulerian(np.eye(3, dtype=int), rows, cols)
    assert words in str(info.value)


# --------------------------------------------------- Camion's theorem itself
@settings(max_examples=150, deadline=None)
@given(ternary)
def test_camions_criterion_agrees_with_tu_by_brute_force(A):
    """The theorem on random matrices, both sides by enumeration (no search code involved)."""
    tu, order = brute_force(A)
    camion = brute_force_camion(A)
    assert (camion is None) == tu
    if not tu:
        assert camion == order  # a smallest violator is a smallest Camion violator


# ------------------------------------------------------------- the search
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ternary)
def test_exhaustive_search_against_brute_force(A):
    tu, order = brute_force(A)
    verdict = eulerian_search(A, 7)
    assert verdict.is_tu == tu
    assert_valid(verdict, A)
    if not tu:
        assert verdict.stats["eulerian_submatrix"]["determinant"] in (2, -2)  # smallest first: never singular
        assert verdict.certificate.size == order
        if order > 2:
            assert eulerian_search(A, order - 1).verdict == "UNDECIDED"
    assert verdict.is_tu == exhaustive_tu(A).is_tu


@pytest.mark.heavy
@settings(max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ternary)
def test_exhaustive_search_against_brute_force_heavy(A):
    verdict = eulerian_search(A, 7)
    assert verdict.is_tu == brute_force(A)[0]
    assert_valid(verdict, A)


@settings(max_examples=100, deadline=None)
@given(ternary, st.integers(0, 2**32 - 1))
def test_random_search_is_sound_and_reproducible(A, seed):
    verdict = eulerian_search(A, 7, method="random", seed=seed, tries=30)
    assert_valid(verdict, A)
    if brute_force(A)[0]:
        assert verdict.verdict in ("UNDECIDED", "TU")
        if verdict.verdict == "UNDECIDED":
            assert "found in 30 tries" in verdict.message
        else:  # only when nothing survives the reductions
            assert "2-core of the row/column graph is empty" in verdict.proof
    again = eulerian_search(A, 7, method="random", seed=seed, tries=30)
    assert again.certificate == verdict.certificate and again.stats.get("seed", seed) == seed


def test_singular_violator_yields_a_violating_minor_inside():
    """An Eulerian 5 x 5 matrix with sum 2 and determinant 0: the certificate is found inside it."""
    S = np.array([[0, 1, 0, 0, -1], [1, -1, 1, -1, 0], [1, -1, 1, 1, 0], [0, 0, -1, 0, 1], [0, -1, 1, 0, 0]])
    assert violates_camion(S, range(5), range(5)) and sympy.Matrix(S).det() == 0
    A = as_integer_matrix(S)
    eulerian = submatrix_certificate(A, range(5), range(5))
    inner = _violating_minor_inside(A, eulerian)
    assert inner.size < 5 and abs(inner.determinant) == 2
    assert inner.determinant == sympy.Matrix(S[np.ix_(inner.rows, inner.cols)]).det()
    verdict = eulerian_search(S, 5, method="random", seed=1, max_violators=5)
    assert verdict.verdict == "NOT TU"
    assert_valid(verdict, S)


def test_several_violators():
    A = sp.block_diag([cycle_incidence(3), cycle_incidence(5), [[1, 1], [1, -1]]], format="csc")
    verdict = eulerian_search(A, 5, max_violators=3)
    sizes = sorted(len(v["rows"]) for v in verdict.stats["violators"])
    assert sizes == [2, 3, 5]
    for v in verdict.stats["violators"]:
        assert violates_camion(A, v["rows"], v["cols"])
    assert verdict.certificate.size == 2  # the smallest comes first


# ----------------------------------------------------------- known matrices
@pytest.mark.parametrize("n", [3, 5, 7])
def test_odd_cycle(n):
    verdict = eulerian_search(cycle_incidence(n), n)
    assert verdict.verdict == "NOT TU" and verdict.stats["eulerian_submatrix"]["sum"] == 2 * n
    assert eulerian_search(cycle_incidence(n), n - 1).verdict == "UNDECIDED"
    assert eulerian_search(cycle_incidence(n + 1), n + 1).verdict == "TU"


def test_network_matrix_is_tu():
    rng = np.random.default_rng(7)
    arcs = [(u, v) for u in range(7) for v in range(7) if u != v and rng.random() < 0.35]
    A = np.zeros((7, len(arcs)), dtype=np.int64)
    for j, (u, v) in enumerate(arcs):
        A[u, j], A[v, j] = 1, -1
    verdict = eulerian_search(A, 7)
    assert verdict.verdict == "TU" and "Camion" in verdict.proof


def test_unit_cube_d_is_not_tu():
    D = build_matrix((1, 1, 1), 2, "D")
    verdict = eulerian_search(D, 9, method="random", seed=0, tries=400)
    assert verdict.verdict == "NOT TU", verdict.message
    assert_valid(verdict, D.matrix.toarray())
    small = eulerian_search(D, 5)
    assert (small.verdict, small.max_size) == ("UNDECIDED", 5)


def test_time_limit_and_bad_parameters():
    D = build_matrix((1, 1, 1), 2, "D")
    verdict = eulerian_search(D, 9, time_limit=0.0)
    assert verdict.verdict == "UNDECIDED" and verdict.stats["timed_out"]
    assert f"UNDECIDED up to size {verdict.max_size}" in verdict.message
    with pytest.raises(InputError, match="max_size=0"):
        eulerian_search([[1]], 0)
    with pytest.raises(InputError, match="unknown method"):
        eulerian_search([[1]], 1, method="greedy")
    assert eulerian_search([[3]], 1).certificate.determinant == 3
    assert eulerian_search(np.zeros((0, 4), dtype=int), 2).verdict == "TU"
