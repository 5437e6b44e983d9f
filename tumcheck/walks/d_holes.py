"""The smallest unbalanced holes of D, by an exact search over twisted closed walks of the walk graph.

:func:`odd_hole_search` decides whether D (of a space or a sub-dictionary) has
an unbalanced hole and finds a smallest one, with the proof that none is
smaller: the lower bound from the cheapest odd closed walk in the parity double
cover of :class:`~tumcheck.walks.graph.WalkGraph`, deepened until a walk is
realized with vertex-disjoint connectors.  The argument is in
:mod:`tumcheck.walks` and ``proofs/theorem-1.md``.

>>> general_lower_bound(), general_lower_bound(drop_flat_folds=True)
(9, 11)
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence

from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import SubDictionary, subdictionary_d
from tumcheck.verdict import TUVerdict
from tumcheck.walks.graph import Deadline, DHole, WalkGraph, _hole_from_walk, _realize

__all__ = ["odd_hole_search", "find_odd_holes", "smallest_hole_from", "general_lower_bound"]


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
