"""Exact determinants on Python integers: Bareiss elimination, and the hole lemma in O(k) for a hole."""

from __future__ import annotations

import operator
from fractions import Fraction
from typing import Any

import numpy as np
import scipy.sparse as sp

from tumcheck.errors import InputError


def _integer(value: Any, where: str) -> int:
    try:
        return operator.index(value)
    except TypeError:
        pass
    if isinstance(value, float | Fraction | np.floating) and value == int(value):
        return int(value)
    raise InputError(f"entry {where} = {value!r} is not an integer")


def _integer_rows(entries: Any) -> list[list[int]]:
    """Validated square list of lists of Python ints."""
    if sp.issparse(entries):
        entries = entries.toarray()
    if isinstance(entries, np.ndarray):
        if entries.ndim != 2:
            raise InputError(f"determinant needs a 2-D array, got shape {entries.shape}")
        if np.issubdtype(entries.dtype, np.integer):
            rows = entries.astype(object).tolist()  # object keeps Python ints, no overflow
        else:
            rows = entries.tolist()
    else:
        rows = [list(row) for row in entries]
    n = len(rows)
    out = []
    for i, row in enumerate(rows):
        if len(row) != n:
            raise InputError(f"determinant needs a square matrix: row {i} has {len(row)} entries, expected {n}")
        out.append([_integer(x, f"({i}, {j})") for j, x in enumerate(row)])
    return out


def _bareiss(a: list[list[int]]) -> int:
    """Determinant of the square list-of-lists ``a`` (modified in place)."""
    n = len(a)
    sign, previous = 1, 1
    for k in range(n - 1):
        if a[k][k] == 0:
            swap = next((i for i in range(k + 1, n) if a[i][k] != 0), None)
            if swap is None:
                return 0
            a[k], a[swap] = a[swap], a[k]
            sign = -sign
        pivot, row_k = a[k][k], a[k]
        for i in range(k + 1, n):
            row_i = a[i]
            factor = row_i[k]
            for j in range(k + 1, n):
                # Sylvester's identity: the division is exact.
                row_i[j] = (row_i[j] * pivot - factor * row_k[j]) // previous
        previous = pivot
    return sign * a[n - 1][n - 1] if n else 1


def bareiss_determinant(entries: Any) -> int:
    """The exact determinant of a square integer matrix.

    Fraction-free Gaussian elimination (E. H. Bareiss, *Math. Comp.* 22,
    1968): after step ``k`` every entry is a ``(k+1) x (k+1)`` minor of the
    input, so all divisions are exact and all numbers stay integers; a zero
    pivot is replaced by swapping in a lower row (which flips the sign).
    Python integers never overflow.  The determinant of the 0 x 0 matrix is 1.

    Parameters
    ----------
    entries : sequence of sequences, numpy array or scipy.sparse matrix
        Integer entries (integer-valued floats and Fractions are accepted).

    Raises
    ------
    InputError
        If the matrix is not square or an entry is not an integer.

    >>> bareiss_determinant([[0, 2], [3, 1]])
    -6
    >>> bareiss_determinant([[2**70, 1], [1, 1]]) == 2**70 - 1
    True
    """
    return _bareiss(_integer_rows(entries))


def _permutation_sign(perm: np.ndarray) -> int:
    """The sign of a permutation of ``0..k-1`` (from its number of cycles), in O(k)."""
    seen = np.zeros(perm.size, dtype=bool)
    cycles = 0
    for start in range(perm.size):
        if not seen[start]:
            cycles += 1
            i = start
            while not seen[i]:
                seen[i] = True
                i = perm[i]
    return -1 if (perm.size - cycles) % 2 else 1


def hole_determinant(entries: Any) -> int | None:
    """The exact determinant of a hole submatrix by the hole lemma in O(k), or ``None`` if it is not a hole.

    A *hole* submatrix has exactly two nonzeros in every row and column, and
    its row/column graph is one cycle (``proofs/hole-lemma.md``, Lemma 1).
    Its edges then form two perfect matchings ``s`` and ``t`` (alternate
    edges of the cycle), the only permutations in the Leibniz expansion with
    a nonzero product, so ``det = sign(s) prod A[i, s(i)] + sign(t) prod
    A[i, t(i)]``, for any nonzero integer entries and any order of the rows
    and columns.  Finding the structure reads the nonzeros once.

    >>> hole_determinant([[1, 1, 0], [0, 1, 1], [1, 0, 1]])
    2
    >>> hole_determinant([[1, 1], [1, 1]]), hole_determinant([[1, 1, 1], [1, 1, 0], [0, 1, 1]]) is None
    (0, True)
    """
    A = np.asarray(entries.toarray() if sp.issparse(entries) else entries)
    if A.ndim != 2 or A.shape[0] != A.shape[1] or A.shape[0] < 2 or not np.issubdtype(A.dtype, np.integer):
        return None
    k = A.shape[0]
    rows, cols = np.nonzero(A)  # row-major: each row's two columns are adjacent
    if rows.size != 2 * k or np.any(np.bincount(rows, minlength=k) != 2) or np.any(np.bincount(cols, minlength=k) != 2):
        return None
    row_cols = cols.reshape(k, 2)
    t_rows, t_cols = np.nonzero(A.T)
    col_rows = t_cols.reshape(k, 2)
    s = np.full(k, -1, dtype=np.int64)  # matching s: row -> column
    t = np.full(k, -1, dtype=np.int64)
    row, col = 0, int(row_cols[0, 0])
    for _ in range(k):  # walk the cycle: row -(s)- col -(t)- next row -(s)- ...
        s[row] = col
        a, b = col_rows[col]
        row = int(b if a == row else a)
        t[row] = col
        c1, c2 = row_cols[row]
        col = int(c2 if c1 == col else c1)
        if row == 0:
            break
    if (s < 0).any() or (t < 0).any():
        return None  # several disjoint cycles
    index = np.arange(k)
    first = int(np.prod(np.sign(A[index, s]))) * _permutation_sign(s)
    second = int(np.prod(np.sign(A[index, t]))) * _permutation_sign(t)
    if np.any(np.abs(A[rows, cols]) != 1):  # general entries: exact products in Python integers
        first = _permutation_sign(s) * _product(A[index, s])
        second = _permutation_sign(t) * _product(A[index, t])
    return first + second


def _product(values: np.ndarray) -> int:
    out = 1
    for v in values.tolist():
        out *= int(v)
    return out
