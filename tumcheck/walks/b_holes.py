"""The smallest unbalanced holes of B: twisted cycles of distinct triangles (Moebius strips), and abstract walk types.

A hole of B passes through distinct triangles, each sharing an edge with the
next, and is unbalanced iff the cycle is twisted; :func:`b_hole_search` finds a
shortest one by bounded cycle search with the determinant recomputed exactly,
or proves that none exists.  :func:`twisted_walk_types` lists the twisted
closed walks of ``t`` triangles up to relabelling, the combinatorial types the
proofs of ``proofs/theorem-1.md`` go through.

>>> len(twisted_walk_types(4)) > 0
True
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components, dijkstra

from tumcheck.determinants import bareiss_determinant
from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import LabelledMatrix, constraint_matrix_b
from tumcheck.verdict import Submatrix, TUVerdict
from tumcheck.walks.graph import Deadline

__all__ = ["b_hole_search", "twisted_walk_types"]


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
