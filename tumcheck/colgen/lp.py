"""The LP relaxation (9) by row and column generation: the loop and its stopping proof.

:func:`solve_colgen` grows a :class:`~tumcheck.colgen.master.RelaxedMaster`
until no frontier column is used, then proves the master point optimal for
all of (9) by a final pricing round over the whole dictionary
(:func:`~tumcheck.colgen.pricing.price_dictionary`); see
:mod:`tumcheck.colgen` for the argument.

>>> from tumcheck.boundary import rectangle
>>> from tumcheck.lattice import TriangleSpace
>>> space = TriangleSpace((2, 2, 1), max_edge_sq=2)
>>> result = solve_colgen(space, rectangle(space, 2, 2, conormal="up"))
>>> result.status, round(result.objective, 9)
('optimal', 18.0)
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from tumcheck.colgen.certificates import restricted_model
from tumcheck.colgen.costs import QuadrangleCosts
from tumcheck.colgen.fans import DEFAULT_BLOCK_PAIRS, EdgeFans
from tumcheck.colgen.master import KIND_QUADRANGLE, KIND_TRIANGLE, RelaxedMaster
from tumcheck.colgen.orbits import MasterOrbits, SymmetryBroken, instance_group, vertex_on_support
from tumcheck.colgen.pricing import price_dictionary
from tumcheck.colgen.region import DEFAULT_FLAT_DEPTH, DEFAULT_PARTNERS_PER_LEAK, check_growth
from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.solve import DEFAULT_TOLERANCE, SolveResult, check_integrality

__all__ = ["ColumnGenerationResult", "solve_colgen"]


@dataclass
class ColumnGenerationResult(SolveResult):
    """A :class:`~tumcheck.solve.SolveResult` with the column generation's numbers in ``details``."""

    details: dict[str, Any] = field(default_factory=dict)


