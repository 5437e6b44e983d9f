"""Minimal violators: the smallest violating submatrices of B and D, and the smallest non-TU sub-dictionaries.

:func:`minimal_violator` runs the complete walk search on one case of
:data:`MINIMAL_CASES` (optionally confirmed by the exhaustive search below its
size); :func:`smallest_subdictionary` finds the fewest oriented triangles whose
D is not TU, against :func:`subdictionary_lower_bound`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import subdictionary_d
from tumcheck.walks import (
    Deadline,
    WalkGraph,
    b_hole_search,
    general_lower_bound,
    odd_hole_search,
    smallest_hole_from,
)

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
    deadline = Deadline(None)
    while best is None and bound <= min(sub.matrix.shape):
        for start in graph.flags.tolist():
            hole = smallest_hole_from(graph, int(start), bound, deadline)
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
