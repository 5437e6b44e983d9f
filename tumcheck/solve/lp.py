"""The LP relaxation (9)/(10) (or the B LP) by HiGHS's dual simplex or interior point with crossover."""

from __future__ import annotations

import time
from typing import Literal

import numpy as np

from tumcheck.errors import InputError
from tumcheck.solve.exact import DEFAULT_TOLERANCE
from tumcheck.solve.highs import _result, _status, load_model, new_highs, run_interruptibly, set_basis
from tumcheck.solve.model import Model
from tumcheck.solve.result import SolveResult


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
