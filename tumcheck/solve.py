"""The integer program (8), its LP relaxation (9)/(10) and the minimal-surface LP, solved with HiGHS.

Models (all of the form ``min c.x  s.t.  A x = rhs,  lower <= x <= upper``):

* **eq. (8)/(9)** -- ``formulation="D"``: ``A`` is the flag incidence matrix
  D of Section 4.1 (:func:`tumcheck.matrices.constraint_matrix_d`), ``rhs`` is
  r' (:func:`tumcheck.boundary.rhs_d`), the conormal triangles J are fixed to 1
  by their bounds (eq. 10 with the augmented rows written as bounds), and
  ``c`` is the energy of :func:`tumcheck.energy.objective`.  With integrality
  this is the ILP (8), without it the relaxation (9).
* **Section 2.2** -- ``formulation="B"``: ``A`` is the edge incidence matrix
  B (:func:`tumcheck.matrices.constraint_matrix_b`), ``rhs`` is r of eq. (1)
  (:func:`tumcheck.boundary.rhs_b`), J fixed as in eq. (2) (``fix_conormal``),
  ``c`` the triangle areas: the minimal-surface LP of Sullivan and Grady.

The relaxation is solved by HiGHS's dual simplex (or interior point with
crossover), so the answer is a basic solution, i.e. a vertex of
``P = {A x = rhs, lower <= x <= upper}``; the ILP by HiGHS's branch and cut.
Every answer is then checked in exact arithmetic (:func:`check_integrality`):

* entries within ``tol`` of a bound are rounded to it, the others form the
  fractional support ``F``;
* the columns ``A[:, F]`` must be linearly independent -- decided exactly
  (rational elimination on the rows they touch), which is what makes the point
  a vertex of ``P``;
* the entries on ``F`` are recomputed exactly, as rationals, from
  ``A[:, F] x_F = rhs - A x_rounded``, and the whole exact point is checked to
  satisfy ``A x = rhs`` and the bounds.

"integral" is reported only when ``F`` is empty after that check, i.e. when
the rounded point satisfies ``A x = rhs`` exactly, in integers.

Example: the unit square spanned by two triangles in the plane; the conormal
triangles J are the two halves themselves, so the LP is forced and flat.

>>> import numpy as np
>>> from tumcheck.lattice import TriangleSpace
>>> from tumcheck.matrices import constraint_matrix_d
>>> space = TriangleSpace((1, 1, 0), max_edge_sq=2)
>>> D = constraint_matrix_d(space)
>>> p = [space.point_id(c) for c in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]]
>>> J = [space.oriented_id((p[0], p[1], p[2])), space.oriented_id((p[0], p[2], p[3]))]
>>> rhs = np.zeros(D.shape[0], dtype=np.int64)
>>> for T, (u, v) in [(J[0], (p[0], p[1])), (J[0], (p[1], p[2])), (J[1], (p[2], p[3])), (J[1], (p[3], p[0]))]:
...     rhs[3 * T + list(space.triangle_edges[T // 2]).index(space.edge_id(u, v))] = 1
>>> cost = np.ones(D.shape[1])
>>> model = model_from_matrix(D, rhs, cost, fixed=J)
>>> result = solve_lp(model)
>>> result.status, result.objective, result.integrality.integral, result.integrality.vertex_proved
('optimal', 3.0, True, True)
>>> [space.describe_oriented(t) for t in result.triangles]
['T3[(0,0,0)->(1,1,0)->(0,1,0)]', 'T4[(0,0,0)->(1,0,0)->(1,1,0)]']
"""

from __future__ import annotations

import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from fractions import Fraction
from functools import cached_property
from typing import Any, Literal

import numpy as np
import scipy.sparse as sp

from tumcheck.errors import InputError
from tumcheck.lattice import Quadrangles, TriangleSpace
from tumcheck.matrices import LabelledMatrix, constraint_matrix_b, constraint_matrix_d
from tumcheck.rational import refined_solve

__all__ = [
    "Model",
    "SolveResult",
    "IntegralityReport",
    "GapReport",
    "MemoryEstimate",
    "ExactSolution",
    "build_model",
    "model_from_matrix",
    "solve_lp",
    "solve_ilp",
    "solve",
    "integrality_gap",
    "check_integrality",
    "exact_solve",
    "exact_duals",
    "set_basis",
    "estimate_check_memory",
    "estimate_memory",
    "check_memory",
    "available_memory_gb",
    "show_solver_log",
]

Status = Literal["optimal", "infeasible", "time_limit", "iteration_limit", "unbounded", "error"]
DEFAULT_TOLERANCE = 1e-6

# Basis status codes, as in HiGHS's HighsBasisStatus.
BASIS_LOWER, BASIS_BASIC, BASIS_UPPER, BASIS_ZERO, BASIS_NONBASIC = 0, 1, 2, 3, 4


