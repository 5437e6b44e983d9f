"""The optimal face of an LP relaxation: exact duals, the face's free columns, and its vertices.

For ``min c.x  s.t.  A x = r,  l <= x <= u`` (:class:`tumcheck.solve.Model`)
and any dual vector ``y``, with reduced costs ``d = c - A^T y``, every
feasible ``x`` satisfies

    c.x = L(y) + sum_j d_j (x_j - b_j),   L(y) = y.r + sum_j min(d_j l_j, d_j u_j),

where ``b_j`` is ``l_j`` if ``d_j > 0`` and ``u_j`` if ``d_j < 0``; every term
of the sum is ``>= 0``.  So ``L(y)`` is a lower bound (weak duality), and when
a feasible ``x*`` reaches it, ``y`` is optimal and the **optimal face** is
exactly

    F = {x in P : x_j = b_j for every j with d_j != 0}.

:func:`explore_face` takes an optimal simplex basis (``solve_lp(...,
keep_basis=True)``), computes ``y`` exactly from it (``B^T y = c_B`` in
rationals, with the costs taken as the exact rationals of their float64
values, or as given; :func:`tumcheck.rational.refined_solve` does it for
large bases), proves ``c.x* = L(y)`` in rationals (when floating point broke
a tie the wrong way, :func:`tumcheck.exact_simplex.exact_primal_simplex`
first finishes the simplex method in rationals), fixes the columns
with ``d_j != 0`` at ``b_j`` and finds the vertices of ``F``:

* **complete enumeration** when ``F`` is small: the equations on the free
  columns are solved exactly for a basis of them (RREF over QQ), which
  leaves ``F`` as a polytope in ``k`` free coordinates with ``2 n_free``
  inequalities; every ``k``-subset of them is tried (:func:`face_vertices_exact`),
  so every vertex is found;
* otherwise **directions**: minimize ``w.x`` over ``F`` for ``w = +-e_j`` for
  each free column and for seeded random ``w``, each LP warm-started by
  HiGHS from the current basis with the model kept loaded and only the costs
  changed.  The vertices found are a sample.

Every vertex found is checked exactly: ``A x = r`` and the bounds in
rationals, the vertex property by the exact rank of its fractional columns
(:func:`tumcheck.solve.check_integrality`), and ``c.x = L(y)``.

>>> from tumcheck.lattice import TriangleSpace
>>> from tumcheck.boundary import rectangle
>>> from tumcheck.solve import build_model, solve_lp
>>> space = TriangleSpace((2, 2, 1), 2)
>>> model = build_model(space, rectangle(space, 2, 2, conormal="inward"))
>>> face = explore_face(solve_lp(model, keep_basis=True))
>>> face.success, face.objective, face.method, len(face.vertices), len(face.fractional_vertices)
(True, Fraction(0, 1), 'complete', 1, 0)
>>> cup = build_model(space, rectangle(space, 2, 2, conormal="up"))  # many tied cups of energy 18
>>> face = explore_face(solve_lp(cup, keep_basis=True))
>>> face.method, len(face.vertices), len(face.fractional_vertices), face.dimension_bound, len(face.free)
('sampled', 15, 0, 8, 80)
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
import scipy.sparse as sp

from tumcheck.errors import InputError
from tumcheck.exact_simplex import exact_primal_simplex
from tumcheck.solve import (
    BASIS_BASIC,
    Model,
    SolveResult,
    check_integrality,
    exact_duals,
    exact_solve,
    load_model,
    new_highs,
    set_basis,
)

__all__ = [
    "FaceResult",
    "FaceVertex",
    "explore_face",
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


# ================================================================ results
@dataclass
class FaceVertex:
    """One vertex of the optimal face, exact: ``x`` (nonzero entries), its fractional entries and denominators."""

    x: dict[int, Fraction]
    objective: Fraction
    found_by: list[str] = field(default_factory=list)

    @property
    def fractional(self) -> dict[int, Fraction]:
        return {j: v for j, v in self.x.items() if v.denominator != 1}

    @property
    def integral(self) -> bool:
        return not self.fractional

    @property
    def denominators(self) -> list[int]:
        return sorted({v.denominator for v in self.fractional.values()})

    @property
    def values(self) -> list[Fraction]:
        return sorted(set(self.fractional.values()))

    def as_array(self, n: int) -> np.ndarray:
        x = np.zeros(n)
        for j, v in self.x.items():
            x[j] = float(v)
        return x

    def key(self) -> tuple:
        return tuple(sorted(self.x.items()))


@dataclass
class FaceResult:
    """What :func:`explore_face` found, in the manner of ``scipy.optimize.OptimizeResult``.

    ``success`` is True when the starting point was proved optimal exactly
    (``c.x* = L(y)`` in rationals) and every vertex passed its exact checks.
    ``method`` is ``"complete"`` (every vertex of the face enumerated) or
    ``"sampled"`` (the vertices found by ``n_lps`` direction LPs).
    ``objective`` is the exact LP optimum ``L(y)``; ``dual`` the exact ``y``;
    ``free`` the columns with zero reduced cost and ``l < u`` (the face lives
    on them), ``n_fixed`` the others; ``dimension_bound`` is
    ``len(free) - rank A[:, free]`` (exact), an upper bound on ``dim F``;
    ``support`` the columns positive in some vertex found; ``ones`` the
    columns fixed at 1 on the face (every other column off ``free`` is 0).
    """

    success: bool
    message: str
    method: str
    objective: Fraction | None
    dual: list[Fraction]
    free: np.ndarray
    n_fixed: int
    dimension_bound: int | None
    vertices: list[FaceVertex]
    n_lps: int
    model: Model
    cost: list[Fraction] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    rejected: list[str] = field(default_factory=list)
    ones: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    @property
    def complete(self) -> bool:
        return self.method == "complete"

    @property
    def fractional_vertices(self) -> list[FaceVertex]:
        return [v for v in self.vertices if not v.integral]

    @property
    def integral_vertices(self) -> list[FaceVertex]:
        return [v for v in self.vertices if v.integral]

    @property
    def support(self) -> list[int]:
        return sorted({j for v in self.vertices for j, value in v.x.items() if value > 0})

    @property
    def denominators(self) -> list[int]:
        return sorted({d for v in self.vertices for d in v.denominators})

    def as_dict(self) -> dict[str, Any]:
        """Plain data (for a sweep record or JSON)."""
        return {
            "success": self.success,
            "method": self.method,
            "complete": self.complete,
            "message": self.message,
            "objective": None if self.objective is None else str(self.objective),
            "objective_float": None if self.objective is None else float(self.objective),
            "n_free": int(len(self.free)),
            "n_fixed": int(self.n_fixed),
            "dimension_bound": self.dimension_bound,
            "support": len(self.support),
            "n_lps": self.n_lps,
            "vertices": len(self.vertices),
            "integral_vertices": len(self.integral_vertices),
            "fractional_vertices": len(self.fractional_vertices),
            "denominators": self.denominators,
            "fractional_values": sorted({str(v) for f in self.fractional_vertices for v in f.values}),
            "timings": dict(self.timings),
        }

    def summary(self) -> str:
        """A few readable lines: face size, method, vertices, fractional ones with their denominators."""
        lines = [self.message]
        if self.objective is not None:
            lines.append(f"LP optimum (exact): {_short(self.objective)} ~ {float(self.objective):.12g}")
        lines.append(
            f"face: {len(self.free)} free columns, {self.n_fixed} fixed by nonzero reduced cost or bounds, "
            f"dimension <= {self.dimension_bound}; support of the vertices found: {len(self.support)} columns"
        )
        how = "complete enumeration" if self.complete else f"sampled by {self.n_lps} direction LPs"
        lines.append(
            f"vertices ({how}): {len(self.vertices)} distinct, {len(self.integral_vertices)} integral, "
            f"{len(self.fractional_vertices)} fractional"
        )
        for k, v in enumerate(self.fractional_vertices[:10]):
            values = ", ".join(str(q) for q in v.values[:6])
            lines.append(
                f"  fractional vertex {k}: {len(v.fractional)} fractional entries, denominators {v.denominators}, "
                f"values {values} (found by {', '.join(v.found_by[:3])})"
            )
        for reason in self.rejected[:5]:
            lines.append(f"  rejected: {reason}")
        return "\n".join(lines)


def _short(q: Fraction, limit: int = 60) -> str:
    text = str(q)
    return text if len(text) <= limit else f"{text[: limit // 2]}...{text[-limit // 2 :]} ({len(text)} digits)"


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


# ================================================================ explore
def _check_input(result: SolveResult) -> None:
    if not isinstance(result, SolveResult):
        raise InputError(f"explore_face needs a SolveResult, got {type(result).__name__}")
    if result.mip is not None:
        raise InputError("explore_face needs an LP relaxation result, not an ILP one")
    if result.status != "optimal" or result.x is None:
        raise InputError(f"explore_face needs an optimal LP result; this one is {result.status}: {result.message}")
    if result.basis is None:
        raise InputError(
            "explore_face needs the optimal basis: solve with solve_lp(..., keep_basis=True) "
            "(an interior point answer without crossover has none)"
        )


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


def _highs_for_face(reduced: Model, basis=None):
    """HiGHS with the face's LP loaded (costs 0) and solved once, so that the direction LPs start warm.

    ``basis`` (column and row status codes of the face's LP), when given, is
    the optimal basis of the whole LP restricted to the face: a feasible
    basis of the face's LP, so this first solve needs no phase 1.
    """
    if basis is not None:
        highs = _highs_with_basis(reduced, basis)
    else:
        highs = new_highs(False)
        load_model(highs, reduced)
        highs.setOptionValue("presolve", "off")
        highs.setOptionValue("solver", "simplex")
        highs.setOptionValue("simplex_strategy", 4)  # primal simplex: a cost change keeps the basis primal feasible
    highs.run()
    return highs


def _face_basis(model: Model, basis, free: np.ndarray):
    """The LP's optimal basis restricted to the face's LP (:func:`restrict_to_face`), or ``None`` if it is not one.

    The basic columns of an optimal basis have reduced cost 0, so they are
    free columns, and they touch only rows the free columns touch.  When the
    free basic columns and the basic slacks of those rows number exactly the
    face's rows, they form a basis of the face's LP (the whole basis matrix is
    block triangular with them as one block) at the same point.
    """
    if basis is None:
        return None
    col_status, row_status = basis
    rows = np.unique(sp.csc_array(model.matrix.matrix)[:, free].indices) if len(free) else np.zeros(0, np.int64)
    face_cols, face_rows = col_status[free], row_status[rows]
    if int((face_cols == BASIS_BASIC).sum() + (face_rows == BASIS_BASIC).sum()) != len(rows):
        return None
    return face_cols.copy(), face_rows.copy()


def _highs_with_basis(model: Model, basis):
    """HiGHS with the model loaded and ``basis`` set, ready for primal simplex re-solves."""
    highs = new_highs(False)
    load_model(highs, model)
    highs.setOptionValue("presolve", "off")
    highs.setOptionValue("solver", "simplex")
    highs.setOptionValue("simplex_strategy", 4)  # primal simplex: a cost change keeps the basis primal feasible
    set_basis(highs, basis)
    return highs


def _record_solution(highs, model: Model, record, rejected: list[str], name: str) -> None:
    """Check HiGHS's current point exactly (a vertex of P, recomputed in rationals) and record it."""
    x = np.asarray(highs.getSolution().col_value, dtype=np.float64)
    report = check_integrality(model, x)
    if not report.vertex_proved:
        rejected.append(f"{name}: {report.message}")
        return
    record(report.exact_vector(x), name)


def _probe_support(highs, reduced: Model, free, vertices, record, max_rounds: int = 50):
    """The face's columns that vanish on the whole face, proved exactly; returns ``(columns, LPs run)``.

    On the face's own LP (:func:`restrict_to_face`), round by round: maximize
    the sum of the columns not positive in any vertex found; a positive
    optimum gives a vertex with new positive columns (recorded), an optimum 0
    is proved exactly by the dual of that LP's basis (its Lagrangian bound is
    0 in rationals), so those columns are 0 everywhere on the face.  If a proof
    fails or the rounds run out, nothing is claimed (an empty array is returned).
    """
    n_lps = 0
    previous = np.zeros(0, dtype=np.int32)
    for _ in range(max_rounds):
        seen = {j for v in vertices.values() for j, value in v.x.items() if value > 0}
        unseen = np.array([j for j in free.tolist() if j not in seen], dtype=np.int32)
        if not unseen.size:
            return np.zeros(0, dtype=np.int64), n_lps
        if previous.size:
            highs.changeColsCost(previous.size, previous, np.zeros(previous.size))
        highs.changeColsCost(unseen.size, unseen, -np.ones(unseen.size))
        previous = unseen
        highs.run()
        n_lps += 1
        if highs.getModelStatus().name != "kOptimal":
            break
        before = len(vertices)
        _record_solution(highs, reduced, record, [], f"support probe {n_lps}")
        if len(vertices) > before:
            continue
        basis = highs.getBasis()
        codes = (
            np.array([int(c) for c in basis.col_status], dtype=np.int8),
            np.array([int(c) for c in basis.row_status], dtype=np.int8),
        )
        probe_cost = [Fraction(0)] * reduced.n_cols
        for j in unseen.tolist():
            probe_cost[j] = Fraction(-1)
        try:
            y = exact_duals(reduced, codes, probe_cost)
        except ValueError:
            break
        if lagrangian_bound(reduced, y, reduced_costs(reduced, probe_cost, y)) == 0:
            # min -sum x_unseen >= 0 on the face: all of them vanish there
            return unseen.astype(np.int64), n_lps
        break
    return np.zeros(0, dtype=np.int64), n_lps


def _directions(free: np.ndarray, n_random: int, coordinate: bool, seed: int):
    """``(name, columns, weights)`` for each direction: ``+-e_j`` per free column, then seeded Gaussian ones."""
    if coordinate:
        for j in free.tolist():
            yield f"+e{j}", np.array([j]), np.array([1.0])
            yield f"-e{j}", np.array([j]), np.array([-1.0])
    rng = np.random.default_rng(seed)
    for k in range(n_random):
        yield f"random{k}", free, rng.standard_normal(len(free))


def _attained(vertices: dict, j: int, weight: float, model: Model) -> bool:
    """Whether a known vertex has ``x_j`` at the bound that minimizing ``weight * x_j`` moves toward."""
    target = Fraction(int(model.lower[j] if weight > 0 else model.upper[j]))
    return any(v.x.get(j, Fraction(0)) == target for v in vertices.values())


def explore_face(
    result: SolveResult,
    *,
    directions: int = 50,
    coordinate: bool = True,
    seed: int = 0,
    cost: Sequence[Fraction] | None = None,
    enumeration_limit: int = DEFAULT_ENUMERATION_LIMIT,
    max_lps: int | None = None,
    progress: bool = False,
    time_limit: float | None = None,
    dual_only: bool = False,
) -> FaceResult:
    """Explore the optimal face of an LP answer (see the module docstring).

    ``result``: an optimal :func:`tumcheck.solve.solve_lp` answer with its
    basis (``keep_basis=True``).  ``cost``: the exact costs (default: the
    exact rationals of the model's float64 costs).  ``directions``: seeded
    random directions, after the ``+-e_j`` ones when ``coordinate``;
    ``max_lps`` caps the number of direction LPs, ``time_limit`` their time.
    The face is enumerated completely instead when at most
    ``enumeration_limit`` subsets have to be tried.  ``progress``: a tqdm bar
    over the direction LPs on stderr.  ``dual_only`` stops once the
    starting vertex is proved optimal by an exact dual (``method`` ``"dual"``,
    ``vertices`` the starting vertex alone, ``free`` the columns of zero
    reduced cost).  Bad input raises
    :class:`~tumcheck.errors.InputError` with the reason.
    """
    _check_input(result)
    model = result.model
    timings: dict[str, float] = {}
    start = time.perf_counter()
    cost = exact_cost(model) if cost is None else [Fraction(c) for c in cost]
    if len(cost) != model.n_cols:
        raise InputError(f"cost has {len(cost)} entries for {model.n_cols} columns")
    basis, x_float = result.basis, result.x
    report = result.integrality if result.integrality is not None else check_integrality(model, x_float)
    n = model.n_cols
    pivots = 0
    try:
        y = exact_duals(model, basis, cost)
    except ValueError as exc:
        raise InputError(f"the basis cannot give exact duals: {exc}") from None
    d = reduced_costs(model, cost, y)
    bound = lagrangian_bound(model, y, d)
    empty = FaceResult(False, "", "none", None, y, np.zeros(0, dtype=np.int64), n, None, [], 0, model, cost, timings)
    if not report.vertex_proved:
        empty.message = f"the LP answer is not an exact vertex: {report.message}"
        timings["duals"] = time.perf_counter() - start
        return empty
    start_vertex = report.exact_vector(x_float)
    start_objective = sum((cost[j] * v for j, v in start_vertex.items()), Fraction(0))
    if start_objective != bound:
        # A float tie broken the wrong way: finish the simplex method in rationals from this basis.
        polished = exact_primal_simplex(model, basis, cost)
        pivots = polished.pivots
        if not polished.optimal:
            empty.message = (
                f"the basis is not exactly optimal for the exact costs (c.x* - L(y) = "
                f"{float(start_objective - bound):.3g}) and the exact simplex did not finish: {polished.message}; "
                "the optimal face is not determined"
            )
            timings["duals"] = time.perf_counter() - start
            return empty
        basis, y = polished.basis, polished.y
        x_float = np.zeros(n)
        for j, v in polished.x.items():
            x_float[j] = float(v)
        report = check_integrality(model, x_float)
        d = reduced_costs(model, cost, y)
        bound = lagrangian_bound(model, y, d)
        start_vertex = report.exact_vector(x_float) if report.vertex_proved else {}
        start_objective = sum((cost[j] * v for j, v in start_vertex.items()), Fraction(0))
        if not report.vertex_proved or start_vertex != polished.x or start_objective != bound:
            empty.message = f"the exact simplex's vertex did not pass the exact checks: {report.message}"
            timings["duals"] = time.perf_counter() - start
            return empty
    timings["duals"] = time.perf_counter() - start
    lower, upper = model.lower, model.upper
    nonzero = np.array([dj != 0 for dj in d], dtype=bool)
    free = np.flatnonzero(~nonzero & (lower < upper))
    fixed_cols = np.flatnonzero(nonzero | (lower >= upper))
    if dual_only:
        message = "starting vertex optimal exactly (c.x* = L(y) in rationals); the face's vertices not explored"
        if pivots:
            message += f" (after {pivots} exact simplex pivots)"
        start_point = FaceVertex(start_vertex, start_objective, ["start"])
        timings["total"] = sum(timings.values())
        return FaceResult(
            True, message, "dual", bound, y, free, len(fixed_cols), None, [start_point], 0, model, cost, timings
        )
    sign = np.array([1 if dj > 0 else -1 if dj < 0 else 0 for dj in d], dtype=np.int64)
    fixed_vals = np.where(sign[fixed_cols] < 0, upper[fixed_cols], lower[fixed_cols]).astype(np.float64)
    fixed_values = {int(j): Fraction(int(v)) for j, v in zip(fixed_cols, fixed_vals, strict=True) if v}
    vertices: dict[tuple, FaceVertex] = {}
    rejected: list[str] = []

    on_face_value = np.zeros(n, dtype=np.int64)  # the face value of each fixed column (0 or 1)
    on_face_value[fixed_cols] = fixed_vals.astype(np.int64)
    is_fixed = np.zeros(n, dtype=bool)
    is_fixed[fixed_cols] = True
    ones = set(fixed_values)

    def record(x: dict[int, Fraction], how: str) -> bool:
        """Check a candidate vertex exactly and keep it; True when it is new."""
        key = tuple(sorted(x.items()))
        if key in vertices:
            vertices[key].found_by.append(how)
            return False
        reasons = exact_vertex_check(model, x)
        if not ones <= set(x) or any(is_fixed[j] and v != on_face_value[j] for j, v in x.items()):
            reasons.append("a fixed column leaves its face value")
        value = sum((cost[j] * v for j, v in x.items()), Fraction(0))
        if value != bound:
            reasons.append(f"c.x - L(y) = {float(value - bound):.3g} != 0")
        if reasons:
            rejected.append(f"{how}: {reasons[0]}")
            return False
        vertices[key] = FaceVertex(x, value, [how])
        return True

    record(start_vertex, "start")
    t0 = time.perf_counter()
    # The face as an LP of its own: the free columns and the rows they touch, the fixed columns moved to r.
    reduced = restrict_to_face(model, free, fixed_values)
    reduced_vertices: dict[tuple, FaceVertex] = {}
    position = {int(j): k for k, j in enumerate(free.tolist())}
    start_reduced = {position[j]: v for j, v in start_vertex.items() if j in position}
    reduced_vertices[tuple(sorted(start_reduced.items()))] = FaceVertex(start_reduced, bound)

    def record_reduced(xr: dict[int, Fraction], how: str) -> bool:
        full = dict(fixed_values)
        full.update({int(free[k]): v for k, v in xr.items()})
        full = {j: v for j, v in sorted(full.items()) if v != 0}
        new = record(full, how)
        if new:
            reduced_vertices[tuple(sorted(xr.items()))] = FaceVertex(xr, bound, [how])
        return new

    highs = _highs_for_face(reduced, _face_basis(model, basis, free))
    local = np.arange(len(free), dtype=np.int64)
    vanishing_local, probes = _probe_support(highs, reduced, local, reduced_vertices, record_reduced)
    timings["support"] = time.perf_counter() - t0
    vanishing = free[vanishing_local]
    active_local = np.setdiff1d(local, vanishing_local)
    active = free[active_local]
    face_fixed = np.union1d(fixed_cols, vanishing)
    t0 = time.perf_counter()
    dimension = 0
    if len(active):
        sub = sp.csc_array(model.matrix.matrix)[:, active]
        rows = np.unique(sub.indices)
        dimension = len(active) - exact_solve(sub[rows], [0] * len(rows)).rank
    timings["dimension"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    enumerated = None
    if math.comb(2 * len(active), dimension) <= enumeration_limit:
        enumerated = face_vertices_exact(model, active, fixed_values, limit=enumeration_limit)
    timings["enumerate"] = time.perf_counter() - t0
    n_lps = probes
    if enumerated is not None:
        for x in enumerated[0]:
            record(x, "enumeration")
        method = "complete"
    else:
        method = "sampled"
        t0 = time.perf_counter()
        n_lps += _run_directions(
            highs,
            reduced,
            active_local,
            record_reduced,
            reduced_vertices,
            directions,
            coordinate,
            seed,
            max_lps,
            progress,
            time_limit,
            rejected,
        )
        timings["directions"] = time.perf_counter() - t0
    timings["total"] = sum(timings.values())
    found = list(vertices.values())
    n_frac = sum(not v.integral for v in found)
    how = (
        f"complete enumeration ({len(active)} free columns, face dimension <= {dimension})"
        if method == "complete"
        else f"{n_lps} direction LPs (sampled; the face is too large to enumerate)"
    )
    message = (
        f"optimal face explored by {how}: {len(found)} distinct vertices, {n_frac} fractional; "
        f"starting vertex optimal exactly (c.x* = L(y) in rationals)"
    )
    if pivots:
        message += f" after {pivots} exact simplex pivot(s) past float ties broken the wrong way"
    if rejected:
        message += f"; {len(rejected)} LP answers rejected by the exact checks"
    return FaceResult(
        not rejected,
        message,
        method,
        bound,
        y,
        active,
        len(face_fixed),
        dimension,
        found,
        n_lps,
        model,
        cost,
        timings,
        rejected,
        np.array(sorted(fixed_values), dtype=np.int64),
    )


def _run_directions(
    highs, model, free, record, vertices, directions, coordinate, seed, max_lps, progress, time_limit, rejected
) -> int:
    """Minimize each direction over the face, warm-started; returns the number of LPs run.

    A coordinate direction is skipped when a vertex found already attains the
    bound it moves toward (its optimal value is then known).
    """
    planned = (2 * len(free) if coordinate else 0) + directions
    budget = planned if max_lps is None else min(planned, max_lps)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=budget, desc="face directions", unit="LP", leave=False)
    start = time.perf_counter()
    n_lps = 0
    previous = np.zeros(0, dtype=np.int32)
    try:
        for name, cols, weights in _directions(free, directions, coordinate, seed):
            if n_lps >= budget or (time_limit is not None and time.perf_counter() - start > time_limit):
                break
            if len(cols) == 1 and _attained(vertices, int(cols[0]), weights[0], model):
                planned -= 1
                budget = min(budget, planned)
                if bar is not None:
                    bar.total = budget
                    bar.refresh()
                continue
            if previous.size:
                highs.changeColsCost(previous.size, previous, np.zeros(previous.size))
            idx = cols.astype(np.int32)
            highs.changeColsCost(idx.size, idx, weights.astype(np.float64))
            previous = idx
            highs.run()
            n_lps += 1
            if bar is not None:
                bar.update(1)
            if highs.getModelStatus().name != "kOptimal":
                rejected.append(f"{name}: HiGHS status {highs.modelStatusToString(highs.getModelStatus())}")
                continue
            _record_solution(highs, model, record, rejected, name)
    finally:
        if bar is not None:
            bar.close()
    return n_lps
