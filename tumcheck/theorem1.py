"""Theorem 1 of the paper: where D and B stop being totally unimodular.

The paper (Section 4.2, Theorem 1, Fig. 4, Table 1) proves that D is not
totally unimodular (TU) by exhibiting a square Eulerian submatrix whose entry
sum is not divisible by 4 (Camion's criterion).  This module makes that claim
checkable inside real lattice triangle spaces: it knows which submatrices of D
and B can violate total unimodularity at all, searches them exactly, rebuilds
the Fig. 4 configuration in the smallest space it fits, and finds the minimal
violators.  The proofs are in ``proofs/theorem-1.md``; the lemmas are quoted
here briefly.

Holes are the only minimal violators
------------------------------------
A square 0/+-1 matrix is *minimally non-TU* if its determinant is not in
{-1, 0, 1} but every proper square submatrix's is.  Such a matrix has
determinant +-2 and is Eulerian (every row and column has an even number of
nonzeros; ``tumcheck.determinants``, Lemma; Camion 1965).  Every column of B
and of D has at most three nonzeros, so in a minimally non-TU submatrix every
column has exactly two; counting nonzeros, every row has exactly two as well,
and connectedness leaves a single cycle: a **hole** (``proofs/hole-lemma.md``).
So B, D and every sub-dictionary's D are TU exactly when they have no
unbalanced hole, and the smallest violating submatrix is the shortest
unbalanced hole.

Holes of D are twisted closed walks
-----------------------------------
Going around a hole of D, the triangle columns ``T_1, ..., T_t`` form a closed
walk: ``T_i`` is entered through the row (flag) of one side and left through
another, and a *connector* of ``L_i >= 1`` quadrangle columns on the shared
edge ``e_i`` leads to ``T_{i+1}``.  The quadrangles on an edge pair opposite
orientations, so ``L_i`` is odd iff ``T_i`` and ``T_{i+1}`` induce opposite
orientations on ``e_i``.  The hole has ``k = t + sum L_i`` columns and entry
sum ``2 (t - sum L_i)``, so it is unbalanced iff ``k`` is odd, iff an odd
number of steps join equally oriented triangles: the walk is *twisted* like a
Moebius band.  Twisted walks need ``t >= 4`` (``proofs/hole-lemma.md``,
Proposition 3); a walk of 4 is twisted only if it passes from a triangle to its
own reverse (a *bounce*), whose one-column connector is a flat fold.  Hence
every violator of D has size >= 9, and >= 11 with ``drop_flat_folds``
(``proofs/theorem-1.md``, Proposition 5).

The rest of the module rebuilds Fig. 4 / Table 1 (:func:`reconstruct_fig4`,
:func:`smallest_embedding`; the printed table cannot be taken literally, see
:func:`printed_table_facts` and ``proofs/theorem-1.md``, Section 9), finds the
minimal violators and the smallest non-TU sub-dictionaries, draws them, and
writes the reproduction (:func:`reproduce_theorem1`, ``tumcheck reproduce
theorem1 --out DIR``).

Searching by walks (method ``"walks"``)
---------------------------------------
:func:`odd_hole_search` works on the *walk graph*: states are flags
``(T, a)`` (``T`` entered through side ``a``); a step leaves ``T`` by another
side ``b`` and enters any other triangle ``S`` on that edge, costing ``1 +
d(T_b, S_c)`` (one triangle column plus the shortest quadrangle path on the
edge).  Every hole is a closed walk of equal or larger cost, with the parity of
its size, so

* no odd closed walk (a strongly connected component of the parity double
  cover containing both copies of a state) proves TU;
* the cheapest odd closed walk is a lower bound on the size of any violator;
* an exact depth-first search over walks, deepening the size bound from the
  proven lower bound, pruned by exact distances in the double cover and
  realized with vertex-disjoint connectors, finds a smallest hole; every hole
  it returns has its determinant recomputed exactly.

:func:`b_hole_search` does the same for B, whose holes are twisted cycles of
distinct triangles (Moebius strips; the shortest are the 5-vertex ones).

Example
-------
>>> from tumcheck.lattice import TriangleSpace
>>> v = odd_hole_search(TriangleSpace((1, 1, 0), 2))
>>> v.verdict, v.certificate.size, v.certificate.determinant in (-2, 2), v.stats["minimal"]
('NOT TU', 9, True, True)
>>> odd_hole_search(TriangleSpace((1, 1, 0), 2), drop_flat_folds=True).verdict
'TU'
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components, dijkstra

from tumcheck.determinants import bareiss_determinant
from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import LabelledMatrix, constraint_matrix_b, constraint_matrix_d
from tumcheck.verdict import Submatrix, TUVerdict

__all__ = [
    "SubDictionary",
    "subdictionary_d",
    "WalkGraph",
    "DHole",
    "odd_hole_search",
    "find_odd_holes",
    "general_lower_bound",
    "b_hole_search",
    "twisted_walk_types",
    "fans",
    "Fig4Configuration",
    "reconstruct_fig4",
    "smallest_embedding",
    "draw_triangles",
    "draw_configuration",
    "PRINTED_COLUMNS",
    "PRINTED_ROWS",
    "printed_table_facts",
    "MINIMAL_CASES",
    "minimal_violator",
    "subdictionary_lower_bound",
    "smallest_subdictionary",
    "fan_configuration_verdict",
    "certificate_of",
    "certify",
    "configuration_verdict",
    "reproduce_theorem1",
]

_INF = np.iinfo(np.int64).max // 4


# ------------------------------------------------------------ sub-dictionaries
@dataclass
class SubDictionary:
    """The matrix D of a sub-dictionary: a set of oriented triangles of a :class:`TriangleSpace`.

    The dictionary of the paper (Section 2.1) is any collection of oriented
    triangles; D of a sub-dictionary ``O`` has the rows ``(T, e)`` for ``T`` in
    ``O``, the triangle columns of ``O``, and the quadrangle columns ``{T, S}``
    with both ``T`` and ``S`` in ``O`` (eq. 8).  A quadrangle is determined by
    its two triangles alone, so this is exactly the submatrix of the space's D
    on those rows and columns: ``rows`` and ``cols`` are indices into
    ``constraint_matrix_d(space, drop_flat_folds)``, and every certificate
    found here is a certificate for the whole space as well.

    >>> from tumcheck.lattice import TriangleSpace
    >>> sub = subdictionary_d(TriangleSpace((1, 1, 0), 2), [0, 1, 2])
    >>> sub.matrix.shape, sub.rows.tolist()[:4], sub.cols.tolist()
    ((9, 7), [0, 1, 2, 3], [0, 1, 2, 8, 10, 12, 20])
    """

    space: TriangleSpace
    oriented: np.ndarray
    drop_flat_folds: bool = False

    @cached_property
    def quadrangle_index(self) -> np.ndarray:
        """Indices into ``space.quadrangles(drop_flat_folds)`` of the quadrangles inside the sub-dictionary."""
        quads = self.space.quadrangles(drop_flat_folds=self.drop_flat_folds)
        member = self.member
        return np.flatnonzero(member[quads.plus] & member[quads.minus])

    @cached_property
    def member(self) -> np.ndarray:
        """Boolean mask over all oriented triangles of the space."""
        mask = np.zeros(self.space.n_oriented, dtype=bool)
        mask[self.oriented] = True
        return mask

    @cached_property
    def rows(self) -> np.ndarray:
        """Flag ids ``3 T + k`` (rows of the space's D), sorted."""
        return (3 * self.oriented[:, None] + np.arange(3)).ravel()

    @cached_property
    def cols(self) -> np.ndarray:
        """Column ids of the space's D: the triangles, then ``n_oriented + quadrangle index``."""
        return np.concatenate([self.oriented, self.space.n_oriented + self.quadrangle_index])

    @property
    def n_quadrangles(self) -> int:
        return int(self.quadrangle_index.size)

    @cached_property
    def matrix(self) -> sp.csc_array:
        """D restricted to the sub-dictionary, ``int8``, shape ``(3 |O|, |O| + #quadrangles)``."""
        quads = self.space.quadrangles(drop_flat_folds=self.drop_flat_folds).take(self.quadrangle_index)
        n_tri = self.oriented.size
        local = np.searchsorted(self.rows, np.stack([quads.plus_flag, quads.minus_flag], axis=1))
        indices = np.concatenate([np.arange(3 * n_tri), np.sort(local, axis=1).ravel()])
        data = np.concatenate([np.ones(3 * n_tri, np.int8), -np.ones(2 * quads.size, np.int8)])
        indptr = np.concatenate([np.arange(0, 3 * n_tri, 3), 3 * n_tri + 2 * np.arange(quads.size + 1)])
        return sp.csc_array((data, indices, indptr), shape=(3 * n_tri, n_tri + quads.size))

    @cached_property
    def full(self) -> LabelledMatrix:
        """The whole space's D (built on first use)."""
        return constraint_matrix_d(self.space, drop_flat_folds=self.drop_flat_folds)

    def row_label(self, row: int) -> str:
        return self.space.describe_flag(int(self.rows[row]))

    def col_label(self, col: int) -> str:
        return self.full.col_label(int(self.cols[col]))

    def to_full(self, rows: Sequence[int], cols: Sequence[int]) -> tuple[list[int], list[int]]:
        """Map local row and column indices to indices of the space's D."""
        return [int(self.rows[i]) for i in rows], [int(self.cols[j]) for j in cols]


def subdictionary_d(
    space: TriangleSpace, oriented: Iterable[int] | None = None, drop_flat_folds: bool = False
) -> SubDictionary:
    """D of the sub-dictionary ``oriented`` of ``space`` (all of it if ``None``); see :class:`SubDictionary`.

    Raises :class:`~tumcheck.errors.InputError` naming an id that is not an
    oriented triangle of the space.
    """
    if oriented is None:
        ids = np.arange(space.n_oriented, dtype=np.int64)
    else:
        ids = np.unique(np.asarray(list(oriented), dtype=np.int64))
        bad = ids[(ids < 0) | (ids >= space.n_oriented)]
        if bad.size:
            raise InputError(f"oriented triangle id {int(bad[0])} is not in {space} (ids 0..{space.n_oriented - 1})")
    return SubDictionary(space, ids, bool(drop_flat_folds))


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


class _Deadline:
    def __init__(self, time_limit: float | None):
        self.end = None if time_limit is None else time.monotonic() + time_limit
        self.expired = False

    def check(self) -> bool:
        if self.end is not None and time.monotonic() > self.end:
            self.expired = True
        return self.expired


def _walk_holes(
    graph: WalkGraph,
    start: int,
    bound: int,
    deadline: _Deadline,
    prefix: Sequence[tuple[int, int, int]] = (),
    canonical: bool = True,
    stats: dict | None = None,
) -> DHole | None:
    """Smallest odd hole of size <= ``bound`` whose walk starts at state ``start``.

    The walk begins with the triangle of flag ``start``, entered through that
    flag.  A ``prefix`` of steps ``(T, in_side, out_side)`` (the first entering
    through ``start``) is forced; after it the search is free.  With
    ``canonical`` (and no prefix) every other triangle column has a larger id
    than the first, so each hole is found from its smallest triangle column.
    """
    stats = stats if stats is not None else {}
    to_close = graph.distances_to(start, 1)
    flag_pos = {int(f): i for i, f in enumerate(graph.flags.tolist())}
    first_triangle = start // 3
    canonical = canonical and not prefix
    best: list = [None, bound]

    def close(walk):
        stats["walks"] = stats.get("walks", 0) + 1
        connectors = _realize(graph, walk, best[1])
        if connectors is not None:
            hole = _hole_from_walk(graph, walk, connectors)
            if hole.size <= best[1]:
                best[0], best[1] = hole, hole.size - 2  # odd holes have odd sizes

    def extend(state: int, parity: int, cost: int, walk: list, used: set, forced_out: int | None = None):
        if deadline.check():
            return
        t, in_side = divmod(state, 3)
        for out_side in range(3) if forced_out is None else (forced_out,):
            if out_side == in_side:
                continue
            for target, d in graph.targets[3 * t + out_side]:
                step = 1 + d
                new_cost, new_parity = cost + step, parity ^ (step & 1)
                if new_cost > best[1]:
                    break  # targets are sorted by distance
                if target == start:
                    if new_parity == 1:
                        close([*walk, (t, in_side, out_side)])
                    continue
                nxt = target // 3
                if nxt in used or (canonical and nxt < first_triangle):
                    continue
                if new_cost + to_close[2 * flag_pos[target] + new_parity] > best[1]:
                    continue
                walk.append((t, in_side, out_side))
                used.add(nxt)
                extend(target, new_parity, new_cost, walk, used)
                used.discard(nxt)
                walk.pop()

    if not prefix:
        extend(start, 0, 0, [], {first_triangle})
        return best[0]
    if 3 * prefix[0][0] + prefix[0][1] != start:
        raise ValueError("the prefix must enter its first triangle through the start flag")
    walk, used, cost, parity = [], {first_triangle}, 0, 0
    for (t, in_side, out_side), (nxt, nxt_in, _) in zip(prefix, prefix[1:], strict=False):
        d = dict(graph.targets[3 * t + out_side]).get(3 * nxt + nxt_in)
        if d is None or nxt in used:
            return None
        walk.append((t, in_side, out_side))
        used.add(nxt)
        cost, parity = cost + 1 + d, parity ^ ((1 + d) & 1)
    last, last_in, last_out = prefix[-1]
    if cost <= bound:
        extend(3 * last + last_in, parity, cost, walk, used, forced_out=last_out)
    return best[0]


def find_odd_holes(
    graph: WalkGraph,
    *,
    lower_bound: int = 9,
    max_size: int | None = None,
    starts: Iterable[int] | None = None,
    time_limit: float | None = None,
    stats: dict | None = None,
) -> DHole | None:
    """A smallest odd hole of D whose walk starts at one of ``starts`` (all flags by default).

    Iterative deepening on the size bound, from ``lower_bound`` (which must be
    a valid lower bound, e.g. :func:`general_lower_bound`) in steps of 2: the
    search for one bound is complete over the start states, so the first hole
    found has the least size over them -- with all flags as starts, the least
    size of any odd hole of D.  Returns ``None`` if there is none of size
    ``<= max_size``, or on time-out (``stats["timed_out"]``);
    ``stats["searched_up_to"]`` is the largest bound searched completely.
    """
    stats = stats if stats is not None else {}
    deadline = _Deadline(time_limit)
    candidates = [int(f) for f in (graph.flags if starts is None else starts)]
    largest = min(graph.sub.matrix.shape)
    ceiling = largest if max_size is None else min(max_size, largest)
    bound = lower_bound + 1 - lower_bound % 2
    stats["timed_out"] = False
    stats["searched_up_to"] = bound - 2
    while bound <= ceiling:
        for start in candidates:
            hole = _walk_holes(graph, start, bound, deadline, stats=stats)
            if hole is not None:
                return hole  # every bound below was searched completely: size == bound
            if deadline.expired:
                stats["timed_out"] = True
                return None
        stats["searched_up_to"] = bound
        bound += 2
    stats["searched_up_to"] = ceiling  # every odd size <= ceiling was searched or is below the proven bound
    return None


def general_lower_bound(drop_flat_folds: bool = False) -> int:
    """The least size of an odd hole of any D: 9, and 11 without flat folds (proofs/theorem-1.md, Proposition 5).

    A twisted walk has ``t >= 4`` triangle columns and at least one even
    connector, so ``k >= 2 t + 1 >= 9``; a twisted walk of 4 bounces (see
    :func:`twisted_walk_types`), and a bounce costs 3 columns without the flat
    fold ``{T, reverse T}``, so ``k >= 11`` then.
    """
    return 11 if drop_flat_folds else 9


def odd_hole_search(
    source: TriangleSpace | SubDictionary,
    *,
    drop_flat_folds: bool = False,
    max_size: int | None = None,
    time_limit: float | None = None,
) -> TUVerdict:
    """Decide whether D (of a space or a sub-dictionary) is TU by the walk search (method ``"walks"``).

    * ``"TU"`` when the walk graph has no odd closed walk: then D has no
      unbalanced hole, hence (holes are the only minimal violators) no
      violating submatrix at all.
    * ``"NOT TU"`` with a smallest odd hole as certificate (indices into the
      space's D, exact determinant +-2).  The search deepens the size bound
      from the proven bound of :func:`general_lower_bound`
      (``stats["lower_bound"]``) in steps of 2 and is complete for each bound, so the hole is a smallest violating
      submatrix of D (``stats["minimal"]``, False only after a time-out).
    * ``"UNDECIDED"`` on time-out, or when there is no hole of size <= ``max_size``.

    ``drop_flat_folds`` is used when ``source`` is a space (a
    :class:`SubDictionary` carries its own).
    """
    started = time.perf_counter()
    sub = source if isinstance(source, SubDictionary) else subdictionary_d(source, None, drop_flat_folds)
    graph = WalkGraph.build(sub)
    n_rows, n_cols = sub.matrix.shape
    stats = {
        "rows": n_rows,
        "cols": n_cols,
        "oriented_triangles": int(sub.oriented.size),
        "quadrangles": sub.n_quadrangles,
        "drop_flat_folds": sub.drop_flat_folds,
    }
    if not graph.has_odd_closed_walk():
        stats["seconds"] = time.perf_counter() - started
        return TUVerdict(
            "TU",
            "walks",
            proof=(
                "the walk graph has no odd closed walk, so D has no unbalanced hole; holes are the only "
                "minimal violators of a 0/+-1 matrix with at most 3 nonzeros per column (proofs/theorem-1.md, "
                "Lemma 2), so every square submatrix has determinant 0 or +-1"
            ),
            stats=stats,
            message=f"TU: no odd closed walk among {graph.flags.size} states",
        )
    stats["lower_bound"] = general_lower_bound(sub.drop_flat_folds)
    hole = find_odd_holes(
        graph, lower_bound=stats["lower_bound"], max_size=max_size, time_limit=time_limit, stats=stats
    )
    stats["seconds"] = time.perf_counter() - started
    if hole is None and not stats["timed_out"] and stats["searched_up_to"] >= min(n_rows, n_cols):
        return TUVerdict(
            "TU",
            "walks",
            proof=(
                f"exhaustive search: D has no odd hole of any size (up to {min(n_rows, n_cols)}); holes are the "
                "only minimal violators (proofs/theorem-1.md, Lemma 2)"
            ),
            stats=stats,
            message="TU: no odd hole of any size",
        )
    if hole is None:
        if stats["timed_out"]:
            reason = f"time limit reached; no odd hole of size <= {stats.get('searched_up_to')}"
        else:
            reason = f"no odd hole of size <= {max_size}"
        return TUVerdict(
            "UNDECIDED",
            "walks",
            max_size=max_size,
            stats=stats,
            message=f"UNDECIDED: {reason} (every violator has size >= {stats['lower_bound']})",
        )
    cert = hole.submatrix(sub.full)
    if cert.determinant not in (-2, 2):  # an odd hole has det +-2 (hole lemma); recomputed exactly here
        raise AssertionError(f"walk search produced a hole with determinant {cert.determinant}")
    stats.update(
        size=hole.size,
        minimal=not stats["timed_out"],
        triangle_columns=len(hole.walk),
        quadrangle_columns=hole.size - len(hole.walk),
        subdictionary=hole.subdictionary,
        walk=[list(w) for w in hole.walk],
        connectors=hole.connectors,
    )
    proved = "smallest violator" if stats["minimal"] else "time limit reached before minimality was proved"
    return TUVerdict(
        "NOT TU",
        "walks",
        certificate=cert,
        max_size=max_size,
        stats=stats,
        message=f"NOT TU: {hole.size} x {hole.size} odd hole of D, det {cert.determinant} ({proved})",
    )


# ------------------------------------------------------------- abstract walks
def _sides(triangle: tuple[int, int, int]) -> list[tuple[int, int]]:
    a, b, c = triangle
    return [(a, b), (b, c), (a, c)]


def _twist(walk: Sequence[tuple[tuple[int, int, int], tuple[int, int], tuple[int, int]]]) -> int:
    """Orientation character (0 or 1) of a closed walk: the parity of the number of triangles it passes
    around their middle vertex (vertices compared as labels; any order gives the same parity)."""
    count = 0
    for triangle, entry, leave in walk:
        pivot = (set(entry) & set(leave)).pop()
        count += pivot == sorted(triangle)[1]
    return count & 1


def twisted_walk_types(
    t: int, *, bounces: bool = True, distinct: bool = False, chordless: bool = False
) -> list[tuple[tuple[tuple[int, int, int], tuple[int, int], tuple[int, int]], ...]]:
    """All twisted closed walks of ``t`` triangles, up to relabelling the vertices.

    A closed walk passes through triangles ``t_1, ..., t_t``; ``t_i`` is entered
    through one side and left through another, which is a side of
    ``t_{i+1}``.  As triangle columns of D each unoriented triangle can occur at
    most twice (once per orientation); a *bounce* is a step from a triangle to
    itself (to its reverse).  ``distinct`` asks for pairwise different
    triangles and ``chordless`` asks in addition that the crossed edges be
    distinct and that no triangle's third side be one of them: together, the
    triangle columns of a hole of B.  A walk is *twisted* when its orientation
    character is odd (see :func:`_twist`); only twisted walks carry odd holes
    of D and unbalanced holes of B.  Vertices are labelled in order of first
    appearance, starting from the triangle ``(0, 1, 2)``, so every
    combinatorial type appears (at least once).

    >>> [len(twisted_walk_types(t)) for t in (1, 2, 3)]
    [0, 0, 0]
    >>> len(twisted_walk_types(4, bounces=False)), len(twisted_walk_types(4)) > 0
    (0, True)
    >>> {len(set().union(*map(set, (s[0] for s in w)))) for w in twisted_walk_types(5, distinct=True, chordless=True)}
    {5}
    """
    if t < 1:
        raise InputError(f"walk length t={t} must be at least 1")
    found = []
    first = (0, 1, 2)

    def extend(walk: list, counts: dict, n_labels: int):
        triangle, entry, leave = walk[-1]
        if len(walk) == t:
            first_entry = walk[0][1]
            if leave == first_entry and (bounces or triangle != first) and (t > 1 or triangle != first):
                if _twist(walk) and (not chordless or _chordless(walk)):
                    found.append(tuple(walk))
            return
        for apex in range(n_labels + 1):
            if apex in leave:
                continue
            nxt = tuple(sorted((*leave, apex)))
            if nxt == triangle and not bounces:
                continue
            if counts.get(nxt, 0) >= (1 if distinct else 2):
                continue
            labels = max(n_labels, apex + 1)
            counts[nxt] = counts.get(nxt, 0) + 1
            for side in _sides(nxt):
                if side != leave:
                    walk.append((nxt, leave, side))
                    extend(walk, counts, labels)
                    walk.pop()
            counts[nxt] -= 1

    for entry in _sides(first):
        for leave in _sides(first):
            if leave != entry:
                extend([(first, entry, leave)], {first: 1}, 3)
    # A closed walk of length 1 would enter and leave through the same side: none exist.
    return found


def _chordless(walk) -> bool:
    """Crossed edges distinct, and no triangle's third side among them (the rows of a hole of B)."""
    rows = [step[1] for step in walk]
    if len(set(rows)) != len(rows):
        return False
    thirds = [next(s for s in _sides(tri) if s not in (entry, leave)) for tri, entry, leave in walk]
    return not set(thirds) & set(rows)


# ------------------------------------------------------------------ B holes
@dataclass
class _BWalkGraph:
    """Walk graph of B: states ``3 t + a`` (unoriented triangle ``t`` entered through side ``a``)."""

    space: TriangleSpace
    on_edge: list[np.ndarray]
    lifted: sp.csr_array

    @classmethod
    def build(cls, space: TriangleSpace) -> _BWalkGraph:
        n_tri = space.n_triangles
        edge = space.triangle_edges.ravel()  # flag 3 t + k -> edge
        order = np.argsort(edge, kind="stable")
        starts = np.searchsorted(edge[order], np.arange(space.n_edges + 1))
        on_edge = [order[starts[e] : starts[e + 1]] for e in range(space.n_edges)]
        # Arcs: state 3t+a, out side b != a, edge e = side b; every other state 3s+c on e.
        src, dst, flip = [], [], []
        counts = np.diff(starts)
        for b_shift in (1, 2):
            out_flag = np.arange(3 * n_tri)
            state = 3 * (out_flag // 3) + (out_flag % 3 + b_shift) % 3
            e = edge[out_flag]
            reps = counts[e]
            s_rep = np.repeat(state, reps)
            o_rep = np.repeat(out_flag, reps)
            pos = np.repeat(starts[e], reps) + (np.arange(reps.sum()) - np.repeat(np.cumsum(reps) - reps, reps))
            target = order[pos]
            keep = target // 3 != o_rep // 3
            s_rep, o_rep, target = s_rep[keep], o_rep[keep], target[keep]
            twist = ((s_rep % 3) + (o_rep % 3) == 1).astype(np.int64)  # in/out sides {0, 1}: middle vertex
            src.append(s_rep)
            dst.append(target)
            flip.append(twist)
        s_all, d_all, f_all = np.concatenate(src), np.concatenate(dst), np.concatenate(flip)
        n = 3 * n_tri
        rows = np.concatenate([2 * s_all, 2 * s_all + 1])
        cols = np.concatenate([2 * d_all + f_all, 2 * d_all + (1 - f_all)])
        lifted = sp.csr_array((np.ones(rows.size), (rows, cols)), shape=(2 * n, 2 * n))
        return cls(space, on_edge, lifted)

    def has_odd_closed_walk(self) -> bool:
        if self.lifted.nnz == 0:
            return False
        _, label = connected_components(self.lifted, directed=True, connection="strong")
        return bool(np.any(label[0::2] == label[1::2]))


def _b_cycles(graph: _BWalkGraph, start: int, bound: int, deadline: _Deadline, stats: dict):
    """Smallest unbalanced hole of B of size <= bound whose smallest triangle is entered through state ``start``."""
    space = graph.space
    te = space.triangle_edges
    to_close = dijkstra(graph.lifted.T.tocsr(), directed=True, indices=2 * start + 1)
    t0, a0 = divmod(start, 3)
    first_row = int(te[t0, a0])
    best: list = [None, bound]

    def extend(t: int, a: int, parity: int, walk: list, used: set, rows: set, thirds: dict):
        if deadline.check():
            return
        for b in range(3):
            if b == a:
                continue
            e = int(te[t, b])
            third = int(te[t, 3 - a - b])
            if third in rows or e in thirds or third == e:
                continue
            new_parity = parity ^ int(a + b == 1)
            size = len(walk) + 1
            if e == first_row:
                if new_parity == 1 and size <= best[1] and size >= 3 and third not in rows:
                    best[0], best[1] = [*walk, (t, a, b)], size - 1
                continue
            if e in rows or size + 1 > best[1]:
                continue
            for flag in graph.on_edge[e].tolist():
                s, c = divmod(flag, 3)
                if s == t or s in used or s < t0:
                    continue
                if size + to_close[2 * flag + new_parity] > best[1]:
                    continue
                walk.append((t, a, b))
                used.add(s)
                rows.add(e)
                thirds[third] = thirds.get(third, 0) + 1  # two triangles may share a third side
                extend(s, c, new_parity, walk, used, rows, thirds)
                thirds[third] -= 1
                if not thirds[third]:
                    del thirds[third]
                rows.discard(e)
                used.discard(s)
                walk.pop()

    extend(t0, a0, 0, [], {t0}, {first_row}, {})
    stats["starts"] = stats.get("starts", 0) + 1
    return best[0]


def _b_submatrix(space: TriangleSpace, walk, matrix: LabelledMatrix | None = None) -> Submatrix:
    te = space.triangle_edges
    rows = [int(te[t, a]) for t, a, _ in walk]
    cols = [2 * t for t, _, _ in walk]
    matrix = matrix if matrix is not None else constraint_matrix_b(space)
    entries = matrix.submatrix(rows, cols)
    return Submatrix(
        tuple(rows),
        tuple(cols),
        tuple(tuple(int(x) for x in r) for r in entries),
        bareiss_determinant(entries.tolist()),
    )


def b_hole_search(space: TriangleSpace, *, max_size: int | None = None, time_limit: float | None = None) -> TUVerdict:
    """Decide whether B of ``space`` is TU by its walk structure (method ``"walks"``).

    The holes of B are cycles of distinct triangles ``t_1, ..., t_k`` joined
    through distinct edges (rows), with no triangle's third side among the
    rows; such a hole has determinant +-2 iff its walk is twisted (a Moebius
    strip).  ``"TU"`` when B's walk graph has no odd closed walk; otherwise an
    iterative-deepening search from the proven bound 5 (no twisted walk of
    fewer than 5 distinct triangles, :func:`twisted_walk_types`) returns a
    smallest unbalanced hole (``"NOT TU"``), or ``"UNDECIDED"`` on time-out
    or beyond ``max_size``.

    >>> from tumcheck.lattice import TriangleSpace
    >>> b_hole_search(TriangleSpace((1, 1, 1), 3)).certificate.size
    5
    >>> b_hole_search(TriangleSpace((1, 1, 0), 2)).verdict
    'TU'
    """
    started = time.perf_counter()
    graph = _BWalkGraph.build(space)
    stats: dict = {"rows": space.n_edges, "cols": space.n_oriented, "lower_bound": 5}
    if not graph.has_odd_closed_walk():
        stats["seconds"] = time.perf_counter() - started
        return TUVerdict(
            "TU",
            "walks",
            proof=(
                "B's walk graph has no twisted (odd) closed walk, so B has no unbalanced hole; holes are the "
                "only minimal violators of a 0/+-1 matrix with at most 3 nonzeros per column "
                "(proofs/theorem-1.md, Lemma 2)"
            ),
            stats=stats,
            message="TU: no twisted closed walk of triangles",
        )
    deadline = _Deadline(time_limit)
    largest = min(space.n_edges, space.n_triangles)  # no square submatrix of B (up to parallel columns) is larger
    ceiling = largest if max_size is None else min(max_size, largest)
    bound = 5
    walk = None
    stats["searched_up_to"] = 4
    while bound <= ceiling and walk is None:
        for start in range(3 * space.n_triangles):
            walk = _b_cycles(graph, start, bound, deadline, stats)
            if walk is not None or deadline.expired:
                break
        if walk is None and not deadline.expired:
            stats["searched_up_to"] = bound
            bound += 1
        if deadline.expired:
            break
    stats["timed_out"] = deadline.expired
    stats["seconds"] = time.perf_counter() - started
    if walk is None and stats["searched_up_to"] >= largest:
        return TUVerdict(
            "TU",
            "walks",
            proof=(
                f"exhaustive search: B has no unbalanced hole of any size (up to {largest}, the largest possible); "
                "holes are the only minimal violators (proofs/theorem-1.md, Lemma 2)"
            ),
            stats=stats,
            message=f"TU: no unbalanced hole of B of any size (searched up to {largest})",
        )
    if walk is None:
        return TUVerdict(
            "UNDECIDED",
            "walks",
            max_size=max_size,
            stats=stats,
            message=f"UNDECIDED: no unbalanced hole of B of size <= {stats['searched_up_to']}",
        )
    cert = _b_submatrix(space, walk)
    if cert.determinant not in (-2, 2):
        raise AssertionError(f"walk search produced a B hole with determinant {cert.determinant}")
    stats.update(size=cert.size, minimal=True, triangles=[t for t, _, _ in walk], walk=[list(w) for w in walk])
    return TUVerdict(
        "NOT TU",
        "walks",
        certificate=cert,
        max_size=max_size,
        stats=stats,
        message=f"NOT TU: {cert.size} x {cert.size} twisted cycle of triangles in B, det {cert.determinant}"
        " (smallest violator)",
    )


# ----------------------------------------------------------- Fig. 4 rebuilt
def fans(space: TriangleSpace) -> list[tuple[int, int, int, int]]:
    """Every fan of the space: ``(v, t1, t5, t9)``, three unoriented triangles pairwise sharing distinct edges.

    Three distinct triangles pairwise sharing three distinct edges are the
    three faces of a (possibly flat) tetrahedron ``v a b c`` around the common
    vertex ``v``: ``t1 = vab``, ``t5 = vac``, ``t9 = vbc`` with ``e1 = va``,
    ``e2 = vb``, ``e3 = vc`` (the paper's T1, T5, T9; ``a < b < c``).

    >>> len(fans(TriangleSpace((1, 1, 0), 2)))
    4
    """
    tri = space.triangles
    keys = {tuple(t): i for i, t in enumerate(tri.tolist())}
    found = []
    for v in range(space.n_points):
        around = [t for t in tri[np.any(tri == v, axis=1)].tolist()]
        others = sorted({p for t in around for p in t if p != v})
        pairs = {tuple(sorted(p for p in t if p != v)) for t in around}
        for a, b, c in _triples(others):
            if (a, b) in pairs and (a, c) in pairs and (b, c) in pairs:
                key = lambda *p: keys[tuple(sorted(p))]  # noqa: E731
                found.append((v, key(v, a, b), key(v, a, c), key(v, b, c)))
    return found


def _triples(items: list[int]):
    for i in range(len(items)):
        for j in range(i + 1, len(items)):
            for k in range(j + 1, len(items)):
                yield items[i], items[j], items[k]


def _side(space: TriangleSpace, triangle: int, edge: int) -> int:
    return int(np.flatnonzero(space.triangle_edges[triangle] == edge)[0])


@dataclass
class Fig4Configuration:
    """The Fig. 4 / Table 1 configuration rebuilt in a triangle space.

    ``fan`` holds the oriented triangles named T1, T5, T9 by the paper and
    ``fan_edges`` the edges e1 = T1 n T5, e2 = T1 n T9, e3 = T5 n T9; ``hole``
    is the odd hole of D through them (walk ``T5 -e3- T9 -e2- T1 ~~> T5``,
    re-entering T5 through e1), ``labels`` names every oriented triangle it
    uses (T1 ... Tn) and ``edge_labels`` every edge it crosses.
    """

    space: TriangleSpace
    drop_flat_folds: bool
    hole: DHole
    fan: tuple[int, int, int]
    fan_edges: tuple[int, int, int]
    labels: dict[int, str]
    edge_labels: dict[int, str]
    certificate: Submatrix = field(default=None)

    def __post_init__(self):
        if self.certificate is None:
            self.certificate = self.hole.submatrix()

    @property
    def size(self) -> int:
        return self.hole.size

    @property
    def entry_sum(self) -> int:
        return self.certificate.total

    def row_name(self, flag: int) -> str:
        t, k = divmod(int(flag), 3)
        edge = int(self.space.triangle_edges[t // 2, k])
        return f"({self.labels[t]}, {self.edge_labels[edge]})"

    def col_name(self, col: int) -> str:
        n = self.space.n_oriented
        if col < n:
            return self.labels[int(col)]
        quads = self.space.quadrangles(drop_flat_folds=self.drop_flat_folds)
        q = int(col) - n
        pair = sorted((self.labels[int(quads.plus[q])], self.labels[int(quads.minus[q])]), key=_label_number)
        return "T" + ",".join(p[1:] for p in pair)

    def describe_triangle(self, oriented: int) -> str:
        verts = self.space.oriented_vertices(int(oriented))
        return " -> ".join(self.space.describe_point(v) for v in verts)


def _label_number(label: str) -> int:
    return int(label[1:])


def _name_configuration(space: TriangleSpace, hole: DHole, fan, fan_edges) -> tuple[dict, dict]:
    """Labels in the paper's scheme: T1, T5, T9 for the fan; T2..T8 around e1, T10..T13 around e2,
    T14..T17 around e3 (as in Table 1), then T18, T19, ... for triangles meeting none of them."""
    te = space.triangle_edges
    e1, e2, e3 = fan_edges
    labels = {fan[0]: "T1", fan[1]: "T5", fan[2]: "T9"}
    pools = {e1: [2, 3, 4, 6, 7, 8], e2: [10, 11, 12, 13], e3: [14, 15, 16, 17]}
    spare = iter(range(18, 10_000))
    met: dict[int, list[int]] = {}
    for t, a, b in hole.walk:
        met.setdefault(t, []).extend([int(te[t // 2, a]), int(te[t // 2, b])])
    for path in hole.connectors:
        edge = int(te[path[0] // 6, path[0] % 3])
        for f in path[1:-1]:
            met.setdefault(f // 3, []).append(edge)
    for t in [t for t, _, _ in hole.walk] + hole.connector_triangles:
        if t in labels:
            continue
        number = None
        for edge in (e1, e2, e3):
            if edge in met[t] and pools[edge]:
                number = pools[edge].pop(0)
                break
        labels[t] = f"T{number if number is not None else next(spare)}"
    edge_labels = {e1: "e1", e2: "e2", e3: "e3"}
    others = 0
    for t, a, b in hole.walk:
        for side in (a, b):
            edge = int(te[t // 2, side])
            if edge not in edge_labels:
                others += 1
                edge_labels[edge] = f"f{others}"
    return labels, edge_labels


def reconstruct_fig4(
    space: TriangleSpace, *, drop_flat_folds: bool = False, max_size: int | None = None, time_limit: float | None = None
) -> Fig4Configuration | None:
    """Rebuild Fig. 4 in ``space``: the smallest odd hole of D through a fan in the paper's pattern.

    The paper's configuration is a fan T1, T5, T9 with chains of quadrangles
    around e1, e2, e3, and only T1, T5, T9 as triangle columns.  That cannot
    violate Camion's criterion (the *fan lemma*, ``proofs/theorem-1.md``: the
    walk T1 -e1- T5 -e3- T9 -e2- T1 is never twisted), so the reconstruction
    keeps the paper's quadrangle chains T5 -e3- T9 and T9 -e2- T1 and replaces
    the e1 chain from T1 to T5 by the cheapest route that re-enters T5
    through e1 and twists the walk.  Returns the smallest such hole (ties:
    the first in the canonical order of fans), or ``None`` if there is none
    of size <= ``max_size``.

    >>> c = reconstruct_fig4(TriangleSpace((1, 1, 0), 2))
    >>> c.size, c.entry_sum % 4, abs(c.certificate.determinant)
    (9, 2, 2)
    """
    sub = subdictionary_d(space, None, drop_flat_folds)
    graph = WalkGraph.build(sub)
    if not graph.has_odd_closed_walk():
        return None
    deadline = _Deadline(time_limit)
    te = space.triangle_edges
    patterns = []
    for _, t1, t5, t9 in fans(space):
        e1, e2, e3 = (int(np.intersect1d(te[x], te[y])[0]) for x, y in ((t1, t5), (t1, t9), (t5, t9)))
        for roles in ((t1, t5, t9, e1, e2, e3), (t1, t9, t5, e2, e1, e3), (t5, t1, t9, e1, e3, e2),
                      (t5, t9, t1, e3, e1, e2), (t9, t1, t5, e2, e3, e1), (t9, t5, t1, e3, e2, e1)):  # fmt: skip
            u1, u5, u9, f1, f2, f3 = roles  # T1, T5, T9 and e1 (T1 n T5), e2 (T1 n T9), e3 (T5 n T9)
            for orient in range(8):
                o1, o5, o9 = (2 * u1 + (orient & 1), 2 * u5 + (orient >> 1 & 1), 2 * u9 + (orient >> 2 & 1))
                for out1 in range(3):
                    if out1 == _side(space, u1, f2):
                        continue
                    prefix = [
                        (o5, _side(space, u5, f1), _side(space, u5, f3)),
                        (o9, _side(space, u9, f3), _side(space, u9, f2)),
                        (o1, _side(space, u1, f2), out1),
                    ]
                    patterns.append(((o1, o5, o9), (f1, f2, f3), prefix))
    largest = min(sub.matrix.shape)
    ceiling = largest if max_size is None else min(max_size, largest)
    bound = general_lower_bound(drop_flat_folds)
    while bound <= ceiling:
        for fan, fan_edges, prefix in patterns:
            start = 3 * prefix[0][0] + prefix[0][1]
            hole = _walk_holes(graph, start, bound, deadline, prefix=prefix, canonical=False)
            if hole is not None:
                labels, edge_labels = _name_configuration(space, hole, fan, fan_edges)
                return Fig4Configuration(space, drop_flat_folds, hole, fan, fan_edges, labels, edge_labels)
            if deadline.expired:
                return None
        bound += 2
    return None


def smallest_embedding(
    *,
    drop_flat_folds: bool = False,
    max_points: int = 12,
    max_edge_sq: Iterable[int] = (1, 2, 3, 4, 5),
    time_limit: float | None = None,
) -> tuple[Fig4Configuration | None, list[dict]]:
    """The smallest triangle space in which :func:`reconstruct_fig4` succeeds, and the log of spaces tried.

    Spaces are boxes ``nx >= ny >= nz`` (the others are congruent) ordered by
    the number of lattice points, then ``max_edge_sq``; within the first class
    that holds the configuration every shape is tried and the smallest
    configuration kept (the first shape on ties).  Every smaller candidate is
    shown not to hold one (each log entry says why).
    """
    candidates = []
    for nx in range(max_points):
        for ny in range(nx + 1):
            for nz in range(ny + 1):
                points = (nx + 1) * (ny + 1) * (nz + 1)
                if points <= max_points:
                    candidates.extend((points, k, (nx, ny, nz)) for k in max_edge_sq)
    log = []
    best = None
    for points, k, shape in sorted(candidates):
        if best is not None and (points, k) != best[0]:
            break  # the rest of the best (points, max_edge_sq) class has been tried too
        space = TriangleSpace(shape, k)
        entry = {"shape": list(shape), "max_edge_sq": k, "points": points, "triangles": space.n_triangles}
        if space.n_triangles == 0:
            log.append(entry | {"result": "no triangles"})
            continue
        config = reconstruct_fig4(space, drop_flat_folds=drop_flat_folds, time_limit=time_limit)
        if config is None:
            tu = odd_hole_search(space, drop_flat_folds=drop_flat_folds, time_limit=time_limit)
            log.append(entry | {"result": f"no configuration; D is {tu.verdict} ({tu.message})"})
            continue
        log.append(entry | {"result": f"configuration with a {config.size} x {config.size} odd hole"})
        if best is None or config.size < best[1].size:
            best = ((points, k), config)
    return (best[1] if best else None), log


# ----------------------------------------------------------------- pictures
_FAN_COLOURS = {"T1": "#d62728", "T5": "#1f77b4", "T9": "#2ca02c"}
_EDGE_COLOURS = {"e1": "#9467bd", "e2": "#ff7f0e", "e3": "#17becf"}


def draw_triangles(
    space: TriangleSpace,
    labels: dict[int, str],
    path: str,
    *,
    edge_labels: dict[int, str] | None = None,
    title: str = "",
    highlight: Iterable[int] = (),
) -> str:
    """A matplotlib 3D picture (Agg canvas, no display needed) of labelled oriented triangles.

    Each triangle is drawn translucent with its label placed off its centroid
    along its normal, with a short arrow for the normal, so a triangle and its
    reverse (which coincide as sets) show as two labels on opposite sides.
    ``edge_labels`` names edges drawn thick; ``highlight`` triangles are drawn
    more opaque.  Returns ``path``.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    edge_labels = edge_labels or {}
    highlight = set(highlight)
    fig = Figure(figsize=(8, 7))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    pts = space.points.astype(float)
    ax.scatter(pts[:, 0], pts[:, 1], pts[:, 2], s=8, c="#999999", depthshade=False)
    ids = sorted(labels, key=lambda t: _label_number(labels[t]) if labels[t][1:].isdigit() else 0)
    scale = max(1.0, float(max(space.shape)))
    # Flat configurations: lift the reverse copies slightly so both show.
    for t in ids:
        verts = space.oriented_vertices(t)
        xyz = pts[verts]
        normal = space.integer_normals(np.array([t]))[0].astype(float)
        unit = normal / np.linalg.norm(normal)
        label = labels[t]
        colour = _FAN_COLOURS.get(label, "#7f7f7f")
        alpha = 0.45 if (label in _FAN_COLOURS or t in highlight) else 0.18
        ax.add_collection3d(Poly3DCollection([xyz], facecolors=colour, edgecolors="#333333", linewidths=0.6,
                                             alpha=alpha))  # fmt: skip
        centre = xyz.mean(axis=0)
        tip = centre + 0.12 * scale * unit
        ax.quiver(*centre, *(0.1 * scale * unit), color=colour, linewidth=1.2, arrow_length_ratio=0.35)
        ax.text(*tip, label, color=colour if colour != "#7f7f7f" else "#222222", fontsize=10, fontweight="bold",
                bbox={"facecolor": "white", "alpha": 0.7, "edgecolor": "none", "pad": 1})  # fmt: skip
    for edge, name in edge_labels.items():
        u, v = space.edges[edge]
        seg = pts[[u, v]]
        colour = _EDGE_COLOURS.get(name, "#444444")
        ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color=colour, linewidth=3.2 if name in _EDGE_COLOURS else 1.8,
                linestyle="-" if name in _EDGE_COLOURS else "--")  # fmt: skip
        mid = 0.62 * seg[0] + 0.38 * seg[1] + np.array([0.03, 0.03, 0.04]) * scale  # off-centre: fewer clashes
        ax.text(*mid, name, color=colour, fontsize=11, fontweight="bold",
                bbox={"facecolor": "white", "alpha": 0.6, "edgecolor": "none", "pad": 1})  # fmt: skip
    nx, ny, nz = space.shape
    ax.set_xlim(-0.1, nx + 0.1)
    ax.set_ylim(-0.1, ny + 0.1)
    ax.set_zlim(-0.1, max(nz, 1) + 0.1)
    ax.set_box_aspect((max(nx, 0.5), max(ny, 0.5), max(nz, 0.5)))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.view_init(elev=28 if nz else 55, azim=-58)
    if title:
        ax.set_title(title, fontsize=10)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    return str(path)


def draw_configuration(config: Fig4Configuration, path: str) -> str:
    """Picture of a rebuilt Fig. 4 configuration: T1, T5, T9 in colour, the edges e1, e2, e3 thick."""
    title = (
        f"{config.space}, drop_flat_folds={config.drop_flat_folds}: "
        f"{config.size} x {config.size} Eulerian submatrix, sum {config.entry_sum}, "
        f"det {config.certificate.determinant}"
    )
    return draw_triangles(config.space, config.labels, path, edge_labels=config.edge_labels, title=title)


# ---------------------------------------------------- the printed Table 1
#: The column heads of the printed Table 1, as in the paper copy (3 triangles, 22 quadrangles).
PRINTED_COLUMNS = (
    "T1", "T5", "T9", "T1,2", "T2,3", "T3,4", "T4,5", "T2,5", "T5,6", "T1,6", "T1,7", "T7,8", "T2,8",
    "T1,9", "T9,10", "T10,11", "T1,12", "T12,13", "T9,13", "T9,5", "T5,14", "T14,15", "T6,15", "T16,17", "T5,17",
)  # fmt: skip
#: The 19 printed rows (triangle, edge).
PRINTED_ROWS = tuple(
    [(f"T{i}", "e1") for i in range(1, 9)]
    + [(f"T{i}", "e2") for i in range(9, 14)]
    + [("T9", "e3"), ("T5", "e3")]
    + [(f"T{i}", "e3") for i in range(14, 18)]
)
#: The triangles the text puts around each edge (e2 also holds T1, which shares it with T9).
PRINTED_CHAINS = {"e1": set(range(1, 9)), "e2": {1, *range(9, 14)}, "e3": {5, 9, *range(14, 18)}}
_FAN_EDGES = {1: ("e1", "e2"), 5: ("e1", "e3"), 9: ("e2", "e3")}


def printed_table_facts(columns: Sequence[str] = PRINTED_COLUMNS, rows: Sequence = PRINTED_ROWS) -> dict:
    """What the printed Table 1 says when read literally, computed from its row and column heads.

    A quadrangle ``Ti,j`` lies on the edge whose chain (``PRINTED_CHAINS``)
    holds both triangles; the triangle columns T1, T5, T9 meet their two
    fan edges.  Returned: the printed size, the quadrangles on no common edge,
    the rows the columns need but the table lacks, the rows with an odd sum
    once those are added, and, per edge, whether the quadrangle graph is
    bipartite and which side T1, T5, T9 fall on.

    >>> f = printed_table_facts()
    >>> f["printed_size"], f["no_common_edge"], f["missing_rows"]
    ((19, 25), ['T6,15'], ['(T1, e2)'])
    """
    entries: dict[tuple[str, str], list[str]] = {}
    no_edge, graphs = [], {e: [] for e in PRINTED_CHAINS}
    for col in columns:
        numbers = [int(x) for x in col[1:].split(",")]
        if len(numbers) == 1:
            for edge in _FAN_EDGES[numbers[0]]:
                entries.setdefault((f"T{numbers[0]}", edge), []).append(col)
            continue
        on = [e for e, chain in PRINTED_CHAINS.items() if set(numbers) <= chain]
        if len(on) != 1:
            no_edge.append(col)
            continue
        graphs[on[0]].append(tuple(numbers))
        for n in numbers:
            entries.setdefault((f"T{n}", on[0]), []).append(col)
    printed = {f"({t}, {e})" for t, e in rows}
    needed = sorted(f"({t}, {e})" for t, e in entries)
    missing = [r for r in needed if r not in printed]
    odd = []
    for (t, e), cols in sorted(entries.items()):
        total = sum(1 if c in ("T1", "T5", "T9") else -1 for c in cols)
        if total % 2:
            odd.append(f"({t}, {e})")
    sides = {}
    for edge, pairs in graphs.items():
        colour: dict[int, int] = {}
        bipartite = True
        for start in sorted({n for p in pairs for n in p}):
            if start in colour:
                continue
            colour[start] = 0
            stack = [start]
            while stack:
                u = stack.pop()
                for a, b in pairs:
                    if u in (a, b):
                        w = b if u == a else a
                        if w not in colour:
                            colour[w] = 1 - colour[u]
                            stack.append(w)
                        elif colour[w] == colour[u]:
                            bipartite = False
        fan = {f"T{n}": colour.get(n) for n in (1, 5, 9) if n in PRINTED_CHAINS[edge]}
        sides[edge] = {"quadrangles": len(pairs), "bipartite": bipartite, "fan_sides": fan}
    return {
        "printed_size": (len(rows), len(columns)),
        "no_common_edge": no_edge,
        "missing_rows": missing,
        "rows_needed": len(needed),
        "odd_rows": odd,
        "edges": sides,
        "entry_sum": 2 * 3 - 2 * (len(columns) - 3),
    }


# ------------------------------------------------------- minimal violators
#: The minimal-violator cases of the reproduction: (label, matrix, shape, max_edge_sq, drop_flat_folds).
MINIMAL_CASES = (
    ("D-cube-2", "D", (1, 1, 1), 2, False),
    ("D-cube-2-no-flat-folds", "D", (1, 1, 1), 2, True),
    ("D-cube-3", "D", (1, 1, 1), 3, False),
    ("D-cube-3-no-flat-folds", "D", (1, 1, 1), 3, True),
    ("B-cube-2", "B", (1, 1, 1), 2, False),
    ("B-cube-3", "B", (1, 1, 1), 3, False),
)


def minimal_violator(
    matrix: str, shape: Sequence[int], max_edge_sq: int, drop_flat_folds: bool = False, *, confirm: bool = False,
    time_limit: float | None = None, confirm_time_limit: float | None = None,
) -> dict:  # fmt: skip
    """The smallest violating square submatrix of B or D of a space, with how its minimality is proved.

    The walk search (:func:`odd_hole_search`, :func:`b_hole_search`) is
    complete size by size, and holes are the only minimal violators, so its
    first hole is a smallest violator.  With ``confirm`` the independent
    exhaustive search of :func:`tumcheck.determinants.exhaustive_tu` (every
    connected Eulerian square submatrix) is run up to one size below, and must
    find nothing; ``confirm_time_limit`` bounds it (``row["exhaustive"]``
    then says up to which order it got).  Returns plain data with the verdict
    (its certificate) under ``"verdict"``.
    """
    space = TriangleSpace(tuple(shape), max_edge_sq)
    started = time.perf_counter()
    if matrix == "D":
        verdict = odd_hole_search(space, drop_flat_folds=drop_flat_folds, time_limit=time_limit)
        bound = general_lower_bound(drop_flat_folds)
    elif matrix == "B":
        verdict = b_hole_search(space, time_limit=time_limit)
        bound = 5
    else:
        raise InputError(f"unknown matrix {matrix!r}: expected 'B' or 'D'")
    seconds = time.perf_counter() - started
    row = {
        "matrix": matrix,
        "shape": list(shape),
        "max_edge_sq": max_edge_sq,
        "drop_flat_folds": bool(drop_flat_folds) if matrix == "D" else None,
        "verdict": verdict,
        "size": verdict.certificate.size if verdict.certificate else None,
        "determinant": verdict.certificate.determinant if verdict.certificate else None,
        "general_bound": bound,
        "seconds": seconds,
        "proof": (
            f"walk search complete for every size below {verdict.certificate.size}"
            if verdict.verdict == "NOT TU" and verdict.stats.get("minimal")
            else verdict.message
        ),
    }
    if confirm and verdict.certificate is not None:
        from tumcheck.determinants import exhaustive_tu
        from tumcheck.matrices import build_matrix

        labelled = build_matrix(tuple(shape), max_edge_sq, matrix, drop_flat_folds=drop_flat_folds)
        started = time.perf_counter()
        check = exhaustive_tu(labelled, max_size=verdict.certificate.size - 1, time_limit=confirm_time_limit)
        row["exhaustive"] = {
            "verdict": check.verdict,
            "max_size": check.max_size,
            "message": check.message,
            "seconds": time.perf_counter() - started,
            "confirms": check.verdict == "UNDECIDED" and check.max_size == verdict.certificate.size - 1,
        }
    return row


def subdictionary_lower_bound(drop_flat_folds: bool = False) -> int:
    """Fewest oriented triangles of a sub-dictionary whose D is not TU: at least 5, and 6 without flat folds.

    An odd hole has ``t >= 4`` triangle columns and a connector of even length,
    whose inner flag belongs to a further triangle (not a triangle column:
    that column would then meet three rows); without flat folds a walk of 4
    bounces, and the bounce's connector has two inner flags of two more
    triangles (proofs/theorem-1.md, Proposition 6).
    """
    return 6 if drop_flat_folds else 5


def smallest_subdictionary(space: TriangleSpace, *, drop_flat_folds: bool = False) -> dict:
    """A sub-dictionary of ``space`` with the fewest oriented triangles whose D is not TU.

    Among the smallest odd holes of D (from every start state), the one needing
    the fewest oriented triangles is taken; it is optimal when it meets
    :func:`subdictionary_lower_bound`.  The result also re-checks, with the
    walk search on the sub-dictionaries themselves, that D of the chosen
    sub-dictionary is not TU while D of each of its one-smaller subsets is TU.
    """
    sub = subdictionary_d(space, None, drop_flat_folds)
    graph = WalkGraph.build(sub)
    bound = general_lower_bound(drop_flat_folds)
    best = None
    deadline = _Deadline(None)
    while best is None and bound <= min(sub.matrix.shape):
        for start in graph.flags.tolist():
            hole = _walk_holes(graph, int(start), bound, deadline)
            if hole is not None and (best is None or len(hole.subdictionary) < len(best.subdictionary)):
                best = hole
        bound += 2
    if best is None:
        return {"space": str(space), "drop_flat_folds": drop_flat_folds, "found": False}
    chosen = best.subdictionary
    verdict = odd_hole_search(subdictionary_d(space, chosen, drop_flat_folds))
    smaller = [
        odd_hole_search(subdictionary_d(space, [t for t in chosen if t != drop], drop_flat_folds)).verdict
        for drop in chosen
    ]
    return {
        "space": space,
        "drop_flat_folds": drop_flat_folds,
        "found": True,
        "oriented": chosen,
        "size": len(chosen),
        "lower_bound": subdictionary_lower_bound(drop_flat_folds),
        "optimal": len(chosen) == subdictionary_lower_bound(drop_flat_folds),
        "verdict": verdict,
        "subsets_tu": all(v == "TU" for v in smaller),
        "hole": best,
    }


def fan_configuration_verdict(config: Fig4Configuration, *, time_limit: float | None = 60) -> TUVerdict:
    """TU verdict (CMR) for the paper's literal configuration in ``config``'s space.

    The matrix: rows all flags on e1, e2, e3; columns T1, T5, T9 and every
    quadrangle of the space on e1, e2 or e3 -- the three triangle columns
    with the complete quadrangle chains around the three edges.  The fan lemma
    says it is TU; CMR confirms it with a decomposition.
    """
    from tumcheck.cmr import cmr_tu

    space, drop = config.space, config.drop_flat_folds
    d = constraint_matrix_d(space, drop_flat_folds=drop)
    quads = d.quadrangles
    edges = np.asarray(config.fan_edges)
    flag_edge = space.triangle_edges[np.arange(3 * space.n_oriented) // 6, np.arange(3 * space.n_oriented) % 3]
    rows = np.flatnonzero(np.isin(flag_edge, edges))
    cols = np.concatenate([np.asarray(config.fan), space.n_oriented + np.flatnonzero(np.isin(quads.edge, edges))])
    return cmr_tu(d.matrix[rows][:, cols], time_limit=time_limit)


# ------------------------------------------------------------ reproduction
def certificate_of(verdict: TUVerdict, source, **notes) -> dict:
    """The certificate (a dict) of a NOT TU verdict on ``source``, re-checked by the independent verifier.

    The certificate format (``tumcheck.certificate``) names the kind of
    certificate; a walk-search result is an unbalanced hole, so it is stored
    as a ``"holes"`` certificate, with ``found_by`` naming the search that
    found it and ``notes`` (plain data) added to its search statistics.
    Raises ``AssertionError`` if the verifier rejects it.
    """
    import dataclasses

    from tumcheck.certificate import certificate_dict, verify_certificate

    stats = dict(verdict.stats) | {"found_by": f"tumcheck.theorem1 ({verdict.method} search)"} | notes
    method = "holes" if verdict.method == "walks" else verdict.method
    cert = certificate_dict(dataclasses.replace(verdict, method=method, stats=stats), source)
    check = verify_certificate(cert)
    if not check.ok:
        raise AssertionError(f"certificate rejected: {check.reasons}")
    return cert


def certify(verdict: TUVerdict, source: LabelledMatrix, path, **notes) -> dict:
    """Write :func:`certificate_of` as JSON to ``path``, re-check the file, and return what was checked."""
    import json

    from tumcheck.certificate import verify_certificate

    Path(path).write_text(json.dumps(certificate_of(verdict, source, **notes), indent=1) + "\n")
    check = verify_certificate(path)
    if not check.ok:
        raise AssertionError(f"certificate {path} rejected: {check.reasons}")
    return {"path": str(path), "ok": check.ok, "determinant": check.determinant, "checked": check.checked}


def configuration_verdict(config: Fig4Configuration) -> TUVerdict:
    """The NOT TU verdict backed by a rebuilt configuration (method ``"walks"``)."""
    cert = config.certificate
    return TUVerdict(
        "NOT TU",
        "walks",
        certificate=cert,
        stats={
            "configuration": "Fig. 4 / Table 1, rebuilt",
            "labels": {str(t): name for t, name in config.labels.items()},
            "edge_labels": {str(e): name for e, name in config.edge_labels.items()},
            "row_names": [config.row_name(r) for r in cert.rows],
            "column_names": [config.col_name(c) for c in cert.cols],
            "walk": [list(w) for w in config.hole.walk],
            "connectors": config.hole.connectors,
            "entry_sum": cert.total,
        },
        message=(
            f"NOT TU: {cert.size} x {cert.size} Eulerian submatrix of D with entry sum {cert.total} "
            f"(= {cert.total % 4} mod 4) and determinant {cert.determinant}"
        ),
    )


def _matrix_markdown(config: Fig4Configuration) -> list[str]:
    cert = config.certificate
    heads = [config.col_name(c) for c in cert.cols]
    lines = ["| row \\ column | " + " | ".join(heads) + " | row sum |", "|---" * (len(heads) + 2) + "|"]
    for r, entries in zip(cert.rows, cert.entries, strict=True):
        cells = [f"{v:+d}" if v else "." for v in entries]
        lines.append(f"| {config.row_name(r)} | " + " | ".join(cells) + f" | {sum(entries)} |")
    lines.append("| column sum | " + " | ".join(str(s) for s in cert.col_sums) + f" | **{cert.total}** |")
    return lines


def _configuration_markdown(config: Fig4Configuration, cert_path: str, picture: str, fan_tu: TUVerdict | None):
    cert = config.certificate
    walk = " -> ".join(
        f"{config.labels[t]} ({config.edge_labels[int(config.space.triangle_edges[t // 2, a])]} in, "
        f"{config.edge_labels[int(config.space.triangle_edges[t // 2, b])]} out)"
        for t, a, b in config.hole.walk
    )
    lines = [
        f"Space: `{config.space}`, `drop_flat_folds={config.drop_flat_folds}` "
        f"(D is {3 * config.space.n_oriented} x {constraint_matrix_d(config.space, config.drop_flat_folds).shape[1]}).",
        "",
        f"![configuration]({picture})",
        "",
        "| label | oriented triangle (cyclic vertex order) | role |",
        "|---|---|---|",
    ]
    columns = set(config.hole.triangles)
    for t, name in sorted(config.labels.items(), key=lambda kv: _label_number(kv[1])):
        role = "fan (paper's name)" if name in ("T1", "T5", "T9") else ""
        role = (role + ", " if role else "") + ("triangle column" if t in columns else "quadrangles only")
        lines.append(f"| {name} | {config.describe_triangle(t)} | {role} |")
    lines += ["", "| edge | endpoints |", "|---|---|"]
    for e, name in sorted(config.edge_labels.items(), key=lambda kv: (kv[1][0], int(kv[1][1:]))):
        u, v = config.space.edges[e]
        lines.append(f"| {name} | {config.space.describe_point(u)} - {config.space.describe_point(v)} |")
    lines += [
        "",
        f"Walk of the triangle columns: {walk} -> back to {config.labels[config.hole.walk[0][0]]}.",
        "",
        *_matrix_markdown(config),
        "",
        f"Every row and column sum is even (the submatrix is Eulerian); the entry sum is **{cert.total}**, "
        f"which is {cert.total % 4} mod 4, so Camion's criterion fails; the exact determinant "
        f"(fraction-free Bareiss, re-checked with sympy by the verifier) is **{cert.determinant}**. "
        f"Certificate: [`{Path(cert_path).name}`]({cert_path}) (`tumcheck verify {Path(cert_path).name}`).",
    ]
    if fan_tu is not None:
        lines += [
            "",
            f"The paper's literal configuration in this space -- the rows of all flags on e1, e2, e3, the "
            f"columns T1, T5, T9 and all quadrangles on e1, e2, e3 -- is **{fan_tu.verdict}** "
            f"({fan_tu.message}), as the fan lemma says.",
        ]
    return lines


PRINTED_TABLE_NOTES = """\
Read literally, the printed Table 1 cannot be the matrix of the proof:

* it has {rows} rows and {cols} columns, so it is not square;
* the columns T1,9 and T1,12 need the row (T1, e2), which is not printed (with it, {needed} rows);
* the column {no_edge} names T6 (a triangle of the e1 chain) and T15 (of the e3 chain), which share no edge,
  so it is no quadrangle of the configuration;
* with (T1, e2) added, the rows {odd} have odd sums, so the matrix is not Eulerian;
* the e1 chain puts T1 and T5 on the same side of its quadrangle graph (both induce the same orientation of
  e1), while T1,9 and T9,5 join T9 directly to both: for three triangles around a vertex this is impossible,
  since the number of such same-orientation contacts is always even (the fan lemma, proofs/theorem-1.md);
  read as T15,16, the column T6,15 would close the odd cycle T5-T14-T15-T16-T17 on e3, impossible when
  quadrangles join opposite orientations (eq. 8);
* its entry sum would be 2 * 3 - 2 * 22 = {total}, 2 mod 4, whatever the rows: that part of the claim only
  counts columns.

More fundamentally, **no** matrix with only T1, T5, T9 as triangle columns and quadrangle chains around
e1, e2, e3 violates Camion's criterion in D as tumcheck builds it (quadrangles join triangles inducing
opposite orientations): going around such an Eulerian submatrix passes T1, T5, T9 in a fan, and a fan is
never twisted (proofs/theorem-1.md, Lemma 4). A violation needs a twisted (Moebius-like) closed chain of
triangle columns, and the shortest has four. The reconstruction therefore keeps the paper's fan and its
chains on e3 (T5 - T9) and e2 (T9 - T1), and replaces the chain on e1 by the cheapest route from T1 back
into T5 through e1 that twists the chain. It then chooses the smallest such configuration, in the
smallest triangle space that holds one (fewest lattice points, then smallest max_edge_sq). Labels follow
the paper's scheme: T1, T5, T9 for the fan, T2..T8 for further triangles met on e1, T10..T13 on e2,
T14..T17 on e3, T18.. for the rest.
"""


def reproduce_theorem1(
    out_dir,
    *,
    confirm: bool = False,
    time_limit: float | None = None,
    confirm_time_limit: float | None = 1800.0,
    progress: bool = False,
) -> dict:
    """Write the Theorem 1 reproduction to ``out_dir`` and return a summary (plain data plus paths).

    Files: ``theorem1.md`` (the summary), ``fig4.png`` and
    ``fig4-no-flat-folds.png`` (the rebuilt configurations),
    ``subdictionary*.png`` (the smallest non-TU sub-dictionaries) and
    ``certificates/*.json`` (every NOT TU claim, each re-checked by
    :func:`tumcheck.certificate.verify_certificate` as it is written).  With
    ``confirm`` the minimal violators are also confirmed by the exhaustive
    search below their size, each within ``confirm_time_limit`` seconds (here:
    under a minute per case for the cube with ``max_edge_sq=2``, 11 and 21
    minutes for D with ``max_edge_sq=3`` with and without flat folds; a search
    cut off by the limit is reported with the order it completed).
    """
    from tqdm import tqdm

    out = Path(out_dir)
    certs = out / "certificates"
    certs.mkdir(parents=True, exist_ok=True)
    bar = tqdm(total=4, desc="theorem 1", disable=not progress)
    summary: dict = {"out": str(out), "configurations": [], "minimal": [], "subdictionaries": []}
    facts = printed_table_facts()
    md = [
        "# Theorem 1: D is not totally unimodular",
        "",
        "Reproduction of Section 4.2 (Theorem 1, Fig. 4, Table 1) of Schoenemann, Masnou and Cremers, "
        "with checkable certificates. Proofs: `proofs/theorem-1.md`.",
        "",
        "## The printed Table 1",
        "",
        PRINTED_TABLE_NOTES.format(
            rows=facts["printed_size"][0],
            cols=facts["printed_size"][1],
            needed=facts["rows_needed"],
            no_edge=", ".join(facts["no_common_edge"]),
            odd=", ".join(facts["odd_rows"]),
            total=facts["entry_sum"],
        ),
    ]
    for drop, stem in ((False, "fig4"), (True, "fig4-no-flat-folds")):
        config, log = smallest_embedding(drop_flat_folds=drop, time_limit=time_limit)
        bar.update()
        if config is None:
            md += [f"## Rebuilt configuration (drop_flat_folds={drop})", "", "None found in the spaces tried.", ""]
            continue
        source = constraint_matrix_d(config.space, drop_flat_folds=drop)
        verdict = configuration_verdict(config)
        cert = certify(verdict, source, certs / f"theorem-1-{stem}.json", drop_flat_folds=drop)
        picture = draw_configuration(config, out / f"{stem}.png")
        try:
            fan_tu = fan_configuration_verdict(config)
        except ImportError:  # CMR is a test extra
            fan_tu = None
        chosen = next(
            i
            for i, e in enumerate(log)
            if e["result"].startswith("configuration") and tuple(e["shape"]) == tuple(config.space.shape)
            and e["max_edge_sq"] == config.space.max_edge_sq
        )  # fmt: skip
        smaller = [entry for entry in log[:chosen] if entry["result"] != "no triangles"]
        md += [
            f"## Rebuilt configuration{' without flat folds' if drop else ''}",
            "",
            f"Smallest space: `shape={tuple(config.space.shape)}`, `max_edge_sq={config.space.max_edge_sq}` "
            f"({len(log)} candidate spaces tried in order; those with triangles before it: "
            + ("; ".join(f"{tuple(e['shape'])}, k={e['max_edge_sq']}: {e['result']}" for e in smaller) or "none")
            + ").",
            "",
            *_configuration_markdown(config, f"certificates/{Path(cert['path']).name}", f"{stem}.png", fan_tu),
            "",
        ]
        summary["configurations"].append(
            {
                "drop_flat_folds": drop,
                "shape": list(config.space.shape),
                "max_edge_sq": config.space.max_edge_sq,
                "size": config.size,
                "entry_sum": config.entry_sum,
                "determinant": config.certificate.determinant,
                "certificate": cert["path"],
                "picture": picture,
                "fan_configuration": None if fan_tu is None else fan_tu.verdict,
            }
        )
    md += [
        "## Minimal violators",
        "",
        "Smallest violating square submatrix (every smaller one has determinant 0 or +-1). Holes are the only "
        "minimal violators (proofs/theorem-1.md, Lemma 2), and the walk search is complete size by size"
        + ("; the exhaustive search of `tumcheck.determinants` is run below each size as well." if confirm else ".")
        + "",
        "",
        "| matrix | space | drop_flat_folds | size | det | general bound | proof | seconds | certificate |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, kind, shape, k, drop in MINIMAL_CASES:
        row = minimal_violator(
            kind, shape, k, drop, confirm=confirm, time_limit=time_limit, confirm_time_limit=confirm_time_limit
        )
        verdict = row.pop("verdict")
        cert_path = None
        if verdict.verdict == "NOT TU":
            space = TriangleSpace(shape, k)
            source = constraint_matrix_d(space, drop) if kind == "D" else constraint_matrix_b(space)
            cert_path = certify(verdict, source, certs / f"theorem-1-minimal-{name}.json")["path"]
        proof = row["proof"]
        if "exhaustive" in row:
            ex = row["exhaustive"]
            if ex["confirms"]:
                proof += f"; exhaustive search: no violator below {row['size']} ({ex['seconds']:.0f} s)"
            else:
                proof += f"; exhaustive search stopped at its time limit: none up to {ex['max_size']}"
        md.append(
            f"| {kind} | {tuple(shape)}, k={k} | {'' if kind == 'B' else drop} | {row['size']} | {row['determinant']} "
            f"| {row['general_bound']} | {proof} | {row['seconds']:.2f} | "
            + (f"[`{Path(cert_path).name}`](certificates/{Path(cert_path).name})" if cert_path else "")
            + " |"
        )
        summary["minimal"].append(row | {"name": name, "certificate": cert_path})
    bar.update()
    md += [
        "",
        "## Smallest sub-dictionaries with D not TU",
        "",
        "Fewest oriented triangles whose D (rows: their flags; columns: them and their quadrangles) is not TU. "
        "The lower bound is proved in proofs/theorem-1.md (Proposition 6); each listed set also has D TU "
        "after removing any one triangle (checked).",
        "",
    ]
    for drop, shape, stem in ((False, (1, 1, 0), "subdictionary"), (True, (1, 1, 1), "subdictionary-no-flat-folds")):
        space = TriangleSpace(shape, 2)
        result = smallest_subdictionary(space, drop_flat_folds=drop)
        labels = {t: f"S{i + 1}" for i, t in enumerate(result["oriented"])}
        columns = set(result["hole"].triangles)
        picture = draw_triangles(
            space,
            labels,
            out / f"{stem}.png",
            title=f"{space}: {result['size']} oriented triangles, D not TU (triangle columns opaque)",
            highlight=columns,
        )
        verdict = result["verdict"]
        cert_path = certify(
            verdict,
            constraint_matrix_d(space, drop),
            certs / f"theorem-1-{stem}.json",
            subdictionary=[int(t) for t in result["oriented"]],
        )["path"]
        md += [
            f"### {'Without' if drop else 'With'} flat folds: {result['size']} oriented triangles "
            f"(lower bound {result['lower_bound']}; {'optimal' if result['optimal'] else 'not shown optimal'})",
            "",
            f"![sub-dictionary]({stem}.png)",
            "",
            "| label | oriented triangle | in the odd hole |",
            "|---|---|---|",
            *[
                f"| {labels[t]} | {' -> '.join(space.describe_point(v) for v in space.oriented_vertices(t))} | "
                + ("triangle column" if t in columns else "quadrangles only")
                + " |"
                for t in result["oriented"]
            ],
            "",
            f"{verdict.message}; every subset with one triangle fewer: "
            f"{'TU' if result['subsets_tu'] else 'NOT all TU'}. Certificate: "
            f"[`{Path(cert_path).name}`](certificates/{Path(cert_path).name}).",
            "",
        ]
        summary["subdictionaries"].append(
            {
                "drop_flat_folds": drop,
                "shape": list(shape),
                "max_edge_sq": 2,
                "size": result["size"],
                "optimal": result["optimal"],
                "oriented": [int(t) for t in result["oriented"]],
                "certificate": cert_path,
                "picture": picture,
            }
        )
    bar.update()
    md += [
        "## Monotonicity",
        "",
        "A quadrangle is determined by its two triangles, so D of a sub-dictionary is a submatrix of D of "
        "any dictionary containing it: every certificate above stays a certificate in every triangle space "
        "whose dictionary contains (a congruent copy of) its triangles -- any box containing the shape, "
        "with any larger max_edge_sq (proofs/theorem-1.md, Proposition 7). The flat-fold-free certificates "
        "hold for D with or without flat folds; the others need the flat folds.",
        "",
    ]
    path = out / "theorem1.md"
    path.write_text("\n".join(md) + "\n")
    bar.update()
    bar.close()
    summary["markdown"] = str(path)
    return summary