# ====================================================================== model
@dataclass
class Model:
    """``min cost.x  s.t.  matrix x = rhs,  lower <= x <= upper`` (see the module docstring).

    ``fixed`` are the columns with ``lower = upper = 1`` (the conormal
    triangles J).  ``formulation`` is ``"D"`` (eqs. 8-10) or ``"B"``
    (Section 2.2); ``energy`` names the objective.  Column ``j`` of a D model
    is the oriented triangle ``j`` for ``j < space.n_oriented`` and the
    quadrangle ``j - space.n_oriented`` of ``matrix.quadrangles`` after that.
    """

    matrix: LabelledMatrix
    rhs: np.ndarray
    cost: np.ndarray
    fixed: np.ndarray
    formulation: str = "D"
    energy: str = "custom"
    boundary: Any = None
    timings: dict[str, float] = field(default_factory=dict)
    name: str = ""

    @property
    def space(self) -> TriangleSpace:
        return self.matrix.space

    @property
    def quadrangles(self) -> Quadrangles | None:
        return self.matrix.quadrangles

    @property
    def n_rows(self) -> int:
        return int(self.matrix.shape[0])

    @property
    def n_cols(self) -> int:
        return int(self.matrix.shape[1])

    @property
    def n_triangle_columns(self) -> int:
        return self.space.n_oriented

    @cached_property
    def max_column_weight(self) -> int:
        """The largest ``sum_i |a_ij|`` over the columns: it bounds ``|A^T k|`` by ``max |k|`` times it."""
        return int(abs(self.matrix.matrix).sum(axis=0).max(initial=1))

    @property
    def lower(self) -> np.ndarray:
        lower = np.zeros(self.n_cols)
        lower[self.fixed] = 1.0
        return lower

    @property
    def upper(self) -> np.ndarray:
        return np.ones(self.n_cols)

    def col_label(self, col: int) -> str:
        return self.matrix.col_label(int(col))

    def row_label(self, row: int) -> str:
        return self.matrix.row_label(int(row))

    def with_cost(self, cost: np.ndarray, energy: str | None = None) -> Model:
        """The same model with another objective (length ``n_cols``)."""
        cost = np.asarray(cost, dtype=np.float64)
        if cost.shape != (self.n_cols,):
            raise InputError(f"cost vector has shape {cost.shape}, the model has {self.n_cols} columns")
        return replace(self, cost=cost, energy=energy or self.energy)

    def __str__(self) -> str:
        return (
            f"{self.formulation}-model of {self.space} ({self.name or 'no boundary name'}, energy {self.energy}): "
            f"{self.n_rows} rows x {self.n_cols} columns, nnz {self.matrix.matrix.nnz}, {len(self.fixed)} fixed"
        )


def model_from_matrix(
    matrix: LabelledMatrix,
    rhs: np.ndarray | Sequence[int],
    cost: np.ndarray | Sequence[float],
    fixed: np.ndarray | Sequence[int] = (),
    *,
    energy: str = "custom",
    boundary: Any = None,
    name: str = "",
) -> Model:
    """A :class:`Model` from a D or B :class:`~tumcheck.matrices.LabelledMatrix`, a right-hand side and costs.

    ``rhs`` must be integer (r or r'), ``fixed`` the columns fixed to 1 (J).
    Raises :class:`~tumcheck.errors.InputError` naming the first problem.

    >>> from tumcheck.lattice import TriangleSpace
    >>> from tumcheck.matrices import constraint_matrix_b
    >>> B = constraint_matrix_b(TriangleSpace((1, 1, 0), 2))
    >>> model_from_matrix(B, [0] * 5, [1.0] * 8)
    Traceback (most recent call last):
    ...
    tumcheck.errors.InputError: right-hand side has length 5, the matrix has 6 rows
    """
    n_rows, n_cols = matrix.shape
    rhs_array = np.asarray(rhs)
    if rhs_array.shape != (n_rows,):
        raise InputError(f"right-hand side has length {rhs_array.size}, the matrix has {n_rows} rows")
    if rhs_array.size and not np.all(rhs_array == np.round(rhs_array)):
        bad = int(np.flatnonzero(rhs_array != np.round(rhs_array))[0])
        raise InputError(f"right-hand side entry {bad} = {rhs_array[bad]} is not an integer")
    cost_array = np.asarray(cost, dtype=np.float64)
    if cost_array.shape != (n_cols,):
        raise InputError(f"cost vector has length {cost_array.size}, the matrix has {n_cols} columns")
    if not np.all(np.isfinite(cost_array)):
        bad = int(np.flatnonzero(~np.isfinite(cost_array))[0])
        raise InputError(f"cost of column {bad} ({matrix.col_label(bad)}) is {cost_array[bad]!r}")
    fixed_array = np.unique(np.asarray(fixed, dtype=np.int64))
    if fixed_array.size and (fixed_array[0] < 0 or fixed_array[-1] >= n_cols):
        raise InputError(
            f"fixed column {int(fixed_array[-1] if fixed_array[-1] >= n_cols else fixed_array[0])} is out of range"
        )
    kind = "D" if matrix.kind == "D" else "B"
    return Model(matrix, rhs_array.astype(np.int64), cost_array, fixed_array, kind, energy, boundary, name=name)


@dataclass(frozen=True)
class MemoryEstimate:
    """Expected peak memory of building and solving a model, from cheap counts (``k_e``)."""

    n_rows: int
    n_cols: int
    nnz: int
    bytes: int

    @property
    def gigabytes(self) -> float:
        return self.bytes / 1e9

    def __str__(self) -> str:
        return f"{self.n_rows} rows x {self.n_cols} columns, nnz {self.nnz}: about {self.gigabytes:.2f} GB"


# Fitted to the peak RSS of build + HiGHS dual simplex (bench/bench_solve.py --ladder): 1.03 GB at
# 1.8 M columns, 3.39 GB at 5.3 M, 5.17 GB at 9.9 M, 8.90 GB at 14.2 M, 12.06 GB at 19.3 M; the
# estimate is 4-30 % above these.
_BYTES_BASE = 150e6
_BYTES_PER_COLUMN = 600.0
_BYTES_PER_ROW = 1000.0
_MIP_FACTOR = 3.0