def solve_colgen(
    space: TriangleSpace,
    boundary,
    energy: str = "willmore",
    *,
    cost: np.ndarray | None = None,
    area_weight: float | None = None,
    drop_flat_folds: bool = False,
    time_limit: float | None = None,
    progress: bool = False,
    tol: float = DEFAULT_TOLERANCE,
    pricing_tolerance: float = 1e-9,
    final_pricing: Literal["exact", "full", "bound"] = "exact",
    flat_depth: int = DEFAULT_FLAT_DEPTH,
    partners_per_leak: int = DEFAULT_PARTNERS_PER_LEAK,
    max_rounds: int | None = None,
    extension: Literal["area", "zero"] = "area",
    block_pairs: int = DEFAULT_BLOCK_PAIRS,
    fans: EdgeFans | None = None,
    symmetry: bool = True,
) -> ColumnGenerationResult:
    """The LP relaxation (9) by row and column generation, with the final pricing round as proof.

    See the module docstring for the master problem and the stopping proof.
    ``energy`` / ``area_weight`` as in :func:`tumcheck.energy.objective`, or an
    explicit ``cost`` vector in the full model's column order.  The result is
    a :class:`~tumcheck.solve.SolveResult` on the restricted model (all
    triangles, the generated quadrangles) with the same exact integrality and
    vertex check as the HiGHS path; ``details`` holds ``rounds``,
    ``region_triangles`` (``region``: their ids), ``generated_quadrangles``, ``dictionary_quadrangles``,
    ``quadrangle_ids`` (canonical ids of the model's quadrangles),
    ``pricing_rounds`` (dictionary-wide pricing passes; more than one when one
    found negative columns, e.g. for costs below 0), ``final_pricing``
    (:meth:`PricingRound.as_dict`: minimum reduced cost, Lagrangian bound),
    ``duals`` (row duals; the extension outside the region), ``lower_bound`` (the best
    master optimum: a proven lower bound of (9) when no cost is negative, also
    when a time limit stops the loop; else ``None``) and ``history`` (one entry per
    master solve: ``master_objective``, a lower bound of (9) while every cost
    is ``>= 0``; ``region_triangles``, ``generated_quadrangles``, ``leaks``
    and the cumulative ``simplex_iterations``).

    ``max_rounds`` (default: no limit) stops the loop with status
    ``"iteration_limit"``.  A run stopped by it or by ``time_limit`` after at
    least one master solve carries in ``dual`` the duals of its best master,
    extended outside the region: their Lagrangian bound of (9), computed
    exactly, is the certificate's (:func:`tumcheck.optimality.optimality_certificate`).

    ``flat_depth`` and ``partners_per_leak`` set how far the region grows at a
    leak (module docstring).  They change the path, never the optimum or its
    proof.  The defaults (0, 4) are the one setting measured within 1.4x of the
    fastest on every benchmark instance, in boxes the boundary fills as in boxes
    much wider than it (README, performance table); larger values are for
    experiments.

    ``extension`` sets the duals of the flags outside the region, in the
    frontier costs and the final pricing: ``"area"`` (default) a third of
    each triangle's cost on each of its flags, ``"zero"`` 0 (the same when
    the energy has no area term).  Both prove the same optimum; with an area
    term ``"area"`` makes leaks cost and keeps the region near the surface.

    ``symmetry`` (default True): when the instance is invariant under lattice
    maps of the box (:func:`~tumcheck.colgen.orbits.instance_group`; not with an
    explicit ``cost``), the master is solved on their orbits and the region
    grows by whole orbits (:mod:`tumcheck.colgen.orbits`); the answer is a
    vertex found on the support of the symmetric optimum, and the proof is
    the same final pricing.  ``details["symmetries"]`` names the maps used
    (``[]`` for none), ``details["master_orbit_columns"]`` counts the master's
    columns, ``details["vertex"]`` how the vertex was found; a map that fails on a quadrangle
    (``details["symmetry_dropped"]``) makes the run start again without the group.
    """
    if boundary.space != space:
        raise InputError(f"boundary {boundary.name!r} belongs to {boundary.space}, not to {space}")
    if final_pricing not in ("exact", "full", "bound"):
        raise InputError(f"unknown final_pricing {final_pricing!r}: expected 'exact', 'full' or 'bound'")
    check_growth(flat_depth, partners_per_leak)
    if extension not in ("area", "zero"):
        raise InputError(f"unknown extension {extension!r}: expected 'area' or 'zero'")
    from tumcheck.boundary import rhs_d

    start = time.perf_counter()
    fans = EdgeFans(space, drop_flat_folds) if fans is None else fans
    costs = QuadrangleCosts(fans, energy, cost=cost, area_weight=area_weight)
    rhs = rhs_d(boundary)
    fixed = boundary.fixed_triangles
    orbits = None
    if symmetry and cost is None:
        elements, _ = instance_group(space, rhs, fixed, costs.triangle, {}, whole=False)
        orbits = MasterOrbits(fans, costs, elements) if elements else None
    run = dict(
        space=space,
        boundary=boundary,
        fans=fans,
        costs=costs,
        rhs=rhs,
        fixed=fixed,
        extension=extension,
        flat_depth=flat_depth,
        partners_per_leak=partners_per_leak,
        time_limit=time_limit,
        max_rounds=max_rounds,
        progress=progress,
        tol=tol,
        pricing_tolerance=pricing_tolerance,
        final_pricing=final_pricing,
        block_pairs=block_pairs,
        start=start,
    )
    if orbits is not None:
        try:
            return _solve(orbits=orbits, **run)
        except SymmetryBroken as broken:
            # The time limit counts from ``start``: the retry gets what is left of it.
            result = _solve(orbits=None, **run)
            result.details["symmetry_dropped"] = str(broken)
            return result
    return _solve(orbits=None, **run)


