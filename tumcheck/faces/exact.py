"""Exact arithmetic on an LP and its optimal face: rational costs, reduced costs, the Lagrangian bound, vertex checks
and the complete enumeration of a small face.

Every function here works in rationals (:class:`fractions.Fraction`, Python
integers) on a :class:`tumcheck.solve.Model`; the identity they rest on,
``c.x = L(y) + sum_j d_j (x_j - b_j)``, is stated in :mod:`tumcheck.faces`.

>>> import scipy.sparse as sp
>>> from fractions import Fraction
>>> from tumcheck.solve import Model
>>> none_fixed = np.zeros(0, dtype=np.int64)
>>> model = Model(PlainMatrix(sp.csc_array([[1, 1]])), np.array([1]), np.array([1.0, 2.0]), none_fixed, "x1+x2=1")
>>> d = reduced_costs(model, exact_cost(model), [Fraction(1)])
>>> d, lagrangian_bound(model, [Fraction(1)], d), exact_vertex_check(model, {0: Fraction(1)})
([Fraction(0, 1), Fraction(1, 1)], Fraction(1, 1), [])
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import scipy.sparse as sp

from tumcheck.solve import (
    Model,
)

__all__ = [
    "exact_cost",
    "reduced_costs",
    "lagrangian_bound",
    "exact_vertex_check",
    "face_vertices_exact",
    "DEFAULT_ENUMERATION_LIMIT",
    "restrict_to_face",
    "PlainMatrix",
]

#: Complete enumeration is done when at most this many subsets of inequalities have to be tried.
DEFAULT_ENUMERATION_LIMIT = 20_000


# ============================================================ exact numbers
def exact_cost(model: Model) -> list[Fraction]:
    """The model's costs as the exact rationals of their float64 values."""
    return [Fraction(float(c)) for c in model.cost]


