"""The restricted master: a relaxation of (9) over a region of triangles, in one HiGHS instance.

A *region* ``R`` of oriented triangles (at first the conormal triangles ``J``)
carries the rows of its flags.  The master holds

* the triangle columns of ``R`` (``J`` fixed to 1),
* every quadrangle column between two triangles of ``R``, except those with
  ``w_q >= m_a + m_b`` (the frontier costs of its two flags, below): the
  master's dual has ``y_f >= -m_f``, so their reduced cost is ``>= 0`` and
  they are kept in a pool, offered again whenever frontier costs rise and
  priced explicitly before the final round,
* one **frontier column** per flag ``f = (T, e)`` of ``R``: ``-1`` in row ``f``,
  cost ``m_f`` = the least ``w_q + y_hat_b`` over the quadrangles joining ``f``
  to a flag ``b`` of a triangle outside ``R``, where ``y_hat`` is the fixed
  *extension* of the duals outside the region (``extension``: one value per
  triangle, on each of its flags; the head of the candidate list,
  :mod:`tumcheck.colgen.region`).

The frontier column stands for all those quadrangles at once, with the rows
of the outside triangles dropped: while the extension is feasible for the
columns wholly outside ``R`` (:mod:`tumcheck.colgen`), the master is a
**relaxation** of eq. (9) (a feasible ``x`` of (9) maps to a feasible master
point of no larger cost: keep the columns of ``R``, put on the frontier
column of ``f`` the sum of ``x`` over the quadrangles from ``f`` to outside
triangles).  A frontier
column with ``x > 0`` (a *leak*) says where the surface leaves ``R``; the
region grows there and the master is solved again by HiGHS's dual simplex
from the previous basis (new columns by ``addCols``, rows by ``addRows``; a
frontier column whose cost changes is closed by its bounds and replaced).
Big-M artificial columns were tried first and abandoned: their duals are
degenerate and blow up, and the master then swallowed most of the dictionary.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse as sp

from tumcheck.colgen.costs import QuadrangleCosts
from tumcheck.colgen.fans import EdgeFans, PairBlock
from tumcheck.colgen.orbits import MasterOrbits
from tumcheck.colgen.region import CandidateLists, GrowingArray, flat_closure
from tumcheck.solve import new_highs

__all__ = ["RelaxedMaster", "MODEL_STATUS", "KIND_TRIANGLE", "KIND_QUADRANGLE", "KIND_FRONTIER"]

KIND_TRIANGLE, KIND_QUADRANGLE, KIND_FRONTIER = 0, 1, 2
MODEL_STATUS = {
    "kOptimal": "optimal",
    "kInfeasible": "infeasible",
    "kUnboundedOrInfeasible": "infeasible",
    "kUnbounded": "unbounded",
    "kTimeLimit": "time_limit",
}


class RelaxedMaster:
    """The master problem of the module docstring, held in one HiGHS instance."""

    def __init__(
        self,
        fans: EdgeFans,
        costs: QuadrangleCosts,
        rhs: np.ndarray,
        fixed: np.ndarray,
        flat_depth: int,
        partners_per_leak: int = 2,
        extension: np.ndarray | None = None,
        orbits: MasterOrbits | None = None,
    ):
        self.fans, self.costs, self.rhs, self.fixed = fans, costs, rhs, fixed
        self.orbits = orbits
        self.extension = np.zeros(fans.space.n_oriented) if extension is None else np.asarray(extension, float)
        self.flat_depth = int(flat_depth)
        self.partners_per_leak = int(partners_per_leak)  # 1..MAX_PARTNERS_PER_LEAK, checked by solve_colgen
        space = fans.space
        self.highs = new_highs()
        for option, value in (
            ("presolve", "off"),
            ("solver", "simplex"),
            ("simplex_strategy", 1),
        ):
            self.highs.setOptionValue(option, value)
        self.is_fixed = np.zeros(space.n_oriented, dtype=bool)
        self.is_fixed[fixed] = True
        self.in_region = np.zeros(space.n_oriented, dtype=bool)
        self.row_of = np.full(3 * space.n_oriented, -1, dtype=np.int64)
        self.row_flag = GrowingArray(np.int64)
        self.row_size = GrowingArray(np.float64)  # flags in each row's orbit (1 without a group)
        self.frontier_col = GrowingArray(np.int64, fill=-1)
        self.frontier_tri = GrowingArray(np.int64, fill=-1)
        self.candidates = CandidateLists(fans, costs, self.extension)
        self.col_kind = GrowingArray(np.int8)
        self.col_ref = GrowingArray(np.int64)
        self.simplex_iterations = 0
        self.generated = 0
        # Cost of each row's live frontier column (inf: none), and the region quadrangles kept out of the
        # master because two frontier columns dominate them (see _offer_quadrangles).
        self.frontier_cost = GrowingArray(np.float64, fill=np.inf)
        self.pool_cost = GrowingArray(np.float64)
        self.pool_plus = GrowingArray(np.int64)
        self.pool_minus = GrowingArray(np.int64)
        self.pool_ids = GrowingArray(np.int64)
        self.pool_size = GrowingArray(np.int64)
        self.pool_alive = GrowingArray(bool)

    # ------------------------------------------------------------ columns
    def _add_columns(self, kind, ref, cost, lower, upper, starts, index, values) -> np.ndarray:
        n = len(cost)
        first = self.col_kind.size
        if n:
            self.highs.addCols(
                n,
                np.asarray(cost, dtype=np.float64),
                np.asarray(lower, dtype=np.float64),
                np.asarray(upper, dtype=np.float64),
                len(index),
                np.asarray(starts, dtype=np.int32),
                np.asarray(index, dtype=np.int32),
                np.asarray(values, dtype=np.float64),
            )
            self.col_kind.extend(np.full(n, kind, dtype=np.int8))
            self.col_ref.extend(np.asarray(ref, dtype=np.int64))
        return first + np.arange(n, dtype=np.int64)

    def _orbit_entries(self, rows: np.ndarray, signs: float, sizes: np.ndarray):
        """Column entries of orbit columns: ``rows`` (one line per column) get ``signs * |O| / |R|``, entries of
        one column in the same row added up (a map that fixes the column may pair two of its rows)."""
        n, width = rows.shape
        values = signs * (sizes[:, None] / self.row_size.data[rows])
        if self.orbits is None:
            return np.arange(0, width * n, width), rows.ravel(), values.ravel()
        columns = np.repeat(np.arange(n), width)
        matrix = sp.csc_array((values.ravel(), (rows.ravel(), columns)), shape=(self.row_flag.size, n))
        matrix.sum_duplicates()
        return matrix.indptr[:-1], matrix.indices, matrix.data

    def _add_quadrangles(self, cost, plus_flag, minus_flag, ids, sizes) -> None:
        n = len(ids)
        rows = np.stack([self.row_of[plus_flag], self.row_of[minus_flag]], axis=1)
        starts, index, values = self._orbit_entries(rows, -1.0, sizes.astype(np.float64))
        self._add_columns(KIND_QUADRANGLE, ids, sizes * cost, np.zeros(n), np.ones(n), starts, index, values)
        self.generated += n

    def _set_frontier(self, rows: np.ndarray) -> None:
        """(Re)place the frontier columns of ``rows`` after their candidate pointers moved."""
        if not len(rows):
            return
        old = self.frontier_col.data[rows]
        old = old[old >= 0]
        if len(old):
            zeros = np.zeros(len(old))
            self.highs.changeColsBounds(len(old), old.astype(np.int32), zeros, zeros)
        tri, cost, live = self.candidates.head(rows)
        self.frontier_col.data[rows] = -1
        self.frontier_tri.data[rows] = np.where(live, tri, -1)
        self.frontier_cost.data[rows] = np.where(live, cost, np.inf)
        rows_live = rows[live]
        n = len(rows_live)
        # The orbit of a frontier column is its flag's: coefficient -1 in its row, cost |R| m_f.
        cols = self._add_columns(
            KIND_FRONTIER,
            rows_live,
            self.row_size.data[rows_live] * cost[live],
            np.zeros(n),
            np.ones(n),
            np.arange(n),
            rows_live,
            -np.ones(n),
        )
        self.frontier_col.data[rows_live] = cols

    # ------------------------------------------------------------ region
    def add_triangles(self, triangles: np.ndarray) -> int:
        """Add triangles (and their flat continuations, ``flat_depth`` steps) to the region; returns how many.

        With a group (``orbits``) the region grows by whole orbits: one row per new flag orbit, one column
        per new triangle or quadrangle orbit (:mod:`tumcheck.colgen.orbits`).
        """
        triangles = np.asarray(triangles, dtype=np.int64)
        if self.orbits is not None:
            triangles = self.orbits.close(triangles)
        new_tri, levels, blocks = flat_closure(
            self.fans, self.costs, self.in_region, triangles, self.flat_depth, self.orbits
        )
        if not len(new_tri):
            return 0
        # Rows (one per flag orbit) and triangle columns (one per triangle orbit) of the whole batch.
        self.in_region[new_tri] = True
        new_flags = (3 * new_tri[:, None] + np.arange(3)).ravel()
        if self.orbits is None:
            flag_rep, flag_size = new_flags, np.ones(len(new_flags))
            tri_rep, tri_size = new_tri, np.ones(len(new_tri))
        else:
            flag_rep, flag_size = self.orbits.flag_orbits(new_flags)
            tri_rep, tri_size = self.orbits.triangle_orbits(new_tri)
        is_rep_flag = flag_rep == new_flags
        rep_flags = new_flags[is_rep_flag]
        first_row = self.row_flag.size
        self.row_of[rep_flags] = first_row + np.arange(len(rep_flags))
        self.row_of[new_flags] = self.row_of[flag_rep]
        self.row_flag.extend(rep_flags)
        self.row_size.extend(flag_size[is_rep_flag].astype(np.float64))
        n_rows = len(rep_flags)
        self.frontier_col.extend(np.full(n_rows, -1))
        self.frontier_tri.extend(np.full(n_rows, -1))
        self.frontier_cost.extend(np.full(n_rows, np.inf))
        self.candidates.extend(n_rows)
        rhs = self.rhs[rep_flags].astype(np.float64)
        empty_i, empty_f = np.zeros(0, dtype=np.int32), np.zeros(0)
        self.highs.addRows(n_rows, rhs, rhs, 0, empty_i, empty_i, empty_f)
        is_rep_tri = tri_rep == new_tri
        rep_tri, sizes = new_tri[is_rep_tri], tri_size[is_rep_tri].astype(np.float64)
        n = len(rep_tri)
        starts, index, values = self._orbit_entries(self.row_of[3 * rep_tri[:, None] + np.arange(3)], 1.0, sizes)
        self._add_columns(
            KIND_TRIANGLE,
            rep_tri,
            sizes * self.costs.triangle[rep_tri],
            self.is_fixed[rep_tri].astype(np.float64),
            np.ones(n),
            starts,
            index,
            values,
        )
        # Every quadrangle between region triangles joins the master, once: from the new flag, or the
        # smaller flag when both triangles are new; with a group, one member per orbit (its least id as key).
        is_new = np.zeros(len(self.in_region), dtype=bool)
        is_new[new_tri] = True
        inner = []
        for flags, (pairs, partner, cost) in zip(levels, blocks, strict=True):
            own = flags[pairs.source]
            other_flag = np.where(own == pairs.plus_flag, pairs.minus_flag, pairs.plus_flag)
            if self.orbits is None:
                inside = self.in_region[partner] & (~is_new[partner] | (own < other_flag))
            else:
                inside = self.in_region[partner]
            if inside.any():
                inner.append((cost[inside], pairs.plus_flag[inside], pairs.minus_flag[inside], pairs.ids[inside]))
            # Candidate lists: one per row, from its representative flag.
            is_row_flag = self.row_flag.data[self.row_of[flags]] == flags
            if not is_row_flag.all():
                keep = is_row_flag[pairs.source]
                renumber = np.cumsum(is_row_flag) - 1
                pairs = dataclasses.replace(pairs.take(keep), source=renumber[pairs.source[keep]])
                flags, partner, cost = flags[is_row_flag], partner[keep], cost[keep]
            self.candidates.fill(self.row_of[flags], pairs, partner, cost, self.in_region)
        rows_new = first_row + np.arange(n_rows)
        # Old rows whose cheapest outside partner just joined move on to the next one.
        head = self.frontier_tri.data[:first_row]
        affected = np.flatnonzero((head >= 0) & is_new[np.maximum(head, 0)])
        self.candidates.advance(affected, self.row_flag.data, self.in_region)
        self._set_frontier(np.concatenate([affected, rows_new]))
        # Frontier costs only rise, so pooled quadrangles may stop being dominated: offer them again.
        self._release_pool()
        if inner:
            cost, plus_flag, minus_flag, ids = (np.concatenate(parts) for parts in zip(*inner, strict=True))
            if self.orbits is None:
                sizes = np.ones(len(ids), dtype=np.int64)
            else:
                q = self.fans.quadrangles(ids)
                block = PairBlock(q.edge, q.plus, q.minus, plus_flag, minus_flag, ids, np.arange(len(ids)))
                key, sizes = self.orbits.quadrangle_orbits(block, cost)
                first = np.unique(key, return_index=True)[1]
                cost, plus_flag, minus_flag, ids, sizes = (
                    cost[first],
                    plus_flag[first],
                    minus_flag[first],
                    ids[first],
                    sizes[first],
                )
            self._offer_quadrangles(cost, plus_flag, minus_flag, ids, sizes)
        return len(new_tri)

    def grow(self, rows: np.ndarray) -> int:
        """The surface leaves the region at ``rows``: bring in the cheapest outside triangles behind them.

        The ``partners_per_leak`` cheapest (the frontier column's own and the next ones) join, which
        saves rounds: each HiGHS re-solve costs about 10 ms even when nothing changes.
        """
        return self.add_triangles(self.candidates.picks(rows, self.partners_per_leak))

    def add_columns_priced(self, quadrangle_ids: np.ndarray, triangles: np.ndarray) -> int:
        """Bring in columns that a final pricing round found negative."""
        quads = self.fans.quadrangles(quadrangle_ids)
        return self.add_triangles(np.concatenate([triangles, quads.plus, quads.minus]))

    # ------------------------------------------------------------ dominated quadrangles
    def _dominated(self, cost: np.ndarray, plus_flag: np.ndarray, minus_flag: np.ndarray) -> np.ndarray:
        """``w_q >= m_a + m_b``: the frontier columns of both flags do the quadrangle's job for no more.

        The master's dual satisfies ``y_f >= -m_f`` for every live frontier column, so such a
        quadrangle has ``d_q = w_q + y_a + y_b >= 0`` at every master optimum: leaving it out changes
        neither the master's optimum nor its duals' feasibility (up to HiGHS's dual tolerance, which
        the explicit check in :meth:`price_pool` covers).
        """
        bound = self.frontier_cost.data[self.row_of[plus_flag]] + self.frontier_cost.data[self.row_of[minus_flag]]
        return cost >= bound

    def _offer_quadrangles(self, cost, plus_flag, minus_flag, ids, sizes) -> None:
        dominated = self._dominated(cost, plus_flag, minus_flag)
        keep = ~dominated
        if keep.any():
            self._add_quadrangles(cost[keep], plus_flag[keep], minus_flag[keep], ids[keep], sizes[keep])
        if dominated.any():
            self.pool_cost.extend(cost[dominated])
            self.pool_plus.extend(plus_flag[dominated])
            self.pool_minus.extend(minus_flag[dominated])
            self.pool_ids.extend(ids[dominated])
            self.pool_size.extend(sizes[dominated])
            self.pool_alive.extend(np.ones(int(dominated.sum()), dtype=bool))

    def _take_from_pool(self, take: np.ndarray) -> None:
        """Move pooled quadrangles (positions ``take``) into the master."""
        if len(take):
            self.pool_alive.data[take] = False
            pool = (self.pool_cost, self.pool_plus, self.pool_minus, self.pool_ids, self.pool_size)
            self._add_quadrangles(*(part.data[take] for part in pool))

    def _release_pool(self) -> None:
        alive = np.flatnonzero(self.pool_alive.view)
        if len(alive):
            free = ~self._dominated(self.pool_cost.data[alive], self.pool_plus.data[alive], self.pool_minus.data[alive])
            self._take_from_pool(alive[free])

    @property
    def pooled(self) -> int:
        """Region quadrangles currently left out as dominated."""
        return int(self.pool_alive.view.sum())

    def price_pool(self, y: np.ndarray, threshold: float) -> tuple[float, int]:
        """Reduced costs of the pooled quadrangles at flag duals ``y`` (:meth:`full_duals`); those below
        ``threshold`` join the master.

        Returns the minimum and its quadrangle id (``inf, -1`` for an empty pool), which the final
        pricing round reports with its own.
        """
        alive = np.flatnonzero(self.pool_alive.view)
        if not len(alive):
            return np.inf, -1
        reduced = self.pool_cost.data[alive] + y[self.pool_plus.data[alive]] + y[self.pool_minus.data[alive]]
        least = int(np.argmin(reduced))
        found = float(reduced[least]), int(self.pool_ids.data[alive[least]])
        self._take_from_pool(alive[reduced < threshold])
        return found

    # ------------------------------------------------------------- solve
    def solve(self, time_limit: float | None) -> tuple[str, str]:
        if time_limit is not None:
            # HiGHS compares its limit with the run time accumulated over all runs of this instance.
            self.highs.setOptionValue("time_limit", float(self.highs.getRunTime() + max(time_limit, 0.0)))
        self.highs.run()
        self.simplex_iterations += int(self.highs.getInfo().simplex_iteration_count)
        status = self.highs.getModelStatus()
        return MODEL_STATUS.get(status.name, "error"), self.highs.modelStatusToString(status)

    def primal(self) -> np.ndarray:
        """The column values alone: each access to a HiGHS solution vector copies it into a Python list."""
        return np.asarray(self.highs.getSolution().col_value)

    def duals(self) -> np.ndarray:
        return np.asarray(self.highs.getSolution().row_dual)

    def used_frontier(self, x: np.ndarray, tolerance: float) -> np.ndarray:
        """Rows whose frontier column carries ``x > tolerance``."""
        cols = self.frontier_col.view
        rows = np.flatnonzero(cols >= 0)
        return rows[x[cols[rows]] > tolerance]

    def full_duals(self, y: np.ndarray) -> np.ndarray:
        """The master's duals ``y`` on the region's flags (spread over each row's orbit: ``y_R / |R|``), the
        extension on every other flag.

        ``y`` may come from an earlier round (rows are only appended): the rows added since take the extension.
        """
        full = np.repeat(self.extension, 3)
        if self.orbits is None:
            full[self.row_flag.view[: len(y)]] = y
            return full
        flags = np.flatnonzero(self.row_of >= 0)
        rows = self.row_of[flags]
        known = rows < len(y)
        full[flags[known]] = np.asarray(y)[rows[known]] / self.row_size.data[rows[known]]
        return full
