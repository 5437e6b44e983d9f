"""Exploring the optimal face of an LP answer: exact duals from its basis, the free columns, then complete
enumeration or warm-started direction LPs (:func:`explore_face`; the method is described in :mod:`tumcheck.faces`)."""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from fractions import Fraction

import numpy as np
import scipy.sparse as sp

from tumcheck.errors import InputError
from tumcheck.exact_simplex import exact_primal_simplex
from tumcheck.faces.exact import (
    DEFAULT_ENUMERATION_LIMIT,
    exact_cost,
    exact_vertex_check,
    face_vertices_exact,
    lagrangian_bound,
    reduced_costs,
    restrict_to_face,
)
from tumcheck.faces.results import FaceResult, FaceVertex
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

__all__ = ["explore_face"]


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