def estimate_memory(space: TriangleSpace, formulation: str = "D", *, ilp: bool = False) -> MemoryEstimate:
    """Estimate the peak memory of :func:`build_model` plus a solve, before building anything.

    The quadrangle count is ``sum_e k_e**2`` (``k_e`` triangles on edge ``e``),
    an upper bound when flat folds are dropped.  Every count comes from
    :meth:`~tumcheck.lattice.TriangleSpace.dictionary_counts` (templates
    times placements), so nothing is enumerated or allocated: a space far too
    large to build is estimated at once.

    >>> from tumcheck.lattice import TriangleSpace
    >>> est = estimate_memory(TriangleSpace((1, 1, 1), 2))
    >>> est.n_rows, est.n_cols, est.nnz
    (192, 448, 960)
    """
    counts = space.dictionary_counts()
    n_or = counts.n_oriented
    if formulation == "B":
        n_rows, n_cols, nnz = counts.n_edges_bound, n_or, 3 * n_or
    elif formulation == "D":
        n_quads = counts.sum_k_sq
        n_rows, n_cols, nnz = 3 * n_or, n_or + n_quads, 3 * n_or + 2 * n_quads
    else:
        raise InputError(f"unknown formulation {formulation!r}: expected 'D' or 'B'")
    size = _BYTES_BASE + _BYTES_PER_COLUMN * n_cols + _BYTES_PER_ROW * n_rows
    if ilp:
        size = _BYTES_BASE + _MIP_FACTOR * (size - _BYTES_BASE)
    return MemoryEstimate(n_rows, n_cols, nnz, int(size))


# Fitted to the peak RSS of `tumcheck verify` on optimality certificates of full models: 0.57 GB at
# 3.26 M columns, 1.03 GB at 6.70 M, 1.39 GB at 9.87 M, 3.98 GB at 28.8 M, 4.55 GB at 33.1 M (0.15 GB +
# 129 B per column, within 4 %); about 16 % added.
_CHECK_BYTES_PER_COLUMN = 150.0
_CHECK_BYTES_PER_ROW = 200.0


def estimate_check_memory(space: TriangleSpace, formulation: str = "D") -> MemoryEstimate:
    """Estimate the peak memory of building the model and checking a certificate on it, with no solver.

    What ``tumcheck verify`` needs to re-check an optimality certificate of a
    full model: the build and exact integer arithmetic on ``A x`` and
    ``A^T y``, without HiGHS's copy of the model and its factors
    (:func:`estimate_memory`).

    >>> from tumcheck.lattice import TriangleSpace
    >>> space = TriangleSpace((10, 10, 5), 9)
    >>> round(estimate_check_memory(space).gigabytes, 2), round(estimate_memory(space).gigabytes, 2)
    (10.14, 40.62)
    """
    full = estimate_memory(space, formulation)
    size = _BYTES_BASE + _CHECK_BYTES_PER_COLUMN * full.n_cols + _CHECK_BYTES_PER_ROW * full.n_rows
    return MemoryEstimate(full.n_rows, full.n_cols, full.nnz, int(size))


def available_memory_gb() -> float | None:
    """The memory the system can give a new process now (``MemAvailable`` of ``/proc/meminfo``), in GB.

    ``None`` where it cannot be read (no ``/proc``): then no default limit applies.
    """
    try:
        with open("/proc/meminfo") as stream:
            for line in stream:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024 / 1e9
    except (OSError, ValueError, IndexError):
        return None
    return None


def check_memory(estimate: MemoryEstimate, max_memory: float | None) -> None:
    """Refuse (``InputError`` with the estimate) when ``estimate`` exceeds ``max_memory`` gigabytes.

    >>> from tumcheck.lattice import TriangleSpace
    >>> check_memory(estimate_memory(TriangleSpace((200, 200, 200), 9)), 16.0)
    Traceback (most recent call last):
    ...
    tumcheck.errors.InputError: refusing to build: estimated ... about 956204.74 GB, above the limit of 16 GB ...
    """
    if max_memory is not None and estimate.gigabytes > max_memory:
        raise InputError(
            f"refusing to build: estimated {estimate}, above the limit of {max_memory:.3g} GB "
            "(--max-memory GB raises it; --max-memory inf removes it)"
        )


