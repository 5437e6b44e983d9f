"""Exact rational algebra on a model: linear systems, the integrality check of an answer, the duals of a basis.

:func:`exact_solve` solves an integer system over the rationals; :func:`check_integrality` proves that an LP/ILP
answer is a vertex and recomputes it exactly (the three checks of :mod:`tumcheck.solve`);
:func:`exact_duals` computes the dual solution of a basis in rationals.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
import scipy.sparse as sp

from tumcheck.errors import InputError
from tumcheck.rational import refined_solve
from tumcheck.solve.model import BASIS_BASIC, Model

DEFAULT_TOLERANCE = 1e-6


@dataclass
class ExactSolution:
    """Result of :func:`exact_solve`: ``rank`` of the matrix, consistency, and the unique solution if any."""

    rank: int
    n_unknowns: int
    consistent: bool
    solution: list[Fraction] | None

    @property
    def full_column_rank(self) -> bool:
        return self.rank == self.n_unknowns


def exact_solve(matrix, rhs: Sequence[int | Fraction]) -> ExactSolution:
    """Solve ``matrix z = rhs`` exactly over the rationals (``matrix`` integer, sparse or dense).

    Singleton rows and columns are peeled off first (the matrices here are
    nearly triangular), the remaining core goes to sympy's exact sparse RREF
    over QQ.  ``rank`` is exact; ``solution`` is set when the system is
    consistent and the columns are independent (the solution is then unique).

    >>> r = exact_solve([[1, 1, 0], [0, 1, 1], [1, 0, 1]], [1, 1, 1])
    >>> r.rank, r.consistent, [str(v) for v in r.solution]
    (3, True, ['1/2', '1/2', '1/2'])
    >>> exact_solve([[1, 1], [2, 2]], [1, 3]).consistent
    False
    """
    from sympy import QQ
    from sympy.polys.matrices import DomainMatrix

    csr = sp.csr_array(matrix, dtype=np.int64)
    csr.eliminate_zeros()
    n_eq, n_unknowns = csr.shape
    rhs_values = [Fraction(v) for v in rhs]
    if len(rhs_values) != n_eq:
        raise InputError(f"right-hand side has length {len(rhs_values)}, the system has {n_eq} equations")
    rows: list[dict[int, int]] = [
        dict(
            zip(
                csr.indices[csr.indptr[i] : csr.indptr[i + 1]].tolist(),
                csr.data[csr.indptr[i] : csr.indptr[i + 1]].tolist(),
                strict=True,
            )
        )
        for i in range(n_eq)
    ]
    original = [dict(r) for r in rows]
    cols: list[set[int]] = [set() for _ in range(n_unknowns)]
    for i, r in enumerate(rows):
        for j in r:
            cols[j].add(i)
    b = list(rhs_values)
    value: list[Fraction | None] = [None] * n_unknowns
    alive_rows = set(range(n_eq))
    alive_cols = set(range(n_unknowns))
    deferred: list[tuple[int, int]] = []
    consistent = True
    rank = 0

    def drop_row(i: int) -> None:
        alive_rows.discard(i)
        for j in rows[i]:
            cols[j].discard(i)

    changed = True
    while changed:
        changed = False
        # Row singletons fix their unknown; empty rows must read 0 = 0.
        stack = [i for i in alive_rows if len(rows[i]) <= 1]
        while stack:
            i = stack.pop()
            if i not in alive_rows or len(rows[i]) > 1:
                continue
            if not rows[i]:
                alive_rows.discard(i)
                if b[i] != 0:
                    consistent = False
                continue
            ((j, a),) = rows[i].items()
            value[j] = b[i] / a
            rank += 1
            changed = True
            drop_row(i)
            alive_cols.discard(j)
            for k in list(cols[j]):
                b[k] -= rows[k].pop(j) * value[j]
                if len(rows[k]) <= 1:
                    stack.append(k)
            cols[j].clear()
        # Column singletons: the unknown is set by its one row once the rest is known.
        for j in [j for j in alive_cols if len(cols[j]) == 1]:
            if j not in alive_cols or len(cols[j]) != 1:
                continue
            (i,) = cols[j]
            deferred.append((i, j))
            rank += 1
            changed = True
            drop_row(i)
            alive_cols.discard(j)
        # Unknowns in no remaining row are free (rank deficiency) unless already known.
        for j in [j for j in alive_cols if not cols[j]]:
            alive_cols.discard(j)
    core_rows = sorted(alive_rows)
    core_cols = sorted(alive_cols)
    if core_rows:
        position = {j: p for p, j in enumerate(core_cols)}
        last = len(core_cols)
        data = {}
        for p, i in enumerate(core_rows):
            entries = {position[j]: QQ(a) for j, a in rows[i].items()}
            if b[i] != 0:
                entries[last] = QQ(b[i].numerator, b[i].denominator)
            if entries:
                data[p] = entries
        augmented = DomainMatrix(data, (len(core_rows), last + 1), QQ)
        reduced, pivots = augmented.rref()
        if last in pivots:
            consistent = False
            pivots = pivots[:-1]
        rank += len(pivots)
        if consistent and len(pivots) == len(core_cols):
            rep = reduced.to_sdm()
            for p, col in enumerate(pivots):
                entry = rep.get(p, {}).get(last, QQ(0))
                value[core_cols[col]] = Fraction(int(entry.numerator), int(entry.denominator))
    if not consistent or rank < n_unknowns:
        return ExactSolution(rank, n_unknowns, consistent, None)
    for i, j in reversed(deferred):
        rest = sum((a * value[k] for k, a in original[i].items() if k != j), Fraction(0))
        value[j] = (rhs_values[i] - rest) / original[i][j]
    return ExactSolution(rank, n_unknowns, True, [Fraction(v) for v in value])


@dataclass
class IntegralityReport:
    """The exact check of an LP/ILP answer (see :mod:`tumcheck.solve`).

    ``integral`` and ``vertex_proved`` are only True when the exact checks ran
    and passed.  ``fractional`` lists ``(column, value, label)`` for the entries
    strictly between their bounds; ``exact_values`` maps those columns to the
    exact rationals recomputed from the support; ``feasible`` says the exact
    point satisfies ``A x = rhs`` and the bounds.
    """

    integral: bool
    vertex_proved: bool
    feasible: bool
    fractional: list[tuple[int, float, str]] = field(default_factory=list)
    exact_values: dict[int, Fraction] = field(default_factory=dict)
    support_size: int = 0
    support_rank: int | None = None
    rows_touched: int = 0
    max_deviation: float = 0.0
    tolerance: float = DEFAULT_TOLERANCE
    message: str = ""

    @property
    def distinct_values(self) -> list[Fraction]:
        return sorted(set(self.exact_values.values()))

    def exact_vector(self, x: np.ndarray) -> dict[int, Fraction]:
        """Nonzero entries of the exact point: ``x`` rounded, with the fractional entries exact."""
        exact = {int(j): Fraction(int(round(x[j]))) for j in np.flatnonzero(np.abs(x) > self.tolerance)}
        exact.update(self.exact_values)
        return {j: v for j, v in sorted(exact.items()) if v != 0}


def check_integrality(
    model: Model, x: np.ndarray, *, tol: float = DEFAULT_TOLERANCE, max_exact: int = 20000
) -> IntegralityReport:
    """Classify ``x``'s entries, prove that it is a vertex of the LP polytope and recompute it exactly.

    See :mod:`tumcheck.solve` for the three checks.  ``max_exact`` bounds the
    size of the fractional support handled by the exact elimination.

    >>> from tumcheck.boundary import rectangle
    >>> from tumcheck.lattice import TriangleSpace
    >>> from tumcheck.solve import build_model, solve_lp
    >>> space = TriangleSpace((2, 2, 1), 2)
    >>> model = build_model(space, rectangle(space, 2, 2, conormal="inward"))
    >>> x = solve_lp(model).x
    >>> check_integrality(model, x).integral
    True
    >>> halved = check_integrality(model, np.where(x > 0.5, 0.5, 0.0))  # not the vertex of its support
    >>> halved.integral, halved.vertex_proved, halved.feasible
    (False, False, False)
    """
    x = np.asarray(x, dtype=np.float64)
    if x.shape != (model.n_cols,):
        raise InputError(f"solution has length {x.size}, the model has {model.n_cols} columns")
    lower, upper = model.lower, model.upper
    at_lower = np.abs(x - lower) <= tol
    at_upper = ~at_lower & (np.abs(x - upper) <= tol)
    support = np.flatnonzero(~(at_lower | at_upper))
    rounded = np.where(at_upper, upper, lower).astype(np.int64)
    rounded[support] = 0
    fractional = [(int(j), float(x[j]), model.col_label(j)) for j in support]
    report = IntegralityReport(False, False, False, fractional, support_size=len(support), tolerance=tol)
    A = model.matrix.matrix
    residual = model.rhs - A.astype(np.int64) @ rounded
    touched = np.zeros(model.n_rows, dtype=bool)
    if len(support):
        sub = A[:, support]
        touched[sub.indices] = True
    violated = np.flatnonzero((residual != 0) & ~touched)
    if violated.size:
        i = int(violated[0])
        report.message = (
            f"the rounded point violates {violated.size} rows outside the fractional support, "
            f"e.g. {model.row_label(i)} (residual {int(residual[i])}): not a feasible point within tolerance {tol:g}"
        )
        return report
    if not len(support):
        report.integral = report.vertex_proved = report.feasible = True
        report.support_rank = 0
        report.message = (
            f"integral: every entry is within {tol:g} of 0 or 1, and the rounded x satisfies "
            f"{model.formulation} x = rhs exactly (integers) with the {len(model.fixed)} fixed columns at 1"
        )
        return report
    if len(support) > max_exact:
        report.message = f"{len(support)} fractional entries: above max_exact={max_exact}, vertex not proved"
        return report
    rows = np.flatnonzero(touched)
    report.rows_touched = len(rows)
    system = sp.csc_array(A[rows][:, support], dtype=np.int64)
    exact = exact_solve(system, residual[rows].tolist())
    report.support_rank = exact.rank
    if not exact.consistent:
        report.message = (
            f"the {len(support)} fractional entries admit no exact solution of the rows they touch "
            f"with the other entries rounded: not a vertex within tolerance {tol:g}"
        )
        return report
    if not exact.full_column_rank:
        report.message = (
            f"the {len(support)} fractional support columns have exact rank {exact.rank} < {len(support)}: "
            "they are dependent, so the point is not a vertex (not a basic solution)"
        )
        return report
    values = dict(zip(support.tolist(), exact.solution, strict=True))
    outside = [j for j, v in values.items() if not lower[j] <= v <= upper[j]]
    if outside:
        j = outside[0]
        report.message = f"exact recomputation puts {model.col_label(j)} at {values[j]}, outside its bounds"
        return report
    report.max_deviation = float(max(abs(float(v) - x[j]) for j, v in values.items()))
    if report.max_deviation > max(10 * tol, 1e-5):
        report.message = (
            f"the exact solution on the fractional support is {report.max_deviation:.3g} away from x: "
            "x is not the vertex of its support"
        )
        return report
    strictly = {j: v for j, v in values.items() if lower[j] < v < upper[j]}
    report.exact_values = strictly
    report.fractional = [(j, float(x[j]), model.col_label(j)) for j in strictly]
    report.feasible = report.vertex_proved = True
    if not strictly:
        report.integral = True
        report.message = "integral after exact recomputation of the near-fractional entries (vertex proved)"
        return report
    shown = ", ".join(str(v) for v in sorted(set(strictly.values())))
    report.message = (
        f"FRACTIONAL vertex: {len(strictly)} entries strictly between 0 and 1 (exact values {shown}); "
        f"vertex proved: the {len(support)} support columns have exact rank {exact.rank} on the "
        f"{len(rows)} rows they touch, and the exact point satisfies {model.formulation} x = rhs"
    )
    return report


def exact_duals(model: Model, basis: tuple[np.ndarray, np.ndarray], cost: Sequence[Fraction]) -> list[Fraction]:
    """The dual solution ``y`` of a basis, computed exactly in rationals.

    ``basis`` holds HiGHS's column and row status codes.  A basic column ``j``
    has zero reduced cost, ``A[:, j].y = cost[j]``; a basic row (its slack is
    basic) has ``y_i = 0``.  The equations hold exactly for the ``y``
    returned (the proofs built on ``y`` need no more: every ``y`` gives the
    bound ``L(y)``).  Raises ``ValueError`` if they have no solution.

    >>> from tumcheck.boundary import rectangle
    >>> from tumcheck.lattice import TriangleSpace
    >>> from tumcheck.solve import build_model, solve_lp
    >>> space = TriangleSpace((2, 2, 1), 2)
    >>> model = build_model(space, rectangle(space, 2, 2, conormal="up"))
    >>> result = solve_lp(model, keep_basis=True)
    >>> y = exact_duals(model, result.basis, [Fraction(c) for c in model.cost])
    >>> A, basic = model.matrix.matrix.toarray(), np.flatnonzero(result.basis[0] == BASIS_BASIC)
    >>> all(Fraction(model.cost[j]) == sum(int(A[i, j]) * y[i] for i in np.flatnonzero(A[:, j])) for j in basic)
    True
    """
    col_status, row_status = basis
    basic_cols = np.flatnonzero(col_status == BASIS_BASIC)
    basic_rows = np.flatnonzero(row_status == BASIS_BASIC)
    free_rows = np.setdiff1d(np.arange(model.n_rows), basic_rows)
    if len(basic_cols) != len(free_rows):
        raise ValueError(f"basis has {len(basic_cols)} basic columns for {len(free_rows)} nonbasic rows")
    system = model.matrix.matrix.astype(np.int64)[free_rows][:, basic_cols].T
    rhs = [Fraction(cost[j]) for j in basic_cols]
    # Large bases: float LU proposes the digits, exact integer residuals prove them (tumcheck.rational);
    # elimination over QQ when that cannot conclude (and to report the rank of a singular basis).
    solution = refined_solve(system, rhs)
    if solution is None:
        exact = exact_solve(system, rhs)
        if exact.solution is None:
            raise ValueError(f"basis matrix is singular (exact rank {exact.rank} < {len(basic_cols)})")
        solution = exact.solution
    y = [Fraction(0)] * model.n_rows
    for i, v in zip(free_rows.tolist(), solution, strict=True):
        y[i] = v
    return y
