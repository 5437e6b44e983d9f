"""The ILP (8) after column generation: incumbent, reduced-cost fixing, root cuts, branch and cut.

:func:`solve_ilp_colgen` never builds the full model: the LP by
:func:`~tumcheck.colgen.lp.solve_colgen` gives duals ``y`` and the
Lagrangian bound ``L``; an incumbent ``U`` comes from HiGHS's MIP on the
generated columns of small reduced cost; every column with reduced cost
``> U - L`` is fixed to 0 by one pricing round over the whole dictionary
(a column with ``d_j > U - L`` at 1 costs more than the incumbent); the
reduced ILP gets rounds of {0, 1/2}-cuts (:mod:`tumcheck.colgen.cuts`) and
HiGHS's branch and cut proves its optimum, which is the optimum of (8).

>>> from tumcheck.boundary import rectangle
>>> from tumcheck.lattice import TriangleSpace
>>> space = TriangleSpace((2, 2, 1), max_edge_sq=2)
>>> result = solve_ilp_colgen(space, rectangle(space, 2, 2, conormal="up"))
>>> result.status, round(result.objective, 9)
('optimal', 18.0)
"""

from __future__ import annotations

import time
from typing import Any, Literal

import numpy as np

from tumcheck.colgen.certificates import restricted_model
from tumcheck.colgen.costs import QuadrangleCosts
from tumcheck.colgen.cuts import cut_loop, highs_with_cuts, parity_cut
from tumcheck.colgen.fans import EdgeFans
from tumcheck.colgen.lp import ColumnGenerationResult, solve_colgen
from tumcheck.colgen.master import MODEL_STATUS
from tumcheck.colgen.pricing import price_dictionary
from tumcheck.colgen.region import DEFAULT_FLAT_DEPTH, DEFAULT_PARTNERS_PER_LEAK
from tumcheck.lattice import Quadrangles, TriangleSpace
from tumcheck.solve import DEFAULT_TOLERANCE, check_integrality

__all__ = ["solve_ilp_colgen"]


def _keep_supported(model_rhs: np.ndarray, fans: EdgeFans, quads: Quadrangles, fixed: np.ndarray) -> np.ndarray:
    """Peel quadrangles that no integer solution can use: mask over ``quads``.

    A triangle outside ``J`` with a flag of ``r' = 0`` and no remaining
    quadrangle there is 0 in every feasible point (its row reads
    ``x_T = sum of those quadrangles``); a quadrangle on such a triangle is 0
    too.  Repeated to a fixpoint.
    """
    space = fans.space
    keep = np.ones(quads.size, dtype=bool)
    is_fixed = np.zeros(space.n_oriented, dtype=bool)
    is_fixed[fixed] = True
    while True:
        cover = np.zeros(3 * space.n_oriented, dtype=np.int64)
        np.add.at(cover, quads.plus_flag[keep], 1)
        np.add.at(cover, quads.minus_flag[keep], 1)
        open_flag = (cover == 0) & (model_rhs == 0)
        dead = open_flag.reshape(-1, 3).any(axis=1) & ~is_fixed
        drop = keep & (dead[quads.plus] | dead[quads.minus])
        if not drop.any():
            return keep
        keep &= ~drop


