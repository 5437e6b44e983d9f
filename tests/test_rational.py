"""Exact solves by numeric iterative refinement: agreement with elimination over QQ, refusals, large bases."""

from fractions import Fraction

import numpy as np
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from tumcheck.rational import exact_matvec, refined_solve
from tumcheck.solve import exact_solve


@st.composite
def square_systems(draw):
    n = draw(st.integers(1, 9))
    entries = draw(st.lists(st.integers(-2, 2), min_size=n * n, max_size=n * n))
    rhs = draw(
        st.lists(
            st.one_of(
                st.floats(-100, 100, allow_nan=False, allow_infinity=False),
                st.fractions(min_value=-10, max_value=10, max_denominator=12),
            ),
            min_size=n,
            max_size=n,
        )
    )
    return np.array(entries, dtype=np.int64).reshape(n, n), rhs


@settings(max_examples=300, deadline=None)
@given(square_systems())
def test_refined_solve_gives_an_exact_solution_or_declines(system):
    matrix, rhs = system
    exact = exact_solve(matrix, rhs)
    z = refined_solve(matrix, rhs)
    if z is None:
        return  # declined: the caller eliminates over QQ
    lhs = [sum((int(a) * v for a, v in zip(row, z, strict=True)), Fraction(0)) for row in matrix]
    assert lhs == [Fraction(r) for r in rhs]  # always an exact solution
    assert exact.consistent
    if exact.solution is not None:
        assert z == exact.solution  # the only one when the matrix is nonsingular


def test_refined_solve_on_a_large_sparse_basis_with_binary64_costs():
    # A spanning-tree-like basis (unimodular): each unknown is its parent's plus a float cost.
    rng = np.random.default_rng(7)
    n = 20_000
    parent = np.array([rng.integers(0, i) if i else 0 for i in range(n)])
    rows = np.concatenate([np.arange(n), np.arange(1, n)])
    cols = np.concatenate([np.arange(n), parent[1:]])
    data = np.concatenate([np.ones(n, dtype=np.int64), -np.ones(n - 1, dtype=np.int64)])
    matrix = sp.csr_array((data, (rows, cols)), shape=(n, n))
    cost = rng.random(n) * 10.0 ** rng.integers(-8, 3, size=n)
    z = refined_solve(matrix, cost.tolist())
    assert z is not None
    expected = [Fraction(0)] * n
    for i in range(n):
        expected[i] = Fraction(float(cost[i])) + (expected[parent[i]] if i else 0)
    assert z == expected


def test_exact_matvec_is_exact_beyond_int64():
    matrix = sp.csr_array(np.array([[1, -1], [2, 3]], dtype=np.int64))
    big = np.array([2**80 + 1, 2**79], dtype=object)
    assert exact_matvec(matrix, big).tolist() == [2**80 + 1 - 2**79, 2 * (2**80 + 1) + 3 * 2**79]
