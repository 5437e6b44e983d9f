"""Memory estimates before anything is built, and the refusal above a limit.

:func:`estimate_memory` (a build plus a HiGHS solve) and :func:`estimate_check_memory` (a build plus the exact
checks of a certificate, no solver) count rows, columns and nonzeros from
:meth:`~tumcheck.lattice.TriangleSpace.dictionary_counts`; :func:`check_memory` refuses an estimate above a
limit in GB; :func:`available_memory_gb` is what the system can give a new process now (the CLI's default limit).
"""

from __future__ import annotations

from dataclasses import dataclass

from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace


@dataclass(frozen=True)
class MemoryEstimate:
    """Expected peak memory of building and solving a model, from cheap counts (``k_e``)."""

    n_rows: int
    n_cols: int
    nnz: int
    bytes: int

    @property
    def gigabytes(self) -> float:
        return self.bytes / 1e9

    def __str__(self) -> str:
        return f"{self.n_rows} rows x {self.n_cols} columns, nnz {self.nnz}: about {self.gigabytes:.2f} GB"


# Fitted to the peak RSS of build + HiGHS dual simplex (bench/bench_solve.py --ladder): 1.03 GB at
# 1.8 M columns, 3.39 GB at 5.3 M, 5.17 GB at 9.9 M, 8.90 GB at 14.2 M, 12.06 GB at 19.3 M; the
# estimate is 4-30 % above these.
_BYTES_BASE = 150e6
_BYTES_PER_COLUMN = 600.0
_BYTES_PER_ROW = 1000.0
_MIP_FACTOR = 3.0


def estimate_memory(space: TriangleSpace, formulation: str = "D", *, ilp: bool = False) -> MemoryEstimate:
    """Estimate the peak memory of :func:`build_model` plus a solve, before building anything.

    The quadrangle count is ``sum_e k_e**2`` (``k_e`` triangles on edge ``e``),
    an upper bound when flat folds are dropped.  Every count comes from
    :meth:`~tumcheck.lattice.TriangleSpace.dictionary_counts` (templates
    times placements), so nothing is enumerated or allocated: a space far too
    large to build is estimated at once.

    >>> from tumcheck.lattice import TriangleSpace
    >>> est = estimate_memory(TriangleSpace((1, 1, 1), 2))
    >>> est.n_rows, est.n_cols, est.nnz
    (192, 448, 960)
    """
    counts = space.dictionary_counts()
    n_or = counts.n_oriented
    if formulation == "B":
        n_rows, n_cols, nnz = counts.n_edges_bound, n_or, 3 * n_or
    elif formulation == "D":
        n_quads = counts.sum_k_sq
        n_rows, n_cols, nnz = 3 * n_or, n_or + n_quads, 3 * n_or + 2 * n_quads
    else:
        raise InputError(f"unknown formulation {formulation!r}: expected 'D' or 'B'")
    size = _BYTES_BASE + _BYTES_PER_COLUMN * n_cols + _BYTES_PER_ROW * n_rows
    if ilp:
        size = _BYTES_BASE + _MIP_FACTOR * (size - _BYTES_BASE)
    return MemoryEstimate(n_rows, n_cols, nnz, int(size))


# Fitted to the peak RSS of `tumcheck verify` on optimality certificates of full models: 0.57 GB at
# 3.26 M columns, 1.03 GB at 6.70 M, 1.39 GB at 9.87 M, 3.98 GB at 28.8 M, 4.55 GB at 33.1 M (0.15 GB +
# 129 B per column, within 4 %); about 16 % added.
_CHECK_BYTES_PER_COLUMN = 150.0
_CHECK_BYTES_PER_ROW = 200.0


def estimate_check_memory(space: TriangleSpace, formulation: str = "D") -> MemoryEstimate:
    """Estimate the peak memory of building the model and checking a certificate on it, with no solver.

    What ``tumcheck verify`` needs to re-check an optimality certificate of a
    full model: the build and exact integer arithmetic on ``A x`` and
    ``A^T y``, without HiGHS's copy of the model and its factors
    (:func:`estimate_memory`).

    >>> from tumcheck.lattice import TriangleSpace
    >>> space = TriangleSpace((10, 10, 5), 9)
    >>> round(estimate_check_memory(space).gigabytes, 2), round(estimate_memory(space).gigabytes, 2)
    (10.14, 40.62)
    """
    full = estimate_memory(space, formulation)
    size = _BYTES_BASE + _CHECK_BYTES_PER_COLUMN * full.n_cols + _CHECK_BYTES_PER_ROW * full.n_rows
    return MemoryEstimate(full.n_rows, full.n_cols, full.nnz, int(size))


def available_memory_gb() -> float | None:
    """The memory the system can give a new process now (``MemAvailable`` of ``/proc/meminfo``), in GB.

    ``None`` where it cannot be read (no ``/proc``): then no default limit applies.
    """
    try:
        with open("/proc/meminfo") as stream:
            for line in stream:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024 / 1e9
    except (OSError, ValueError, IndexError):
        return None
    return None


def check_memory(estimate: MemoryEstimate, max_memory: float | None) -> None:
    """Refuse (``InputError`` with the estimate) when ``estimate`` exceeds ``max_memory`` gigabytes.

    >>> from tumcheck.lattice import TriangleSpace
    >>> check_memory(estimate_memory(TriangleSpace((200, 200, 200), 9)), 16.0)
    Traceback (most recent call last):
    ...
    tumcheck.errors.InputError: refusing to build: estimated ... about 956204.74 GB, above the limit of 16 GB ...
    """
    if max_memory is not None and estimate.gigabytes > max_memory:
        raise InputError(
            f"refusing to build: estimated {estimate}, above the limit of {max_memory:.3g} GB "
            "(--max-memory GB raises it; --max-memory inf removes it)"
        )