def _incumbent(lp, fans: EdgeFans, costs: QuadrangleCosts, boundary, remaining) -> tuple[float, str, list[dict]]:
    """A feasible point of the ILP (8) and its value ``U``, for reduced-cost fixing.

    HiGHS's branch and cut runs on the generated columns whose LP reduced cost
    is at most ``tau`` (all triangle columns kept), ``tau`` doubling from
    ``1e-3 max(1, |LP|)`` until that small ILP is feasible, and at last on all
    generated columns.  Any feasible point of a restricted model, padded with
    zeros, is feasible for (8) (the model has every row), so ``U`` is an upper
    bound of (8) whatever ``tau`` gave it; the branch and cut on the kept
    columns afterwards proves the optimum.
    """
    model, y = lp.model, lp.details["duals"]
    n_tri = fans.space.n_oriented
    reduced = model.cost - model.matrix.matrix.T @ y
    quad_d = reduced[n_tri:]
    ids = lp.details["quadrangle_ids"]
    lagrangian = lp.details["final_pricing"]["lagrangian_bound"]
    tries: list[dict] = []

    def attempt(tau: float) -> tuple[float | None, bool]:
        take = quad_d <= tau
        everything = bool(take.all())
        sub = model if everything else restricted_model(fans, costs, boundary, ids[take], boundary.name)
        mip = highs_with_cuts(sub, [], integer=True, time_limit=remaining())
        mip.run()
        feasible = int(mip.getInfo().primal_solution_status) == 2
        value = float(mip.getInfo().objective_function_value) if feasible else None
        tries.append({"threshold": float(tau), "quadrangles": int(take.sum()), "value": value})
        return value, everything

    tau = 1e-3 * max(1.0, abs(lp.objective))
    while True:
        value, everything = attempt(tau)
        if value is not None or everything:
            break
        tau *= 2.0
    if value is None:
        return np.inf, "none: the generated columns admit no integer point", tries
    wider = value - lagrangian
    if not everything and (quad_d <= wider).sum() > (quad_d <= tau).sum():
        better, _ = attempt(wider)
        value = min(value, better) if better is not None else value
    last = tries[-1]
    return value, f"branch and cut on the generated columns with d <= {last['threshold']:.3g}", tries