class _Stages:
    """Time named stages; with ``progress``, show them on a tqdm bar."""

    def __init__(self, names: Sequence[str], progress: bool, desc: str) -> None:
        self.timings: dict[str, float] = {}
        self._bar = None
        if progress:
            from tqdm import tqdm

            self._bar = tqdm(total=len(names), desc=desc, unit="stage", leave=True)

    def run(self, name: str, function, *args, **kwargs):
        if self._bar is not None:
            self._bar.set_postfix_str(name)
        start = time.perf_counter()
        value = function(*args, **kwargs)
        self.timings[name] = time.perf_counter() - start
        if self._bar is not None:
            self._bar.update(1)
        return value

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def build_model(
    space: TriangleSpace,
    boundary,
    energy: str = "willmore",
    formulation: Literal["D", "B"] = "D",
    drop_flat_folds: bool = False,
    *,
    area_weight: float | None = None,
    fix_conormal: bool = True,
    max_memory: float | None = None,
    progress: bool = False,
) -> Model:
    """Build eq. (8)-(10) (``"D"``) or the Section 2.2 LP (``"B"``) for ``boundary`` in ``space``.

    ``energy`` is passed to :func:`tumcheck.energy.objective` for D; the B
    formulation has only triangle columns and takes ``energy="area"``.
    ``fix_conormal`` (B only) fixes the conormal triangles J as in eq. (2);
    without it B x = r is eq. (1) alone.  With ``max_memory`` (GB) the build
    is refused early, with the estimate, when :func:`estimate_memory` exceeds it.

    >>> from tumcheck.boundary import rectangle
    >>> space = TriangleSpace((2, 2, 1), 2)
    >>> model = build_model(space, rectangle(space, 2, 2, conormal="up"))
    >>> model.n_rows, model.n_cols, model.fixed.size
    (672, 1840, 8)
    >>> build_model(space, rectangle(space, 2, 2), max_memory=0.01)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    tumcheck.errors.InputError: refusing to build: estimated 672 rows x 1840 columns, ... above the limit of 0.01 GB ...
    """
    from tumcheck.boundary import rhs_b, rhs_d
    from tumcheck.energy import area_weights, objective

    if formulation not in ("D", "B"):
        raise InputError(f"unknown formulation {formulation!r}: expected 'D' or 'B'")
    if formulation == "B" and energy != "area":
        raise InputError(f"the B formulation (Section 2.2) has no quadrangles and takes energy 'area', not {energy!r}")
    if boundary.space != space:
        raise InputError(f"boundary {boundary.name!r} belongs to {boundary.space}, not to {space}")
    estimate = estimate_memory(space, formulation)
    check_memory(estimate, max_memory)
    names = ["matrix", "right-hand side", "weights"]
    # The bar names the size; the memory estimate is the caller's (a method solves more or less than this model).
    size = f"{estimate.n_rows} rows x {estimate.n_cols} columns, nnz {estimate.nnz}"
    stages = _Stages(names, progress, desc=f"build {formulation} ({size})")
    try:
        if formulation == "D":
            matrix = stages.run("matrix", constraint_matrix_d, space, drop_flat_folds=drop_flat_folds)
            rhs = stages.run("right-hand side", rhs_d, boundary)
            kwargs = {} if area_weight is None else {"area_weight": area_weight}
            cost = stages.run("weights", objective, space, matrix.quadrangles, energy=energy, **kwargs)
            fixed = boundary.fixed_triangles
        else:
            matrix = stages.run("matrix", constraint_matrix_b, space)
            rhs = stages.run("right-hand side", rhs_b, boundary)
            cost = stages.run("weights", area_weights, space)
            fixed = boundary.fixed_triangles if fix_conormal else np.zeros(0, dtype=np.int64)
    finally:
        stages.close()
    model = model_from_matrix(matrix, rhs, cost, fixed, energy=energy, boundary=boundary, name=boundary.name)
    model.timings.update({f"build {k}": v for k, v in stages.timings.items()})
    model.timings["build"] = sum(stages.timings.values())
    return model


# ============================================================ exact algebra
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


