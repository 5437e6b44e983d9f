"""The reduced matrix the searches walk: zero and parallel lines dropped, the 2-core, its components.

:class:`SearchGraph` holds the connected components (:class:`Block`) of the row/column graph that remain after
the reductions of :mod:`tumcheck.determinants`, which no smallest violator can be affected by.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from tumcheck.determinants.certificates import _DENSE_LIMIT, submatrix_certificate
from tumcheck.verdict import Submatrix


def _parallel_representatives(A: sp.csr_array) -> np.ndarray:
    """Mask of rows of ``A`` that are nonzero and not parallel (equal up to sign) to an earlier row.

    Rows are hashed by two random integer projections after normalising the
    sign of their first nonzero entry; hash-equal rows are then compared
    exactly, so a collision can only keep a row, never drop one wrongly.
    """
    A = sp.csr_array(A)
    n_rows = A.shape[0]
    nonzero = np.diff(A.indptr) > 0
    first = np.zeros(n_rows, dtype=np.int64)
    first[nonzero] = A.data[A.indptr[:-1][nonzero]]
    normal = sp.csr_array(sp.diags_array(np.where(first < 0, -1, 1), dtype=np.int64) @ A)
    rng = np.random.default_rng(0x7C0FFEE)
    # Entries are in {-1, 0, 1} here, so |key| < n_cols * 2**31 cannot overflow int64.
    weights = rng.integers(1, 2**31, size=(A.shape[1], 2), dtype=np.int64)
    keys = np.asarray(normal @ weights)
    _, group = np.unique(keys, axis=0, return_inverse=True)
    group = group.ravel()
    order = np.lexsort((np.arange(n_rows), group))
    is_head = np.ones(n_rows, dtype=bool)
    is_head[1:] = group[order[1:]] != group[order[:-1]]
    head_of = order[np.maximum.accumulate(np.where(is_head, np.arange(n_rows), 0))]
    representative = np.empty(n_rows, dtype=np.int64)
    representative[order] = head_of
    same = _line_counts(sp.csr_array(normal - normal[representative])) == 0
    keep = nonzero & ~(same & (representative != np.arange(n_rows)))
    return keep


def _line_counts(A: sp.csr_array) -> np.ndarray:
    """Number of nonzero entries in each row of ``A``."""
    A = sp.csr_array(A, copy=True)
    A.eliminate_zeros()
    return np.diff(A.indptr)


def _two_core(A: sp.csr_array, rows: np.ndarray, cols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of the 2-core of the bipartite graph of ``A[rows][:, cols]`` (original indices).

    Peels all rows and columns of degree < 2 at once, pass after pass (each
    pass is two sparse matrix-vector products).
    """
    pattern = sp.csr_array(A[rows][:, cols] != 0, dtype=np.int64)
    alive_rows = np.ones(len(rows), dtype=bool)
    alive_cols = np.ones(len(cols), dtype=bool)
    while True:
        low_rows = alive_rows & (pattern @ alive_cols.astype(np.int64) < 2)
        low_cols = alive_cols & (pattern.T @ alive_rows.astype(np.int64) < 2)
        if not low_rows.any() and not low_cols.any():
            return rows[alive_rows], cols[alive_cols]
        alive_rows &= ~low_rows
        alive_cols &= ~low_cols


