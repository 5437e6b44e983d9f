"""Optimality certificates: a solved point and a dual lower bound, both re-checked in integers.

For the LP relaxation ``min c.x`` over ``P = {A x = r, l <= x <= u}`` (here
``l = 0`` except ``l_J = 1`` on the conormal triangles, ``u = 1``), weak
duality gives, for *every* row vector ``y``, the Lagrangian bound

    ``L(y) = y.r + sum_j min(d_j l_j, d_j u_j)``, with ``d = c - A^T y``,

``L(y) <= c.x`` for every ``x`` in ``P``, so ``L(y)`` bounds the LP optimum
and the ILP optimum from below (Wolsey, *Integer Programming*, 1998, Sec. 2.5).
A point ``x*`` of ``P`` whose cost ``c.x*`` exceeds ``L(y)`` by ``delta`` is
optimal within ``delta``; when ``x*`` is integral it solves the ILP (8) within
``delta``.

An *optimality certificate* records the instance (the generator's parameters,
pinned by SHA-256 digests of ``A`` and of the float64 costs), the point (its
nonzero entries, as exact rationals), and the solver's dual ``y`` rounded
down to the grid ``k 2^-K`` (integers ``k``; the rows that differ from a
default rule: 0, or column generation's extension, a third of the triangle's
cost).  The costs are the exact rationals of
their float64 values.  The checker recomputes

* ``A x* = r`` and ``l <= x* <= u`` in integers over the common denominator
  of ``x*`` (and, for a fractional ``x*``, that it is a vertex: the exact rank
  of its fractional columns);
* ``L(y)`` exactly: ``A^T k`` in 64-bit integers (the magnitudes are checked
  first), a column adds 0 when ``l_j = 0`` and ``floor(c_j 2^K) - (A^T k)_j >=
  0`` (then ``d_j >= 0``), and the few others are added in rationals;
* ``delta = c.x* - L(y)`` in rationals,

and accepts the claim "optimal within delta" when ``delta`` is the recorded
one and at most ``tolerance * max(1, |c.x*|)``.  ``delta`` is of the order of
the solver's tolerances (its dual is feasible only to about 1e-7, and the grid
moves it by ``2^-K``).

A run stopped early (a time limit) has no point, and its dual can be far from
feasible for the original costs (a simplex stopped while its costs are still
shifted): :func:`polish_dual` first raises ``L`` by exact coordinate ascent,
and the certificate records the solver's own bound beside the raised one.
The checker is the same: it recomputes ``L`` of the recorded dual.

A column generation answer lives on a restricted model (every triangle, the
generated quadrangles): its certificate adds the exact sum of the negative
reduced costs of the quadrangles outside it
(:func:`tumcheck.colgen.certificates.exact_outside_pricing`), priced lazily
over the whole dictionary, so that ``L`` bounds the full LP (9) without
building it.

>>> from tumcheck.boundary import rectangle
>>> from tumcheck.lattice import TriangleSpace
>>> from tumcheck.solve import build_model, solve_lp
>>> space = TriangleSpace((2, 2, 1), 5)
>>> spec = {"shape": [2, 2, 1], "max_edge_sq": 5, "boundary": "rect:2x2", "conormal": "up"}
>>> lp = solve_lp(build_model(space, rectangle(space, 2, 2, conormal="up")))
>>> certificate = optimality_certificate(lp, spec)
>>> certificate["optimal"], certificate["point"]["integral"], certificate["objective_float"]
(True, True, 17.0)
>>> check = verify_optimality_certificate(certificate)
>>> check.ok, float(check.gap) < 1e-9
(True, True)
>>> certificate["point"]["support"]["0"] = "1/2"
>>> verify_optimality_certificate(certificate).reasons[0]
'the point is not in P: row ...'
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from tumcheck.errors import InputError
from tumcheck.files import write_text
from tumcheck.instances import (
    RESTRICTED_METHODS,
    colgen_restricted_model,
    cost_digest,
    energy_instance,
    hunt_model,
    instance_mismatches,
    matrix_digest,
    space_of,
)
from tumcheck.solve import (
    Model,
    SolveResult,
    available_memory_gb,
    build_model,
    check_memory,
    estimate_check_memory,
)

__all__ = [
    "OPTIMALITY_KIND",
    "DEFAULT_SCALE_BITS",
    "OPTIMALITY_TOLERANCE",
    "OptimalityCheck",
    "dyadic_dual",
    "lagrangian_lower_bound",
    "polish_dual",
    "point_reasons",
    "optimality_certificate",
    "check_optimality_certificate",
    "verify_optimality_certificate",
    "write_optimality_certificate",
    "describe",
]

OPTIMALITY_KIND = "tumcheck optimality certificate"
#: The dual's grid: ``y_i = k_i 2^-K`` (fewer bits when the magnitudes need them).
DEFAULT_SCALE_BITS = 50
#: A point is called optimal when ``c.x - L <= OPTIMALITY_TOLERANCE * max(1, |c.x|)``.
OPTIMALITY_TOLERANCE = 1e-9
_INT64_SAFE = 2**62


@dataclass
class OptimalityCheck:
    """Outcome of :func:`check_optimality_certificate`: ``ok``, the reasons it failed, the exact numbers."""

    ok: bool
    reasons: list[str] = field(default_factory=list)
    objective: Fraction | None = None
    lower_bound: Fraction | None = None
    gap: Fraction | None = None
    integral: bool = False
    optimal: bool = False
    checked: list[str] = field(default_factory=list)


def _bits(value: float) -> int:
    return max(0, math.frexp(float(value))[1]) if value > 0 else 0


def dyadic_dual(y: np.ndarray, model: Model, scale_bits: int = DEFAULT_SCALE_BITS) -> tuple[np.ndarray, int]:
    """``(k, K)``: the dual ``y`` on the grid ``k 2^-K`` (int64 ``k``), ``K <= scale_bits`` chosen so that
    every integer of :func:`lagrangian_lower_bound` stays below ``2^62``.

    >>> from tumcheck.faces import PlainMatrix
    >>> from tumcheck.solve import model_from_matrix
    >>> import scipy.sparse as sp
    >>> m = model_from_matrix(PlainMatrix(sp.csc_array(np.array([[1, 1]]))), [1], [0.5, 0.75])
    >>> k, scale = dyadic_dual(np.array([0.5]), m, 4)
    >>> k.tolist(), scale, lagrangian_lower_bound(m, k, scale)
    ([8], 4, (Fraction(1, 2), 0))
    """
    y = np.asarray(y, dtype=np.float64)
    if y.shape != (model.n_rows,) or not np.all(np.isfinite(y)):
        raise InputError(f"the dual has shape {y.shape} or a non-finite entry; the model has {model.n_rows} rows")
    column_weight = model.max_column_weight
    largest = max(float(np.abs(model.cost).max(initial=0.0)), float(np.abs(y).max(initial=0.0)) * column_weight)
    scale = min(scale_bits, 60 - _bits(largest) - _bits(column_weight + 1))
    if scale < 0:
        raise InputError(f"costs or duals too large for a 64-bit certificate (largest {largest:.3g})")
    # Rounded down: a triangle's flags then never sum above its cost by rounding (column generation's
    # extension y = c_T / 3 prices outside triangles at exactly 0).
    return np.floor(np.ldexp(y, scale)).astype(np.int64), scale


def lagrangian_lower_bound(model: Model, k: np.ndarray, scale: int) -> tuple[Fraction, int]:
    """``(L, negative)``: the exact Lagrangian bound ``L(y)`` of the dual ``y = k 2^-scale``, with the float64
    costs as exact rationals, and the number of columns with a negative reduced cost (each lowers ``L``).

    ``L(y) <= c.x`` for every ``x`` in ``P`` (see the module docstring).  The
    reduced costs are first bounded from below in int64 with the costs floored
    to the grid; a column whose floored reduced cost is ``>= 0`` and whose
    lower bound is 0 adds exactly 0, and the few others (the fixed ones and the
    negative ones) are added in rationals.  Raises ``InputError`` when a
    magnitude would not fit 64-bit integers.
    """
    k = np.asarray(k, dtype=np.int64)
    if not np.all(np.isfinite(model.cost)):
        raise InputError("a cost is not finite")
    A = model.matrix.matrix
    column_weight = model.max_column_weight
    scaled_cost = np.ldexp(model.cost, scale)
    if (
        np.abs(scaled_cost).max(initial=0) >= _INT64_SAFE
        or int(np.abs(k).max(initial=0)) * column_weight >= _INT64_SAFE
    ):
        raise InputError(f"the grid 2^-{scale} makes a cost or dual too large for 64-bit integers")
    lower, upper = model.lower, model.upper
    if (
        lower.min(initial=0) < 0
        or not np.array_equal(np.round(lower), lower)
        or not np.array_equal(np.round(upper), upper)
    ):
        raise InputError("the bounds must be nonnegative integers")
    priced = (A.T @ k).astype(np.int64)
    floored = np.floor(scaled_cost).astype(np.int64) - priced  # <= 2^scale d_j, exactly
    rows = np.flatnonzero(model.rhs)
    total = Fraction(int(np.sum(k[rows].astype(object) * model.rhs[rows].astype(object), initial=0)), 1 << scale)
    # With 0 <= l_j <= u_j, min(d_j l_j, d_j u_j) is 0 when l_j = 0 and d_j >= 0: only the others count.
    for j in np.flatnonzero((floored < 0) | (lower != 0)).tolist():
        d = Fraction(float(model.cost[j])) - Fraction(int(priced[j]), 1 << scale)
        total += min(d * int(lower[j]), d * int(upper[j]))
    return total, int((floored < 0).sum())


def polish_dual(model: Model, k: np.ndarray, scale: int, max_steps: int = 1_000_000) -> tuple[np.ndarray, int]:
    """``(k', moved)``: the dual ``y = k 2^-scale`` raised by exact coordinate ascent on ``L``; ``moved`` rows.

    ``L(y)`` is concave and piecewise linear in each ``y_i`` alone (its
    breakpoints are where a reduced cost of row ``i``'s columns crosses 0).
    While some column has a negative reduced cost, a row ``i`` it meets is
    moved to the maximizer of ``L`` along ``y_i``: the slope there is
    ``r_i - sum_j a_ij u_j`` over the columns with ``d_j < 0`` and ``a_ij l_j``
    over the others, and the step ends at the first breakpoint where it turns
    nonpositive.  Rows whose columns change sign are queued again; every move
    raises ``L`` (the reduced costs are those of the costs floored to the grid,
    so the moves stay on it), and the loop stops when no queued row can rise
    or after ``max_steps`` rows.  It repairs a dual that is infeasible for the
    original costs, such as a simplex's stopped by a time limit while its costs
    were still shifted (Luenberger and Ye, *Linear and Nonlinear
    Programming*, 2008, Sec. 8.9: coordinate ascent).  It applies to
    matrices with entries in {-1, 0, 1}; others are returned unchanged.

    >>> from tumcheck.faces import PlainMatrix
    >>> from tumcheck.solve import model_from_matrix
    >>> import scipy.sparse as sp
    >>> m = model_from_matrix(PlainMatrix(sp.csc_array(np.array([[1, 1]]))), [1], [0.5, 0.75])
    >>> lagrangian_lower_bound(m, np.array([24]), 4)[0]  # y = 3/2: both reduced costs negative
    Fraction(-1, 4)
    >>> k, moved = polish_dual(m, np.array([24]), 4)  # down to y = 3/4, where L is the optimum 1/2
    >>> k.tolist(), moved, lagrangian_lower_bound(m, k, 4)[0]
    ([12], 1, Fraction(1, 2))
    """
    A = model.matrix.matrix
    k = np.array(k, dtype=np.int64)
    if A.nnz and int(abs(A.data).max()) != 1:
        return k, 0
    csr, csc = A.tocsr(), A.tocsc()
    d = np.floor(np.ldexp(model.cost, scale)).astype(np.int64) - (A.T @ k).astype(np.int64)
    lower, upper = model.lower.astype(np.int64), model.upper.astype(np.int64)
    rhs = np.asarray(model.rhs, dtype=np.int64)

    def rows_of(cols: np.ndarray) -> np.ndarray:
        return np.unique(csc[:, cols].indices)

    negative = np.flatnonzero(d < 0)
    queue = rows_of(negative).tolist() if negative.size else []
    queued = np.zeros(model.n_rows, dtype=bool)
    queued[queue] = True
    steps = moved = 0
    while queue and steps < max_steps:
        i = queue.pop()
        queued[i] = False
        steps += 1
        cols = csr.indices[csr.indptr[i] : csr.indptr[i + 1]]
        a = csr.data[csr.indptr[i] : csr.indptr[i + 1]].astype(np.int64)
        dj = d[cols]
        breaks = dj * a  # y_i moves by breaks_j when column j's reduced cost reaches 0 (a = +-1)
        step = 0
        for direction in (1, -1):
            # The slope of L along direction * y_i just past 0 (d_j = 0 counts on the side it moves to).
            below = (dj < 0) | ((dj == 0) & (a * direction > 0))
            slope = direction * rhs[i] - direction * int(np.sum(a * np.where(below, upper[cols], lower[cols])))
            if slope <= 0:
                continue
            ahead = (direction * breaks > 0) | ((breaks == 0) & ~below)
            order = np.argsort(direction * breaks[ahead], kind="stable")
            points = breaks[ahead][order]
            if not points.size:
                break  # L rises without end along y_i: the LP is infeasible; leave y_i as it is
            falling = slope - np.cumsum((upper[cols] - lower[cols])[ahead][order])
            stop = np.flatnonzero(falling <= 0)
            step = int(points[stop[0]] if stop.size else points[-1])
            break
        if step:
            moved += 1
            k[i] += step
            d[cols] -= a * step
            fresh = cols[d[cols] < 0]
            if fresh.size:
                for r in rows_of(fresh).tolist():
                    if not queued[r]:
                        queued[r] = True
                        queue.append(r)
    return k, moved


def _support(x: dict[int, Fraction], n_cols: int) -> tuple[np.ndarray, int] | str:
    """The point as int64 numerators over their common denominator, or the reason it cannot be."""
    if any(not 0 <= j < n_cols for j in x):
        return f"column {next(j for j in x if not 0 <= j < n_cols)} is outside the model's {n_cols} columns"
    common = math.lcm(*(v.denominator for v in x.values())) if x else 1
    if common >= _INT64_SAFE or any(abs(v) * common >= _INT64_SAFE for v in x.values()):
        return f"the point's common denominator {common} is too large"
    numerators = np.zeros(n_cols, dtype=np.int64)
    for j, v in x.items():
        numerators[j] = int(v * common)
    return numerators, common


def point_reasons(model: Model, x: dict[int, Fraction]) -> list[str]:
    """Why ``x`` (its nonzero entries) is not a point of ``P``, or, when fractional, not a vertex; ``[]`` if it is.

    Feasibility in integers over the common denominator ``q``:
    ``A (q x) = q r`` and ``q l <= q x <= q u``.  An integral point of ``P``
    (a 0/1 point of the unit cube) is a vertex of ``P``; a fractional one is
    a vertex when its fractional columns are linearly independent (exact rank,
    :func:`tumcheck.faces.exact_vertex_check`).
    """
    support = _support(x, model.n_cols)
    if isinstance(support, str):
        return [support]
    numerators, common = support
    reasons = []
    below = numerators < model.lower.astype(np.int64) * common
    above = numerators > model.upper.astype(np.int64) * common
    if below.any() or above.any():
        j = int(np.flatnonzero(below | above)[0])
        reasons.append(f"x[{j}] = {x.get(j, 0)} ({model.col_label(j)}) is outside its bounds")
    activity = (model.matrix.matrix @ numerators).astype(np.int64)
    wrong = np.flatnonzero(activity != model.rhs.astype(np.int64) * common)
    if wrong.size:
        i = int(wrong[0])
        reasons.append(
            f"the point is not in P: row {model.row_label(i)} has A x = {Fraction(int(activity[i]), common)}, "
            f"r = {int(model.rhs[i])} ({wrong.size} rows)"
        )
    if not reasons and common != 1:
        from tumcheck.faces import exact_vertex_check

        reasons.extend(f"not a vertex: {r}" for r in exact_vertex_check(model, x))
    return reasons


def _objective(model: Model, x: dict[int, Fraction]) -> Fraction:
    return sum((Fraction(float(model.cost[j])) * v for j, v in x.items()), Fraction(0))


def _instance(model: Model, spec: dict) -> dict:
    return {
        "spec": spec,
        "n_rows": model.n_rows,
        "n_cols": model.n_cols,
        "nnz": int(model.matrix.matrix.nnz),
        "matrix_sha256": matrix_digest(model),
        "cost_sha256": cost_digest(model.cost),
        "rhs_rows": np.flatnonzero(model.rhs).tolist(),
        "fixed_columns": model.fixed.tolist(),
    }


#: Statuses of a run stopped early, whose dual (when it has one) is certified as a lower bound alone.
STOPPED = ("time_limit", "iteration_limit")

#: How a certificate's dual fills the rows it does not list.
DUAL_DEFAULTS = ("zero", "third of the triangle's cost")


def _default_dual(model: Model, rule: str, scale: int) -> np.ndarray:
    """The dual numerators of the rows a certificate does not list: 0, or (D only; row ``3 t + s`` is a flag
    of triangle ``t``) ``floor(2^K c_t / 3)``, the extension column generation uses outside its region."""
    if rule == "zero":
        return np.zeros(model.n_rows, dtype=np.int64)
    if rule != DUAL_DEFAULTS[1] or model.formulation != "D":
        raise ValueError(f"unknown dual default {rule!r} for a {model.formulation} model")
    third = np.floor(np.ldexp(model.cost[: model.n_triangle_columns] / 3.0, scale)).astype(np.int64)
    return np.repeat(third, 3)


def _dual_record(model: Model, k: np.ndarray, scale: int) -> dict:
    """The dual as the rule that fills most rows and the rows that differ from it (a compact file)."""
    best = None
    for rule in DUAL_DEFAULTS[: 2 if model.formulation == "D" else 1]:
        listed = np.flatnonzero(k != _default_dual(model, rule, scale))
        if best is None or listed.size < best[1].size:
            best = (rule, listed)
    rule, listed = best
    return {
        "scale_bits": scale,
        "default": rule,
        "numerators": dict(zip(map(str, listed.tolist()), k[listed].tolist(), strict=True)),
    }


def _restricted(spec: dict) -> bool:
    return spec.get("method") in RESTRICTED_METHODS


def _outside(spec: dict, k: np.ndarray, scale: int, model: Model | None = None) -> tuple[Fraction, int]:
    """Exact sum and count of the negative reduced costs of the quadrangles outside a column generation model.

    ``d_q = c_q + y_a + y_b`` for quadrangle ``q`` on edge ``e`` with flags
    ``a``, ``b`` (D has ``-1`` there).  When every quadrangle cost is at least
    ``c_low`` (0 for the energies), an edge whose ``c_low + min y_plus +
    min y_minus >= 0`` (exactly, in integers on the grid) holds no negative
    one; only the other edges are priced, exactly
    (:func:`tumcheck.colgen.certificates.exact_outside_pricing`).
    """
    from tumcheck.colgen.certificates import exact_outside_pricing

    rebuilt, fans, costs, ids = colgen_restricted_model(spec)
    if model is not None and (rebuilt.n_cols != model.n_cols or not np.array_equal(rebuilt.cost, model.cost)):
        # e.g. a result of explicit costs: the spec names the energies, and would price the outside with them
        raise ValueError("the spec does not rebuild this result's restricted model and costs: nothing to certify")
    nonempty = np.flatnonzero(fans.k > 0)
    doubtful = nonempty
    low = math.floor(np.ldexp(costs.lower_bound, scale)) if np.isfinite(costs.lower_bound) else None
    if low is not None and nonempty.size:
        plus = k[3 * fans.plus_triangle + fans.side]
        minus = k[3 * fans.minus_triangle + fans.side]
        starts = fans.start[nonempty]
        bound = low + np.minimum.reduceat(plus, starts) + np.minimum.reduceat(minus, starts)
        doubtful = nonempty[bound < 0]
    pricing = exact_outside_pricing(fans, costs, (k, scale), ids, edges=doubtful)
    return pricing.negative_sum, pricing.negative


def optimality_certificate(
    result: SolveResult,
    spec: dict,
    *,
    scale_bits: int = DEFAULT_SCALE_BITS,
    tolerance: float = OPTIMALITY_TOLERANCE,
) -> dict:
    """The optimality certificate of an optimal LP or ILP result with a dual (see the module docstring); of a
    result stopped early (a time or round limit, :data:`STOPPED`) with a dual, a certificate of the lower
    bound alone (``point`` null).

    ``spec`` rebuilds the model: ``shape``, ``max_edge_sq``, ``boundary``,
    ``conormal``, ``energy`` (``area_weight``), ``drop_flat_folds``,
    ``formulation``; a column generation result adds ``"method": "colgen"``
    and its ``quadrangle_ids``.  ``result.dual`` is the LP relaxation's row
    dual (for an ILP result from branch and cut, that of its LP relaxation).
    The certificate is checked against ``result.model`` before it is
    returned.  Raises ``ValueError`` when the result has no point or no dual,
    or the check fails.
    """
    from tumcheck import __version__

    bound_only = result.status in STOPPED and result.dual is not None
    if not bound_only and (result.status != "optimal" or result.x is None or result.dual is None):
        raise ValueError(f"nothing to certify: status {result.status}, point and dual required")
    model = result.model
    report = result.integrality
    x = None if bound_only else _exact_point(result)
    k, scale = dyadic_dual(result.dual, model, scale_bits)
    bound, negative = lagrangian_lower_bound(model, k, scale)
    polish = None
    if bound_only and not _restricted(spec) and negative:
        # A dual stopped mid-run can be far from feasible for the original costs: repair it (the bound only rises;
        # a restricted model's outside quadrangles are left to the solver's dual as it is).
        polished, moved = polish_dual(model, k, scale)
        try:
            better, fewer = lagrangian_lower_bound(model, polished, scale)
        except InputError:
            better = None
        adopted = better is not None and better > bound
        polish = {"rows_moved": moved if adopted else 0, "solver_bound": str(bound), "solver_bound_float": float(bound)}
        if adopted:
            k, bound, negative = polished, better, fewer
    outside_negative, extra = 0, None
    if _restricted(spec):
        extra, outside_negative = _outside(spec, k, scale, model)
        bound += extra
    objective = None if x is None else _objective(model, x)
    gap = None if x is None else objective - bound
    integral = bool(x is not None and report is not None and report.integral)
    if model.formulation == "D":
        problem = "ILP (8)" if result.mip is not None else "LP relaxation (9)"
    else:  # Section 2.2's B x = r
        problem = "ILP of B x = r" if result.mip is not None else "LP relaxation of B x = r"
    certificate = {
        "kind": OPTIMALITY_KIND,
        "version": __version__,
        "statement": (
            "x is a point of P = {A x = r, l <= x <= u} (a vertex; integral when so recorded) of cost c.x; the dual "
            "y = k 2^-scale_bits has Lagrangian bound L = y.r + sum_j min(d_j l_j, d_j u_j), d = c - A^T y (c: the "
            "exact rationals of the float64 costs), so no point of P (hence no integral one) costs less than L: "
            "x is optimal within gap = c.x - L"
        ),
        "problem": problem,
        "method": result.method,
        "instance": _instance(model, spec),
        # Stopped early: no point, and the bound of the solver's dual at that moment (column generation: its best
        # master's).
        "point": None
        if x is None
        else {"support": {str(j): str(v) for j, v in sorted(x.items())}, "integral": integral},
        "dual": _dual_record(model, k, scale),
        "objective": None if x is None else str(objective),
        "objective_float": None if x is None else float(objective),
        "lower_bound": str(bound),
        "lower_bound_float": float(bound),
        "gap": None if x is None else str(gap),
        "gap_float": None if x is None else float(gap),
        "negative_reduced_costs": negative + outside_negative,
        "tolerance": tolerance,
        "optimal": x is not None and bool(gap <= tolerance * max(1.0, abs(float(objective)))),
        "stopped": result.message if bound_only else None,
        # The solver's own dual's bound, and how many rows the coordinate ascent moved (polish_dual).
        "polish": polish,
        "solver_note": (
            "ILP optimality beyond this bound is HiGHS's branch and cut in floating point (not certified)"
            if result.mip is not None and not integral_lp(result)
            else None
        ),
    }
    check = check_optimality_certificate(certificate, model, outside=extra)
    if not check.ok:
        raise ValueError("certificate failed its own re-check: " + "; ".join(check.reasons))
    return certificate


def integral_lp(result: SolveResult) -> bool:
    """Whether an ILP result came from an integral LP optimum (no branch and cut to trust)."""
    return bool(result.mip is not None and result.mip.get("nodes") == 0 and "LP optimum integral" in result.method)


def _exact_point(result: SolveResult) -> dict[int, Fraction]:
    """The point's nonzero entries as exact rationals: rounded 0/1 entries, and the exact vertex values."""
    report = result.integrality
    if report is None:
        raise ValueError("the point has no exact integrality check")
    model = result.model
    x = np.asarray(result.x, dtype=np.float64)
    at_upper = np.abs(x - model.upper) <= np.abs(x - model.lower)
    point = {int(j): Fraction(1) for j in np.flatnonzero(at_upper & (model.upper == 1))}
    for col, _, _ in report.fractional:
        value = report.exact_values.get(col)
        if value is None:
            raise ValueError(f"x[{col}] has no exact value: the vertex was not proved")
        point.pop(int(col), None)
        if value:
            point[int(col)] = Fraction(value)
    return point


def check_optimality_certificate(
    certificate: dict, model: Model | None = None, *, outside: Fraction | None = None
) -> OptimalityCheck:
    """Re-check an optimality certificate exactly; ``model`` skips the rebuild (the writer's own check), and
    ``outside`` the pricing outside a restricted model (its exact negative sum, just computed by the writer).

    Without ``model`` the instance is rebuilt from its spec and compared with
    the recorded digests, sizes, ``r`` and ``J``; a rebuild larger than this
    machine's available memory is refused up front (``InputError`` with the
    estimate).
    """
    instance = certificate["instance"]
    spec = instance["spec"]
    reasons: list[str] = []
    if model is None:
        _refuse_if_too_large(spec)
        try:
            model = _rebuild(spec)
        except InputError as exc:
            return OptimalityCheck(False, [f"the certificate's instance cannot be built: {exc}"])
        for key, value in (("n_rows", model.n_rows), ("n_cols", model.n_cols), ("nnz", int(model.matrix.matrix.nnz))):
            if instance[key] != value:
                reasons.append(f"the rebuilt model has {key} {value}, the certificate {instance[key]}")
        if not reasons:
            reasons.extend(instance_mismatches(model, instance, instance["cost_sha256"]))
        if reasons:
            return OptimalityCheck(False, reasons)
    point = certificate["point"]
    x = None if point is None else {int(j): Fraction(v) for j, v in point["support"].items() if Fraction(v) != 0}
    if x is not None:
        reasons.extend(point_reasons(model, x))
    integral = x is not None and all(v.denominator == 1 for v in x.values())
    if x is not None and point["integral"] and not integral:
        reasons.append("the point is recorded integral but has a fractional entry")
    dual = certificate["dual"]
    scale = int(dual["scale_bits"])
    k = _default_dual(model, dual["default"], scale)
    for i, v in dual["numerators"].items():
        if not 0 <= int(i) < model.n_rows:
            reasons.append(f"dual row {i} is outside the model's {model.n_rows} rows")
            return OptimalityCheck(False, reasons)
        k[int(i)] = int(v)
    bound, _ = lagrangian_lower_bound(model, k, scale)
    if _restricted(spec):
        bound += _outside(spec, k, scale)[0] if outside is None else outside
    objective = None if x is None else _objective(model, x)
    gap = None if x is None else objective - bound
    for name, value in (("objective", objective), ("lower_bound", bound), ("gap", gap)):
        recorded = certificate[name]
        if (None if recorded is None else Fraction(recorded)) != value:
            reasons.append(f"the recorded {name} {recorded} differs from the recomputed {value}")
    optimal = x is not None and gap <= certificate["tolerance"] * max(1.0, abs(float(objective)))
    if certificate["optimal"] and not optimal:
        reasons.append(f"recorded optimal, but c.x - L = {float(gap):.3g} exceeds the tolerance")
    checked = [
        f"the dual's Lagrangian bound, exactly (y on the grid 2^-{scale}, A^T y in integers)"
        + (", with every quadrangle outside the restricted model priced exactly" if _restricted(spec) else "")
    ]
    if x is not None:
        checked.insert(0, "the point: A x = r and bounds in integers" + ("" if integral else ", vertex by exact rank"))
        checked.append("cost.x and the gap in rationals")
    return OptimalityCheck(not reasons, reasons, objective, bound, gap, integral, bool(optimal), checked)


def _refuse_if_too_large(spec: dict) -> None:
    """``InputError`` with the estimate when the full model of ``spec`` exceeds the memory available here
    (checked before the boundary is parsed: that alone enumerates the space's triangles)."""
    if not _restricted(spec):
        check_memory(estimate_check_memory(space_of(spec), spec.get("formulation", "D")), available_memory_gb())


def _rebuild(spec: dict) -> Model:
    """The model of a certificate's spec: column generation's restricted model, a hunt's perturbed model, or
    the generator's."""
    if _restricted(spec):
        return colgen_restricted_model(spec)[0]
    space, boundary, energy, weight, drop_flat_folds = energy_instance(spec)
    formulation = spec.get("formulation", "D")
    if (spec.get("perturbation") or {}).get("kind", "none") != "none":
        return hunt_model(spec)[0]
    return build_model(space, boundary, energy, formulation, drop_flat_folds, area_weight=weight)


def verify_optimality_certificate(certificate: dict | str | Path) -> OptimalityCheck:
    """Re-check an optimality certificate from scratch (a dict, or the path of its JSON file)."""
    if not isinstance(certificate, dict):
        certificate = json.loads(Path(certificate).read_text())
    return check_optimality_certificate(certificate)


def write_optimality_certificate(certificate: dict, path: str | Path) -> Path:
    """Write a certificate of :func:`optimality_certificate` (checked when made) as compact JSON, whole or not
    at all."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return write_text(path, json.dumps(certificate, separators=(",", ":")) + "\n")


def describe(certificate: dict[str, Any]) -> str:
    """One line: what the certificate proves (its recorded numbers; :func:`check_optimality_certificate`
    confirms them)."""
    polish = certificate.get("polish")
    if certificate["point"] is None:
        return (
            f"{certificate['problem']}: no point of the relaxation costs less than "
            f"{certificate['lower_bound_float']:.12g} (exact bound of the solver's dual when it stopped"
            + (
                f", raised from {polish['solver_bound_float']:.12g} by coordinate ascent on {polish['rows_moved']} rows"
                if polish and polish["rows_moved"]
                else ""
            )
            + f": {certificate['stopped']})"
        )
    what = "an integral point" if certificate["point"]["integral"] else "a vertex"
    line = (
        f"{certificate['problem']}: {what} of cost {certificate['objective_float']:.12g}; no point of the relaxation "
        f"costs less than {certificate['lower_bound_float']:.12g} (exact bound of the dual)"
    )
    if certificate["optimal"]:
        return line + f": optimal within {certificate['gap_float']:.3g}"
    line += f": {certificate['gap_float']:.3g} above that bound, so not proved optimal by it"
    if certificate.get("solver_note"):
        line += f"; {certificate['solver_note']}"
    return line
