"""Violating minors as certificates: a square submatrix with its exact determinant, or one bad entry."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import scipy.sparse as sp

from tumcheck.determinants.exact import _bareiss, hole_determinant
from tumcheck.verdict import Submatrix, as_integer_matrix

# Matrices with at most this many entries are handled as dense arrays (less overhead): sliced here, reduced in
# tumcheck.determinants.graph.
_DENSE_LIMIT = 4096


def submatrix_certificate(matrix: sp.csc_array, rows: Sequence[int], cols: Sequence[int]) -> Submatrix:
    """The square submatrix at sorted ``rows`` and ``cols`` with its exact determinant.

    >>> A = as_integer_matrix([[1, 1, 0], [0, 1, 1], [1, 0, 1]])
    >>> submatrix_certificate(A, [2, 0, 1], [0, 1, 2]).determinant
    2
    """
    rows = tuple(sorted(int(i) for i in rows))
    cols = tuple(sorted(int(j) for j in cols))
    r, c = np.asarray(rows, dtype=np.int64), np.asarray(cols, dtype=np.int64)
    if matrix.shape[0] * matrix.shape[1] <= _DENSE_LIMIT:
        dense = matrix.toarray()[np.ix_(r, c)]  # cheaper than sparse fancy indexing for small matrices
    else:
        dense = sp.csr_array(matrix)[r][:, c].toarray()
    entries = tuple(map(tuple, dense.astype(np.int64).tolist()))  # Python ints, fast for large k
    determinant = hole_determinant(dense)  # O(k) for a hole; Bareiss (O(k^3)) for anything else
    if determinant is None:
        determinant = _bareiss([list(r) for r in entries])
    return Submatrix(rows, cols, entries, determinant)


def entry_violation(M: Any) -> Submatrix | None:
    """An entry outside {-1, 0, 1} as a 1 x 1 violating submatrix, or ``None``.

    Of all such entries the first in row-major order is returned.

    >>> entry_violation([[1, 0], [-1, 3]])
    Submatrix(rows=(1,), cols=(1,), entries=((3,),), determinant=3)
    >>> entry_violation([[1, 0], [-1, 1]]) is None
    True
    """
    A = as_integer_matrix(M)
    bad = np.flatnonzero(np.abs(A.data) > 1)
    if not bad.size:
        return None
    col_of_entry = np.repeat(np.arange(A.shape[1]), np.diff(A.indptr))
    row, col = A.indices[bad], col_of_entry[bad]
    first = np.lexsort((col, row))[0]
    value = int(A.data[bad[first]])
    return Submatrix((int(row[first]),), (int(col[first]),), ((value,),), value)
