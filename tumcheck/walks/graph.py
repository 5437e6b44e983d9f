"""The walk graph of D: flags as states, steps through triangles and quadrangle connectors, holes realized.

A state is a flag ``(T, a)``: triangle ``T`` entered through side ``a``.  A
step leaves ``T`` by another side and enters another triangle on that edge
through the cheapest path of quadrangle columns on the edge (a *connector*).
:class:`WalkGraph` holds the steps, their costs and the parity double cover
that :mod:`tumcheck.walks.d_holes` searches; :class:`DHole` is a realized hole
(rows, columns, exact determinant).  The definitions are in
:mod:`tumcheck.walks` and ``proofs/theorem-1.md``, Section 3.

>>> from tumcheck.lattice import TriangleSpace
>>> from tumcheck.matrices import subdictionary_d
>>> graph = WalkGraph.build(subdictionary_d(TriangleSpace((1, 1, 0), 2), None, False))
>>> len(graph.flags) == graph.sub.matrix.shape[0], graph.lifted.shape == (2 * len(graph.flags),) * 2
(True, True)
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components, dijkstra

from tumcheck.determinants import bareiss_determinant
from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import LabelledMatrix, SubDictionary, constraint_matrix_d
from tumcheck.verdict import Submatrix

__all__ = ["WalkGraph", "DHole", "Deadline"]

_INF = np.iinfo(np.int64).max // 4


# ----------------------------------------------------------------- walk graph
@dataclass
class WalkGraph:
    """The walk graph of D of a sub-dictionary (see the module docstring).

    ``flags`` are the sub-dictionary's flags; ``neighbours[f]`` the flags that
    share a quadrangle with flag ``f``; ``targets[f]`` the pairs ``(g, d)``
    with ``g`` another flag on the same edge at quadrangle distance ``d``
    (finite), cheapest first.  ``lifted`` is the parity double cover: node
    ``2 i + p`` is flag ``flags[i]`` reached with size parity ``p``; an arc
    costs the step's number of columns.
    """

    sub: SubDictionary
    flags: np.ndarray
    neighbours: dict[int, list[int]]
    targets: dict[int, list[tuple[int, int]]]
    lifted: sp.csr_array

    @classmethod
    def build(cls, sub: SubDictionary) -> WalkGraph:
        space = sub.space
        flags = sub.rows
        quads = space.quadrangles(drop_flat_folds=sub.drop_flat_folds).take(sub.quadrangle_index)
        a, b = quads.plus_flag, quads.minus_flag
        neighbours: dict[int, list[int]] = {int(f): [] for f in flags}
        for p, m in zip(a.tolist(), b.tolist(), strict=True):
            neighbours[p].append(m)
            neighbours[m].append(p)
        # Quadrangle distances, edge block by edge block (the quadrangle graph is block diagonal).
        edge = space.triangle_edges[flags // 6, flags % 3]
        order = np.argsort(edge, kind="stable")
        bounds = np.flatnonzero(np.diff(edge[order])) + 1
        pair_f, pair_g, pair_d = [], [], []
        for block in np.split(order, bounds):
            block_flags = flags[block]
            n = block_flags.size
            adjacency = np.zeros((n, n), dtype=bool)
            pos = {int(f): i for i, f in enumerate(block_flags)}
            for i, f in enumerate(block_flags.tolist()):
                for g in neighbours[f]:
                    adjacency[i, pos[g]] = True
            dist = np.full((n, n), _INF, dtype=np.int64)
            reached = np.eye(n, dtype=bool)
            frontier = reached.copy()
            dist[reached] = 0
            step = 0
            while frontier.any():
                step += 1
                frontier = (frontier.astype(np.int64) @ adjacency.astype(np.int64) > 0) & ~reached
                dist[frontier] = step
                reached |= frontier
            i, j = np.nonzero((dist < _INF) & ~np.eye(n, dtype=bool))
            pair_f.append(block_flags[i])
            pair_g.append(block_flags[j])
            pair_d.append(dist[i, j])
        pf = np.concatenate(pair_f) if pair_f else np.zeros(0, np.int64)
        pg = np.concatenate(pair_g) if pair_g else np.zeros(0, np.int64)
        pd = np.concatenate(pair_d) if pair_d else np.zeros(0, np.int64)
        by = np.lexsort((pd, pf))
        pf, pg, pd = pf[by], pg[by], pd[by]
        targets: dict[int, list[tuple[int, int]]] = {int(f): [] for f in flags}
        for f, g, d in zip(pf.tolist(), pg.tolist(), pd.tolist(), strict=True):
            targets[f].append((g, d))
        # Lifted graph: state (T, a) -> out-flag (T, b), b != a -> target flag g; cost 1 + d.  A state and a
        # target fix b (the side of T on the target's edge), so no arc is repeated (csr would add repeats).
        index = np.searchsorted(flags, pg)
        src_rows, dst_rows, costs = [], [], []
        for shift in (1, 2):
            state = 3 * (pf // 3) + (pf % 3 + shift) % 3
            s_index = np.searchsorted(flags, state)
            for parity in (0, 1):
                src_rows.append(2 * s_index + parity)
                dst_rows.append(2 * index + (parity ^ ((1 + pd) & 1)))
                costs.append(1 + pd)
        n_nodes = 2 * flags.size
        if src_rows:
            lifted = sp.csr_array(
                (np.concatenate(costs).astype(float), (np.concatenate(src_rows), np.concatenate(dst_rows))),
                shape=(n_nodes, n_nodes),
            )
        else:
            lifted = sp.csr_array((n_nodes, n_nodes))
        return cls(sub, flags, neighbours, targets, lifted)

    def node(self, flag: int, parity: int) -> int:
        return 2 * int(np.searchsorted(self.flags, flag)) + parity

    def has_odd_closed_walk(self) -> bool:
        """Whether some closed walk has odd size (both parity copies of a state in one strong component)."""
        if self.flags.size == 0 or self.lifted.nnz == 0:
            return False
        _, label = connected_components(self.lifted, directed=True, connection="strong")
        return bool(np.any(label[0::2] == label[1::2]))

    def odd_closure_costs(self, sources: np.ndarray | None = None) -> np.ndarray:
        """Cheapest odd closed walk through each state (``inf`` if none), for the states ``sources`` (all if None)."""
        idx = np.arange(self.flags.size) if sources is None else np.searchsorted(self.flags, sources)
        if idx.size == 0 or self.lifted.nnz == 0:
            return np.full(idx.size, np.inf)
        dist = dijkstra(self.lifted, directed=True, indices=2 * idx)
        return dist[np.arange(idx.size), 2 * idx + 1]

    @cached_property
    def _reversed(self) -> sp.csr_array:
        return self.lifted.T.tocsr()

    def distances_to(self, flag: int, parity: int) -> np.ndarray:
        """Cheapest cost from every lifted node to the node ``(flag, parity)``."""
        return dijkstra(self._reversed, directed=True, indices=self.node(flag, parity))


# ----------------------------------------------------------------- D holes
@dataclass
class DHole:
    """An unbalanced (odd) hole of D found by the walk search.

    ``walk`` lists the triangle columns as ``(T, in_side, out_side)``;
    ``connectors[i]`` the flags of the quadrangle path from ``(T_i, out)`` to
    ``(T_{i+1}, in)``.  ``rows`` and ``cols`` are indices into the space's D,
    in cycle order (so the submatrix is lower bidiagonal plus a corner entry).
    """

    space: TriangleSpace
    drop_flat_folds: bool
    walk: list[tuple[int, int, int]]
    connectors: list[list[int]]
    rows: list[int]
    cols: list[int]

    @property
    def size(self) -> int:
        return len(self.rows)

    @property
    def triangles(self) -> list[int]:
        """Oriented triangles of the triangle columns, in walk order."""
        return [t for t, _, _ in self.walk]

    @property
    def connector_triangles(self) -> list[int]:
        """Oriented triangles whose flags lie inside connectors (no triangle column)."""
        inner = sorted({f // 3 for path in self.connectors for f in path[1:-1]})
        return inner

    @property
    def subdictionary(self) -> list[int]:
        """All oriented triangles the hole needs: its sub-dictionary."""
        return sorted(set(self.triangles) | set(self.connector_triangles))

    def submatrix(self, matrix: LabelledMatrix | None = None) -> Submatrix:
        """The hole's submatrix of D with its exact determinant."""
        matrix = matrix if matrix is not None else constraint_matrix_d(self.space, self.drop_flat_folds)
        entries = matrix.submatrix(self.rows, self.cols)
        return Submatrix(
            tuple(self.rows),
            tuple(self.cols),
            tuple(tuple(int(x) for x in r) for r in entries),
            bareiss_determinant(entries.tolist()),
        )


