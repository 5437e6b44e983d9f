"""Complete searches for the smallest unbalanced holes of D and B, by closed walks of triangles.

Theorem 1 of the paper (Section 4.2) shows that D is not totally unimodular;
this module finds, in a real lattice triangle space, the *smallest* submatrices
that violate total unimodularity, exactly, and proves that none is smaller.
The proofs are in ``proofs/hole-lemma.md`` and ``proofs/theorem-1.md``; the
lemmas are quoted here briefly.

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
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components, dijkstra

from tumcheck.determinants import bareiss_determinant
from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import LabelledMatrix, SubDictionary, constraint_matrix_b, constraint_matrix_d, subdictionary_d
from tumcheck.verdict import Submatrix, TUVerdict

__all__ = [
    "WalkGraph",
    "DHole",
    "odd_hole_search",
    "find_odd_holes",
    "smallest_hole_from",
    "Deadline",
    "general_lower_bound",
    "b_hole_search",
    "twisted_walk_types",
]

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


def smallest_hole_from(
    graph: WalkGraph,
    start: int,
    bound: int,
    deadline: Deadline,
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
    deadline = Deadline(time_limit)
    candidates = [int(f) for f in (graph.flags if starts is None else starts)]
    largest = min(graph.sub.matrix.shape)
    ceiling = largest if max_size is None else min(max_size, largest)
    bound = lower_bound + 1 - lower_bound % 2
    stats["timed_out"] = False
    stats["searched_up_to"] = bound - 2
    while bound <= ceiling:
        for start in candidates:
            hole = smallest_hole_from(graph, start, bound, deadline, stats=stats)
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


def _b_cycles(graph: _BWalkGraph, start: int, bound: int, deadline: Deadline, stats: dict):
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
    deadline = Deadline(time_limit)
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
