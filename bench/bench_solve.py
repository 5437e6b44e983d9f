"""Benchmark: the LP relaxation (9) by HiGHS's dual simplex, against CLP's dual simplex (cylp), in one run.

Default instance (the issue's): ``shape=(4, 4, 2)``, ``max_edge_sq=9``, the
4 x 4 square at ``z = 0`` with conormal ``up``, Willmore energy -- about 1.8
million columns.  Each solver runs in its own fresh process, so that the peak
resident memory (``ru_maxrss``) of each is its own: build + pass + solve for
HiGHS (tumcheck's :func:`tumcheck.solve.solve_lp`), build + load + ``dual()``
for CLP on the same arrays.  Both answers go through the same exact
integrality check, and the optima must agree.

``--ladder`` then climbs a ladder of larger spaces with HiGHS alone (a time
limit of ``--ladder-time`` seconds per instance, build included, and a memory
cap of ``--ladder-memory`` GB checked against tumcheck's estimate before the
build) and reports the largest instance solved to optimality.

Usage::

    python bench/bench_solve.py                    # HiGHS vs CLP on the default instance
    python bench/bench_solve.py --shape 3 3 2 --max-edge-sq 5 --boundary rect:2x2
    python bench/bench_solve.py --ladder           # also the ladder (long: up to 10 min per rung)
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import queue
import resource
import sys
import time

# Rungs in increasing column count (1.8, 3.3, 5.1, 5.3, 6.3, 9.9, 14.2, 19.3, 22.1, 25.2 million); the
# last is above 16 GB by tumcheck's estimate and is refused there.
LADDER = [
    ((4, 4, 2), 9, "rect:4x4"),
    ((5, 5, 2), 9, "rect:4x4"),
    ((6, 6, 2), 9, "rect:4x4"),
    ((4, 4, 4), 9, "rect:4x4"),
    ((5, 5, 3), 9, "rect:4x4"),
    ((6, 6, 3), 9, "rect:4x4"),
    ((7, 7, 3), 9, "rect:4x4"),
    ((8, 8, 3), 9, "rect:4x4"),
    ((9, 8, 3), 9, "rect:4x4"),
    ((9, 9, 3), 9, "rect:4x4"),
]


def _peak_gb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 / 1e9


def _model(shape, max_edge_sq, boundary, conormal):
    from tumcheck.boundary import parse_boundary
    from tumcheck.lattice import TriangleSpace
    from tumcheck.solve import build_model

    space = TriangleSpace(tuple(shape), max_edge_sq)
    start = time.perf_counter()
    model = build_model(space, parse_boundary(space, boundary, conormal), "willmore")
    return model, time.perf_counter() - start


def run_highs(shape, max_edge_sq, boundary, conormal, method="simplex", time_limit=None) -> dict:
    from tumcheck.solve import solve_lp

    model, build = _model(shape, max_edge_sq, boundary, conormal)
    remaining = None if time_limit is None else max(time_limit - build, 0.0)
    result = solve_lp(model, method=method, time_limit=remaining)
    report = result.integrality
    return {
        "solver": f"HiGHS {method}",
        "n_rows": model.n_rows,
        "n_cols": model.n_cols,
        "build": build,
        "load": result.timings.get("pass", 0.0),
        "solve": result.timings.get("solve", 0.0),
        "status": result.status,
        "objective": result.objective,
        "iterations": result.iterations,
        "integral": bool(report and report.integral),
        "check": report.message if report else result.message,
        "peak_gb": _peak_gb(),
    }


def run_clp(shape, max_edge_sq, boundary, conormal) -> dict:
    import numpy as np
    from cylp.cy import CyClpSimplex
    from cylp.cy.CyCoinPackedMatrix import CyCoinPackedMatrix

    from tumcheck.solve import check_integrality

    model, build = _model(shape, max_edge_sq, boundary, conormal)
    start = time.perf_counter()
    coo = model.matrix.matrix.tocoo()
    matrix = CyCoinPackedMatrix(True, coo.row.astype(np.int32), coo.col.astype(np.int32), coo.data.astype(float))
    clp = CyClpSimplex()
    rhs = model.rhs.astype(float)
    clp.loadProblem(matrix, model.lower, model.upper, model.cost, rhs, rhs)
    clp.logLevel = 0
    load = time.perf_counter() - start
    start = time.perf_counter()
    status = clp.dual()
    solve = time.perf_counter() - start
    x = np.asarray(clp.primalVariableSolution, dtype=float)
    report = check_integrality(model, x) if status == "optimal" else None
    return {
        "solver": "CLP dual simplex",
        "n_rows": model.n_rows,
        "n_cols": model.n_cols,
        "build": build,
        "load": load,
        "solve": solve,
        "status": status,
        "objective": float(clp.objectiveValue) if status == "optimal" else None,
        "iterations": int(clp.iteration),
        "integral": bool(report and report.integral),
        "check": report.message if report else status,
        "peak_gb": _peak_gb(),
    }


def _child(results, function, args) -> None:
    results.put(function(*args))


def in_fresh_process(function, *args, timeout=None) -> dict:
    """Run ``function(*args)`` in a new spawned process (its own peak memory); a failure record if it dies."""
    context = mp.get_context("spawn")
    results = context.Queue()
    process = context.Process(target=_child, args=(results, function, args))
    process.start()
    deadline = None if timeout is None else time.monotonic() + timeout
    try:
        while True:
            try:
                return results.get(timeout=1.0)
            except queue.Empty:
                if not process.is_alive():
                    return {"status": f"failed: the process died (exit code {process.exitcode})"}
                if deadline is not None and time.monotonic() > deadline:
                    return {"status": f"failed: no answer within {timeout:g} s"}
    finally:
        if process.is_alive():
            process.terminate()
        process.join()


def _line(r: dict) -> str:
    objective = "-" if r.get("objective") is None else f"{r['objective']:.10g}"
    return (
        f"{r['solver']:<22} {r['n_rows']:>8} x {r['n_cols']:<9} build {r['build']:6.2f} s  load {r['load']:5.2f} s  "
        f"solve {r['solve']:7.2f} s  total {r['build'] + r['load'] + r['solve']:7.2f} s  peak {r['peak_gb']:5.2f} GB  "
        f"{r['status']}  objective {objective}  iterations {r['iterations']}"
    )


def compare(shape, max_edge_sq, boundary, conormal, ipm: bool) -> int:
    print(f"instance: shape {tuple(shape)}, max_edge_sq {max_edge_sq}, {boundary} (conormal {conormal}), Willmore")
    highs = in_fresh_process(run_highs, shape, max_edge_sq, boundary, conormal)
    print(_line(highs))
    print(f"  {highs['check']}")
    clp = in_fresh_process(run_clp, shape, max_edge_sq, boundary, conormal)
    print(_line(clp))
    print(f"  {clp['check']}")
    if ipm:
        highs_ipm = in_fresh_process(run_highs, shape, max_edge_sq, boundary, conormal, "ipm")
        print(_line(highs_ipm))
    same = highs["status"] == clp["status"] == "optimal" and abs(highs["objective"] - clp["objective"]) <= 1e-7 * max(
        1.0, abs(clp["objective"])
    )
    ratio_solve = highs["solve"] / clp["solve"]
    ratio_total = (highs["build"] + highs["load"] + highs["solve"]) / (clp["build"] + clp["load"] + clp["solve"])
    print(f"same optimum: {same}")
    print(f"ratio HiGHS / CLP: solve {ratio_solve:.2f}, build + load + solve {ratio_total:.2f}")
    total = highs["build"] + highs["load"] + highs["solve"]
    print(f"HiGHS build + solve {total:.2f} s (target <= 15 s): {'met' if total <= 15 else 'MISSED'}")
    return 0 if same else 1


def ladder(conormal: str, time_limit: float, memory_gb: float) -> None:
    from tumcheck.lattice import TriangleSpace
    from tumcheck.solve import estimate_memory

    print(f"ladder: HiGHS dual simplex, {time_limit:g} s per instance (build included), {memory_gb:g} GB")
    largest = None
    failures = 0
    for shape, max_edge_sq, boundary in LADDER:
        estimate = estimate_memory(TriangleSpace(shape, max_edge_sq))
        head = f"shape {shape}, max_edge_sq {max_edge_sq}, {boundary}: estimate {estimate}"
        if estimate.gigabytes > memory_gb:
            print(f"{head}: refused (estimate above {memory_gb:g} GB)")
            break
        start = time.perf_counter()
        r = in_fresh_process(
            run_highs, shape, max_edge_sq, boundary, conormal, "simplex", time_limit, timeout=time_limit + 120
        )
        wall = time.perf_counter() - start
        if "solver" not in r:
            print(f"{head}: {r['status']} after {wall:.0f} s")
            break
        print(f"{head}\n  {_line(r)}")
        if r["peak_gb"] > memory_gb:
            break
        if r["status"] != "optimal":
            # Difficulty is not monotone in size: go on, but stop after two misses in a row.
            failures += 1
            if failures == 2:
                break
            continue
        failures = 0
        largest = (shape, max_edge_sq, boundary, r)
    if largest:
        shape, max_edge_sq, boundary, r = largest
        print(
            f"largest solved within {time_limit:g} s and {memory_gb:g} GB: shape {shape}, max_edge_sq {max_edge_sq}, "
            f"{boundary}: {r['n_cols']} columns, {r['build'] + r['load'] + r['solve']:.1f} s, "
            f"peak {r['peak_gb']:.2f} GB"
        )


def add_instance_arguments(parser, shape=(4, 4, 2), max_edge_sq=9, boundary="rect:4x4", conormal="up") -> None:
    """``--shape``, ``--max-edge-sq``, ``--boundary`` and ``--conormal``, shared by the bench scripts."""
    parser.add_argument("--shape", type=int, nargs=3, default=list(shape))
    parser.add_argument("--max-edge-sq", type=int, default=max_edge_sq)
    parser.add_argument("--boundary", default=boundary)
    parser.add_argument("--conormal", default=conormal)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_instance_arguments(parser)
    parser.add_argument("--ipm", action="store_true", help="also time HiGHS interior point + crossover")
    parser.add_argument("--ladder", action="store_true", help="then find the largest instance solvable in the limits")
    parser.add_argument("--ladder-time", type=float, default=600.0)
    parser.add_argument("--ladder-memory", type=float, default=16.0)
    args = parser.parse_args(argv)
    rc = compare(args.shape, args.max_edge_sq, args.boundary, args.conormal, args.ipm)
    if args.ladder:
        ladder(args.conormal, args.ladder_time, args.ladder_memory)
    return rc


if __name__ == "__main__":
    sys.exit(main())
