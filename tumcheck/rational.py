"""Exact solutions of large sparse square systems by numeric iterative refinement.

For an integer matrix ``M`` (n x n) and a rational right-hand side ``b``,
:func:`refined_solve` finds an exact rational solution of ``M z = b`` (the
solution when ``M`` is nonsingular; uniqueness is not checked), with a
floating-point LU factorization (``scipy.sparse.linalg.splu``) doing the
heavy work and integer arithmetic keeping every step exact
(numeric-symbolic iterative refinement; Wan, "An algorithm to solve integer
linear systems exactly using numerical methods", J. Symbolic Comput. 41, 2006):

* scale ``b`` to integers ``B = s b``;
* keep integers ``X`` and a residual ``R`` with the invariant
  ``M X = 2^t B - R`` exactly (``X = 0``, ``R = B``, ``t = 0`` at the start);
* each step solves ``M w = R`` in floating point, rounds ``2^k w`` to integers
  ``W`` and sets ``X <- 2^k X + W``, ``R <- 2^k R - M W``, ``t <- t + k``, the
  residual computed exactly with Python integers (vectorized);
* when ``R = 0`` the invariant *is* the proof: ``z = X / (2^t s)`` solves the
  system exactly.  Otherwise, once ``t`` is large, each entry is rounded to the
  nearest rational of small denominator (continued fractions) and the
  candidate is accepted only if ``M z = b`` holds exactly.

Nothing is trusted to the floating-point solve: it only proposes digits, and
the exact residual decides.  ``None`` is returned when the factorization is
singular in floating point or the refinement does not converge (then the
caller falls back to elimination over QQ).

>>> z = refined_solve([[1, 1, 0], [0, 1, 1], [1, 0, 1]], [1, 1, 1])
>>> [str(v) for v in z]
['1/2', '1/2', '1/2']
>>> [str(v) for v in refined_solve([[2, 1], [1, 3]], [1, 0])]  # determinant 5: the rounding path
['3/5', '-1/5']
>>> refined_solve([[1, 1], [1, 1]], [1, 2]) is None  # singular
True
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction

import numpy as np
import scipy.sparse as sp

__all__ = ["refined_solve", "RefinedSolver", "exact_matvec"]

#: Bits gained per refinement step at most (the rounded digits must fit an int64 with room to spare).
STEP_BITS = 40
#: Refinement steps before giving up.
MAX_STEPS = 60


def exact_matvec(matrix: sp.csr_array, values: np.ndarray) -> np.ndarray:
    """``matrix @ values`` exactly: ``matrix`` integer CSR, ``values`` Python integers (object array)."""
    indptr, indices = matrix.indptr, matrix.indices
    products = matrix.data.astype(np.int64).astype(object) * values[indices]
    out = np.zeros(matrix.shape[0], dtype=object)
    nonempty = np.flatnonzero(np.diff(indptr) > 0)
    if nonempty.size:
        out[nonempty] = np.add.reduceat(products, indptr[nonempty])
    return out


def _to_objects(values: np.ndarray) -> np.ndarray:
    """Float array of integral values -> object array of the same Python integers, exactly."""
    if values.size == 0 or float(np.max(np.abs(values))) < 2.0**62:
        return values.astype(np.int64).astype(object)
    return np.array([int(v) for v in values.tolist()], dtype=object)


def _to_floats(values: np.ndarray) -> np.ndarray:
    return np.array([float(v) for v in values.tolist()], dtype=np.float64)


def refined_solve(matrix, rhs: Sequence[int | float | Fraction], *, max_denominator_bits: int = 64):
    """An exact solution of ``matrix z = rhs`` (square, integer), or ``None`` (see the module docstring).

    ``rhs`` entries are taken as exact rationals (a float as the exact value of
    its binary64 number).  The solution is a list of :class:`~fractions.Fraction`.
    ``max_denominator_bits`` bounds the denominators tried by the rational
    rounding when the solution is not of the form ``integer / (2^t s)``.
    """
    return RefinedSolver(matrix).solve(rhs, max_denominator_bits=max_denominator_bits)


class RefinedSolver:
    """One float LU factorization of a square integer matrix, for exact solves with it and its transpose.

    >>> solver = RefinedSolver([[2, 1], [1, 3]])
    >>> [str(v) for v in solver.solve([1, 0])], [str(v) for v in solver.solve([1, 0], transpose=True)]
    (['3/5', '-1/5'], ['3/5', '-1/5'])
    """

    def __init__(self, matrix) -> None:
        from scipy.sparse.linalg import splu

        self.csr = sp.csr_array(matrix, dtype=np.int64)
        n = self.csr.shape[0]
        if self.csr.shape != (n, n):
            raise ValueError(f"refined_solve needs a square matrix, got {self.csr.shape}")
        self.n = n
        self._transposed = None
        self.lu = None
        if n:
            try:
                self.lu = splu(sp.csc_array(self.csr, dtype=np.float64))
            except RuntimeError:  # exactly singular in floating point
                self.lu = None

    def solve(self, rhs, *, transpose: bool = False, max_denominator_bits: int = 64):
        """An exact solution of ``M z = rhs`` (``M^T z = rhs`` with ``transpose``), or ``None``."""
        fractions = [Fraction(v) for v in rhs]
        if len(fractions) != self.n:
            raise ValueError(f"right-hand side has length {len(fractions)}, the matrix has {self.n} rows")
        if self.n == 0:
            return []
        if self.lu is None:
            return None
        if transpose and self._transposed is None:
            self._transposed = sp.csr_array(self.csr.T)
        csr = self._transposed if transpose else self.csr
        return _refine(csr, self.lu, "T" if transpose else "N", fractions, max_denominator_bits)


def _refine(csr, lu, trans, fractions, max_denominator_bits):
    """The refinement loop of the module docstring for ``csr z = fractions``, ``lu`` factoring ``csr`` (or its
    transpose, ``trans="T"``)."""
    n = csr.shape[0]
    scale = math.lcm(*{f.denominator for f in fractions})
    target = np.array([f.numerator * (scale // f.denominator) for f in fractions], dtype=object)
    x = np.zeros(n, dtype=object)
    residual = target.copy()
    if max(abs(int(v)) for v in residual.tolist()).bit_length() > 1000:
        return None  # scaled beyond binary64's range (costs of extremely different magnitudes)
    size = float(np.max(np.abs(_to_floats(residual))))
    # The rounding noise of one step: |M W - 2^k M w| <= (max row sum)/2.
    floor = float(np.max(np.add.reduceat(np.abs(csr.data), csr.indptr[:-1]))) if csr.nnz else 1.0
    shift, bits = 0, STEP_BITS
    for _ in range(MAX_STEPS):
        if size == 0.0:
            return [Fraction(int(v), scale << shift) for v in x.tolist()]
        w = lu.solve(_to_floats(residual), trans=trans)
        if not np.all(np.isfinite(w)):
            return None
        top = float(np.max(np.abs(w)))
        while True:
            # k more bits, fewer when the solution is large (the float solve carries ~52 bits in all)
            k = max(0, min(bits, 40 - math.ceil(math.log2(top + 1))))
            digits = _to_objects(np.rint(np.ldexp(w, k)))
            candidate = residual * (1 << k) - exact_matvec(csr, digits)
            now = float(np.max(np.abs(_to_floats(candidate))))
            if now <= max(size if k else size / 2, 4 * floor):
                break  # the residual did not grow: k bits gained (or, at k = 0, the integer part shrank)
            if k == 0:
                return None  # no contraction even without new bits: beyond the float factorization
            bits = k // 2
        x = (x * (1 << k)) + digits
        residual, size, shift = candidate, now, shift + k
        if shift >= 2 * max_denominator_bits + 64:
            break
    else:
        if size == 0.0:
            return [Fraction(int(v), scale << shift) for v in x.tolist()]
    return _rounded(csr, x, shift, scale, fractions, max_denominator_bits)


def _rounded(csr, x, shift, scale, fractions, max_denominator_bits):
    """Round ``x / 2^shift / scale`` entrywise to small denominators; keep it only if it solves exactly."""
    limit = 1 << max_denominator_bits
    # M (z s) = B has an integer right-hand side: its denominators divide det M, small here
    candidate = [Fraction(int(v), 1 << shift).limit_denominator(limit) / scale for v in x.tolist()]
    common = math.lcm(*{c.denominator for c in candidate})
    numerators = np.array([c.numerator * (common // c.denominator) for c in candidate], dtype=object)
    lhs = exact_matvec(csr, numerators)
    if all(int(a) == f * common for a, f in zip(lhs.tolist(), fractions, strict=True)):
        return candidate
    return None
