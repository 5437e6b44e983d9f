"""Probe: can cheap potentials outside a small region extend a restricted master's duals to a proof?

A proof of optimality for (9) over a region ``R`` needs duals ``y`` on every
flag: the master's on ``R`` and some ``y_hat`` outside with every outside
column and every column leaving ``R`` of reduced cost ``>= 0`` (the final
pricing checks exactly that; its Lagrangian bound then equals the objective).
This script takes the region ``R_k`` = the optimum's support plus ``k``
growth layers, solves the *restricted* master on it (no frontier columns, so
the point is feasible for (9)), and prices the whole dictionary with three
extensions:

* ``zero``: ``y_hat = 0`` (what the current stopping proof uses);
* ``greedy``: demand propagation -- every outside flag is raised to what its
  partners demand (``y_hat_b >= -w_q - y_a``), every outside triangle whose
  flags then sum above its cost lowers its undemanded flags equally, and the
  lowered flags demand from their partners in turn, for ``--steps`` sweeps;
* ``planes``: one potential ``psi_P`` per oriented lattice plane, ``y_hat =
  +-(psi_P(head) - psi_P(tail))`` on the flags of outside triangles of ``P``
  (every triangle and every flat pair inside ``P`` then has reduced cost
  exactly ``c``); the planes that carry demand get their potential from a
  difference-constraint system (vectorized Bellman-Ford) whose bounds are
  the crossing quadrangles' demands and, against other planes, half (active
  plane) or all (inactive plane) of the quadrangle's weight; a plane whose
  system is infeasible keeps ``psi = 0``.

Usage::

    python bench/probe_extended_duals.py                 # the 1.8 M headline instance, k = 0, 1, 2
    python bench/probe_extended_duals.py --shape 6 6 2   # the 4 x 4 square in a wider box
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from bench_solve import add_instance_arguments


def restricted_duals(space, boundary, layers: int):
    """Duals of the restricted master on the optimum's support plus ``layers`` growth layers (all partners)."""
    from tumcheck.boundary import rhs_d
    from tumcheck.colgen import EdgeFans, QuadrangleCosts, solve_colgen
    from tumcheck.colgen.master import RelaxedMaster

    reference = solve_colgen(space, boundary, flat_depth=0, partners_per_leak=4)
    fans = EdgeFans(space)
    costs = QuadrangleCosts(fans)
    master = RelaxedMaster(fans, costs, rhs_d(boundary), boundary.fixed_triangles, 0, 8)
    master.add_triangles(np.concatenate([boundary.fixed_triangles, reference.triangles]))
    for _ in range(layers):
        master.grow(np.arange(master.row_flag.size))
    frontier = master.frontier_col.view
    frontier = frontier[frontier >= 0]
    zeros = np.zeros(len(frontier))
    master.highs.changeColsBounds(len(frontier), frontier.astype(np.int32), zeros, zeros)
    master._take_from_pool(np.flatnonzero(master.pool_alive.view))  # no frontier: nothing is dominated
    status, _ = master.solve(None)
    objective = master.highs.getInfo().objective_function_value
    return fans, costs, master.full_duals(master.duals()), master.in_region.copy(), status, objective, reference


