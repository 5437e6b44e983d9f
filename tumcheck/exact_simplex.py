"""Exact primal simplex steps: finish, in rationals, an LP that floating point left almost optimal.

A float-optimal simplex basis of a degenerate LP may have nonbasic columns
whose *exact* reduced cost has the wrong sign (``d_j < 0`` at the lower
bound, ``> 0`` at the upper): two columns tie in exact arithmetic and
floating point broke the tie the wrong way.  The basis then proves nothing
exactly.  :func:`exact_primal_simplex` continues from it with the bounded
primal simplex method (Dantzig, *Linear Programming and Extensions*, 1963,
ch. 18) carried out in rationals, with Bland's rule (the least-index entering
and leaving variables; R. G. Bland, "New finite pivoting rules for the simplex
method", Math. Oper. Res. 2, 1977) so that degenerate pivots cannot cycle:

* ``y`` from ``B^T y = c_B``, ``d = c - A^T y``, exactly;
* no wrong-sign ``d_j``: the basis is optimal, exactly, and ``c.x = L(y)``;
* else the least such ``j`` enters; ``B w = A_j`` exactly; the ratio test over
  the basic variables' bounds (and ``x_j``'s own) picks the least-index
  blocking variable; ``x`` moves exactly.

Each solve is :func:`tumcheck.rational.refined_solve` (float LU, exact
residuals).  The model is ``min c.x, A x = r, l <= x <= u``
(:class:`tumcheck.solve.Model`); the basis uses HiGHS's status codes, a row's
slack (fixed at 0 for an equality row) being basic or not.

>>> from fractions import Fraction
>>> import scipy.sparse as sp
>>> from tumcheck.solve import Model, BASIS_BASIC, BASIS_LOWER
>>> from tumcheck.faces import PlainMatrix
>>> A = sp.csc_array(np.array([[1, 1, 1]], dtype=np.int64))
>>> model = Model(PlainMatrix(A), np.array([1]), np.array([1.0, 1.0, 0.0]), np.zeros(0, dtype=np.int64), "m", "d")
>>> start = (np.array([BASIS_BASIC, BASIS_LOWER, BASIS_LOWER], dtype=np.int8), np.array([BASIS_LOWER], dtype=np.int8))
>>> out = exact_primal_simplex(model, start, [Fraction(1), Fraction(1), Fraction(0)])
>>> out.optimal, out.pivots, out.x, out.objective
(True, 1, {2: Fraction(1, 1)}, Fraction(0, 1))
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import scipy.sparse as sp

from tumcheck.rational import RefinedSolver, exact_matvec
from tumcheck.solve import BASIS_BASIC, BASIS_LOWER, BASIS_UPPER, Model

__all__ = ["ExactSimplexResult", "exact_primal_simplex", "MAX_PIVOTS"]

#: Pivots before giving up (a float-optimal start is a few ties away from an exact optimum).
MAX_PIVOTS = 200


@dataclass
class ExactSimplexResult:
    """``optimal``: the final basis is exactly optimal (no wrong-sign reduced cost); ``basis`` its status codes;
    ``x`` the exact vertex (nonzero entries), ``objective`` ``c.x``, ``y`` the exact dual; ``pivots`` basis changes
    and bound flips; ``message`` why it stopped."""

    optimal: bool
    message: str
    basis: tuple[np.ndarray, np.ndarray]
    x: dict[int, Fraction]
    objective: Fraction | None
    y: list[Fraction] | None
    pivots: int


def _basis_matrix(A: sp.csc_array, cols: np.ndarray, rows: np.ndarray) -> sp.csc_array:
    """``[A[:, cols] | I[:, rows]]``: the basis matrix, basic columns first, then the basic slacks."""
    n_rows = A.shape[0]
    slack = sp.csc_array((np.ones(len(rows), dtype=np.int64), (rows, np.arange(len(rows)))), shape=(n_rows, len(rows)))
    return sp.hstack([A[:, cols], slack], format="csc")


def _reduced_cost_signs(AT: sp.csr_array, cost: np.ndarray, cost_scale: int, y: list[Fraction]) -> np.ndarray:
    """The signs of ``d = c - A^T y``, exactly: ``cost`` holds ``c * cost_scale`` as Python integers."""
    scale = math.lcm(*{v.denominator for v in y})
    Y = np.array([v.numerator * (scale // v.denominator) for v in y], dtype=object)
    # d * cost_scale * scale = cost * scale - (A^T Y) * cost_scale, all integers
    scaled = cost * scale - exact_matvec(AT, Y) * cost_scale
    return (scaled > 0).astype(np.int8) - (scaled < 0).astype(np.int8)


def exact_primal_simplex(
    model: Model,
    basis: tuple[np.ndarray, np.ndarray],
    cost: Sequence[Fraction],
    *,
    max_pivots: int = MAX_PIVOTS,
) -> ExactSimplexResult:
    """Primal simplex in rationals from a (float-optimal) basis; see the module docstring."""
    A = sp.csc_array(model.matrix.matrix, dtype=np.int64)
    n_rows, n = A.shape
    lower = [Fraction(int(v)) for v in model.lower]
    upper = [Fraction(int(v)) for v in model.upper]
    col_status = np.array(basis[0], dtype=np.int8).copy()
    row_status = np.array(basis[1], dtype=np.int8).copy()
    cost = [Fraction(c) for c in cost]
    cost_scale = math.lcm(*{c.denominator for c in cost})
    cost_integers = np.array([c.numerator * (cost_scale // c.denominator) for c in cost], dtype=object)
    AT = sp.csr_array(A.T)
    movable = model.lower < model.upper
    pivots = 0

    def fail(message: str) -> ExactSimplexResult:
        return ExactSimplexResult(False, message, (col_status, row_status), {}, None, None, pivots)

    while True:
        cols = np.flatnonzero(col_status == BASIS_BASIC)
        rows = np.flatnonzero(row_status == BASIS_BASIC)
        if len(cols) + len(rows) != n_rows:
            return fail(f"{len(cols) + len(rows)} basic variables for {n_rows} rows")
        B = _basis_matrix(A, cols, rows)
        # The vertex of the basis: nonbasic columns at their bound, basic ones from B x_B = r - A_N x_N.
        nonbasic_value = np.where(col_status == BASIS_UPPER, model.upper, model.lower).astype(np.int64)
        nonbasic_value[cols] = 0
        rhs = model.rhs.astype(np.int64) - A @ nonbasic_value
        solver = RefinedSolver(B)  # one factorization for the vertex, the dual and the direction
        xb = solver.solve(rhs.tolist())
        if xb is None:
            return fail("the basis matrix gave no exact solution")
        x = {int(j): Fraction(int(v)) for j, v in enumerate(nonbasic_value) if v}
        for j, v in zip(cols.tolist(), xb, strict=False):
            x[j] = v
        slack = {int(i): v for i, v in zip(rows.tolist(), xb[len(cols) :], strict=True)}
        if any(v != 0 for v in slack.values()) or any(not lower[j] <= x[j] <= upper[j] for j in cols.tolist()):
            return fail("the basis is not primal feasible in exact arithmetic")
        y = solver.solve([cost[j] for j in cols.tolist()] + [Fraction(0)] * len(rows), transpose=True)
        if y is None:
            return fail("the basis matrix gave no exact dual")
        sign = _reduced_cost_signs(AT, cost_integers, cost_scale, y)
        wrong = movable & (((sign < 0) & (col_status == BASIS_LOWER)) | ((sign > 0) & (col_status == BASIS_UPPER)))
        candidates = np.flatnonzero(wrong)
        entering = int(candidates[0]) if candidates.size else None  # Bland: the least index enters
        x = {j: v for j, v in x.items() if v != 0}
        if entering is None:
            objective = sum((cost[j] * v for j, v in x.items()), Fraction(0))
            return ExactSimplexResult(
                True, f"exactly optimal after {pivots} pivots", (col_status, row_status), x, objective, y, pivots
            )
        if pivots >= max_pivots:
            return fail(f"not exactly optimal after {max_pivots} pivots")
        j = entering
        w = solver.solve(A[:, [j]].toarray().ravel().tolist())
        if w is None:
            return fail("the basis matrix gave no exact direction")
        # x_j moves by +t (from lower) or -t (from upper); the basic variables by -/+ t w.
        direction = 1 if col_status[j] == BASIS_LOWER else -1
        best_t, leave = upper[j] - lower[j], None  # None: x_j reaches its other bound first (a bound flip)
        basic_vars = [("col", int(c)) for c in cols] + [("row", int(r)) for r in rows]
        for position, (kind, index) in enumerate(basic_vars):
            move = -direction * w[position]
            if move == 0:
                continue
            value = x.get(index, Fraction(0)) if kind == "col" else Fraction(0)
            low, high = (lower[index], upper[index]) if kind == "col" else (Fraction(0), Fraction(0))
            t = (high - value) / move if move > 0 else (low - value) / move
            order = index if kind == "col" else n + index  # Bland: the least index among ties leaves
            if t < best_t or (t == best_t and leave is not None and order < leave[2]):
                best_t, leave = t, (kind, index, order, move > 0)
        pivots += 1
        if leave is None:
            col_status[j] = BASIS_UPPER if direction == 1 else BASIS_LOWER  # bound flip
            continue
        kind, index, _, to_upper = leave
        col_status[j] = BASIS_BASIC
        if kind == "col":
            col_status[index] = BASIS_UPPER if to_upper else BASIS_LOWER
        else:
            row_status[index] = BASIS_LOWER
