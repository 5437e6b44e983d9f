"""Probe: how small can the region of a zero-extension proof be?  The most compact optimal dual of (9).

Column generation proves its optimum with duals ``y`` that are 0 outside its
region (:mod:`tumcheck.colgen`, extension ``"zero"``; the ``"area"``
extension is 0 too when the energy has no area term).  Any optimal dual of
the full model whose support lies in a region ``R`` is such a proof over
``R``.  This script solves the full LP with HiGHS, then the LP

    minimize   sum_f (1 + dist_f) |y_f|
    subject to c_j - (D^T y)_j >= 0      for every column j not fixed,
               L(y) >= optimum - 1e-7    (the Lagrangian bound of y),

where ``dist_f`` is the distance from the centroid of flag ``f``'s triangle
to the nearest triangle of the optimum: the optimal dual that stays closest
to the surface.  It prints how many triangles carry a nonzero dual, by
distance, beside the dictionary's, and re-checks the proof: least reduced
cost and bound.  Compare with the region column generation grows
(``details["region_triangles"]``).

Usage::

    python bench/probe_compact_duals.py                          # (4,4,2), max_edge_sq 9, rect:4x4 up
    python bench/probe_compact_duals.py --shape 6 6 2            # the same square in a wider box (minutes)
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from bench_solve import add_instance_arguments


def compact_duals(shape, max_edge_sq: int, spec: str, conormal: str, energy: str) -> dict:
    import highspy
    import scipy.sparse as sp
    from scipy.spatial import cKDTree

    from tumcheck.boundary import parse_boundary
    from tumcheck.colgen import solve_colgen
    from tumcheck.lattice import TriangleSpace
    from tumcheck.solve import build_model, new_highs, solve_lp

    space = TriangleSpace(tuple(shape), max_edge_sq)
    boundary = parse_boundary(space, spec, conormal)
    model = build_model(space, boundary, energy)
    start = time.perf_counter()
    full = solve_lp(model)
    lp_seconds = time.perf_counter() - start
    optimum = full.objective
    matrix = sp.csc_matrix(model.matrix.matrix, dtype=np.float64)
    centroid = space.points[space.oriented_vertices()].mean(axis=1)
    support = np.flatnonzero(full.x[: space.n_oriented] > 1e-9)
    distance = cKDTree(centroid[support]).query(centroid)[0]
    weight = np.repeat(1.0 + distance, 3)
    fixed = model.fixed
    free = np.setdiff1d(np.arange(model.n_cols), fixed)
    transposed = sp.csr_matrix(matrix.T)[free]
    n = matrix.shape[0]
    # L(y) = y.r + sum_fixed (c_j - D_j^T y) when every other column prices >= 0: linear in y.
    bound_row = np.asarray(model.rhs, dtype=np.float64) - np.asarray(matrix[:, fixed].sum(axis=1)).ravel()
    bound_rhs = optimum - 1e-7 * max(1.0, abs(optimum)) - float(model.cost[fixed].sum())
    rows = sp.vstack(
        [sp.hstack([transposed, -transposed]), sp.csr_matrix(np.concatenate([bound_row, -bound_row])[None, :])]
    ).tocsr()
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = 2 * n, rows.shape[0]
    lp.col_cost_ = np.concatenate([weight, weight])
    lp.col_lower_, lp.col_upper_ = np.zeros(2 * n), np.full(2 * n, np.inf)
    lp.row_lower_ = np.concatenate([np.full(len(free), -np.inf), [bound_rhs]])
    lp.row_upper_ = np.concatenate([model.cost[free], [np.inf]])
    lp.a_matrix_.format_ = highspy.MatrixFormat.kRowwise
    lp.a_matrix_.start_, lp.a_matrix_.index_, lp.a_matrix_.value_ = rows.indptr, rows.indices, rows.data
    highs = new_highs()
    highs.passModel(lp)
    start = time.perf_counter()
    highs.run()
    dual_seconds = time.perf_counter() - start
    status = highs.modelStatusToString(highs.getModelStatus())
    z = np.asarray(highs.getSolution().col_value)
    y = z[:n] - z[n:]
    carrying = np.abs(y.reshape(-1, 3)).max(axis=1) > 1e-9
    reduced = model.cost - matrix.T @ y
    reduced_free = reduced[free]
    bound = float(model.rhs @ y + reduced[fixed].sum() + np.minimum(reduced_free, 0.0).sum())
    colgen = solve_colgen(space, boundary, energy)
    shells = [0.0, 0.01, 1.0, 2.0, 3.0, 5.0, np.inf]
    return {
        "instance": [list(shape), max_edge_sq, spec, conormal, energy],
        "triangles": int(space.n_oriented),
        "optimum": optimum,
        "optimum_triangles": int(len(support)),
        "dual_status": status,
        "carrying": int(carrying.sum()),
        "by_distance": [
            (
                lo,
                hi,
                int((carrying & (distance >= lo) & (distance < hi)).sum()),
                int(((distance >= lo) & (distance < hi)).sum()),
            )
            for lo, hi in zip(shells, shells[1:], strict=False)
        ],
        "min_reduced_cost": float(reduced_free.min()),
        "bound": bound,
        "colgen_region": int(colgen.details["region_triangles"]),
        "lp_seconds": lp_seconds,
        "dual_seconds": dual_seconds,
    }


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_instance_arguments(parser)
    parser.add_argument("--energy", default="willmore")
    args = parser.parse_args(argv)
    r = compact_duals(args.shape, args.max_edge_sq, args.boundary, args.conormal, args.energy)
    print(
        f"instance {r['instance']}: {r['triangles']} oriented triangles, "
        f"optimum {r['optimum']:.12g} on {r['optimum_triangles']}"
    )
    print(f"  full LP {r['lp_seconds']:.1f} s; compact dual LP {r['dual_seconds']:.1f} s ({r['dual_status']})")
    print(f"  triangles with a nonzero dual: {r['carrying']}; column generation's region: {r['colgen_region']}")
    for lo, hi, carrying, total in r["by_distance"]:
        print(f"    distance [{lo:g}, {hi:g}) from the optimum: {carrying} of {total}")
    print(f"  proof re-checked: least reduced cost {r['min_reduced_cost']:.3g}, bound {r['bound']:.12g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