# ========================================================= integrality check
@dataclass
class IntegralityReport:
    """The exact check of an LP/ILP answer (see the module docstring).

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

    See the module docstring for the three checks.  ``max_exact`` bounds the
    size of the fractional support handled by the exact elimination.

    >>> from tumcheck.boundary import rectangle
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


# ============================================================== HiGHS solve
@dataclass
class SolveResult:
    """The answer of an LP or ILP solve, in the manner of ``scipy.optimize.OptimizeResult``.

    ``status`` is ``"optimal"``, ``"infeasible"``, ``"time_limit"``,
    ``"iteration_limit"`` (column generation's ``max_rounds``), ``"unbounded"`` or
    ``"error"`` (failures are reported here, not raised); ``x`` is in the model's
    column order; ``triangles`` are the oriented triangle ids with ``x > tol``,
    ``quadrangles`` the indices into the model's quadrangles with ``x > tol``; ``integrality`` is the exact check;
    ``timings`` in seconds; ``mip`` holds gap, dual bound and node count of an
    ILP solve; ``basis`` (on request) the HiGHS basis status codes; ``dual``
    the LP relaxation's row duals ``y`` (reduced costs ``c - A^T y``; on an ILP
    result, those of its LP relaxation), which bound every point of the
    relaxation from below (:mod:`tumcheck.optimality`).
    """

    status: Status
    message: str
    objective: float | None
    x: np.ndarray | None
    triangles: np.ndarray
    quadrangles: np.ndarray
    integrality: IntegralityReport | None
    timings: dict[str, float]
    method: str
    model: Model
    iterations: int = 0
    mip: dict[str, float] | None = None
    basis: tuple[np.ndarray, np.ndarray] | None = None
    infeasibility: str | None = None
    gap: GapReport | None = None
    dual: np.ndarray | None = None

    @property
    def success(self) -> bool:
        return self.status == "optimal"

    def summary(self, max_entries: int = 40) -> str:
        """Readable report: status, objective, sizes, times, integrality with exact fractions and labels."""
        model = self.model
        lines = [str(model), f"status: {self.status} ({self.method}): {self.message}"]
        if self.objective is not None:
            lines.append(f"objective: {self.objective:.10g}")
        lines.append("times: " + ", ".join(f"{k} {v:.3f} s" for k, v in self.timings.items()))
        if self.mip:
            lines.append("ILP: " + ", ".join(f"{k} {v:g}" for k, v in self.mip.items()))
        if self.x is not None:
            lines.append(
                f"solution: {len(self.triangles)} triangles and {len(self.quadrangles)} quadrangles with x > 0"
            )
        report = self.integrality
        if report is not None:
            lines.append(report.message)
            for col, value, label in report.fractional[:max_entries]:
                exact = report.exact_values.get(col)
                lines.append(f"  x[{col}] = {exact if exact is not None else '?'} (~{value:.6f})  {label}")
            if len(report.fractional) > max_entries:
                lines.append(f"  ... {len(report.fractional) - max_entries} more")
        if self.gap is not None:
            lines.append(str(self.gap))
        return "\n".join(lines)


_HIGHS_BANNER_SILENCED = False
_SOLVER_LOG = False


def show_solver_log(show: bool = True) -> None:
    """Show HiGHS's own log for every solve of this process (the CLI's ``--verbose``); off by default."""
    global _SOLVER_LOG
    _SOLVER_LOG = bool(show)


def new_highs(output: bool = False, time_limit: float | None = None):
    """A ``highspy.Highs`` with ``output_flag = output`` (or :func:`show_solver_log`) and an optional time limit.

    HiGHS writes its version banner on stdout (from C, whatever ``output_flag``
    says) when the first instance of a process is created; that one is created
    with file descriptor 1 pointed at the null device, so that the CLI's output
    and piped results stay clean (whatever another thread writes to stdout in
    that millisecond is lost too).  Later instances print nothing.
    """
    global _HIGHS_BANNER_SILENCED
    import highspy

    if _HIGHS_BANNER_SILENCED:
        highs = highspy.Highs()
    else:
        highs = _silently(highspy.Highs)
        _HIGHS_BANNER_SILENCED = True
    highs.setOptionValue("output_flag", bool(output or _SOLVER_LOG))
    if time_limit is not None:
        highs.setOptionValue("time_limit", float(max(time_limit, 0.0)))
    return highs


def run_interruptibly(highs, label: str | None = None) -> int | None:
    """``highs.run()``, stopped by Ctrl-C: HiGHS is cancelled at its next check and ``KeyboardInterrupt`` raised.

    A plain ``run()`` holds the main thread inside C until HiGHS returns, so a
    SIGINT would wait for the whole solve.  Here HiGHS runs in a thread of
    highspy's with its user-interrupt callback on, while the main thread waits
    in short steps and so receives the interrupt at once.  With a ``label``
    a spinner on stderr says what runs, for how long, and how many simplex
    iterations HiGHS has reported (its interrupt callback, every 100
    iterations): a solve has no known total.  It returns that last count
    (``None`` without a label).
    """
    spinner = None
    seen = {"iterations": 0}
    if label is not None:
        from tqdm import tqdm

        spinner = tqdm(total=None, desc=label, bar_format="{desc}: running, {elapsed} elapsed{postfix}", leave=False)

        def note(event) -> None:
            seen["iterations"] = int(event.data_out.simplex_iteration_count)

        highs.cbSimplexInterrupt += note
    highs.HandleUserInterrupt = True
    highs.startSolve()
    try:
        steps = 0
        while not highs.wait(0.1)[0]:
            steps += 1
            if spinner is not None and steps % 10 == 0:
                if seen["iterations"]:
                    spinner.set_postfix_str(f"{seen['iterations']:,} simplex iterations", refresh=False)
                spinner.refresh()
    except KeyboardInterrupt:
        highs.cancelSolve()
        while True:
            try:
                if highs.wait(0.1)[0]:
                    break
            except KeyboardInterrupt:  # a second Ctrl-C while HiGHS winds down: keep waiting, it is near
                continue
        raise
    finally:
        highs.HandleUserInterrupt = False
        if spinner is not None:
            highs.cbSimplexInterrupt -= note
            spinner.close()
    return seen["iterations"] if label is not None else None


def _silently(make):
    """``make()`` with the process's stdout (fd 1, C buffers flushed) sent to the null device."""
    import ctypes
    import os

    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:  # no fd 1 at all: nothing to protect
        return make()
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        try:
            return make()
        finally:
            ctypes.CDLL(None).fflush(None)
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def load_model(highs, model: Model) -> None:
    """Pass the CSC matrix, bounds and costs to HiGHS as numpy arrays (no per-column Python work)."""
    A = model.matrix.matrix
    rhs = model.rhs.astype(np.float64)
    empty_i, empty_f = np.zeros(0, dtype=np.int32), np.zeros(0, dtype=np.float64)
    highs.addRows(model.n_rows, rhs, rhs, 0, empty_i, empty_i, empty_f)
    highs.addCols(
        model.n_cols,
        model.cost,
        model.lower,
        model.upper,
        int(A.nnz),
        A.indptr[:-1].astype(np.int32),
        A.indices.astype(np.int32),
        A.data.astype(np.float64),
    )


_STATUS_NAMES = {
    "kOptimal": "optimal",
    "kInfeasible": "infeasible",
    # Every variable is boxed, so "unbounded or infeasible" can only be infeasible.
    "kUnboundedOrInfeasible": "infeasible",
    "kUnbounded": "unbounded",
    "kTimeLimit": "time_limit",
}


def _status(highs) -> tuple[Status, str]:
    model_status = highs.getModelStatus()
    name = model_status.name
    return _STATUS_NAMES.get(name, "error"), highs.modelStatusToString(model_status)


def _basis_arrays(highs) -> tuple[np.ndarray, np.ndarray]:
    basis = highs.getBasis()
    col = np.fromiter((int(s) for s in basis.col_status), dtype=np.int8, count=len(basis.col_status))
    row = np.fromiter((int(s) for s in basis.row_status), dtype=np.int8, count=len(basis.row_status))
    return col, row


def _farkas_check(model: Model, ray: np.ndarray) -> bool:
    """Whether a (rounded, scaled) dual ray proves ``{A x = rhs, lower <= x <= upper}`` empty, exactly.

    Farkas: for integer ``y``, ``max over the box of y.A x < y.rhs`` certifies
    infeasibility; it is checked in integers for ``y`` and ``-y``.
    """
    scale = np.max(np.abs(ray)) if ray.size else 0.0
    if not scale > 0:
        return False
    A = model.matrix.matrix.astype(np.int64)
    lower = model.lower.astype(np.int64)
    upper = model.upper.astype(np.int64)
    for denominator in (1, 2, 3, 4, 6, 12, 60, 840, 10**6):
        y = np.round(ray / scale * denominator).astype(np.int64)
        for candidate in (y, -y):
            g = A.T @ candidate
            box_max = int(np.where(g > 0, g * upper, g * lower).sum())
            if box_max < int(candidate @ model.rhs):
                return True
    return False