@dataclass
class Block:
    """One connected component of the reduced row/column graph.

    Local vertex ``v < n_rows`` is row ``rows[v]`` of the matrix, vertex
    ``n_rows + j`` is column ``cols[j]``; ``neighbours[v]`` lists the
    neighbours of ``v`` (sorted); ``values[i]`` maps local column ``j`` to the
    entry in local row ``i``.
    """

    rows: np.ndarray
    cols: np.ndarray
    neighbours: list[list[int]]
    values: list[dict[int, int]]

    @property
    def n_rows(self) -> int:
        return len(self.rows)

    @property
    def n_vertices(self) -> int:
        return len(self.rows) + len(self.cols)

    @property
    def nnz(self) -> int:
        return sum(len(v) for v in self.values)

    @property
    def order(self) -> int:
        """The largest order of a square submatrix of the block."""
        return min(len(self.rows), len(self.cols))

    def split(self, vertices) -> tuple[list[int], list[int]]:
        """Local row and column indices of an iterable of local vertex ids."""
        r = self.n_rows
        ordered = sorted(vertices)
        return [v for v in ordered if v < r], [v - r for v in ordered if v >= r]

    def entries(self, rows: list[int], cols: list[int]) -> list[list[int]]:
        return [[self.values[i].get(j, 0) for j in cols] for i in rows]

    def original(self, rows: list[int], cols: list[int]) -> tuple[list[int], list[int]]:
        return [int(self.rows[i]) for i in rows], [int(self.cols[j]) for j in cols]


@dataclass
class SearchGraph:
    """The reduced matrix that the searches walk: components of the 2-core, parallel lines dropped.

    Built by :meth:`from_matrix`; ``reductions`` records what was dropped.
    Valid for matrices with entries in {-1, 0, 1} (see :mod:`tumcheck.determinants`
    for why no smallest violator is lost).
    """

    matrix: sp.csc_array
    blocks: list[Block]
    reductions: dict[str, int] = field(default_factory=dict)

    @classmethod
    def from_matrix(cls, matrix: sp.csc_array) -> SearchGraph:
        m, n = matrix.shape
        if m * n <= _DENSE_LIMIT:
            rows, cols, reductions, (sub_row, sub_col, sub_val), labels = _reduce_dense(matrix.toarray())
        else:
            rows, cols, reductions, (sub_row, sub_col, sub_val), labels = _reduce_sparse(sp.csr_array(matrix))
        label_rows, label_cols = labels
        blocks: list[Block] = []
        for c in range(int(label_rows.max(initial=-1)) + 1):
            local_rows = np.flatnonzero(label_rows == c)
            local_cols = np.flatnonzero(label_cols == c)
            if len(local_rows) and len(local_cols):
                blocks.append(_make_block(sub_row, sub_col, sub_val, rows, cols, local_rows, local_cols))
        blocks.sort(key=lambda b: (b.n_vertices, int(b.rows[0])))
        reductions["components"] = len(blocks)
        return cls(matrix, blocks, reductions)

    @property
    def order(self) -> int:
        """The largest order of a square submatrix that can be a smallest violator."""
        return max((b.order for b in self.blocks), default=0)

    def certificate(self, block: Block, rows: list[int], cols: list[int]) -> Submatrix:
        return submatrix_certificate(self.matrix, *block.original(rows, cols))


def _reduce_sparse(A: sp.csr_array):
    rows = np.flatnonzero(_parallel_representatives(A))
    cols = np.flatnonzero(_parallel_representatives(sp.csr_array(A.T)))
    zero_rows = int((_line_counts(A) == 0).sum())
    zero_cols = int((_line_counts(sp.csr_array(A.T)) == 0).sum())
    reductions = {
        "zero_rows": zero_rows,
        "zero_cols": zero_cols,
        "parallel_rows": A.shape[0] - zero_rows - len(rows),
        "parallel_cols": A.shape[1] - zero_cols - len(cols),
    }
    before = len(rows) + len(cols)
    rows, cols = _two_core(A, rows, cols)
    reductions["outside_2_core"] = before - len(rows) - len(cols)
    sub = sp.coo_array(A[rows][:, cols])
    n_rows = len(rows)
    if sub.nnz:
        bipartite = sp.coo_array(
            (np.ones(2 * sub.nnz), (np.r_[sub.row, n_rows + sub.col], np.r_[n_rows + sub.col, sub.row])),
            shape=(n_rows + len(cols),) * 2,
        )
        _, label = connected_components(sp.csr_array(bipartite), directed=False)
    else:
        label = np.full(n_rows + len(cols), -1)
    return rows, cols, reductions, (sub.row, sub.col, sub.data), (label[:n_rows], label[n_rows:])