def greedy(fans, costs, y, in_region, steps: int, tol: float = 1e-12) -> np.ndarray:
    y_hat = y.copy()
    outside = ~np.repeat(in_region, 3)
    demanded = np.zeros(len(y), dtype=bool)
    active = np.flatnonzero(y_hat < -tol)
    for _ in range(steps):
        if not len(active):
            break
        pairs = fans.partners(active)
        own = active[pairs.source]
        other = np.where(pairs.plus_flag == own, pairs.minus_flag, pairs.plus_flag)
        need = -costs.pair_costs(pairs) - y_hat[own]
        raise_ = outside[other] & (need > y_hat[other] + tol)
        if not raise_.any():
            break
        target = np.full(len(y), -np.inf)
        np.maximum.at(target, other[raise_], need[raise_])
        flags = np.unique(other[raise_])
        y_hat[flags] = target[flags]
        demanded[flags] = True
        tris = np.unique(flags // 3)
        excess = y_hat.reshape(-1, 3)[tris].sum(axis=1) - costs.triangle[tris]
        dem = demanded.reshape(-1, 3)[tris]
        free = (~dem).sum(axis=1)
        lower = (excess > tol) & (free > 0)
        tris, excess, dem, free = tris[lower], excess[lower], dem[lower], free[lower]
        y_hat.reshape(-1, 3)[tris] -= np.where(~dem, (excess / free)[:, None], 0.0)
        active = np.unique((3 * tris[:, None] + np.arange(3))[~dem])
    return y_hat


def oriented_planes(space) -> np.ndarray:
    normal = space.integer_normals()
    normal //= np.gcd.reduce(np.abs(normal), axis=1)[:, None]
    offset = np.einsum("ij,ij->i", normal, space.points[space.oriented_vertices()[:, 0]])
    return np.unique(np.concatenate([normal, offset[:, None]], axis=1), axis=0, return_inverse=True)[1].ravel()


def planes(fans, costs, y, in_region, tol: float = 1e-12) -> tuple[np.ndarray, int, int]:
    space = fans.space
    plane = oriented_planes(space)
    n_edges, n_points = space.n_edges, space.n_points
    flags = np.flatnonzero(np.repeat(in_region, 3))
    pairs = fans.partners(flags)
    own = flags[pairs.source]
    other = np.where(pairs.plus_flag == own, pairs.minus_flag, pairs.plus_flag)
    cross = ~in_region[other // 3]
    demand = (-costs.pair_costs(pairs) - y[own])[cross]
    other, edge = other[cross], pairs.edge[cross]
    other_plus = (pairs.plus_flag != own)[cross]
    active = np.zeros(plane.max() + 1, dtype=bool)
    active[plane[other // 3][demand > tol]] = True
    # One difference constraint L <= psi(v) - psi(u) <= U per (active plane, edge of an outside triangle in it).
    outside_tri = np.flatnonzero(active[plane] & ~in_region)
    keys = np.unique((plane[outside_tri][:, None] * n_edges + space.triangle_edges[outside_tri // 2]).ravel())
    cap = np.full(len(keys), np.inf)
    edges = np.unique(keys % n_edges)
    for first in range(0, len(edges), 2000):
        block = fans.edge_pairs(edges[first : first + 2000])
        weight = costs.pair_costs(block)
        both_out = ~in_region[block.plus] & ~in_region[block.minus]
        p_plane, m_plane = plane[block.plus], plane[block.minus]
        for mine, theirs in ((p_plane, m_plane), (m_plane, p_plane)):
            sel = both_out & (mine != theirs) & active[mine]
            key = mine[sel] * n_edges + block.edge[sel]
            pos = np.minimum(np.searchsorted(keys, key), len(keys) - 1)
            hit = keys[pos] == key
            np.minimum.at(cap, pos[hit], (weight[sel] * np.where(active[theirs[sel]], 0.5, 1.0))[hit])
    upper, lower = cap.copy(), -cap
    key = plane[other // 3] * n_edges + edge
    pos = np.minimum(np.searchsorted(keys, key), len(keys) - 1)
    hit = keys[pos] == key
    np.maximum.at(lower, pos[hit & other_plus], demand[hit & other_plus])
    np.minimum.at(upper, pos[hit & ~other_plus], -demand[hit & ~other_plus])
    key_plane, key_edge = keys // n_edges, keys % n_edges
    ends = np.concatenate([key_plane, key_plane]) * n_points + np.concatenate(
        [space.edges[key_edge, 0], space.edges[key_edge, 1]]
    )
    nodes, index = np.unique(ends, return_inverse=True)
    u, v = index[: len(keys)], index[len(keys) :]
    node_plane = nodes // n_points
    bad = np.zeros(len(active), dtype=bool)
    bad[key_plane[lower > upper + tol]] = True
    tail, head, length = np.concatenate([u, v]), np.concatenate([v, u]), np.concatenate([upper, -lower])
    finite = np.isfinite(length)
    tail, head, length = tail[finite], head[finite], length[finite]
    for _ in range(3):  # drop the planes with a negative cycle and solve again
        alive = ~bad[node_plane[tail]]
        psi = np.zeros(len(nodes))
        for _ in range(int(np.bincount(node_plane).max()) + 1):
            relaxed = psi.copy()
            np.minimum.at(relaxed, head[alive], psi[tail[alive]] + length[alive])
            changed = relaxed < psi - tol
            psi = relaxed
            if not changed.any():
                break
        if not changed.any():
            break
        bad[np.unique(node_plane[changed])] = True
    psi[bad[node_plane]] = 0.0
    y_hat = y.copy()
    out = np.flatnonzero(~np.repeat(in_region, 3))
    tri, side = out // 3, out % 3
    keep = active[plane[tri]] & ~bad[plane[tri]]
    out, tri, side = out[keep], tri[keep], side[keep]
    e = space.triangle_edges[tri // 2, side]
    a = np.searchsorted(nodes, plane[tri] * n_points + space.edges[e, 0])
    b = np.searchsorted(nodes, plane[tri] * n_points + space.edges[e, 1])
    y_hat[out] = space.side_signs(tri)[np.arange(len(tri)), side] * (psi[b] - psi[a])
    return y_hat, int(active.sum()), int((active & bad).sum())


def main(argv=None) -> int:
    from tumcheck.boundary import parse_boundary, rhs_d
    from tumcheck.colgen import price_dictionary
    from tumcheck.lattice import TriangleSpace

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_instance_arguments(parser)
    parser.add_argument("--layers", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--steps", type=int, default=40, help="sweeps of the greedy propagation")
    args = parser.parse_args(argv)
    space = TriangleSpace(tuple(args.shape), args.max_edge_sq)
    boundary = parse_boundary(space, args.boundary, args.conormal)
    for layers in args.layers:
        fans, costs, y, region, status, objective, reference = restricted_duals(space, boundary, layers)
        print(
            f"{space}, {boundary.name}: region = support + {layers} layers, {int(region.sum())} triangles; "
            f"restricted master {status} {objective:.10g} (LP optimum {reference.objective:.10g})"
        )
        for name in ("zero", "greedy", "planes"):
            start = time.perf_counter()
            note = ""
            if name == "zero":
                y_hat = y
            elif name == "greedy":
                y_hat = greedy(fans, costs, y, region, args.steps)
            else:
                y_hat, n_active, n_bad = planes(fans, costs, y, region)
                note = f", {n_active} planes carry demand, {n_bad} of them infeasible"
            seconds = time.perf_counter() - start
            round_ = price_dictionary(
                fans, costs, y_hat, rhs_d(boundary), boundary.fixed_triangles, mode="full", master=region
            )
            print(
                f"  {name:<7} min reduced cost {round_.min_reduced_cost:9.4g}, {round_.negative_quadrangles.size:6d} "
                f"quadrangles and {round_.negative_triangles.size:5d} triangles below -1e-9, Lagrangian bound "
                f"{round_.lagrangian_bound:11.5g} ({seconds:.2f} s{note})"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
