"""The ILP (8) by HiGHS's branch and cut, its integrality gap to the relaxation, and :func:`solve`.

:func:`solve` builds the model and solves the LP relaxation and, when asked (``ilp``) or when the relaxation's
optimum is fractional (``gap``), the ILP too.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Literal

import numpy as np

from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.solve.exact import DEFAULT_TOLERANCE
from tumcheck.solve.highs import _result, _status, load_model, new_highs, run_interruptibly
from tumcheck.solve.lp import solve_lp
from tumcheck.solve.model import Model, build_model
from tumcheck.solve.result import GapReport, SolveResult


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
    fractional = len(lp.integrality.fractional) if lp.integrality else None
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
        # Column generation depends on this package, not the other way round: tumcheck.methods dispatches.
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