def _result(model, highs, status, message, method, timings, tol, keep_basis, integer) -> SolveResult:
    empty = np.zeros(0, dtype=np.int64)
    info = highs.getInfo()
    iterations = int(info.simplex_iteration_count) + int(max(info.ipm_iteration_count, 0))
    mip = None
    if integer:
        mip = {
            "gap": float(info.mip_gap),
            "dual_bound": float(info.mip_dual_bound),
            "nodes": int(info.mip_node_count),
        }
    has_solution = int(info.primal_solution_status) == 2  # kSolutionStatusFeasible
    x = objective = report = None
    triangles = quadrangles = empty
    if has_solution and status in ("optimal", "time_limit"):
        start = time.perf_counter()
        x = np.asarray(highs.getSolution().col_value, dtype=np.float64)
        objective = float(info.objective_function_value)
        report = check_integrality(model, x, tol=tol)
        timings["check"] = time.perf_counter() - start
        selected = x > tol
        n_tri = model.n_triangle_columns
        triangles = np.flatnonzero(selected[:n_tri])
        quadrangles = np.flatnonzero(selected[n_tri:]) if model.formulation == "D" else empty
    basis = _basis_arrays(highs) if keep_basis and status == "optimal" and not integer else None
    result = SolveResult(
        status, message, objective, x, triangles, quadrangles, report, timings, method, model, iterations, mip, basis
    )
    # Any row vector bounds the LP from below (tumcheck.optimality); at a time limit the dual simplex's duals
    # are the best proven bound so far.
    if status in ("optimal", "time_limit") and not integer and int(info.dual_solution_status) >= 1:
        dual = np.asarray(highs.getSolution().row_dual, dtype=np.float64)
        result.dual = dual if dual.shape == (model.n_rows,) and np.all(np.isfinite(dual)) else None
    if status == "infeasible":
        result.infeasibility = _explain_infeasible(model, highs, integer)
        result.message = result.infeasibility
    return result


def _explain_infeasible(model: Model, highs, integer: bool) -> str:
    what = "ILP (8)" if integer else "LP relaxation"
    reason = (
        f"no surface in the dictionary spans boundary {model.name or '(unnamed)'} with the prescribed conormal "
        f"triangles: the {what} is infeasible"
    )
    if integer:
        return reason + " (reported by HiGHS's MIP solver)"
    try:
        _, has_ray, ray = highs.getDualRay()
    except Exception:  # older highspy without the numpy overload
        has_ray, ray = False, np.zeros(0)
    if has_ray and _farkas_check(model, np.asarray(ray, dtype=np.float64)):
        return reason + ", so the ILP is too (Farkas certificate from HiGHS's dual ray verified exactly)"
    return reason + ", so the ILP is too (reported by HiGHS; no exact Farkas certificate)"


def solve_lp(
    model: Model,
    *,
    method: Literal["simplex", "ipm"] = "simplex",
    time_limit: float | None = None,
    progress: bool = False,
    verbose: bool = False,
    presolve: bool = False,
    keep_basis: bool = False,
    tol: float = DEFAULT_TOLERANCE,
    start_basis: tuple[np.ndarray, np.ndarray] | None = None,
) -> SolveResult:
    """Solve the LP relaxation (9)/(10) (or the B LP) with HiGHS; the answer is a vertex.

    ``method="simplex"`` is HiGHS's dual simplex; ``"ipm"`` is its interior
    point method followed by crossover, so that it too ends at a basic
    solution.  ``presolve`` is off by default: on these matrices HiGHS's
    presolve spends longer searching for dependent rows than the simplex
    spends solving.  ``keep_basis`` stores the basis status codes (needed by
    :func:`exact_duals`).  ``verbose`` shows HiGHS's own log (off by default,
    so that the caller's output stays its own).  ``start_basis`` (column and
    row status codes) warm-starts the simplex.  ``progress`` shows a spinner
    while HiGHS runs.  The answer is checked by :func:`check_integrality`.
    """
    if method not in ("simplex", "ipm"):
        raise InputError(f"unknown LP method {method!r}: expected 'simplex' or 'ipm'")
    timings: dict[str, float] = {}
    highs = new_highs(verbose, time_limit)
    start = time.perf_counter()
    load_model(highs, model)
    timings["pass"] = time.perf_counter() - start
    highs.setOptionValue("presolve", "on" if presolve else "off")
    if method == "simplex":
        highs.setOptionValue("solver", "simplex")
        highs.setOptionValue("simplex_strategy", 1)  # dual simplex
        name = "HiGHS dual simplex"
    else:
        highs.setOptionValue("solver", "ipm")
        highs.setOptionValue("run_crossover", "on")
        name = "HiGHS interior point + crossover"
    if start_basis is not None:
        set_basis(highs, start_basis)
    start = time.perf_counter()
    run_interruptibly(highs, f"{name}, {model.n_cols:,} columns" if progress else None)
    timings["solve"] = time.perf_counter() - start
    status, message = _status(highs)
    if status == "time_limit":
        message = f"time limit of {time_limit:g} s reached after {timings['solve']:.2f} s"
    result = _result(model, highs, status, message, name, timings, tol, keep_basis, integer=False)
    if status == "time_limit":
        # An interrupted simplex point is not optimal; keep it only for inspection.
        result.objective = None
    return result


