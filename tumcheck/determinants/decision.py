"""The verdicts: the exhaustive TU decision (:func:`exhaustive_tu`) and the minor search (:func:`minor_search`).

Both answer with a :class:`~tumcheck.verdict.TUVerdict`; :func:`exhaustive_refusal` says when an unbounded
exhaustive decision is too large to attempt.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import scipy.sparse as sp

from tumcheck.determinants.certificates import entry_violation
from tumcheck.determinants.graph import SearchGraph
from tumcheck.determinants.search import nonsingular, search_exhaustive, search_random, search_stats, violating
from tumcheck.errors import InputError
from tumcheck.verdict import TUVerdict, as_integer_matrix

#: Without a time limit or a size bound, the exhaustive decision is not attempted on a matrix whose largest
#: component after the reductions has more rows + columns than this (its cost grows exponentially with them).
EXHAUSTIVE_MAX_VERTICES = 60


def check_positive_int(max_size: Any, name: str = "max_size") -> int | None:
    """``max_size`` as an int (``None`` stays ``None``); ``InputError`` naming ``name`` unless positive."""
    if max_size is None:
        return None
    if isinstance(max_size, bool) or not isinstance(max_size, int | np.integer) or max_size < 1:
        raise InputError(f"{name}={max_size!r} must be a positive integer")
    return int(max_size)


def trivial_verdict(A: sp.csc_array, method: str) -> TUVerdict | None:
    """The verdict when there is nothing to search: an empty matrix, or an entry outside {-1, 0, 1}."""
    if A.shape[0] == 0 or A.shape[1] == 0:
        return TUVerdict(
            "TU", method, proof="the matrix is empty: it has no square submatrix", max_size=0, message="TU (empty)"
        )
    bad = entry_violation(A)
    if bad is not None:
        return TUVerdict(
            "NOT TU",
            method,
            certificate=bad,
            max_size=1,
            message=f"NOT TU: entry ({bad.rows[0]}, {bad.cols[0]}) = {bad.determinant} is outside {{-1, 0, 1}}",
        )
    return None


def reduced_away_verdict(graph: SearchGraph, A: sp.csc_array, method: str) -> TUVerdict | None:
    """``"TU"`` when the reductions leave nothing that could hold a smallest violator, else ``None``."""
    if graph.blocks:
        return None
    return TUVerdict(
        "TU",
        method,
        max_size=min(A.shape),
        stats={"reductions": dict(graph.reductions)},
        proof="all entries are in {-1, 0, 1}, and after dropping zero and parallel lines the 2-core of the "
        "row/column graph is empty, so no square submatrix can be a smallest violator "
        "(lemma in tumcheck.determinants)",
        message=f"TU: every square submatrix (orders 1..{min(A.shape)}) was covered",
    )


def _exhaustive_verdict(A: sp.csc_array, max_size, time_limit, progress, method: str) -> TUVerdict:
    start = time.perf_counter()  # the reductions count against the time limit too
    trivial = trivial_verdict(A, method)
    if trivial is not None:
        return trivial
    graph = SearchGraph.from_matrix(A)
    full = graph.order
    bound = full if max_size is None else min(max_size, full)
    outcome = search_exhaustive(graph, bound, nonsingular, time_limit=time_limit, progress=progress, start=start)
    stats = search_stats(graph, outcome, complete_up_to=outcome.complete_up_to)
    if outcome.found:
        block, rows, cols = outcome.found[0]
        cert = graph.certificate(block, rows, cols)
        if abs(cert.determinant) < 2:  # lemma (e) says this cannot happen; refuse to claim anything if it does
            raise RuntimeError(f"internal error: Eulerian submatrix {cert} has determinant {cert.determinant}")
        return TUVerdict(
            "NOT TU",
            method,
            certificate=cert,
            max_size=cert.size,
            stats=stats,
            message=f"NOT TU: {cert.size} x {cert.size} submatrix with determinant {cert.determinant}",
        )
    reached = outcome.complete_up_to
    if outcome.timed_out:
        return TUVerdict(
            "UNDECIDED",
            method,
            max_size=reached,
            stats=stats,
            message=f"UNDECIDED up to size {reached}: no violating minor of order <= {reached} "
            f"(time limit {time_limit} s reached during order {reached + 1})",
        )
    if bound >= full:
        order = min(A.shape)
        return TUVerdict(
            "TU",
            method,
            max_size=order,
            stats=stats,
            proof=(
                f"exhaustive: all entries are in {{-1, 0, 1}}, and no connected Eulerian square submatrix of order "
                f"2..{full} of the reduced matrix ({len(graph.blocks)} components) has a nonzero determinant "
                f"({outcome.tested} tested); a smallest violating minor would be one (lemma in tumcheck.determinants), "
                f"and no larger square submatrix exists in any component"
            ),
            message=f"TU: every square submatrix (orders 1..{order}) was checked",
        )
    return TUVerdict(
        "UNDECIDED",
        method,
        max_size=bound,
        stats=stats,
        message=f"UNDECIDED up to size {bound}: no violating minor of order <= {bound} ({outcome.tested} candidates)",
    )


def exhaustive_refusal(M: Any) -> str | None:
    """Why an unbounded exhaustive decision of ``M`` is not attempted (one line), or ``None`` if it is small.

    The search's cost grows exponentially with the size of the largest
    component of the reduced matrix (see :mod:`tumcheck.determinants`); above
    :data:`EXHAUSTIVE_MAX_VERTICES` rows + columns it is refused unless a
    time limit or a size bound is given.

    >>> exhaustive_refusal([[1, 1], [1, -1]]) is None
    True
    """
    A = as_integer_matrix(M)
    if A.shape[0] == 0 or A.shape[1] == 0 or entry_violation(A) is not None:
        return None
    graph = SearchGraph.from_matrix(A)
    if not graph.blocks:
        return None
    largest = max(graph.blocks, key=lambda b: b.n_vertices)
    if largest.n_vertices <= EXHAUSTIVE_MAX_VERTICES:
        return None
    return (
        f"the exhaustive search is too large to attempt without a bound: after dropping zero and parallel lines "
        f"and the outside of the 2-core, the largest component has {largest.n_rows} rows and {len(largest.cols)} "
        f"columns (order {largest.order}; the limit is {EXHAUSTIVE_MAX_VERTICES} rows + columns) and the number "
        f"of candidate submatrices grows exponentially with it"
    )


def exhaustive_tu(
    M: Any, *, max_size: int | None = None, time_limit: float | None = None, progress: bool = False
) -> TUVerdict:
    """Decide total unimodularity by checking every square submatrix (for small matrices).

    Returns ``"TU"`` only when every square submatrix was covered, ``"NOT TU"``
    with a smallest violating minor (its exact determinant, +-2 unless an
    entry is outside {-1, 0, 1}), or ``"UNDECIDED"`` with ``max_size`` the
    order up to which no violator exists (when ``max_size`` is below the
    matrix's order, or at the time limit).  Orders are searched smallest
    first; which submatrices suffice is proved in :mod:`tumcheck.determinants`.

    Parameters
    ----------
    M : matrix
        Anything :func:`tumcheck.verdict.as_integer_matrix` accepts.
    max_size : int, optional
        Largest order searched (default: all).
    time_limit : float, optional
        Seconds; the result then says up to which order the search completed.
    progress : bool
        Show a tqdm bar over the orders.

    >>> exhaustive_tu([[1, 1], [1, -1]]).certificate.determinant
    -2
    >>> r = exhaustive_tu([[1, 1, 0], [0, 1, 1], [1, 0, 1]], max_size=2)
    >>> r.verdict, r.max_size
    ('UNDECIDED', 2)
    """
    A = as_integer_matrix(M)
    return _exhaustive_verdict(A, check_positive_int(max_size), time_limit, progress, "exhaustive")


def minor_search(
    M: Any,
    max_size: int,
    *,
    method: str = "exhaustive",
    seed: int | None = None,
    tries: int | None = None,
    time_limit: float | None = None,
    progress: bool = False,
) -> TUVerdict:
    """Search for a square submatrix of order <= ``max_size`` with determinant outside {-1, 0, 1}.

    ``method="exhaustive"`` covers every minor of order <= ``max_size``
    (pruned as in :mod:`tumcheck.determinants`, smallest order first): the result is
    ``"NOT TU"`` with a smallest violating minor, ``"UNDECIDED"`` with
    "no violating minor up to size k", or ``"TU"`` if ``max_size`` reaches the
    order of every component (then all minors were covered).

    ``method="random"`` runs seeded randomized growths of connected
    submatrices (:func:`random_squares`), computing the determinant of every
    square met: ``"NOT TU"`` with the first violating minor met, or
    ``"UNDECIDED"`` with "none found in N tries".  The same ``seed`` gives the
    same search; ``stats["seed"]`` records the seed used.

    >>> odd_cycle = [[1, 1, 0, 0, 0], [0, 1, 1, 0, 0], [0, 0, 1, 1, 0], [0, 0, 0, 1, 1], [1, 0, 0, 0, 1]]
    >>> minor_search(odd_cycle, 5, method="random", seed=1).certificate.determinant
    2
    >>> minor_search(odd_cycle, 4).message
    'UNDECIDED up to size 4: no violating minor of order <= 4 (0 candidates)'
    """
    A = as_integer_matrix(M)
    max_size = check_positive_int(max_size)
    if max_size is None:
        raise InputError("minor_search needs max_size (use exhaustive_tu for a full decision)")
    if method == "exhaustive":
        verdict = _exhaustive_verdict(A, max_size, time_limit, progress, "det")
        verdict.stats["search"] = "exhaustive"
        return verdict
    if method != "random":
        raise InputError(f"unknown method {method!r}: expected 'exhaustive' or 'random'")
    tries = check_positive_int(tries, "tries")
    trivial = trivial_verdict(A, "det")
    if trivial is not None:
        return trivial
    graph = SearchGraph.from_matrix(A)
    trivial = reduced_away_verdict(graph, A, "det")
    if trivial is not None:
        return trivial
    outcome, seed = search_random(
        graph, max_size, violating, seed=seed, tries=tries, time_limit=time_limit, progress=progress
    )
    stats = search_stats(graph, outcome, search="random", seed=seed, tries=outcome.tries)
    if outcome.found:
        cert = graph.certificate(*outcome.found[0])
        return TUVerdict(
            "NOT TU",
            "det",
            certificate=cert,
            max_size=max_size,
            stats=stats,
            message=f"NOT TU: {cert.size} x {cert.size} submatrix with determinant {cert.determinant}",
        )
    return TUVerdict(
        "UNDECIDED",
        "det",
        max_size=max_size,
        stats=stats,
        message=f"UNDECIDED: no violating minor of order <= {max_size} found in {outcome.tries} tries (seed {seed})",
    )