def _quadrangle_columns(space: TriangleSpace, drop_flat_folds: bool, pairs: list[tuple[int, int]]) -> list[int]:
    """Columns of the space's D of the quadrangles joining the given pairs of flags (either order)."""
    quads = space.quadrangles(drop_flat_folds=drop_flat_folds)
    n_flags = 3 * space.n_oriented
    keys = quads.plus_flag * n_flags + quads.minus_flag
    order = np.argsort(keys)
    a = np.array([p for p, _ in pairs], dtype=np.int64)
    b = np.array([q for _, q in pairs], dtype=np.int64)
    columns = []
    for first, second in ((a, b), (b, a)):
        want = first * n_flags + second
        pos = np.minimum(np.searchsorted(keys, want, sorter=order), max(len(keys) - 1, 0))
        hit = keys[order[pos]] == want if len(keys) else np.zeros(len(pairs), dtype=bool)
        columns.append(np.where(hit, order[pos], -1))
    found = np.maximum(columns[0], columns[1])
    if np.any(found < 0):
        raise ValueError("a connector step is not a quadrangle of the space")
    return (space.n_oriented + found).tolist()


def _simple_paths(graph: WalkGraph, source: int, target: int, length: int, blocked: set[int]) -> Iterable[list[int]]:
    """Simple quadrangle paths of exactly ``length`` steps whose inner flags avoid ``blocked``."""
    path = [source]

    def extend(u: int, left: int):
        for v in graph.neighbours[u]:
            if left == 1:
                if v == target:
                    yield [*path, v]
                continue
            if v == target or v in blocked or v in path:
                continue
            path.append(v)
            yield from extend(v, left - 1)
            path.pop()

    yield from extend(source, length)