def solve_ilp(
    model: Model,
    *,
    time_limit: float | None = None,
    mip_gap: float = 0.0,
    progress: bool = False,
    verbose: bool = False,
    tol: float = DEFAULT_TOLERANCE,
) -> SolveResult:
    """Solve the ILP (8) with HiGHS's branch and cut; ``mip_gap=0`` asks for proven optimality.

    ``result.mip`` holds the final relative gap, the dual bound and the node count.

    >>> from tumcheck.boundary import rectangle
    >>> space = TriangleSpace((2, 2, 1), 2)
    >>> result = solve_ilp(build_model(space, rectangle(space, 2, 2, conormal="up")))
    >>> result.status, result.objective, result.integrality.integral, result.mip["gap"]
    ('optimal', 18.0, True, 0.0)
    """
    import highspy

    timings: dict[str, float] = {}
    highs = new_highs(verbose, time_limit)
    start = time.perf_counter()
    load_model(highs, model)
    highs.changeColsIntegrality(
        model.n_cols,
        np.arange(model.n_cols, dtype=np.int32),
        np.full(model.n_cols, int(highspy.HighsVarType.kInteger), dtype=np.uint8),
    )
    timings["pass"] = time.perf_counter() - start
    highs.setOptionValue("mip_rel_gap", float(mip_gap))
    highs.setOptionValue("mip_abs_gap", 0.0 if mip_gap == 0 else 1e-6)
    start = time.perf_counter()
    run_interruptibly(highs, f"HiGHS branch and cut, {model.n_cols:,} columns" if progress else None)
    timings["solve"] = time.perf_counter() - start
    status, message = _status(highs)
    result = _result(model, highs, status, message, "HiGHS branch and cut", timings, tol, False, integer=True)
    if status == "time_limit":
        incumbent = "no integer solution found" if result.x is None else f"incumbent {result.objective:.10g}"
        result.message = (
            f"time limit of {time_limit:g} s reached after {timings['solve']:.2f} s: {incumbent}, "
            f"gap {result.mip['gap']:.3g}, dual bound {result.mip['dual_bound']:.10g}"
        )
    elif status == "optimal":
        result.message = f"optimal within relative gap {mip_gap:g} ({result.mip['nodes']} nodes)"
    return result


# ========================================================= integrality gap
@dataclass
class GapReport:
    """LP relaxation value against the ILP optimum: the integrality gap of one instance."""

    lp_objective: float | None
    ilp_objective: float | None
    lp_status: str
    ilp_status: str
    lp_time: float
    ilp_time: float
    lp_fractional: int
    ilp_nodes: int | None
    proven: bool

    @property
    def absolute(self) -> float | None:
        if self.lp_objective is None or self.ilp_objective is None:
            return None
        return self.ilp_objective - self.lp_objective

    @property
    def relative(self) -> float | None:
        if self.absolute is None:
            return None
        return self.absolute / max(abs(self.ilp_objective), 1e-12)

    def as_dict(self) -> dict[str, Any]:
        return {
            "lp_objective": self.lp_objective,
            "ilp_objective": self.ilp_objective,
            "gap": self.absolute,
            "relative_gap": self.relative,
            "lp_status": self.lp_status,
            "ilp_status": self.ilp_status,
            "lp_time": self.lp_time,
            "ilp_time": self.ilp_time,
            "lp_fractional": self.lp_fractional,
            "ilp_nodes": self.ilp_nodes,
            "ilp_proven_optimal": self.proven,
        }

    def __str__(self) -> str:
        lp = "n/a" if self.lp_objective is None else f"{self.lp_objective:.10g}"
        ilp = "n/a" if self.ilp_objective is None else f"{self.ilp_objective:.10g}"
        gap = "n/a" if self.absolute is None else f"{self.absolute:.6g} (relative {self.relative:.3g})"
        proof = "proven optimal" if self.proven else f"ILP {self.ilp_status}, not proven"
        return (
            f"integrality gap: LP {lp} ({self.lp_time:.2f} s, {self.lp_fractional} fractional entries), "
            f"ILP {ilp} ({self.ilp_time:.2f} s, {self.ilp_nodes} nodes, {proof}): gap {gap}"
        )


def integrality_gap(
    model: Model,
    lp: SolveResult | None = None,
    *,
    time_limit: float | None = None,
    progress: bool = False,
    verbose: bool = False,
) -> tuple[GapReport, SolveResult]:
    """Solve the ILP to proven optimality (``mip_gap=0``) and compare it with the LP relaxation.

    Returns the :class:`GapReport` and the ILP :class:`SolveResult`.

    >>> from tumcheck.boundary import rectangle
    >>> space = TriangleSpace((2, 2, 1), 2)
    >>> report, ilp = integrality_gap(build_model(space, rectangle(space, 2, 2, conormal="up")))
    >>> report.lp_objective, report.ilp_objective, report.absolute, report.proven
    (18.0, 18.0, 0.0, True)
    """
    if lp is None:
        lp = solve_lp(model, progress=progress, verbose=verbose)
    ilp = solve_ilp(model, time_limit=time_limit, mip_gap=0.0, progress=progress, verbose=verbose)
    fractional = len(lp.integrality.fractional) if lp.integrality else 0
    report = GapReport(
        lp.objective,
        ilp.objective,
        lp.status,
        ilp.status,
        sum(v for k, v in lp.timings.items() if k in ("pass", "solve")),
        sum(v for k, v in ilp.timings.items() if k in ("pass", "solve")),
        fractional,
        ilp.mip["nodes"] if ilp.mip else None,
        ilp.status == "optimal" and bool(ilp.integrality and ilp.integrality.integral),
    )
    return report, ilp