def _dense_representatives(X: np.ndarray) -> np.ndarray:
    """Mask of nonzero rows of dense ``X`` not parallel (equal up to sign) to an earlier row."""
    nonzero = (X != 0).any(axis=1)
    first = X[np.arange(X.shape[0]), (X != 0).argmax(axis=1)]
    normal = X * np.where(first < 0, -1, 1)[:, None]
    seen: set[bytes] = set()
    keep = np.zeros(X.shape[0], dtype=bool)
    for i, key in enumerate(map(bytes, normal)):  # small matrices only: a set beats np.unique's overhead
        if key not in seen:
            seen.add(key)
            keep[i] = True
    return keep & nonzero


def _reduce_dense(D: np.ndarray):
    rows = np.flatnonzero(_dense_representatives(D))
    cols = np.flatnonzero(_dense_representatives(D.T))
    zero_rows = int((~(D != 0).any(axis=1)).sum())
    zero_cols = int((~(D != 0).any(axis=0)).sum())
    reductions = {
        "zero_rows": zero_rows,
        "zero_cols": zero_cols,
        "parallel_rows": D.shape[0] - zero_rows - len(rows),
        "parallel_cols": D.shape[1] - zero_cols - len(cols),
    }
    before = len(rows) + len(cols)
    nonzero = D != 0
    while True:  # peel to the 2-core
        sub = nonzero[np.ix_(rows, cols)]
        keep_rows, keep_cols = sub.sum(axis=1) >= 2, sub.sum(axis=0) >= 2
        if keep_rows.all() and keep_cols.all():
            break
        rows, cols = rows[keep_rows], cols[keep_cols]
    reductions["outside_2_core"] = before - len(rows) - len(cols)
    label_rows = np.full(len(rows), -1)
    label_cols = np.full(len(cols), -1)
    component = 0
    for start in range(len(rows)):  # components by breadth-first sweeps of boolean rows/columns
        if label_rows[start] >= 0:
            continue
        reached_rows = np.zeros(len(rows), dtype=bool)
        reached_rows[start] = True
        while True:
            reached_cols = sub[reached_rows].any(axis=0)
            grown = sub[:, reached_cols].any(axis=1) | reached_rows
            if (grown == reached_rows).all():
                break
            reached_rows = grown
        label_rows[reached_rows] = component
        label_cols[reached_cols] = component
        component += 1
    sub_row, sub_col = np.nonzero(sub)
    sub_val = D[rows[sub_row], cols[sub_col]]
    return rows, cols, reductions, (sub_row, sub_col, sub_val), (label_rows, label_cols)


def _make_block(sub_row, sub_col, sub_val, rows, cols, local_rows, local_cols) -> Block:
    """The block of ``(local_rows, local_cols)`` of the reduced matrix given by its nonzeros."""
    row_pos = np.full(len(rows), -1, dtype=np.int64)
    row_pos[local_rows] = np.arange(len(local_rows))
    col_pos = np.full(len(cols), -1, dtype=np.int64)
    col_pos[local_cols] = np.arange(len(local_cols))
    inside = row_pos[sub_row] >= 0
    r_idx, c_idx, vals = row_pos[sub_row[inside]], col_pos[sub_col[inside]], sub_val[inside]
    order = np.lexsort((c_idx, r_idx))
    r_idx, c_idx, vals = r_idx[order], c_idx[order], vals[order]
    n_rows = len(local_rows)
    neighbours: list[list[int]] = [[] for _ in range(n_rows + len(local_cols))]
    values: list[dict[int, int]] = [{} for _ in range(n_rows)]
    for i, j, v in zip(r_idx.tolist(), c_idx.tolist(), vals.tolist(), strict=True):
        neighbours[i].append(n_rows + j)
        neighbours[n_rows + j].append(i)  # rows arrive in increasing order: stays sorted
        values[i][j] = v
    return Block(rows[local_rows], cols[local_cols], neighbours, values)
