"""The randomized search sweep: seeded searches for a TU violator of B or D, one seed per task.

:func:`search_sweep` builds the :class:`~tumcheck.sweep.builtin.Sweep`;
:func:`search_task` runs one seeded search and re-computes exactly, from the
matrix, what a NOT TU certificate it found claims before recording it.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

from tumcheck.errors import InputError
from tumcheck.sweep.builtin import Sweep
from tumcheck.sweep.plain import _positive_int, _shape, seeded_specs

_SEARCH_METHODS = ("det", "camion")


def search_sweep(
    shape: Sequence[int],
    max_edge_sq: int,
    *,
    matrix: str = "D",
    drop_flat_folds: bool = False,
    method: str = "camion",
    max_size: int = 20,
    tries: int = 500,
    seeds: int = 8,
    base_seed: int = 0,
) -> Sweep:
    """Randomized TU searches on B or D of one triangle space, one seed per task.

    Each of the ``seeds`` tasks runs ``tries`` seeded randomized growths of
    :func:`tumcheck.camion.eulerian_search` (``method="camion"``: an Eulerian
    square submatrix whose entry sum is not divisible by 4) or
    :func:`tumcheck.determinants.minor_search` (``method="det"``: a square
    submatrix with determinant outside {-1, 0, 1}) up to order ``max_size``;
    see :func:`search_task`.  The number of tries, not a time limit, bounds each
    task, so that its result depends on its seed only.

    >>> sweep = search_sweep((1, 1, 1), 2, seeds=3, base_seed=5)
    >>> [s["replica"] for s in sweep.specs], len({s["seed"] for s in sweep.specs})
    ([0, 1, 2], 3)
    """
    if matrix not in ("B", "D"):
        raise InputError(f"matrix={matrix!r}: expected 'B' or 'D'")
    if method not in _SEARCH_METHODS:
        raise InputError(f"method={method!r}: expected one of {', '.join(_SEARCH_METHODS)}")
    params = {
        "shape": _shape(shape),
        "max_edge_sq": _positive_int(max_edge_sq, "max_edge_sq"),
        "matrix": matrix,
        "drop_flat_folds": bool(drop_flat_folds),
        "method": method,
        "max_size": _positive_int(max_size, "max_size"),
        "tries": _positive_int(tries, "tries"),
    }
    replicas = [{**params, "replica": i} for i in range(_positive_int(seeds, "seeds"))]
    return Sweep("search", search_task, seeded_specs(replicas, base_seed), timing_keys=("search_seconds",))


@functools.lru_cache(maxsize=4)
def _search_matrix(shape: tuple[int, int, int], max_edge_sq: int, matrix: str, drop_flat_folds: bool):
    from tumcheck.matrices import build_matrix

    # A worker runs many seeds of the same space: build its matrix once.
    return build_matrix(shape, max_edge_sq, matrix, drop_flat_folds=drop_flat_folds)


def search_task(spec: dict) -> dict:
    """One seeded randomized search for a TU violator (the task of :func:`search_sweep`).

    ``spec`` holds ``shape``, ``max_edge_sq``, ``matrix`` (``"B"`` or ``"D"``),
    ``drop_flat_folds``, ``method`` (``"det"`` or ``"camion"``), ``max_size``,
    ``tries`` and ``seed``.  The result holds the verdict, its message, the
    search statistics and, for ``"NOT TU"``, the certificate (rows, columns,
    their labels, entries, determinant) together with ``checked``: what this
    task re-computed exactly from the matrix before recording the claim --
    the submatrix's entries and its Bareiss determinant (|det| >= 2), and for
    ``camion`` also the Eulerian violator's even row and column sums and entry
    sum not divisible by 4 (it is in ``stats["eulerian_submatrix"]``).

    >>> r = search_task({"shape": [1, 1, 1], "max_edge_sq": 2, "matrix": "B", "drop_flat_folds": False,
    ...                  "method": "det", "max_size": 6, "tries": 200, "seed": 1})
    >>> r["verdict"], len(r["certificate"]["rows"]) <= 6, abs(r["certificate"]["determinant"]), r["checked"]
    ('NOT TU', True, 2, 'exact determinant re-computed from the matrix')
    """
    labelled = _search_matrix(
        tuple(_shape(spec["shape"])), int(spec["max_edge_sq"]), spec["matrix"], bool(spec["drop_flat_folds"])
    )
    method = spec["method"]
    options = {"method": "random", "seed": int(spec["seed"]), "tries": int(spec["tries"])}
    if method == "det":
        from tumcheck.determinants import minor_search

        verdict = minor_search(labelled, int(spec["max_size"]), **options)
    elif method == "camion":
        from tumcheck.camion import eulerian_search

        verdict = eulerian_search(labelled, int(spec["max_size"]), **options)
    else:
        raise InputError(f"method={method!r}: expected one of {', '.join(_SEARCH_METHODS)}")
    stats = dict(verdict.stats)
    seconds = stats.pop("seconds", None)
    result = {
        "verdict": verdict.verdict,
        "method": verdict.method,
        "max_size": verdict.max_size,
        "message": verdict.message,
        "stats": stats,
        "certificate": None,
        "checked": None,
        "search_seconds": seconds,
    }
    if verdict.verdict == "NOT TU":
        result["certificate"], result["checked"] = _checked_certificate(labelled, verdict, method)
    return result


# Stores name their task function by module and qualified name (sweep.json): keep the name it has always had.
search_task.__module__ = "tumcheck.sweep"


def _checked_certificate(labelled, verdict, method: str) -> tuple[dict, str]:
    """The certificate as plain data, after re-computing from the matrix what it claims."""
    from tumcheck.determinants import bareiss_determinant

    def exact(rows, cols, claimed_entries) -> tuple[list[int], list[int], list[list[int]]]:
        rows, cols = [int(r) for r in rows], [int(c) for c in cols]
        entries = labelled.submatrix(rows, cols).tolist()
        if [list(r) for r in claimed_entries] != entries:
            raise RuntimeError(f"certificate entries differ from the matrix at rows {rows}, columns {cols}")
        return rows, cols, entries

    certificate = verdict.certificate
    rows, cols, entries = exact(certificate.rows, certificate.cols, certificate.entries)
    determinant = bareiss_determinant(entries)
    if abs(determinant) < 2 or determinant != certificate.determinant:
        raise RuntimeError(
            f"certificate at rows {rows}, columns {cols} claims determinant {certificate.determinant}, "
            f"re-computed {determinant}"
        )
    checked = "exact determinant re-computed from the matrix"
    if method == "camion":
        eulerian = verdict.stats["eulerian_submatrix"]
        e_rows, e_cols, e_entries = exact(eulerian["rows"], eulerian["cols"], eulerian["entries"])
        sums = [sum(r) for r in e_entries] + [sum(c) for c in zip(*e_entries, strict=True)]
        if len(e_rows) != len(e_cols) or any(x % 2 for x in sums) or sum(map(sum, e_entries)) % 4 == 0:
            raise RuntimeError(f"rows {e_rows}, columns {e_cols} are not an Eulerian violator of Camion's criterion")
        checked += "; Eulerian violator's even line sums and entry sum not divisible by 4 re-computed"
    return {
        "rows": rows,
        "cols": cols,
        "row_labels": [labelled.row_label(r) for r in rows],
        "col_labels": [labelled.col_label(c) for c in cols],
        "entries": entries,
        "determinant": determinant,
    }, checked