def _realize(graph: WalkGraph, walk: list[tuple[int, int, int]], budget: int) -> list[list[int]] | None:
    """Cheapest vertex-disjoint connectors for a closed walk, within ``budget`` columns in all."""
    chosen = {t for t, _, _ in walk}
    blocked = {3 * t + k for t in chosen for k in range(3)}
    steps = []
    for i, (t, _, out_side) in enumerate(walk):
        nxt, in_side, _ = walk[(i + 1) % len(walk)]
        source, target = 3 * t + out_side, 3 * nxt + in_side
        shortest = dict(graph.targets[source]).get(target)
        if shortest is None:
            return None
        steps.append((source, target, shortest))
    lower = len(walk) + sum(s[2] for s in steps)
    best: list = [None, budget + 1]

    def assign(i: int, used: set[int], chosen_paths: list[list[int]], cost: int):
        if cost + sum(s[2] for s in steps[i:]) >= best[1]:
            return
        if i == len(steps):
            best[0], best[1] = [list(p) for p in chosen_paths], cost
            return
        source, target, shortest = steps[i]
        rest = sum(s[2] for s in steps[i + 1 :])
        for length in range(shortest, best[1] - cost - rest, 2):
            for p in _simple_paths(graph, source, target, length, blocked | used):
                chosen_paths.append(p)
                assign(i + 1, used | set(p[1:-1]), chosen_paths, cost + length)
                chosen_paths.pop()
                if best[1] == lower:
                    return

    assign(0, set(), [], len(walk))
    return best[0]


def _hole_from_walk(graph: WalkGraph, walk, connectors) -> DHole:
    space, drop = graph.sub.space, graph.sub.drop_flat_folds
    rows, cols = [], []
    for (t, in_side, _), path in zip(walk, connectors, strict=True):
        rows.append(3 * t + in_side)
        cols.append(t)
        rows.extend(path[:-1])
        cols.extend(_quadrangle_columns(space, drop, list(zip(path, path[1:], strict=False))))
    return DHole(space, drop, [tuple(w) for w in walk], connectors, rows, cols)


class Deadline:
    """A wall-clock limit shared by the searches of one call (``None``: no limit); ``expired`` sticks."""

    def __init__(self, time_limit: float | None):
        self.end = None if time_limit is None else time.monotonic() + time_limit
        self.expired = False

    def check(self) -> bool:
        if self.end is not None and time.monotonic() > self.end:
            self.expired = True
        return self.expired