def solve(
    space: TriangleSpace,
    boundary,
    energy: str = "willmore",
    *,
    ilp: bool = False,
    method: Literal["highs"] = "highs",
    formulation: Literal["D", "B"] = "D",
    drop_flat_folds: bool = False,
    lp_method: Literal["simplex", "ipm"] = "simplex",
    time_limit: float | None = None,
    gap: bool = True,
    max_memory: float | None = None,
    progress: bool = False,
    verbose: bool = False,
    keep_basis: bool = False,
) -> SolveResult:
    """Build the model and solve the LP relaxation (and, with ``ilp``, the ILP).

    ``progress`` shows tumcheck's build stages; ``verbose`` shows HiGHS's log.

    ``time_limit`` bounds the whole call: the build time is subtracted before
    each solve.  When the LP optimum is fractional and ``gap`` is set, the ILP
    is solved too and the comparison is attached as ``result.gap``.  With
    ``ilp`` the returned result is the ILP's (with ``gap`` comparing it to the
    LP); when the LP optimum is integral (exact check) it is the ILP's optimum,
    and HiGHS's branch and cut does not run (``mip["nodes"]`` is 0).  Column
    generation is :func:`tumcheck.methods.solve_by_method` with
    ``method="colgen"``.  ``keep_basis`` keeps the LP's optimal basis on the
    LP result (for :func:`tumcheck.faces.explore_face`).
    """
    if method != "highs":
        # Column generation depends on this module, not the other way round: tumcheck.methods dispatches.
        raise InputError(
            f"tumcheck.solve.solve builds the full model for HiGHS; method {method!r}: use "
            "tumcheck.methods.solve_by_method(..., method='colgen') for column generation"
        )
    start = time.perf_counter()
    model = build_model(space, boundary, energy, formulation, drop_flat_folds, max_memory=max_memory, progress=progress)

    def remaining() -> float | None:
        return None if time_limit is None else time_limit - (time.perf_counter() - start)

    if remaining() is not None and remaining() <= 0:
        return _not_started(model, f"time limit of {time_limit:g} s used up by the build")
    lp = solve_lp(
        model, method=lp_method, time_limit=remaining(), progress=progress, verbose=verbose, keep_basis=keep_basis
    )
    lp.timings = {"build": model.timings["build"], **lp.timings}
    fractional = lp.status == "optimal" and lp.integrality is not None and not lp.integrality.integral
    if not (ilp or (gap and fractional)):
        return lp
    if ilp and lp.status == "optimal" and lp.integrality is not None and lp.integrality.integral:
        return _ilp_from_integral_lp(lp)
    if remaining() is not None and remaining() <= 0:
        lp.message += "; no time left for the ILP"
        return lp
    report, ilp_result = integrality_gap(model, lp, time_limit=remaining(), progress=progress, verbose=verbose)
    ilp_result.timings = {"build": model.timings["build"], **ilp_result.timings}
    ilp_result.dual = lp.dual  # the relaxation's bound holds for every integral point too
    target = ilp_result if ilp else lp
    target.gap = report
    return target


def _ilp_from_integral_lp(lp: SolveResult) -> SolveResult:
    """The ILP's result when the LP optimum is integral: that point is feasible for the ILP and no ILP point
    is cheaper than the LP optimum, so it solves the ILP (the exact integrality check is the proof).
    Branch and cut would only solve the same LP again."""
    integer = replace(
        lp,
        method=f"{lp.method}; LP optimum integral",
        message="optimal ILP: the LP optimum is integral (exact check), so it solves the ILP",
        mip={"gap": 0.0, "dual_bound": lp.objective, "nodes": 0},
    )
    seconds = sum(v for k, v in lp.timings.items() if k in ("pass", "solve"))
    integer.gap = GapReport(lp.objective, lp.objective, lp.status, "optimal", seconds, 0.0, 0, 0, True)
    return integer


def _not_started(model: Model, message: str) -> SolveResult:
    empty = np.zeros(0, dtype=np.int64)
    return SolveResult("time_limit", message, None, None, empty, empty, None, dict(model.timings), "none", model)


def set_basis(highs, basis: tuple[np.ndarray, np.ndarray]) -> None:
    """Give HiGHS a starting basis: column and row status codes (``BASIS_*``, HiGHS's order)."""
    import highspy

    col_status, row_status = basis
    hb = highspy.HighsBasis()
    status = highspy.HighsBasisStatus
    codes = [status.kLower, status.kBasic, status.kUpper, status.kZero, status.kNonbasic]
    hb.col_status = [codes[int(s)] for s in col_status]
    hb.row_status = [codes[int(s)] for s in row_status]
    hb.valid = True
    highs.setBasis(hb)


# ================================================================ exact duals
def exact_duals(model: Model, basis: tuple[np.ndarray, np.ndarray], cost: Sequence[Fraction]) -> list[Fraction]:
    """The dual solution ``y`` of a basis, computed exactly in rationals.

    ``basis`` holds HiGHS's column and row status codes.  A basic column ``j``
    has zero reduced cost, ``A[:, j].y = cost[j]``; a basic row (its slack is
    basic) has ``y_i = 0``.  The equations hold exactly for the ``y``
    returned (the proofs built on ``y`` need no more: every ``y`` gives the
    bound ``L(y)``).  Raises ``ValueError`` if they have no solution.

    >>> from tumcheck.boundary import rectangle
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
