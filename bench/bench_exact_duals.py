"""Benchmark: exact duals of an optimal basis, by refinement (float LU + exact residuals) against elimination over QQ.

For each instance the LP is solved with its basis kept, then ``B^T y = c_B``
(the costs as the exact rationals of their float64 values) is solved exactly
twice, in fresh processes, one after the other:

* **refined**: :func:`tumcheck.rational.refined_solve`, what
  :func:`tumcheck.solve.exact_duals` does first;
* **elimination**: :func:`tumcheck.solve.exact_solve` (singleton peeling, then
  sympy's sparse RREF over QQ on the core), what it did before; stopped after
  ``--timeout`` seconds.

Both answers are compared entry by entry when both finish.  Times are CPU
seconds of the worker process (``time.process_time``), medians of
``--repeats`` fresh-process runs; the ratio is elimination / refined.
Instances: ``full:`` the full model of a face-hunt spec, ``colgen:`` the
restricted model column generation ends on.

Usage::

    python bench/bench_exact_duals.py
    python bench/bench_exact_duals.py --repeats 3 --timeout 900
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import statistics
import time

INSTANCES = [
    ("full", (3, 3, 1), 6, "rect:1x1+1+1@0", "outward"),
    ("colgen", (3, 3, 1), 6, "rect:1x1+1+1@0", "outward"),
    ("full", (3, 3, 2), 5, "circle:1.5+1.5+1.5", "up"),
    ("colgen", (4, 4, 2), 24, "rect:4x4", "up"),
]


def _system(kind, shape, max_edge_sq, boundary, conormal):
    from fractions import Fraction

    import numpy as np

    from tumcheck.boundary import parse_boundary
    from tumcheck.lattice import TriangleSpace
    from tumcheck.solve import BASIS_BASIC, build_model, solve_lp

    space = TriangleSpace(shape, max_edge_sq)
    b = parse_boundary(space, boundary, conormal)
    if kind == "colgen":
        from tumcheck.colgen import solve_colgen

        model = solve_colgen(space, b).model
    else:
        model = build_model(space, b)
    lp = solve_lp(model, keep_basis=True)
    col_status, row_status = lp.basis
    cols = np.flatnonzero(col_status == BASIS_BASIC)
    rows = np.setdiff1d(np.arange(model.n_rows), np.flatnonzero(row_status == BASIS_BASIC))
    system = model.matrix.matrix.astype(np.int64)[rows][:, cols].T
    return system, [Fraction(float(model.cost[j])) for j in cols], model.n_rows, model.n_cols


def _worker(method, instance, queue):
    system, rhs, n_rows, n_cols = _system(*instance)
    start = time.process_time()
    if method == "refined":
        from tumcheck.rational import refined_solve

        y = refined_solve(system, rhs)
    else:
        from tumcheck.solve import exact_solve

        y = exact_solve(system, rhs).solution
    queue.put((time.process_time() - start, None if y is None else [str(v) for v in y], system.shape[0], n_cols))


def _run(method, instance, timeout):
    ctx = mp.get_context("spawn")
    queue = ctx.Queue()
    process = ctx.Process(target=_worker, args=(method, instance, queue))
    process.start()
    try:
        return queue.get(timeout=timeout)
    except Exception:  # the queue's Empty: out of time
        return None
    finally:
        process.terminate()
        process.join()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds per elimination run (and its setup)")
    args = parser.parse_args(argv)
    print("| instance | basis size | refined (CPU s) | elimination (CPU s) | elimination / refined | same y |")
    print("| --- | --- | --- | --- | --- | --- |")
    for instance in INSTANCES:
        kind, shape, k, boundary, conormal = instance
        refined = [_run("refined", instance, None) for _ in range(args.repeats)]
        eliminated = [_run("elimination", instance, args.timeout) for _ in range(args.repeats)]
        r_time = statistics.median(t for t, *_ in refined)
        size = refined[0][2]
        finished = [e for e in eliminated if e is not None]
        if len(finished) == len(eliminated):
            e_time = statistics.median(t for t, *_ in finished)
            e_text, ratio = f"{e_time:.2f}", f"{e_time / r_time:.2g}x"
            same = "yes" if all(e[1] == refined[0][1] for e in finished) else "NO"
        else:
            e_text, ratio, same = f"> {args.timeout:g} (stopped)", f"> {args.timeout / r_time:.3g}x", "-"
        name = f"{kind}: {shape} k{k} {boundary} {conormal} ({refined[0][3]} columns)"
        print(f"| {name} | {size} | {r_time:.2f} | {e_text} | {ratio} | {same} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
