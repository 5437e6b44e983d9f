"""Benchmark: exploring an optimal face with 200 directions, warm-started, against the one LP solve and 200 cold solves.

One run, one process, one instance (default: the circle of radius 1.5 at
``z = 0`` in ``(3, 3, 2)`` with ``max_edge_sq = 5``, conormal ``up``, Willmore
energy; about 150k columns).  Three timings, each as CPU time of this process
(``time.process_time``; the machine may be shared, so ratios within the run are
what counts) and wall time:

* **one LP**: :func:`tumcheck.solve.solve_lp` with the basis kept (HiGHS load +
  dual simplex; the exact integrality check excluded);
* **warm**: the face's own LP (:func:`tumcheck.faces.restrict_to_face`: the
  free columns, the rows they touch, the fixed columns moved to the right-hand
  side) loaded into HiGHS once, then ``--directions`` seeded random
  directions over the free columns, each a cost change and a primal simplex
  re-solve from the current basis (what :func:`~tumcheck.faces.explore_face` does);
* **cold**: the same directions, each in a fresh HiGHS with the whole model
  (load, the non-free columns fixed, cost, solve from scratch), and, beside
  it, each in a fresh HiGHS with the face's own LP.

The exact part of :func:`tumcheck.faces.explore_face` (exact duals, support
probe, exact vertex checks) is timed separately and reported beside them.

Usage::

    python bench/bench_faces.py
    python bench/bench_faces.py --shape 3 3 2 --max-edge-sq 5 --boundary circle:1.5+1.5+1.5 --directions 200
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
from bench_solve import add_instance_arguments


def _clock():
    return time.process_time(), time.perf_counter()


def _since(start):
    cpu, wall = _clock()
    return cpu - start[0], wall - start[1]


def main(argv=None) -> int:
    from tumcheck.faces import _highs_for_face, explore_face, restrict_to_face
    from tumcheck.fig5 import face_model
    from tumcheck.solve import load_model, new_highs, solve_lp

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_instance_arguments(parser, (3, 3, 2), 5, "circle:1.5+1.5+1.5")
    parser.add_argument("--directions", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    spec = {
        "shape": args.shape,
        "max_edge_sq": args.max_edge_sq,
        "boundary": args.boundary,
        "conormal": args.conormal,
        "energy": "willmore",
    }
    model, cost = face_model(spec)
    print(f"instance: {spec}, {model.n_rows} rows x {model.n_cols} columns; load average {os.getloadavg()[0]:.2f}")
    start = _clock()
    lp = solve_lp(model, keep_basis=True)
    one_cpu, one_wall = _since(start)
    check = lp.timings.get("check", 0.0)
    print(
        f"one LP solve: {one_cpu - check:.3f} s CPU (exact check {check:.3f} s excluded), {one_wall - check:.3f} s wall"
    )

    start = _clock()
    face = explore_face(lp, cost=cost, directions=0, coordinate=False)
    exact_cpu, exact_wall = _since(start)
    free = face.free
    print(
        f"exact face (duals, support probe, dimension): {exact_cpu:.3f} s CPU, {exact_wall:.3f} s wall; "
        f"{len(free)} free columns, dimension <= {face.dimension_bound}, {face.method}"
    )
    fixed = np.setdiff1d(np.arange(model.n_cols), free)
    values = np.zeros(model.n_cols)
    values[face.ones] = 1.0
    rng = np.random.default_rng(args.seed)
    directions = [rng.standard_normal(len(free)) for _ in range(args.directions)]
    idx = free.astype(np.int32)

    fixed_values = {int(j): 1 for j in face.ones}
    local = np.arange(len(free), dtype=np.int32)

    start = _clock()
    reduced = restrict_to_face(model, free, fixed_values)
    highs = _highs_for_face(reduced)
    optima = []
    for w in directions:
        highs.changeColsCost(local.size, local, w)
        highs.run()
        optima.append(highs.getInfo().objective_function_value)
    warm_cpu, warm_wall = _since(start)

    start = _clock()
    cold_face = []
    for w in directions:
        h = new_highs(False)
        load_model(h, reduced)
        h.setOptionValue("presolve", "off")
        h.changeColsCost(local.size, local, w)
        h.run()
        cold_face.append(h.getInfo().objective_function_value)
    cold_face_cpu, cold_face_wall = _since(start)

    start = _clock()
    cold = []
    for w in directions:
        h = new_highs(False)
        load_model(h, model)
        h.setOptionValue("presolve", "off")
        h.changeColsBounds(len(fixed), fixed.astype(np.int32), values[fixed], values[fixed])
        h.changeColsCost(model.n_cols, np.arange(model.n_cols, dtype=np.int32), np.zeros(model.n_cols))
        h.changeColsCost(idx.size, idx, w)
        h.run()
        cold.append(h.getInfo().objective_function_value)
    cold_cpu, cold_wall = _since(start)
    agree = np.allclose(optima, cold, atol=1e-7) and np.allclose(optima, cold_face, atol=1e-7)
    base = one_cpu - check
    print(
        f"{args.directions} directions warm-started: {warm_cpu:.3f} s CPU ({warm_cpu / base:.2f}x the one LP), "
        f"{warm_wall:.3f} s wall"
    )
    print(
        f"{args.directions} cold solves: {cold_cpu:.3f} s CPU ({cold_cpu / base:.2f}x the one LP, "
        f"{cold_cpu / warm_cpu:.1f}x warm), {cold_wall:.3f} s wall"
    )
    print(
        f"{args.directions} cold solves of the face's own LP: {cold_face_cpu:.3f} s CPU "
        f"({cold_face_cpu / base:.2f}x the one LP), {cold_face_wall:.3f} s wall"
    )
    print(f"direction optima agree (warm vs cold, 1e-7): {agree}; load average {os.getloadavg()[0]:.2f}")
    return 0 if agree else 1


if __name__ == "__main__":
    raise SystemExit(main())