def _solve(
    *,
    space: TriangleSpace,
    boundary,
    fans: EdgeFans,
    costs: QuadrangleCosts,
    rhs: np.ndarray,
    fixed: np.ndarray,
    extension: str,
    flat_depth: int,
    partners_per_leak: int,
    time_limit: float | None,
    max_rounds: int | None,
    progress: bool,
    tol: float,
    pricing_tolerance: float,
    final_pricing: str,
    block_pairs: int,
    start: float,
    orbits: MasterOrbits | None,
) -> ColumnGenerationResult:
    """The loop of :func:`solve_colgen` on its validated arguments and data (``start``: when the call began)."""
    timings: dict[str, float] = {}
    # A negative triangle cost gets no share: the extension stays feasible for the outside columns.
    outside = np.maximum(costs.triangle, 0.0) / 3.0 if extension == "area" else None
    master = RelaxedMaster(fans, costs, rhs, fixed, flat_depth, partners_per_leak, outside, orbits)
    master.add_triangles(fixed)
    timings["setup"] = time.perf_counter() - start

    def remaining() -> float | None:
        return None if time_limit is None else time_limit - (time.perf_counter() - start)

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(desc="row/column generation", unit="round")
    status, message, rounds, final, pricing_rounds = "error", "", 0, None, 0
    solve_time = grow_time = price_time = 0.0
    history: list[dict[str, Any]] = []
    # Only a run that can stop early keeps a dual for its bound (a copy of the master's duals per better round).
    keep_bound = time_limit is not None or max_rounds is not None
    best_bound: tuple[float, np.ndarray | None] = (-np.inf, None)
    try:
        while max_rounds is None or rounds < max_rounds:
            left = remaining()
            if left is not None and left <= 0:
                status, message = "time_limit", f"time limit of {time_limit:g} s reached in round {rounds}"
                break
            rounds += 1
            t0 = time.perf_counter()
            status, message = master.solve(left)
            solve_time += time.perf_counter() - t0
            if status != "optimal":
                if status == "infeasible":
                    message = (
                        f"no surface in the dictionary spans boundary {boundary.name!r}: the LP relaxation is "
                        f"infeasible (its relaxation over {int(master.in_region.sum())} region triangles, with every "
                        "quadrangle among them and the frontier columns, is infeasible, reported by HiGHS)"
                    )
                elif status == "time_limit":
                    message = f"time limit of {time_limit:g} s reached in round {rounds}"
                break
            x_master = master.primal()
            objective = float(master.highs.getInfo().objective_function_value)
            if keep_bound and objective > best_bound[0]:
                # The best round's duals: whatever stops the loop later, they give a Lagrangian bound of (9).
                best_bound = (objective, master.duals().copy())
            t0 = time.perf_counter()
            used = master.used_frontier(x_master, pricing_tolerance)
            price_time += time.perf_counter() - t0
            history.append(
                {
                    "round": rounds,
                    "master_objective": objective,
                    "region_triangles": int(master.in_region.sum()),
                    "generated_quadrangles": int(master.generated),
                    "leaks": int(len(used)),
                    "simplex_iterations": int(master.simplex_iterations),
                }
            )
            if bar is not None:
                bar.set_postfix_str(
                    f"bound {history[-1]['master_objective']:.8g}, region "
                    f"{history[-1]['region_triangles']} triangles, {len(used)} leaks",
                    refresh=False,
                )
                bar.update(1)  # redraws at most every mininterval (the CLI sets 30 s for a log file)
            if len(used):
                t0 = time.perf_counter()
                master.grow(used)
                grow_time += time.perf_counter() - t0
                continue
            # The region's quadrangles left out as dominated are priced here: the final round below
            # skips every quadrangle between region triangles.
            t0 = time.perf_counter()
            duals = master.full_duals(master.duals())
            pool_min, pool_argmin = master.price_pool(duals, -pricing_tolerance)
            price_time += time.perf_counter() - t0
            if pool_min < -pricing_tolerance:
                continue
            final = price_dictionary(
                fans,
                costs,
                duals,
                rhs,
                fixed,
                threshold=-pricing_tolerance,
                mode=final_pricing,
                limit=10_000,
                block_pairs=block_pairs,
                master=master.in_region,
            )
            if pool_min < final.min_reduced_cost:
                final = dataclasses.replace(final, min_reduced_cost=pool_min, argmin=("quadrangle", pool_argmin))
            price_time += final.seconds
            pricing_rounds += 1
            if final.negative_quadrangles.size or final.negative_triangles.size:
                master.add_columns_priced(final.negative_quadrangles, final.negative_triangles)
                continue
            status = "optimal"
            break
        else:
            status, message = "iteration_limit", f"no convergence in {max_rounds} rounds"
    finally:
        if bar is not None:
            bar.close()
    timings.update({"solve": solve_time, "grow": grow_time, "pricing": price_time})
    kind = master.col_kind.view
    ref = master.col_ref.view
    quad_cols = np.flatnonzero(kind == KIND_QUADRANGLE)
    order = np.argsort(ref[quad_cols], kind="stable")
    quad_cols = quad_cols[order]
    ids = ref[quad_cols]
    if orbits is not None:
        # The model holds every member of the generated orbits; each takes its representative's value.
        ids, quad_values = orbits.spread_quadrangles(ids, x_master[quad_cols] if status == "optimal" else 0.0 * ids)
    t0 = time.perf_counter()
    model = restricted_model(fans, costs, boundary, ids, boundary.name)
    timings["model"] = time.perf_counter() - t0
    details: dict[str, Any] = {
        "rounds": rounds,
        "region_triangles": int(master.in_region.sum()),
        "region": np.flatnonzero(master.in_region),
        "master_rows": int(master.row_flag.size),
        "master_columns": int(master.col_kind.size),
        "generated_quadrangles": int(len(ids)),
        "dominated_quadrangles": master.pooled,
        "dictionary_quadrangles": int(fans.n_quadrangles),
        "quadrangle_ids": ids,
        "simplex_iterations": master.simplex_iterations,
        "final_pricing": final.as_dict() if final is not None else None,
        "pricing_rounds": pricing_rounds,
        "flat_depth": flat_depth,
        "partners_per_leak": partners_per_leak,
        "history": history,
        "symmetries": [] if orbits is None else orbits.names,
        "master_orbit_columns": int(master.col_kind.size),
    }
    empty = np.zeros(0, dtype=np.int64)
    result = ColumnGenerationResult(
        status,
        message,
        None,
        None,
        empty,
        empty,
        None,
        timings,
        "row/column generation (HiGHS dual simplex master)",
        model,
        master.simplex_iterations,
        details=details,
    )
    if status == "infeasible":
        result.infeasibility = message
    # Every master is a relaxation of (9) while no cost is negative (the dropped outside columns cost >= 0):
    # its optimum is a proven lower bound, whatever stopped the loop.
    nonnegative = costs.lower_bound >= 0 and bool(np.all(costs.triangle >= 0))
    proven = [h["master_objective"] for h in history] if nonnegative else []
    details["lower_bound"] = max(proven) if proven else None
    if status in ("time_limit", "iteration_limit") and best_bound[1] is not None:
        # The master is a relaxation of (9), so its optimum bounds (9) from below; its duals, extended, say so in a
        # form a certificate re-checks exactly (tumcheck.optimality).
        result.dual = master.full_duals(best_bound[1])
        details["bound_round_objective"] = best_bound[0]
    if status in ("time_limit", "iteration_limit") and proven:
        result.message += (
            f"; lower bound of the LP relaxation (9), the best master's optimum in floating point: "
            f"{details['lower_bound']:.10g}"
        )
    if status == "optimal":
        # The last round's primal point and full duals: the master has not changed since.
        x = np.zeros(model.n_cols)
        tri_cols = np.flatnonzero(kind == KIND_TRIANGLE)
        details["duals"] = duals
        result.dual = np.asarray(duals, dtype=np.float64)
        t0 = time.perf_counter()
        if orbits is None:
            x[ref[tri_cols]] = x_master[tri_cols]
            x[space.n_oriented :] = x_master[quad_cols]
        else:
            # The symmetric optimum is in general no vertex: the LP on its support gives one, no costlier.
            x[: space.n_oriented] = orbits.spread_triangles(ref[tri_cols], x_master[tri_cols], space.n_oriented)
            x[space.n_oriented :] = quad_values
            vertex, vertex_message = vertex_on_support(model, x, pricing_tolerance, duals)
            details["vertex"] = vertex_message
            if vertex is not None:
                x = vertex
            else:
                result.message = f"no vertex found on the symmetric optimum's support ({vertex_message}); "
        result.x = x
        result.objective = float(model.cost @ x)
        result.integrality = check_integrality(model, x, tol=tol)
        timings["check"] = time.perf_counter() - t0
        result.triangles = np.flatnonzero(x[: space.n_oriented] > tol)
        result.quadrangles = np.flatnonzero(x[space.n_oriented :] > tol)
        bound = final.lagrangian_bound
        result.message = (result.message if orbits is not None and vertex is None else "") + (
            f"optimal: {rounds} rounds, region of {details['region_triangles']} triangles, {len(ids)} of "
            f"{fans.n_quadrangles} quadrangles generated"
            + (
                ""
                if orbits is None
                else f" (master on the orbits of {orbits.order} lattice maps: {details['master_orbit_columns']} "
                "columns)"
            )
            + f"; final pricing ({final.mode}) over the whole dictionary "
            f"({final.priced} quadrangles priced, {final.bounded} certified by their edge's bound): "
            f"min reduced cost {final.min_reduced_cost:.3g} >= -{pricing_tolerance:g}, Lagrangian bound "
            f"{bound:.12g} (objective - bound = {result.objective - bound:.3g})"
        )
    timings["total"] = time.perf_counter() - start
    return result
