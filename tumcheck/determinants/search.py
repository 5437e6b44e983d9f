"""The searches: every candidate square, or randomized growths, each tested, within a time limit.

:func:`search_exhaustive` and :func:`search_random` walk a :class:`~tumcheck.determinants.graph.SearchGraph`
and test each square met (:func:`nonsingular`, :func:`violating`, or the caller's test, as in
:mod:`tumcheck.camion`); :func:`search_stats` reports what they met.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tumcheck.determinants.clock import SearchTimeout, _Clock
from tumcheck.determinants.exact import _bareiss
from tumcheck.determinants.graph import Block, SearchGraph
from tumcheck.determinants.squares import eulerian_squares, random_squares


@dataclass
class SearchOutcome:
    """What a search over a :class:`SearchGraph` met.

    ``found``: violators as (block, local rows, local cols), in the order
    found; ``complete_up_to``: every candidate of order at most this was
    tested (exhaustive search); ``tested``: number of candidates tested;
    ``timed_out``: the time limit stopped the search.
    """

    found: list[tuple[Block, list[int], list[int]]] = field(default_factory=list)
    complete_up_to: int = 1
    tested: int = 0
    tested_by_size: dict[int, int] = field(default_factory=dict)
    tries: int = 0
    timed_out: bool = False
    nodes: int = 0
    seconds: float = 0.0


Test = Callable[[Block, list[int], list[int]], bool]


def search_exhaustive(
    graph: SearchGraph,
    max_size: int,
    test: Test,
    *,
    time_limit: float | None = None,
    progress: bool = False,
    max_found: int = 1,
    desc: str = "exhaustive search",
    start: float | None = None,
) -> SearchOutcome:
    """Test every connected Eulerian square submatrix of order ``2 .. max_size``, smallest first.

    Stops once ``max_found`` candidates passed ``test`` (finishing nothing
    beyond), or at the time limit, counted from ``start`` (a
    ``time.perf_counter()`` value; default now); ``complete_up_to`` is the
    largest order whose candidates were all tested.  The clock counts search
    nodes and candidates tested alike, so a level that yields many
    candidates per node stops on time too.
    """
    clock = _Clock(time_limit, start)
    outcome = SearchOutcome()
    bar = _progress_bar(progress, total=max(max_size - 1, 0), desc=desc, unit="order")
    try:
        for k in range(2, max_size + 1):
            for block in graph.blocks:
                if block.order < k:
                    continue
                for rows, cols in eulerian_squares(block, k, clock):
                    clock.step()
                    outcome.tested += 1
                    outcome.tested_by_size[k] = outcome.tested_by_size.get(k, 0) + 1
                    if test(block, rows, cols):
                        outcome.found.append((block, rows, cols))
                        if len(outcome.found) >= max_found:
                            return outcome
            outcome.complete_up_to = k
            if bar is not None:
                bar.update(1)
                bar.set_postfix(nodes=clock.nodes, tested=outcome.tested)
    except SearchTimeout:
        outcome.timed_out = True
    finally:
        outcome.nodes, outcome.seconds = clock.nodes, clock.elapsed
        if bar is not None:
            bar.close()
    outcome.complete_up_to = max(outcome.complete_up_to, max_size if not outcome.timed_out else 1)
    return outcome


def search_random(
    graph: SearchGraph,
    max_size: int,
    test: Test,
    *,
    seed: int | None = None,
    tries: int | None = None,
    time_limit: float | None = None,
    progress: bool = False,
    max_found: int = 1,
    desc: str = "random search",
) -> tuple[SearchOutcome, int]:
    """Run ``tries`` randomized growths (:func:`random_squares`) and test every square met.

    ``tries=None`` means 1000 growths, or as many as fit in ``time_limit``
    when one is given.  Returns the outcome and the seed used (drawn afresh
    when ``seed`` is None, so that every run can be repeated).
    """
    if seed is None:
        seed = int(np.random.SeedSequence().generate_state(1)[0])
    rng = np.random.default_rng(seed)
    if tries is None:
        tries = 1000 if time_limit is None else None
    clock = _Clock(time_limit)
    outcome = SearchOutcome(complete_up_to=1)
    bar = _progress_bar(progress, total=tries, desc=desc, unit="try")
    try:
        while graph.blocks and (tries is None or outcome.tries < tries):
            if clock.expired():
                outcome.timed_out = tries is not None
                break
            outcome.tries += 1
            for block, rows, cols in random_squares(graph, max_size, rng):
                outcome.tested += 1
                k = len(rows)
                outcome.tested_by_size[k] = outcome.tested_by_size.get(k, 0) + 1
                if test(block, rows, cols):
                    key = (id(block), tuple(rows), tuple(cols))
                    if all((id(b), tuple(r), tuple(c)) != key for b, r, c in outcome.found):
                        outcome.found.append((block, rows, cols))
                    if len(outcome.found) >= max_found:
                        return outcome, seed
            if bar is not None:
                bar.update(1)
    finally:
        outcome.seconds = clock.elapsed
        if bar is not None:
            bar.close()
    return outcome, seed


def _progress_bar(progress: bool, total: int | None, desc: str, unit: str):
    if not progress:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=total, desc=desc, unit=unit, leave=False)


def nonsingular(block: Block, rows: list[int], cols: list[int]) -> bool:
    """Test: the (local) square submatrix has a nonzero determinant."""
    return _bareiss(block.entries(rows, cols)) != 0


def violating(block: Block, rows: list[int], cols: list[int]) -> bool:
    """Test: the (local) square submatrix has a determinant outside {-1, 0, 1}."""
    return abs(_bareiss(block.entries(rows, cols))) > 1


def search_stats(graph: SearchGraph, outcome: SearchOutcome, **extra) -> dict[str, Any]:
    """JSON-friendly statistics of a search: reductions, components, candidates tested, time."""
    largest = sorted(graph.blocks, key=lambda b: b.n_vertices, reverse=True)[:5]
    stats = {
        "reductions": dict(graph.reductions),
        "largest_components": [[b.n_rows, len(b.cols)] for b in largest],
        "tested": outcome.tested,
        "tested_by_size": {int(k): int(v) for k, v in sorted(outcome.tested_by_size.items())},
        "seconds": round(outcome.seconds, 6),
        "timed_out": outcome.timed_out,
    }
    if outcome.nodes:
        stats["search_nodes"] = outcome.nodes
    stats.update(extra)
    return stats
