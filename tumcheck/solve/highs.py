"""HiGHS: the instance, the model passed to it, an interruptible run, and its answer read back.

:func:`new_highs` creates an instance (its banner silenced, its log on with :func:`show_solver_log`),
:func:`load_model` passes a :class:`~tumcheck.solve.model.Model`, :func:`set_basis` a starting basis,
:func:`run_interruptibly` runs it so that Ctrl-C stops it.  The answer is read back into a
:class:`~tumcheck.solve.result.SolveResult` with the exact check; an infeasible one gets its reason, with a
Farkas certificate checked exactly when HiGHS gives a dual ray.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from tumcheck.solve.exact import check_integrality
from tumcheck.solve.model import Model
from tumcheck.solve.result import SolveResult, Status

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
                spinner.update(0)  # a redraw, at most every mininterval (the CLI sets 30 s for a log file)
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


def solve_arrays(matrix, rhs, cost, lower, upper, *, time_limit, verbose, label, progress):
    """HiGHS's dual simplex on ``min cost.x  s.t.  matrix x = rhs,  lower <= x <= upper`` (``matrix`` CSC).

    Returns ``(status, message, objective, x, row duals, simplex iterations, the Highs object)``; ``x`` and
    the duals are ``None`` where HiGHS has none.  The orbit LPs of :mod:`tumcheck.symmetry`,
    :mod:`tumcheck.orbit_lp` and :mod:`tumcheck.colgen.orbits` are solved this way.
    """
    highs = new_highs(verbose, time_limit)
    empty_i, empty_f = np.zeros(0, dtype=np.int32), np.zeros(0)
    highs.addRows(len(rhs), rhs, rhs, 0, empty_i, empty_i, empty_f)
    _add_columns(highs, matrix, cost, lower, upper)
    for option, value in (("presolve", "off"), ("solver", "simplex"), ("simplex_strategy", 1)):
        highs.setOptionValue(option, value)
    return _run_arrays(highs, label, progress)


def resolve_with_columns(highs, matrix, cost, lower, upper, *, time_limit, label, progress):
    """Add the columns of ``matrix`` (CSC, one row per row of ``highs``) and re-solve from the current basis.

    ``highs`` comes from :func:`solve_arrays`; ``time_limit`` counts from this call.  Returns what
    :func:`solve_arrays` returns, with this solve's simplex iterations.
    """
    _add_columns(highs, matrix, cost, lower, upper)
    # HiGHS compares its limit with the run time accumulated over every run of the instance.
    limit = np.inf if time_limit is None else highs.getRunTime() + max(float(time_limit), 0.0)
    highs.setOptionValue("time_limit", float(limit))
    return _run_arrays(highs, label, progress)


def _add_columns(highs, matrix, cost, lower, upper) -> None:
    highs.addCols(
        len(cost),
        np.asarray(cost, dtype=np.float64),
        np.asarray(lower, dtype=np.float64),
        np.asarray(upper, dtype=np.float64),
        int(matrix.nnz),
        matrix.indptr[:-1].astype(np.int32),
        matrix.indices.astype(np.int32),
        matrix.data.astype(np.float64),
    )


def _run_arrays(highs, label, progress):
    run_interruptibly(highs, label if progress else None)
    status, message = _status(highs)
    info = highs.getInfo()
    solution = highs.getSolution()
    x = np.asarray(solution.col_value) if int(info.primal_solution_status) == 2 else None
    y = np.asarray(solution.row_dual) if int(info.dual_solution_status) >= 1 else None
    return status, message, float(info.objective_function_value), x, y, int(info.simplex_iteration_count), highs