def reduced_costs(model: Model, cost: Sequence[Fraction], y: Sequence[Fraction]) -> list[Fraction]:
    """``d = cost - A^T y`` exactly, with a common denominator and Python integers (vectorized by column)."""
    common = math.lcm(*{v.denominator for v in y}, *{c.denominator for c in cost})
    Y = np.array([v.numerator * (common // v.denominator) for v in y], dtype=object)
    A = sp.csc_array(model.matrix.matrix)
    indptr, indices, data = A.indptr, A.indices, A.data.astype(np.int64)
    contributions = data.astype(object) * Y[indices]
    sums = np.zeros(model.n_cols, dtype=object)
    nonempty = np.flatnonzero(np.diff(indptr) > 0)
    if nonempty.size:
        sums[nonempty] = np.add.reduceat(contributions, indptr[nonempty])
    return [Fraction(c.numerator * (common // c.denominator) - int(s), common) for c, s in zip(cost, sums, strict=True)]


def lagrangian_bound(model: Model, y: Sequence[Fraction], d: Sequence[Fraction]) -> Fraction:
    """``L(y) = y.r + sum_j min(d_j l_j, d_j u_j)``: a lower bound on the LP for every ``y``, exactly."""
    lower, upper = model.lower, model.upper
    bound = sum((y[i] * int(model.rhs[i]) for i in np.flatnonzero(model.rhs)), Fraction(0))
    return bound + sum((min(dj * int(lower[j]), dj * int(upper[j])) for j, dj in enumerate(d) if dj), Fraction(0))


def exact_vertex_check(model: Model, vertex: dict[int, Fraction]) -> list[str]:
    """Reasons why ``vertex`` (nonzero entries) is not a vertex of ``P``; empty when it is, exactly.

    Checks ``A x = r`` and ``l <= x <= u`` in rationals, and that the columns
    of the entries strictly between their bounds are linearly independent
    (exact rank over the integers), which makes ``x`` a vertex of ``P``.
    """
    from sympy import ZZ
    from sympy.polys.matrices import DomainMatrix

    reasons = []
    lower, upper = model.lower, model.upper
    outside = [j for j, v in vertex.items() if not (0 <= j < model.n_cols and lower[j] <= v <= upper[j])]
    if outside:
        reasons.append(f"x[{outside[0]}] = {vertex[outside[0]]} is outside its bounds or the model")
        return reasons
    missing = [int(j) for j in np.flatnonzero(lower > 0) if vertex.get(int(j), Fraction(0)) < lower[j]]
    if missing:
        reasons.append(f"x[{missing[0]}] is below its lower bound {lower[missing[0]]:g}")
    common = math.lcm(*(v.denominator for v in vertex.values())) if vertex else 1
    columns = np.array(sorted(vertex), dtype=np.int64)
    scaled = np.array([vertex[j].numerator * (common // vertex[j].denominator) for j in columns], dtype=object)
    A = sp.csc_array(model.matrix.matrix)
    activity = np.zeros(model.n_rows, dtype=object)
    if len(columns):
        sub = A[:, columns].tocoo()
        np.add.at(activity, sub.row, sub.data.astype(np.int64).astype(object) * scaled[sub.col])
    target = model.rhs.astype(np.int64).astype(object) * common
    wrong = np.flatnonzero(activity != target)
    if wrong.size:
        i = int(wrong[0])
        reasons.append(f"row {model.row_label(i)}: A x = {Fraction(int(activity[i]), common)}, r = {int(model.rhs[i])}")
    strict = [j for j in columns.tolist() if lower[j] < vertex[j] < upper[j]]
    if strict:
        sub = A[:, strict]
        rows = np.unique(sub.indices)
        dense = sub[rows].toarray().astype(np.int64)
        rank = DomainMatrix.from_list(dense.tolist(), ZZ).rank()
        if rank != len(strict):
            reasons.append(f"the {len(strict)} fractional columns have rank {rank}: not a vertex")
    return reasons


# ======================================================= exact enumeration
def face_vertices_exact(
    model: Model, free: np.ndarray, fixed_values: dict[int, Fraction], *, limit: int = DEFAULT_ENUMERATION_LIMIT
) -> tuple[list[dict[int, Fraction]], int] | None:
    """Every vertex of ``{x in P : x_j = fixed_values[j] off free}``, exactly; ``None`` if above ``limit``.

    The equations restricted to the free columns are brought to reduced row
    echelon form over QQ: ``x_P = b' - R x_N`` for pivot columns ``P`` and
    ``k = |N|`` parameters.  The face is then the polytope of ``x_N`` with the
    ``2 |free|`` inequalities ``l <= x <= u``; its vertices are the feasible
    points where ``k`` linearly independent inequalities are tight, and every
    ``k``-subset of them is tried when ``C(2 |free|, k) <= limit``.  Returns
    ``(vertices as nonzero-entry dicts, k)``; an empty face gives ``[]``.
    """
    from sympy import QQ
    from sympy.polys.matrices import DomainMatrix

    A = sp.csc_array(model.matrix.matrix)
    free = np.asarray(free, dtype=np.int64)
    n_free = len(free)
    residual = [Fraction(int(v)) for v in model.rhs]
    for j, v in fixed_values.items():
        if v:
            lo, hi = A.indptr[j], A.indptr[j + 1]
            for i, a in zip(A.indices[lo:hi].tolist(), A.data[lo:hi].tolist(), strict=True):
                residual[i] -= int(a) * v
    sub = A[:, free] if n_free else sp.csc_array((model.n_rows, 0), dtype=np.int64)
    touched = np.unique(sub.indices) if n_free else np.zeros(0, dtype=np.int64)
    others = np.setdiff1d(np.arange(model.n_rows), touched)
    if any(residual[i] != 0 for i in others.tolist()):
        return [], 0
    dense = sub[touched].toarray().astype(np.int64) if n_free else np.zeros((0, 0), dtype=np.int64)
    rows = [
        [QQ(int(a)) for a in row] + [QQ(residual[i].numerator, residual[i].denominator)]
        for row, i in zip(dense.tolist(), touched.tolist(), strict=True)
    ]
    if rows:
        reduced, pivots = DomainMatrix(rows, (len(rows), n_free + 1), QQ).rref()
        if n_free in pivots:
            return [], 0
        table = [[Fraction(int(e.numerator), int(e.denominator)) for e in row] for row in reduced.to_Matrix().tolist()]
    else:
        pivots, table = (), []
    pivots = list(pivots)
    params = [p for p in range(n_free) if p not in set(pivots)]
    k = len(params)
    # Each free coordinate as an affine function of the parameters: (constant, coefficients).
    affine: list[tuple[Fraction, list[Fraction]]] = [None] * n_free  # type: ignore[list-item]
    for q, p in enumerate(params):
        affine[p] = (Fraction(0), [Fraction(int(q == t)) for t in range(k)])
    for r, p in enumerate(pivots):
        affine[p] = (table[r][n_free], [-table[r][t] for t in params])
    lower, upper = model.lower[free], model.upper[free]
    # Inequalities a.z >= b (z the parameters): x_p >= l_p and -x_p >= -u_p.
    inequalities = []
    for p in range(n_free):
        const, coef = affine[p]
        inequalities.append((coef, Fraction(int(lower[p])) - const))
        inequalities.append(([-c for c in coef], const - Fraction(int(upper[p]))))
    if math.comb(len(inequalities), k) > limit:
        return None
    found: dict[tuple, dict[int, Fraction]] = {}
    for subset in itertools.combinations(range(len(inequalities)), k):
        z = _solve_square([inequalities[s][0] for s in subset], [inequalities[s][1] for s in subset])
        if z is None:
            continue
        if all(sum((a * b for a, b in zip(coef, z, strict=True)), Fraction(0)) >= rhs for coef, rhs in inequalities):
            x = dict(fixed_values)
            for p in range(n_free):
                const, coef = affine[p]
                x[int(free[p])] = const + sum((a * b for a, b in zip(coef, z, strict=True)), Fraction(0))
            x = {j: v for j, v in sorted(x.items()) if v != 0}
            found.setdefault(tuple(x.items()), x)
    return list(found.values()), k


def _solve_square(rows: list[list[Fraction]], rhs: list[Fraction]) -> list[Fraction] | None:
    """The unique solution of a small square rational system, or ``None`` if it is singular."""
    n = len(rows)
    m = [list(r) + [b] for r, b in zip(rows, rhs, strict=True)]
    for c in range(n):
        pivot = next((r for r in range(c, n) if m[r][c] != 0), None)
        if pivot is None:
            return None
        m[c], m[pivot] = m[pivot], m[c]
        for r in range(n):
            if r != c and m[r][c] != 0:
                f = m[r][c] / m[c][c]
                m[r] = [a - f * b for a, b in zip(m[r], m[c], strict=True)]
    return [m[i][n] / m[i][i] for i in range(n)]


@dataclass
class PlainMatrix:
    """An integer matrix with index labels, standing in for a :class:`~tumcheck.matrices.LabelledMatrix`."""

    matrix: sp.csc_array
    kind: str = "plain"

    @property
    def shape(self) -> tuple[int, int]:
        return tuple(self.matrix.shape)

    @property
    def n_triangle_columns(self) -> int:
        return self.matrix.shape[1]

    def row_label(self, row: int) -> str:
        return f"row {int(row)}"

    def col_label(self, col: int) -> str:
        return f"column {int(col)}"


def restrict_to_face(model: Model, free: np.ndarray, fixed_values: dict[int, Fraction]) -> Model:
    """The face ``{x in P : x_j = fixed_values[j] (0 elsewhere) off free}`` as an LP in the free columns alone.

    Columns are ``free`` in order (bounds ``[0, 1]``), rows those the free
    columns touch, right-hand side ``r - A x_fixed`` (integer, the fixed
    values being 0 or 1).  Rows the free columns do not touch are satisfied by
    every point of the face (they are by the optimal vertex).
    """
    A = sp.csc_array(model.matrix.matrix)
    x_fixed = np.zeros(model.n_cols, dtype=np.int64)
    for j, v in fixed_values.items():
        x_fixed[j] = int(v)
    sub = A[:, free] if len(free) else sp.csc_array((model.n_rows, 0), dtype=A.dtype)
    rows = np.unique(sub.indices)
    rhs = (model.rhs.astype(np.int64) - A.astype(np.int64) @ x_fixed)[rows]
    matrix = sp.csc_array(sub[rows], dtype=np.int64)
    return Model(PlainMatrix(matrix), rhs, np.zeros(len(free)), np.zeros(0, dtype=np.int64), "face", "direction")