def solve_ilp_colgen(
    space: TriangleSpace,
    boundary,
    energy: str = "willmore",
    *,
    cost: np.ndarray | None = None,
    area_weight: float | None = None,
    drop_flat_folds: bool = False,
    time_limit: float | None = None,
    cuts: bool = True,
    cut_rounds: int = 20,
    progress: bool = False,
    tol: float = DEFAULT_TOLERANCE,
    flat_depth: int = DEFAULT_FLAT_DEPTH,
    partners_per_leak: int = DEFAULT_PARTNERS_PER_LEAK,
    extension: Literal["area", "zero"] = "area",
    symmetry: bool = True,
) -> ColumnGenerationResult:
    """The ILP (8): LP by :func:`solve_colgen`, reduced-cost fixing, root {0, 1/2}-cuts, HiGHS branch and cut.

    1. The LP relaxation by row and column generation gives the duals ``y``
       and the Lagrangian bound ``L = L(y)`` (a lower bound of (8)).  If its
       optimum is integral (exact check) it solves (8).
    2. An incumbent: HiGHS's MIP on the generated columns of small reduced
       cost (:func:`_incumbent`), value ``U`` (a feasible point of (8)).
    3. **Reduced-cost fixing.**  For every binary ``x`` with ``D x = r'``,
       ``c.x = L + sum_j (d_j x_j - min(d_j l_j, d_j u_j))`` and every term is
       ``>= 0``; so ``x_j = 1`` for a column with ``d_j > U - L`` gives
       ``c.x > U``: no solution better than the incumbent uses it (and the
       incumbent's own columns have ``d_j <= U - L``).  A pricing round over the
       whole dictionary with threshold ``U - L`` (plus a 1e-9 margin) lists the
       columns that stay; triangles left without a quadrangle at a flag of
       ``r' = 0`` are peeled (:func:`_keep_supported`).  The reduced ILP has
       the same optimum as (8).
    4. **Root cuts**: rounds of :func:`zero_half_cuts` on the reduced LP,
       re-solved by HiGHS each time; ``details["cuts"]`` records the bound
       after each round.
    5. HiGHS branch and cut on the reduced ILP with the cuts, ``mip_gap = 0``.

    ``details`` holds ``lp_objective``, ``lp_region_triangles`` and
    ``lp_generated_quadrangles`` (the LP's region and columns), ``lagrangian_bound``, ``incumbent``,
    ``kept_quadrangles`` / ``dictionary_quadrangles``, ``cut_rounds`` (bound
    and number of cuts per round), ``root_bound``, ``gap_closed`` (the share
    of ``ILP - LP`` closed by the cuts), ``bounds`` (proven lower and upper
    bounds of (8), also when a time limit stops a step) and the times of each step.
    ``flat_depth`` / ``partners_per_leak`` / ``extension`` / ``symmetry`` go to :func:`solve_colgen`.  Its
    duals are those of step 3: with ``extension="area"`` an outside triangle prices at 0 and
    stays, but a quadrangle leaving the region prices a third of its outside triangle's cost
    higher.
    """
    import highspy  # noqa: F401  (fail early if missing)

    start = time.perf_counter()

    def remaining() -> float | None:
        return None if time_limit is None else time_limit - (time.perf_counter() - start)

    fans = EdgeFans(space, drop_flat_folds)
    lp = solve_colgen(
        space,
        boundary,
        energy,
        cost=cost,
        area_weight=area_weight,
        drop_flat_folds=drop_flat_folds,
        time_limit=time_limit,
        progress=progress,
        tol=tol,
        flat_depth=flat_depth,
        partners_per_leak=partners_per_leak,
        extension=extension,
        fans=fans,
        symmetry=symmetry,
    )
    timings = {"lp": lp.timings["total"]}
    details: dict[str, Any] = {
        "lp_objective": lp.objective,
        "lp_rounds": lp.details["rounds"],
        "lp_region_triangles": lp.details["region_triangles"],
        "lp_generated_quadrangles": lp.details["generated_quadrangles"],
    }
    if lp.status != "optimal":
        lp.message = f"LP relaxation: {lp.message}"
        lp.details["bounds"] = {"lower": lp.details.get("lower_bound"), "upper": None}
        return lp
    lagrangian = lp.details["final_pricing"]["lagrangian_bound"]
    details["lagrangian_bound"] = lagrangian
    details["lp_fractional"] = len(lp.integrality.fractional)
    if lp.integrality.integral:
        details.update(proof="the LP optimum is integral (exact check), so it solves the ILP", gap_closed=None)
        lp.details.update(details)
        lp.method = "row/column generation; LP optimum integral"
        lp.mip = {"gap": 0.0, "dual_bound": lp.objective, "nodes": 0}
        lp.details["bounds"] = {"lower": lp.objective, "upper": lp.objective}
        lp.message = f"optimal ILP: {lp.integrality.message}; " + lp.message
        return lp
    # 2. incumbent: branch and cut on the generated columns of small reduced cost (any feasible point will do)
    t0 = time.perf_counter()
    costs = QuadrangleCosts(fans, energy, cost=cost, area_weight=area_weight)
    upper, incumbent_from, tries = _incumbent(lp, fans, costs, boundary, remaining)
    timings["incumbent"] = time.perf_counter() - t0
    details.update(incumbent=upper, incumbent_from=incumbent_from, incumbent_tries=tries)
    # 3. reduced-cost fixing over the whole dictionary
    t0 = time.perf_counter()
    from tumcheck.boundary import rhs_d

    rhs = rhs_d(boundary)
    gap = upper - lagrangian
    margin = 1e-9 * max(1.0, abs(upper)) + 1e-9
    threshold = gap + margin if np.isfinite(gap) else np.inf
    kept = price_dictionary(
        fans, costs, lp.details["duals"], rhs, boundary.fixed_triangles, threshold=threshold, mode="exact"
    )
    quads = fans.quadrangles(kept.negative_quadrangles)
    alive = _keep_supported(rhs, fans, quads, boundary.fixed_triangles)
    kept_ids = np.sort(kept.negative_quadrangles[alive])
    reduced = restricted_model(fans, costs, boundary, kept_ids, boundary.name)
    timings["fixing"] = time.perf_counter() - t0
    details.update(
        gap_threshold=threshold,
        priced_below_threshold=int(kept.negative_quadrangles.size),
        kept_quadrangles=int(len(kept_ids)),
        dictionary_quadrangles=int(fans.n_quadrangles),
        fixed_to_zero=int(fans.n_quadrangles - len(kept_ids)),
    )
    # 4. root cuts on the reduced ILP
    t0 = time.perf_counter()
    x_root, rounds_log, rows_found = cut_loop(reduced, cut_rounds if cuts else 0, tol, remaining())
    root = rounds_log[-1]["bound"]
    x_final = x_root if x_root is not None else np.zeros(reduced.n_cols)
    found = [parity_cut(reduced, r, x_final, hole=h) for r, h in rows_found]
    found = [c for c in found if c.columns]
    timings["cuts"] = time.perf_counter() - t0
    details.update(
        cut_rounds=rounds_log,
        root_bound=root,
        cuts=len(found),
        hole_cuts=sum(c.hole for c in found),
    )
    # 5. branch and cut on the reduced ILP with the cuts
    t0 = time.perf_counter()
    mip = highs_with_cuts(reduced, found, integer=True, time_limit=remaining())
    mip.run()
    timings["mip"] = time.perf_counter() - t0
    info = mip.getInfo()
    status = MODEL_STATUS.get(mip.getModelStatus().name, "error")
    empty = np.zeros(0, dtype=np.int64)
    result = ColumnGenerationResult(
        status,
        mip.modelStatusToString(mip.getModelStatus()),
        None,
        None,
        empty,
        empty,
        None,
        timings,
        "row/column generation + reduced-cost fixing + {0,1/2}-cuts + HiGHS branch and cut",
        reduced,
        int(info.simplex_iteration_count),
        mip={"gap": float(info.mip_gap), "dual_bound": float(info.mip_dual_bound), "nodes": int(info.mip_node_count)},
        details=details,
    )
    # The reduced model is a restricted one (its quadrangles named for certificates); the LP's duals bound every
    # point of (9), hence every integer point of the reduced model, from below.
    details["quadrangle_ids"] = kept_ids
    result.dual = lp.dual
    if status == "optimal" or (status == "time_limit" and int(info.primal_solution_status) == 2):
        x = np.asarray(mip.getSolution().col_value)
        result.x = x
        result.objective = float(reduced.cost @ x)
        result.integrality = check_integrality(reduced, x, tol=tol)
        result.triangles = np.flatnonzero(x[: space.n_oriented] > tol)
        result.quadrangles = np.flatnonzero(x[space.n_oriented :] > tol)
    # Proven bounds of (8) whatever stopped the branch and cut: the Lagrangian bound, the reduced LP with
    # cuts and HiGHS's dual bound from below (the reduced ILP has the optimum of (8)); incumbents from above.
    lower = max([lagrangian] + [b for b in (root, float(info.mip_dual_bound)) if b is not None and np.isfinite(b)])
    uppers = [u for u in (upper, result.objective) if u is not None and np.isfinite(u)]
    details["bounds"] = {"lower": lower, "upper": min(uppers) if uppers else None}
    if status == "time_limit":
        shown = "none found" if not uppers else f"{min(uppers):.10g}"
        result.message = f"time limit: proven bounds {lower:.10g} <= ILP (8), best integer point {shown}"
    if status == "optimal":
        ilp = result.objective
        lp_value = lp.objective
        closable = root is not None and ilp - lp_value > 1e-12
        details["gap_closed"] = (root - lp_value) / (ilp - lp_value) if closable else None
        result.message = (
            f"optimal ILP {ilp:.10g} (LP {lp_value:.10g}, root bound with {len(found)} cuts "
            f"{'none' if root is None else f'{root:.10g}'}, "
            f"{'%.1f %%' % (100 * details['gap_closed']) if details['gap_closed'] is not None else 'no'} of the gap "
            f"closed); reduced-cost fixing kept {len(kept_ids)} of {fans.n_quadrangles} quadrangles "
            f"(incumbent {upper:.10g}, threshold {threshold:.6g})"
        )
    timings["total"] = time.perf_counter() - start
    return result
