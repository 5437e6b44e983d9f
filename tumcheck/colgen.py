"""The LP relaxation (9) by row and column generation over a dictionary that is never listed.

The paper (Section 4.4) asks for a solver that uses the structure of D: every
triangle column has three ``+1``, every quadrangle column two ``-1``, both in
flags ``(T, e)`` on one edge.  On an edge ``e`` with ``k_e`` triangles the
quadrangles are the ``k_e x k_e`` pairs (plus orientation, minus orientation),
so they, their weights and their reduced costs can be generated on the fly,
edge block by edge block, from the :class:`~tumcheck.lattice.TriangleSpace`
alone (:class:`EdgeFans`, :class:`QuadrangleCosts`): memory grows with the
triangles, not with the ``sum_e k_e**2`` quadrangles.

Master problem
--------------
A *region* ``R`` of oriented triangles (at first the conormal triangles ``J``)
carries the rows of its flags.  The master holds

* the triangle columns of ``R`` (``J`` fixed to 1),
* every quadrangle column between two triangles of ``R``, except those with
  ``w_q >= m_a + m_b`` (the frontier costs of its two flags, below): the
  master's dual has ``y_f >= -m_f``, so their reduced cost is ``>= 0`` and
  they are kept in a pool, offered again whenever frontier costs rise and
  priced explicitly before the final round,
* one **frontier column** per flag ``f = (T, e)`` of ``R``: ``-1`` in row ``f``,
  cost ``m_f`` = the least weight of a quadrangle joining ``f`` to a triangle
  outside ``R``.

The frontier column stands for all those quadrangles at once, with the rows of
the outside triangles dropped: the master is a **relaxation** of eq. (9) (a
feasible ``x`` of (9) maps to a feasible master point of no larger cost: keep
the columns of ``R``, put on the frontier column of ``f`` the sum of ``x`` over
the quadrangles from ``f`` to outside triangles).  Its dual satisfies
``y_f >= -m_f``, so with ``y = 0`` on the rows outside ``R`` every quadrangle
leaving ``R`` has reduced cost ``w_q + y_f >= m_f + y_f >= 0``.  A frontier
column with ``x > 0`` says where the surface leaves ``R``: the cheapest outside
triangles behind it (``partners_per_leak`` of them) join ``R``, with the
triangles reached from them by flat continuations (weight 0, up to
``flat_depth`` steps), and the master is solved
again by HiGHS's dual simplex from the previous basis (new columns are added
with ``addCols``, rows with ``addRows``; a frontier column whose cost changes
is closed by its bounds and replaced).  Big-M artificial columns were tried
first and abandoned: their duals are degenerate and blow up, and the master
then swallowed most of the dictionary.

Stopping proof
--------------
When no frontier column is used, a **final pricing round** streams over every edge of the
dictionary with ``y`` = the master's duals on ``R`` and 0 elsewhere and
computes the reduced cost ``d_q = w_q + y_a + y_b`` of every quadrangle
(HiGHS's convention ``d = c - A^T y``; D has ``-1`` in both rows of a
quadrangle) and ``d_T = c_T - y_{3T} - y_{3T+1} - y_{3T+2}`` of every triangle.
If the minimum is ``>= -pricing_tolerance`` then the master point, padded with
zeros, is feasible for (9) (no frontier column in use, every row outside ``R``
reads ``0 = 0``), ``y`` is dual feasible for all of (9) within the tolerance and
complementary to it, so the point is optimal for (9).  The round also returns
the Lagrangian bound ``L(y) = y.r' + sum_j min(d_j l_j, d_j u_j)`` over all
columns, a lower bound on (9) for any ``y``.  An edge needs no enumeration
when its bound ``d_q >= (least weight) + (min y_plus + min y_minus)`` is
``>= 0`` (the Willmore and area weights are ``>= 0``; with ``y = 0`` outside
``R`` this holds for most edges) and not below the least reduced cost found
elsewhere: its quadrangles can change neither the minimum nor the bound.  The
default ``final_pricing="exact"`` skips exactly those and reports the same
minimum, column and bound as ``"full"``, which enumerates every quadrangle;
``"bound"`` also skips edges that might hold the minimum and reports a lower
bound of it (:func:`price_dictionary`).

Growth and limits
-----------------
The frontier cost ignores what lies behind the outside triangle, and a flat
continuation costs nothing: a surface can leak into a flat sheet for free
until the sheet reaches the walls of the box.  So the region covers the
surface's neighbourhood *and* the flat sheets leaving it: it grows slowly
with ``max_edge_sq`` (the dictionary grows with ``k_e**2``) but quickly with
the box.  In dual terms: the proof sets ``y = 0`` outside the region, so a
border flag with a flat partner outside needs ``y_f >= 0``, while the flags
along the surface carry duals of both signs; a negative ``y_a`` forces
``y_b >= -y_a`` on its flat partners (``d_q = y_a + y_b >= 0``; ``>= -w_q``
on nearly flat ones, which absorb only ``w_q``), and unused triangles
(``y_1 + y_2 + y_3 <= c_T``) pass the demand on across flat and nearly flat
sheets until enough weight has absorbed it.  In ``(6, 6, 2)`` with the square
in a corner, the optimum uses 54 triangles, while the region held 18,577
(before dominated quadrangles left the master; 20,539 now): half of them
outside the square's footprint, 54 % oblique.
``bench/bench_colgen.py --ladder`` measures both ladders (README, performance
table); on the 4 x 4 square with conormal ``up`` the region is 3,855 triangles
in ``(4, 4, 2)`` at ``max_edge_sq`` 9 (1.8 million quadrangles) and 16,820 at
``max_edge_sq`` 24 (12.6 million), where the full model's simplex is 18 times
slower; but in a ``(6, 6, 2)`` box at ``max_edge_sq`` 9 it is 20,539
triangles, and HiGHS on the full model is only 2.2 times slower.  With the
area energy alone (all quadrangle costs 0) every frontier column is free and
the whole dictionary is generated.

The flat continuations are what floods the sheets: with ``flat_depth=0`` (and
``partners_per_leak=4`` against the extra rounds) the region of that
``(6, 6, 2)`` box stays at 5,590 triangles (about 2,400 of them carry a
nonzero dual at the end; about 4,200 do with the defaults), and the solve is
2.6 times faster.  With that growth the region stops growing with the box:
2,150 / 4,115 / 5,590 / 5,618 / 5,665 triangles from ``(4, 4, 2)`` to
``(8, 8, 2)``, so its ratio to HiGHS grows (4.1x to 8.3x, README) where the
default's falls (5x, 3.5x, 2.2x).  In the ``(4, 4, 2)`` box, where the sheets
are short, the extra rounds (32 against 8; each HiGHS re-solve costs about
0.5 microseconds per master column even when nothing changed) make it slower,
and along ``max_edge_sq`` too (1.00 s against 0.88 s at 12, 2.09 s against
1.52 s at 16), so the defaults stay.

The answer is the master point on a *restricted* model (all triangle columns,
the generated quadrangle columns): it is a vertex of that model, the face of
the full polytope where the other columns are 0, hence a vertex of the full
polytope; :func:`tumcheck.solve.check_integrality` proves it exactly, as on
the HiGHS path.

Example
-------
>>> from tumcheck.boundary import rectangle
>>> space = TriangleSpace((2, 2, 1), max_edge_sq=2)
>>> result = solve_colgen(space, rectangle(space, 2, 2, conormal="up"))
>>> result.status, round(result.objective, 9), result.integrality.integral
('optimal', 18.0, True)
>>> result.details["final_pricing"]["min_reduced_cost"] >= -1e-9
True
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import scipy.sparse as sp

from tumcheck.errors import InputError
from tumcheck.lattice import Quadrangles, TriangleSpace
from tumcheck.matrices import LabelledMatrix
from tumcheck.solve import (
    DEFAULT_TOLERANCE,
    Model,
    SolveResult,
    check_integrality,
    load_model,
    model_from_matrix,
    new_highs,
)

__all__ = [
    "ColumnGenerationResult",
    "EdgeFans",
    "QuadrangleCosts",
    "PricingRound",
    "price_dictionary",
    "full_d_bytes",
    "solve_colgen",
    "MAX_PARTNERS_PER_LEAK",
    "ParityCut",
    "zero_half_cuts",
    "solve_ilp_colgen",
]

# Sign with which the positive orientation 2t of a triangle induces the
# canonical direction of its sides 0, 1, 2 (a->b, b->c, c->a); as in lattice.
_POSITIVE_SIDE_SIGNS = np.array([1, 1, -1], dtype=np.int64)
_DEFAULT_BLOCK_PAIRS = 1 << 16
# Each region flag keeps its _CANDIDATES cheapest outside partners (the candidate lists), so at most that
# many join per leak.
_CANDIDATES = 8
MAX_PARTNERS_PER_LEAK = _CANDIDATES


# ===================================================================== fans
class EdgeFans:
    """The quadrangles of a triangle space, edge by edge, without listing them.

    On edge ``e`` the unoriented triangles containing it are taken in id
    order, ``i = 0 .. k_e - 1``; each gives one orientation that induces the
    edge's canonical direction (``plus``) and one that reverses it
    (``minus``).  Quadrangle ``(i, j)`` pairs plus triangle ``i`` with minus
    triangle ``j`` and has the canonical id ``quad_start[e] + i * k_e + j``,
    the order of :meth:`TriangleSpace.quadrangles`.  All arrays have one entry
    per *position* (a triangle side, ``3 * n_triangles`` of them) or per edge.

    With ``drop_flat_folds`` the pairs folded flat onto each other are left
    out of every enumeration (ids stay the canonical ones of the full list).

    >>> space = TriangleSpace((1, 1, 1), max_edge_sq=2)
    >>> fans = EdgeFans(space)
    >>> fans.n_quadrangles, space.quadrangles().size
    (384, 384)
    >>> q = fans.quadrangles(np.arange(384))
    >>> bool(np.array_equal(q.plus, space.quadrangles().plus))
    True
    """

    def __init__(self, space: TriangleSpace, drop_flat_folds: bool = False) -> None:
        self.space = space
        self.drop_flat_folds = bool(drop_flat_folds)
        n_tri = space.n_triangles
        edge = space.triangle_edges.ravel()
        tri = np.repeat(np.arange(n_tri, dtype=np.int64), 3)
        side = np.tile(np.arange(3, dtype=np.int64), n_tri)
        positive = np.tile(_POSITIVE_SIDE_SIGNS, n_tri)
        order = np.lexsort((tri, edge))
        self.position_edge = edge[order]
        tri, side, positive = tri[order], side[order], positive[order]
        self.plus_triangle = 2 * tri + (positive < 0)
        self.minus_triangle = 2 * tri + (positive > 0)
        self.side = side
        self.k = np.bincount(edge, minlength=space.n_edges).astype(np.int64)
        self.start = np.cumsum(self.k) - self.k
        k2 = self.k * self.k
        self.quad_start = np.cumsum(k2) - k2
        self.n_quadrangles_all = int(k2.sum())
        self.position_of = np.empty((n_tri, 3), dtype=np.int64)
        self.position_of[tri, side] = np.arange(3 * n_tri, dtype=np.int64)
        self.face_cross = space.integer_normals().astype(np.int64)
        self.face_cross_sq = np.einsum("ij,ij->i", self.face_cross, self.face_cross)

    @property
    def n_quadrangles(self) -> int:
        """Number of quadrangles of the dictionary (``sum_e k_e**2``, fewer with ``drop_flat_folds``)."""
        if not self.drop_flat_folds:
            return self.n_quadrangles_all
        if not hasattr(self, "_n_kept"):
            self._n_kept = sum(int((~self.flat_fold(b.plus, b.minus)).sum()) for b in self.blocks())
        return self._n_kept

    # ---------------------------------------------------------- flags
    def flag_positions(self, flags: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Position and role (True: plus) of flags ``3 T + k``."""
        flags = np.asarray(flags, dtype=np.int64)
        oriented = flags // 3
        pos = self.position_of[oriented // 2, flags % 3]
        return pos, self.plus_triangle[pos] == oriented

    def flag_of(self, triangle: np.ndarray, position: np.ndarray) -> np.ndarray:
        """Flag id ``3 T + k`` of oriented triangle ``T`` at a position on one of its sides."""
        return 3 * triangle + self.side[position]

    def flat_fold(self, plus: np.ndarray, minus: np.ndarray) -> np.ndarray:
        """Pairs folded flat onto each other, exactly: antiparallel integer normals."""
        dot = np.einsum("ij,ij->i", self.face_cross[plus], self.face_cross[minus])
        return (dot < 0) & (dot * dot == self.face_cross_sq[plus] * self.face_cross_sq[minus])

    # ---------------------------------------------------- quadrangles
    def quadrangles(self, ids: np.ndarray) -> Quadrangles:
        """The quadrangles with canonical ids ``ids`` (any order kept)."""
        ids = np.asarray(ids, dtype=np.int64)
        edge = np.searchsorted(self.quad_start, ids, side="right") - 1
        local = ids - self.quad_start[edge]
        k = self.k[edge]
        p = self.start[edge] + local // k
        m = self.start[edge] + local % k
        return Quadrangles(edge, self.plus_triangle[p], self.minus_triangle[m], self.side[p], self.side[m])

    def partners(self, flags: np.ndarray) -> PairBlock:
        """Every quadrangle at each of ``flags``: the pairs of the flag with the opposite role on its edge."""
        flags = np.asarray(flags, dtype=np.int64)
        pos, plus_role = self.flag_positions(flags)
        edge = self.position_edge[pos]
        k = self.k[edge]
        source = np.repeat(np.arange(len(flags), dtype=np.int64), k)
        offset = np.arange(int(k.sum()), dtype=np.int64) - np.repeat(np.cumsum(k) - k, k)
        other = np.repeat(self.start[edge], k) + offset
        own = pos[source]
        plus_pos = np.where(plus_role[source], own, other)
        minus_pos = np.where(plus_role[source], other, own)
        return self._pairs(np.repeat(edge, k), plus_pos, minus_pos, source)

    def edge_pairs(self, edges: np.ndarray) -> PairBlock:
        """All quadrangles on ``edges`` (canonical order within each edge)."""
        edges = np.asarray(edges, dtype=np.int64)
        k2 = self.k[edges] ** 2
        total = int(k2.sum())
        pair_edge = np.repeat(edges, k2)
        local = np.arange(total, dtype=np.int64) - np.repeat(np.cumsum(k2) - k2, k2)
        k = self.k[pair_edge]
        start = self.start[pair_edge]
        return self._pairs(pair_edge, start + local // k, start + local % k, np.zeros(total, dtype=np.int64))

    def _pairs(self, edge, plus_pos, minus_pos, source) -> PairBlock:
        plus = self.plus_triangle[plus_pos]
        minus = self.minus_triangle[minus_pos]
        block = PairBlock(
            edge,
            plus,
            minus,
            3 * plus + self.side[plus_pos],
            3 * minus + self.side[minus_pos],
            self.quad_start[edge] + (plus_pos - self.start[edge]) * self.k[edge] + (minus_pos - self.start[edge]),
            source,
        )
        if self.drop_flat_folds:
            block = block.take(~self.flat_fold(plus, minus))
        return block

    def fan_blocks(self, edges: np.ndarray | None = None, block_pairs: int = _DEFAULT_BLOCK_PAIRS):
        """Yield :class:`FanBlock` s: the ``k x k`` fans of edges with equal ``k``, about ``block_pairs`` pairs each."""
        edges = np.flatnonzero(self.k) if edges is None else np.asarray(edges, dtype=np.int64)
        edges = edges[self.k[edges] > 0]
        order = np.argsort(self.k[edges], kind="stable")
        edges = edges[order]
        ks = self.k[edges]
        for k in np.unique(ks):
            group = edges[ks == k]
            step = max(1, block_pairs // int(k * k))
            for first in range(0, len(group), step):
                chunk = group[first : first + step]
                position = self.start[chunk][:, None] + np.arange(k)
                yield FanBlock(
                    chunk,
                    int(k),
                    self.plus_triangle[position],
                    self.minus_triangle[position],
                    self.side[position],
                    self.quad_start[chunk],
                )

    def blocks(self, block_pairs: int = _DEFAULT_BLOCK_PAIRS):
        """Yield :class:`PairBlock` s of whole edges covering the dictionary, about ``block_pairs`` pairs each."""
        k2 = self.k**2
        bounds = np.searchsorted(np.cumsum(k2), np.arange(block_pairs, int(k2.sum()) + block_pairs, block_pairs))
        first = 0
        for last in np.unique(np.minimum(bounds + 1, len(k2))):
            if last > first:
                yield self.edge_pairs(np.arange(first, last))
                first = last


@dataclass
class PairBlock:
    """Quadrangles as parallel arrays: edge, plus and minus triangles, their flags, canonical id, source index."""

    edge: np.ndarray
    plus: np.ndarray
    minus: np.ndarray
    plus_flag: np.ndarray
    minus_flag: np.ndarray
    ids: np.ndarray
    source: np.ndarray

    @property
    def size(self) -> int:
        return int(self.edge.shape[0])

    def take(self, index) -> PairBlock:
        return PairBlock(*(getattr(self, name)[index] for name in self.__dataclass_fields__))


@dataclass
class FanBlock:
    """Edges with the same ``k``: plus and minus triangles ``(E, k)`` and sides; quadrangle ``(i, j)`` of edge
    ``edges[n]`` is ``plus[n, i]`` with ``minus[n, j]``, canonical id ``quad_start[n] + i * k + j``."""

    edges: np.ndarray
    k: int
    plus: np.ndarray
    minus: np.ndarray
    side: np.ndarray
    quad_start: np.ndarray

    @property
    def size(self) -> int:
        return len(self.edges) * self.k * self.k

    @property
    def plus_flag(self) -> np.ndarray:
        return 3 * self.plus + self.side

    @property
    def minus_flag(self) -> np.ndarray:
        return 3 * self.minus + self.side

    @property
    def ids(self) -> np.ndarray:
        local = np.arange(self.k * self.k, dtype=np.int64).reshape(self.k, self.k)
        return self.quad_start[:, None, None] + local


def full_d_bytes(space: TriangleSpace) -> dict[str, int]:
    """Memory of the full D from the counts ``k_e`` alone (nothing else is built).

    ``csc_int64``: the CSC array of :func:`tumcheck.matrices.constraint_matrix_d`
    (int8 values, 64-bit row indices and column pointers, which scipy needs
    beyond ``2**31`` nonzeros); ``csc_compact``: the smallest CSC form (int8
    values, 32-bit row indices, 64-bit pointers); ``quadrangle_arrays``: the
    five int64 arrays of :class:`~tumcheck.lattice.Quadrangles` that the
    generator builds first.

    >>> full_d_bytes(TriangleSpace((1, 1, 1), 2))["quadrangles"]
    384
    """
    k = space.edge_triangle_counts().astype(np.int64)
    quads = int((k * k).sum())
    cols = space.n_oriented + quads
    nnz = 3 * space.n_oriented + 2 * quads
    return {
        "quadrangles": quads,
        "columns": cols,
        "nnz": nnz,
        "csc_int64": nnz * (1 + 8) + 8 * (cols + 1),
        "csc_compact": nnz * (1 + 4) + 8 * (cols + 1),
        "quadrangle_arrays": 40 * quads,
    }


# ==================================================================== costs
class QuadrangleCosts:
    """Objective coefficients generated on the fly, in the model's terms.

    ``energy`` ``"willmore"``, ``"area"`` or ``"willmore+area"`` follow
    :func:`tumcheck.energy.objective` -- the Willmore weight is computed with
    the same operations as :class:`tumcheck.energy.QuadrangleGeometry` (exact
    integer normal products), so the numbers are identical.  Alternatively
    ``cost`` is an explicit vector in the column order of the full model
    (triangles, then quadrangles; the drop-flat-folds list if that is set).

    ``lower_bound`` is a number below every quadrangle cost (0 for the
    energies: ``cos^2 >= 0``).

    >>> space = TriangleSpace((1, 1, 1), max_edge_sq=2)
    >>> fans = EdgeFans(space)
    >>> costs = QuadrangleCosts(fans, "willmore")
    >>> from tumcheck.energy import willmore_weights
    >>> b = next(fans.blocks())
    >>> bool(np.array_equal(costs.pair_costs(b), willmore_weights(space)))
    True
    """

    def __init__(
        self,
        fans: EdgeFans,
        energy: str = "willmore",
        *,
        cost: np.ndarray | None = None,
        area_weight: float | None = None,
    ) -> None:
        from tumcheck.energy import area_weights

        space = fans.space
        self.fans = fans
        self.energy = energy if cost is None else "custom"
        self._explicit = None
        if cost is not None:
            cost = np.asarray(cost, dtype=np.float64)
            n_quads = fans.n_quadrangles
            if cost.shape != (space.n_oriented + n_quads,):
                raise InputError(
                    f"cost vector has length {cost.size}, the model of {space} has {space.n_oriented + n_quads} columns"
                )
            if not np.all(np.isfinite(cost)):
                raise InputError(
                    f"cost vector has a non-finite entry at column {int(np.flatnonzero(~np.isfinite(cost))[0])}"
                )
            self.triangle = cost[: space.n_oriented].copy()
            self._explicit = cost[space.n_oriented :]
            self._kept_ids = None
            if fans.drop_flat_folds:
                self._kept_ids = np.concatenate([b.ids for b in fans.blocks()])
            self.lower_bound = float(self._explicit.min(initial=0.0))
            return
        if energy not in ("willmore", "area", "willmore+area"):
            raise InputError(f"unknown energy {energy!r}: expected 'willmore', 'area' or 'willmore+area'")
        weight = 1.0 if area_weight is None else float(area_weight)
        if not np.isfinite(weight) or weight < 0:
            raise InputError(f"area_weight={area_weight!r} must be a finite non-negative number")
        self.triangle = weight * area_weights(space) if "area" in energy else np.zeros(space.n_oriented)
        self.lower_bound = 0.0
        self._willmore = "willmore" in energy
        scale = space.spacing
        points, edges = space.points, space.edges
        vector = (points[edges[:, 1]] - points[edges[:, 0]]).astype(float)
        self._edge_length = scale * np.sqrt(np.einsum("ij,ij->i", vector, vector))
        self._face_area = 0.5 * scale**2 * np.sqrt(fans.face_cross_sq.astype(float))
        self._face_cross_float = fans.face_cross.astype(np.float64)
        self._face_cross_columns = tuple(np.ascontiguousarray(self._face_cross_float[:, i]) for i in range(3))
        self._face_cross_sq_float = fans.face_cross_sq.astype(np.float64)

    def fan_costs(self, fan: FanBlock) -> np.ndarray:
        """Costs of the quadrangles of a :class:`FanBlock`, shape ``(E, k, k)``; ``inf`` for pairs left out."""
        fans = self.fans
        dot = None
        if self._explicit is not None:
            ids = fan.ids
            if self._kept_ids is None:
                cost = self._explicit[ids]
            else:
                index = np.minimum(np.searchsorted(self._kept_ids, ids), len(self._kept_ids) - 1)
                cost = np.where(self._kept_ids[index] == ids, self._explicit[index], np.inf)
            return cost
        if self._willmore or fans.drop_flat_folds:
            # Integer normals in float64: their products and sums stay below 2**53, so they are exact and the
            # weights equal those of tumcheck.energy bit for bit; the batched matmul is what makes it fast.
            cross = self._face_cross_float
            dot = np.matmul(cross[fan.plus], cross[fan.minus].transpose(0, 2, 1))
            square = self._face_cross_sq_float
            norms_sq = square[fan.plus][:, :, None] * square[fan.minus][:, None, :]
        if self._willmore:
            norms = np.sqrt(norms_sq)
            cos_half_sq = np.clip((norms - dot) / (2.0 * norms), 0.0, 1.0)
            area_sum = self._face_area[fan.plus][:, :, None] + self._face_area[fan.minus][:, None, :]
            cost = 3.0 * (self._edge_length[fan.edges] ** 2)[:, None, None] / area_sum * cos_half_sq
        else:
            cost = np.zeros((len(fan.edges), fan.k, fan.k))
        if fans.drop_flat_folds:
            cost[(dot < 0) & (dot * dot == norms_sq)] = np.inf
        return cost

    def pair_costs(self, pairs: PairBlock) -> np.ndarray:
        """Cost of each quadrangle of ``pairs``."""
        if self._explicit is not None:
            index = pairs.ids if self._kept_ids is None else np.searchsorted(self._kept_ids, pairs.ids)
            return self._explicit[index]
        if not self._willmore:
            return np.zeros(pairs.size)
        # The integer normals as three float64 columns: exact products and sums (below 2**53), and gathers
        # from contiguous 1-D arrays are several times faster than from rows of an int64 (n, 3) array.
        x, y, z = self._face_cross_columns
        plus, minus = pairs.plus, pairs.minus
        dot = x[plus] * x[minus] + y[plus] * y[minus] + z[plus] * z[minus]
        norms = np.sqrt(self._face_cross_sq_float[pairs.plus] * self._face_cross_sq_float[pairs.minus])
        cos_half_sq = np.clip((norms - dot) / (2.0 * norms), 0.0, 1.0)
        area_sum = self._face_area[pairs.plus] + self._face_area[pairs.minus]
        return 3.0 * self._edge_length[pairs.edge] ** 2 / area_sum * cos_half_sq


# ================================================================== pricing
@dataclass
class PricingRound:
    """One pricing pass over the whole dictionary (see the module docstring).

    ``min_reduced_cost`` over all quadrangles and triangles (``argmin`` its
    column: ``("quadrangle", id)`` or ``("triangle", id)``; in ``"bound"`` mode
    a lower bound of the minimum, the skipped edges counting with their
    bound); ``negative_*``
    the columns below ``threshold`` (at most ``limit`` of each kind, most
    negative first); ``lagrangian_bound`` the bound ``L(y)``; ``priced``
    quadrangles whose reduced cost was computed, ``bounded`` those certified
    by the edge bound only; ``seconds``.
    """

    mode: str
    threshold: float
    min_reduced_cost: float
    argmin: tuple[str, int]
    negative_quadrangles: np.ndarray
    negative_quadrangle_costs: np.ndarray
    negative_triangles: np.ndarray
    lagrangian_bound: float
    priced: int
    bounded: int
    blocks: int
    seconds: float

    def as_dict(self) -> dict[str, Any]:
        return {
            "mode": self.mode,
            "threshold": self.threshold,
            "min_reduced_cost": self.min_reduced_cost,
            "argmin": list(self.argmin),
            "negative_quadrangles": int(self.negative_quadrangles.size),
            "negative_triangles": int(self.negative_triangles.size),
            "lagrangian_bound": self.lagrangian_bound,
            "priced_quadrangles": self.priced,
            "bounded_quadrangles": self.bounded,
            "blocks": self.blocks,
            "seconds": self.seconds,
        }


def price_dictionary(
    fans: EdgeFans,
    costs: QuadrangleCosts,
    duals: np.ndarray,
    rhs: np.ndarray,
    fixed: np.ndarray,
    *,
    threshold: float = -1e-9,
    mode: Literal["exact", "full", "bound"] = "exact",
    limit: int | None = None,
    block_pairs: int = _DEFAULT_BLOCK_PAIRS,
    master: np.ndarray | None = None,
) -> PricingRound:
    """Reduced costs of every column of (9) for the row duals ``duals`` (length ``3 n_oriented``).

    Streams over the edges in blocks of about ``block_pairs`` quadrangles:
    ``d_q = c_q + y_a + y_b`` for quadrangle ``q`` on flags ``a``, ``b``;
    ``d_T = c_T - (y_3T + y_3T+1 + y_3T+2)``.  Collects the columns with
    ``d < threshold`` (``limit`` most negative of each kind) and accumulates the
    Lagrangian bound ``y.r' + sum_j min(d_j l_j, d_j u_j)`` with ``l = u = 1`` on
    ``fixed`` and ``[0, 1]`` elsewhere.

    Every quadrangle of edge ``e`` has ``d_q >= low_e = c_min + (min y_plus +
    min y_minus)`` over the edge's flags (``c_min`` = ``costs.lower_bound``; the
    same association as ``d_q``, so the inequality holds in floating point
    too, rounding being monotone).  An edge with ``low_e >= max(0, threshold)``
    holds no column below ``threshold`` and adds exactly 0 to the bound.

    * ``mode="exact"`` (default) also skips such an edge when ``low_e`` is at
      least the least reduced cost found elsewhere: the minimum, its column, the
      lists and the bound are those of ``"full"``, without enumerating the
      edges (usually most of the dictionary, where ``y = 0``) that cannot
      change them.
    * ``mode="full"`` computes every quadrangle's reduced cost.
    * ``mode="bound"`` skips every edge with ``low_e >= max(0, threshold)``; the
      minimum reported is then a lower bound (the skipped edges count with
      their ``low_e``).

    ``master`` (a mask over oriented triangles) marks the columns of a master
    problem -- its triangles and every quadrangle between two of them -- whose
    reduced costs the master's own optimality settles (a column at its upper
    bound may price negative): they count in the bound but not in the
    minimum or the negative lists.

    >>> from tumcheck.boundary import parse_boundary, rhs_d
    >>> space = TriangleSpace((2, 2, 1), max_edge_sq=2)
    >>> boundary = parse_boundary(space, "rect:2x2", "up")
    >>> fans = EdgeFans(space)
    >>> costs = QuadrangleCosts(fans)
    >>> y = solve_colgen(space, boundary).details["duals"]
    >>> rounds = {m: price_dictionary(fans, costs, y, rhs_d(boundary), boundary.fixed_triangles, mode=m)
    ...           for m in ("full", "exact")}
    >>> rounds["exact"].min_reduced_cost == rounds["full"].min_reduced_cost >= -1e-9
    True
    >>> rounds["exact"].priced + rounds["exact"].bounded == rounds["full"].priced == fans.n_quadrangles
    True
    """
    if mode not in ("exact", "full", "bound"):
        raise InputError(f"unknown pricing mode {mode!r}: expected 'exact', 'full' or 'bound'")
    start = time.perf_counter()
    y = np.asarray(duals, dtype=np.float64)
    space = fans.space
    triangle_d = costs.triangle - y.reshape(-1, 3).sum(axis=1)
    is_fixed = np.zeros(space.n_oriented, dtype=bool)
    is_fixed[fixed] = True
    bound = float(y @ rhs) + float(triangle_d[is_fixed].sum()) + float(np.minimum(triangle_d[~is_fixed], 0.0).sum())
    in_master = np.zeros(space.n_oriented, dtype=bool) if master is None else np.asarray(master, dtype=bool)
    outside = ~is_fixed & ~in_master
    best, argmin = np.inf, ("none", -1)
    if outside.any():
        best = float(triangle_d[outside].min())
        argmin = ("triangle", int(np.flatnonzero(outside)[np.argmin(triangle_d[outside])]))
    neg_tri = np.flatnonzero((triangle_d < threshold) & outside)
    neg_tri = neg_tri[np.argsort(triangle_d[neg_tri], kind="stable")][:limit]
    nonempty = fans.k > 0
    low = np.full(space.n_edges, np.inf)
    if mode == "full":
        must = nonempty
    else:
        plus_y = y[3 * fans.plus_triangle + fans.side]
        minus_y = y[3 * fans.minus_triangle + fans.side]
        starts = fans.start[nonempty]
        low[nonempty] = costs.lower_bound + (np.minimum.reduceat(plus_y, starts) + np.minimum.reduceat(minus_y, starts))
        must = nonempty & (low < max(0.0, threshold))
    found_ids, found_d = [], []
    priced = blocks = 0

    def price(edges: np.ndarray) -> None:
        nonlocal best, argmin, bound, priced, blocks
        for fan in fans.fan_blocks(edges, block_pairs):
            blocks += 1
            d = costs.fan_costs(fan)
            finite = np.isfinite(d)
            priced += int(finite.sum())
            d += y[fan.plus_flag][:, :, None] + y[fan.minus_flag][:, None, :]
            bound += float(np.minimum(d[finite], 0.0).sum())
            if master is not None:
                d[in_master[fan.plus][:, :, None] & in_master[fan.minus][:, None, :]] = np.inf
            i = int(np.argmin(d))
            if d.flat[i] < best:
                best, argmin = float(d.flat[i]), ("quadrangle", int(fan.ids.flat[i]))
            neg = np.flatnonzero(d < threshold)
            if neg.size:
                found_ids.append(fan.ids.ravel()[neg])
                found_d.append(d.ravel()[neg])

    price(np.flatnonzero(must))
    skip = nonempty & ~must
    if mode == "exact":
        # Edges whose bound is below the least reduced cost found so far may still hold the minimum.
        later = skip & (low < best)
        price(np.flatnonzero(later))
        skip &= ~later
    # Every quadrangle is either priced or on a skipped edge (n_quadrangles is cached on the fans).
    bounded = int(fans.n_quadrangles - priced) if skip.any() else 0
    ids = np.concatenate(found_ids) if found_ids else np.zeros(0, dtype=np.int64)
    dq = np.concatenate(found_d) if found_d else np.zeros(0)
    order = np.argsort(dq, kind="stable")[:limit]
    if mode == "bound" and skip.any():
        # The skipped edges are certified by their bound: it is a lower bound of their minimum.
        best = min(best, float(low[skip].min()))
    return PricingRound(
        mode,
        threshold,
        best,
        argmin,
        ids[order],
        dq[order],
        neg_tri,
        bound,
        priced,
        bounded,
        blocks,
        time.perf_counter() - start,
    )


# =================================================================== master
_KIND_TRIANGLE, _KIND_QUADRANGLE, _KIND_FRONTIER = 0, 1, 2
_MODEL_STATUS = {
    "kOptimal": "optimal",
    "kInfeasible": "infeasible",
    "kUnboundedOrInfeasible": "infeasible",
    "kUnbounded": "unbounded",
    "kTimeLimit": "time_limit",
}


class _Grow:
    """A numpy array that grows at the end (amortized doubling)."""

    def __init__(self, dtype, width: int | None = None, fill=0) -> None:
        shape = (16,) if width is None else (16, width)
        self.data = np.full(shape, fill, dtype=dtype)
        self.size = 0
        self.fill = fill

    def extend(self, values: np.ndarray) -> None:
        n = len(values)
        if self.size + n > len(self.data):
            grown = np.full((max(2 * len(self.data), self.size + n),) + self.data.shape[1:], self.fill, self.data.dtype)
            grown[: self.size] = self.data[: self.size]
            self.data = grown
        self.data[self.size : self.size + n] = values
        self.size += n

    @property
    def view(self) -> np.ndarray:
        return self.data[: self.size]


class _RelaxedMaster:
    """The master problem of the module docstring, held in one HiGHS instance."""

    def __init__(
        self,
        fans: EdgeFans,
        costs: QuadrangleCosts,
        rhs: np.ndarray,
        fixed: np.ndarray,
        flat_depth: int,
        partners_per_leak: int = 2,
    ):
        self.fans, self.costs, self.rhs, self.fixed = fans, costs, rhs, fixed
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
        self.row_flag = _Grow(np.int64)
        self.frontier_col = _Grow(np.int64, fill=-1)
        self.frontier_tri = _Grow(np.int64, fill=-1)
        self.candidates = _Grow(np.int64, width=_CANDIDATES, fill=-1)
        self.candidate_cost = _Grow(np.float64, width=_CANDIDATES, fill=np.inf)
        self.candidate_pointer = _Grow(np.int64)
        self.candidates_complete = _Grow(bool)
        self.col_kind = _Grow(np.int8)
        self.col_ref = _Grow(np.int64)
        self.simplex_iterations = 0
        self.generated = 0
        # Cost of each row's live frontier column (inf: none), and the region quadrangles kept out of the
        # master because two frontier columns dominate them (see _offer_quadrangles).
        self.frontier_cost = _Grow(np.float64, fill=np.inf)
        self.pool_cost = _Grow(np.float64)
        self.pool_plus = _Grow(np.int64)
        self.pool_minus = _Grow(np.int64)
        self.pool_ids = _Grow(np.int64)
        self.pool_alive = _Grow(bool)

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

    def _add_quadrangles(self, cost, plus_flag, minus_flag, ids) -> None:
        n = len(ids)
        rows = np.stack([self.row_of[plus_flag], self.row_of[minus_flag]], axis=1).ravel()
        self._add_columns(
            _KIND_QUADRANGLE, ids, cost, np.zeros(n), np.ones(n), np.arange(0, 2 * n, 2), rows, -np.ones(2 * n)
        )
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
        pointer = self.candidate_pointer.data[rows]
        tri = self.candidates.data[rows, np.minimum(pointer, _CANDIDATES - 1)]
        cost = self.candidate_cost.data[rows, np.minimum(pointer, _CANDIDATES - 1)]
        live = (pointer < _CANDIDATES) & (tri >= 0)
        self.frontier_col.data[rows] = -1
        self.frontier_tri.data[rows] = np.where(live, tri, -1)
        self.frontier_cost.data[rows] = np.where(live, cost, np.inf)
        rows_live = rows[live]
        n = len(rows_live)
        cols = self._add_columns(
            _KIND_FRONTIER, rows_live, cost[live], np.zeros(n), np.ones(n), np.arange(n), rows_live, -np.ones(n)
        )
        self.frontier_col.data[rows_live] = cols

    def _fill_candidates(self, rows: np.ndarray, pairs: PairBlock, partner: np.ndarray, cost: np.ndarray) -> None:
        """Store the ``_CANDIDATES`` cheapest partners outside the region of each row.

        ``pairs.source`` indexes ``rows``.
        """
        outside = ~self.in_region[partner]
        source, partner, cost = pairs.source[outside], partner[outside], cost[outside]
        # By source, then cost (ties in any fixed order): a quicksort on cost, then a stable sort on source,
        # a radix sort when it fits in 16 bits; three times faster than lexsort here.
        order = np.argsort(cost)
        narrow = source[order].astype(np.uint16) if len(rows) <= np.iinfo(np.uint16).max else source[order]
        order = order[np.argsort(narrow, kind="stable")]
        source, partner, cost = source[order], partner[order], cost[order]
        counts = np.bincount(source, minlength=len(rows))
        rank = np.arange(len(source)) - (np.cumsum(counts) - counts)[source]
        keep = rank < _CANDIDATES
        self.candidates.data[rows] = -1
        self.candidate_cost.data[rows] = np.inf
        self.candidates.data[rows[source[keep]], rank[keep]] = partner[keep]
        self.candidate_cost.data[rows[source[keep]], rank[keep]] = cost[keep]
        self.candidate_pointer.data[rows] = 0
        self.candidates_complete.data[rows] = counts <= _CANDIDATES

    def _advance(self, rows: np.ndarray) -> None:
        """Move the candidate pointers of ``rows`` past partners that joined the region."""
        active = rows
        while len(active):
            pointer = self.candidate_pointer.data[active]
            tri = self.candidates.data[active, np.minimum(pointer, _CANDIDATES - 1)]
            inside = (pointer < _CANDIDATES) & (tri >= 0) & self.in_region[np.maximum(tri, 0)]
            self.candidate_pointer.data[active[inside]] += 1
            active = active[inside]
        # Lists run dry while more partners exist: enumerate those rows again.
        pointer = self.candidate_pointer.data[rows]
        refill = rows[(pointer >= _CANDIDATES) & ~self.candidates_complete.data[rows]]
        if len(refill):
            flags = self.row_flag.data[refill]
            pairs = self.fans.partners(flags)
            plus_role = self.fans.flag_positions(flags)[1][pairs.source]
            partner = np.where(plus_role, pairs.minus, pairs.plus)
            self._fill_candidates(refill, pairs, partner, self.costs.pair_costs(pairs))

    # ------------------------------------------------------------ region
    def add_triangles(self, triangles: np.ndarray) -> int:
        """Add triangles (and their flat continuations, ``flat_depth`` steps) to the region; returns how many."""
        fans = self.fans
        batch = np.unique(np.asarray(triangles, dtype=np.int64))
        batch = batch[~self.in_region[batch]]
        if not len(batch):
            return 0
        levels, blocks = [], []
        is_member = np.zeros(len(self.in_region), dtype=bool)
        for depth in range(self.flat_depth + 1):
            is_member[batch] = True
            flags = (3 * batch[:, None] + np.arange(3)).ravel()
            pairs = fans.partners(flags)
            cost = self.costs.pair_costs(pairs)
            plus_role = fans.flag_positions(flags)[1][pairs.source]
            partner = np.where(plus_role, pairs.minus, pairs.plus)
            levels.append(flags)
            blocks.append((pairs, partner, cost))
            if depth == self.flat_depth:
                break
            flat = partner[(cost <= 0.0) & ~self.in_region[partner] & ~is_member[partner]]
            batch = np.unique(flat)
            if not len(batch):
                break
        new_tri = np.flatnonzero(is_member)
        # Rows and triangle columns of the whole batch.
        self.in_region[new_tri] = True
        new_flags = (3 * new_tri[:, None] + np.arange(3)).ravel()
        first_row = self.row_flag.size
        self.row_of[new_flags] = first_row + np.arange(len(new_flags))
        self.row_flag.extend(new_flags)
        for grow in (self.frontier_col, self.frontier_tri, self.candidate_pointer):
            grow.extend(np.full(len(new_flags), -1 if grow is not self.candidate_pointer else 0))
        self.frontier_cost.extend(np.full(len(new_flags), np.inf))
        self.candidates.extend(np.full((len(new_flags), _CANDIDATES), -1))
        self.candidate_cost.extend(np.full((len(new_flags), _CANDIDATES), np.inf))
        self.candidates_complete.extend(np.zeros(len(new_flags), dtype=bool))
        rhs = self.rhs[new_flags].astype(np.float64)
        empty_i, empty_f = np.zeros(0, dtype=np.int32), np.zeros(0)
        self.highs.addRows(len(new_flags), rhs, rhs, 0, empty_i, empty_i, empty_f)
        n = len(new_tri)
        lower = self.is_fixed[new_tri].astype(np.float64)
        self._add_columns(
            _KIND_TRIANGLE,
            new_tri,
            self.costs.triangle[new_tri],
            lower,
            np.ones(n),
            np.arange(0, 3 * n, 3),
            self.row_of[new_flags],
            np.ones(3 * n),
        )
        # Every quadrangle between region triangles joins the master (once: from the new flag, or the
        # smaller flag when both triangles are new).
        is_new = np.zeros(len(self.in_region), dtype=bool)
        is_new[new_tri] = True
        inner = []
        for flags, (pairs, partner, cost) in zip(levels, blocks, strict=True):
            own = flags[pairs.source]
            other_flag = np.where(own == pairs.plus_flag, pairs.minus_flag, pairs.plus_flag)
            inside = self.in_region[partner] & (~is_new[partner] | (own < other_flag))
            if inside.any():
                inner.append((cost[inside], pairs.plus_flag[inside], pairs.minus_flag[inside], pairs.ids[inside]))
            rows = self.row_of[flags]
            self._fill_candidates(rows, pairs, partner, cost)
        rows_new = self.row_of[new_flags]
        # Old rows whose cheapest outside partner just joined move on to the next one.
        old_rows = np.arange(first_row)
        affected = old_rows[
            is_new[np.maximum(self.frontier_tri.data[:first_row], 0)] & (self.frontier_tri.data[:first_row] >= 0)
        ]
        self._advance(affected)
        self._set_frontier(np.concatenate([affected, rows_new]))
        # Frontier costs only rise, so pooled quadrangles may stop being dominated: offer them again.
        self._release_pool()
        if inner:
            self._offer_quadrangles(*(np.concatenate(parts) for parts in zip(*inner, strict=True)))
        return n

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

    def _offer_quadrangles(self, cost, plus_flag, minus_flag, ids) -> None:
        dominated = self._dominated(cost, plus_flag, minus_flag)
        keep = ~dominated
        if keep.any():
            self._add_quadrangles(cost[keep], plus_flag[keep], minus_flag[keep], ids[keep])
        if dominated.any():
            self.pool_cost.extend(cost[dominated])
            self.pool_plus.extend(plus_flag[dominated])
            self.pool_minus.extend(minus_flag[dominated])
            self.pool_ids.extend(ids[dominated])
            self.pool_alive.extend(np.ones(int(dominated.sum()), dtype=bool))

    def _take_from_pool(self, take: np.ndarray) -> None:
        """Move pooled quadrangles (positions ``take``) into the master."""
        if len(take):
            self.pool_alive.data[take] = False
            pool = (self.pool_cost, self.pool_plus, self.pool_minus, self.pool_ids)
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

    def grow(self, rows: np.ndarray) -> int:
        """The surface leaves the region at ``rows``: bring in the cheapest outside triangles behind them.

        The ``partners_per_leak`` cheapest (the frontier column's own and the next ones) join, which
        saves rounds: each HiGHS re-solve costs about 10 ms even when nothing changes.
        """
        pointer = self.candidate_pointer.data[rows]
        last = _CANDIDATES - 1
        picks = [self.candidates.data[rows, np.minimum(pointer + i, last)] for i in range(self.partners_per_leak)]
        triangles = np.concatenate(picks)
        return self.add_triangles(triangles[triangles >= 0])

    def add_columns_priced(self, quadrangle_ids: np.ndarray, triangles: np.ndarray) -> int:
        """Bring in columns that a final pricing round found negative."""
        quads = self.fans.quadrangles(quadrangle_ids)
        return self.add_triangles(np.concatenate([triangles, quads.plus, quads.minus]))

    # ------------------------------------------------------------- solve
    def solve(self, time_limit: float | None) -> tuple[str, str]:
        if time_limit is not None:
            # HiGHS compares its limit with the run time accumulated over all runs of this instance.
            self.highs.setOptionValue("time_limit", float(self.highs.getRunTime() + max(time_limit, 0.0)))
        self.highs.run()
        self.simplex_iterations += int(self.highs.getInfo().simplex_iteration_count)
        status = self.highs.getModelStatus()
        return _MODEL_STATUS.get(status.name, "error"), self.highs.modelStatusToString(status)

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
        full = np.zeros(len(self.row_of))
        full[self.row_flag.view] = y
        return full


# ============================================================ solve_colgen
@dataclass
class ColumnGenerationResult(SolveResult):
    """A :class:`~tumcheck.solve.SolveResult` with the column generation's numbers in ``details``."""

    details: dict[str, Any] = field(default_factory=dict)


def _restricted_model(fans: EdgeFans, costs: QuadrangleCosts, boundary, ids: np.ndarray, name: str) -> Model:
    """All triangle columns and the quadrangles ``ids`` (sorted) of D, as a :class:`~tumcheck.solve.Model`."""
    from tumcheck import __version__
    from tumcheck.boundary import rhs_d

    space = fans.space
    quads = fans.quadrangles(ids)
    n_rows = 3 * space.n_oriented
    a, b = quads.plus_flag, quads.minus_flag
    quad_rows = np.stack([np.minimum(a, b), np.maximum(a, b)], axis=1).ravel()
    indices = np.concatenate([np.arange(n_rows, dtype=np.int64), quad_rows])
    data = np.concatenate([np.ones(n_rows, dtype=np.int8), -np.ones(2 * quads.size, dtype=np.int8)])
    indptr = np.concatenate(
        [np.arange(0, n_rows, 3, dtype=np.int64), n_rows + 2 * np.arange(quads.size + 1, dtype=np.int64)]
    )
    matrix = sp.csc_array((data, indices, indptr), shape=(n_rows, space.n_oriented + quads.size))
    provenance = {
        "generator": "tumcheck",
        "version": __version__,
        "matrix": "D (restricted: all triangles, generated quadrangles)",
        "shape": list(space.shape),
        "max_edge_sq": space.max_edge_sq,
        "drop_flat_folds": fans.drop_flat_folds,
    }
    labelled = LabelledMatrix(
        matrix, "D", space, quadrangles=quads, drop_flat_folds=fans.drop_flat_folds, provenance=provenance
    )
    pairs = PairBlock(quads.edge, quads.plus, quads.minus, quads.plus_flag, quads.minus_flag, ids, ids)
    cost = np.concatenate([costs.triangle, costs.pair_costs(pairs)])
    return model_from_matrix(
        labelled, rhs_d(boundary), cost, boundary.fixed_triangles, energy=costs.energy, boundary=boundary, name=name
    )


def _check_growth(flat_depth: int, partners_per_leak: int) -> None:
    """One-line errors for the growth parameters (the candidate lists hold ``MAX_PARTNERS_PER_LEAK`` per flag)."""
    if isinstance(flat_depth, bool) or not isinstance(flat_depth, (int, np.integer)) or flat_depth < 0:
        raise InputError(f"flat_depth={flat_depth!r} must be an integer >= 0")
    if (
        isinstance(partners_per_leak, bool)
        or not isinstance(partners_per_leak, (int, np.integer))
        or not 1 <= partners_per_leak <= MAX_PARTNERS_PER_LEAK
    ):
        raise InputError(
            f"partners_per_leak={partners_per_leak!r} must be an integer from 1 to {MAX_PARTNERS_PER_LEAK}"
        )


def solve_colgen(
    space: TriangleSpace,
    boundary,
    energy: str = "willmore",
    *,
    cost: np.ndarray | None = None,
    area_weight: float | None = None,
    drop_flat_folds: bool = False,
    time_limit: float | None = None,
    progress: bool = False,
    tol: float = DEFAULT_TOLERANCE,
    pricing_tolerance: float = 1e-9,
    final_pricing: Literal["exact", "full", "bound"] = "exact",
    flat_depth: int = 6,
    partners_per_leak: int = 2,
    max_rounds: int = 100_000,
    block_pairs: int = _DEFAULT_BLOCK_PAIRS,
    fans: EdgeFans | None = None,
) -> ColumnGenerationResult:
    """The LP relaxation (9) by row and column generation, with the final pricing round as proof.

    See the module docstring for the master problem and the stopping proof.
    ``energy`` / ``area_weight`` as in :func:`tumcheck.energy.objective`, or an
    explicit ``cost`` vector in the full model's column order.  The result is
    a :class:`~tumcheck.solve.SolveResult` on the restricted model (all
    triangles, the generated quadrangles) with the same exact integrality and
    vertex check as the HiGHS path; ``details`` holds ``rounds``,
    ``region_triangles``, ``generated_quadrangles``, ``dictionary_quadrangles``,
    ``quadrangle_ids`` (canonical ids of the model's quadrangles),
    ``pricing_rounds`` (dictionary-wide pricing passes; more than one when one
    found negative columns, e.g. for costs below 0), ``final_pricing``
    (:meth:`PricingRound.as_dict`: minimum reduced cost, Lagrangian bound),
    ``duals`` (row duals, 0 outside the region) and ``history`` (one entry per
    master solve: ``master_objective``, a lower bound of (9) while every cost
    is ``>= 0``; ``region_triangles``, ``generated_quadrangles``, ``leaks``
    and the cumulative ``simplex_iterations``).

    ``flat_depth`` and ``partners_per_leak`` set how far the region grows at a
    leak (module docstring).  They change the path, never the optimum or its
    proof.  The defaults (6, 2) suit boxes that the boundary fills; in a box
    much wider than the boundary, ``flat_depth=0, partners_per_leak=4`` keeps
    the region close to the duals' support (README, performance table).
    """
    if boundary.space != space:
        raise InputError(f"boundary {boundary.name!r} belongs to {boundary.space}, not to {space}")
    if final_pricing not in ("exact", "full", "bound"):
        raise InputError(f"unknown final_pricing {final_pricing!r}: expected 'exact', 'full' or 'bound'")
    _check_growth(flat_depth, partners_per_leak)
    from tumcheck.boundary import rhs_d

    start = time.perf_counter()
    timings: dict[str, float] = {}
    fans = EdgeFans(space, drop_flat_folds) if fans is None else fans
    costs = QuadrangleCosts(fans, energy, cost=cost, area_weight=area_weight)
    rhs = rhs_d(boundary)
    fixed = boundary.fixed_triangles
    master = _RelaxedMaster(fans, costs, rhs, fixed, flat_depth, partners_per_leak)
    master.add_triangles(fixed)
    timings["setup"] = time.perf_counter() - start

    def remaining() -> float | None:
        return None if time_limit is None else time_limit - (time.perf_counter() - start)

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(desc="row/column generation", unit="round")
    status, message, rounds, final, pricing_rounds = "error", "", 0, None, 0
    solve_time = grow_time = price_time = 0.0
    history: list[dict[str, Any]] = []
    try:
        while rounds < max_rounds:
            left = remaining()
            if left is not None and left <= 0:
                status, message = "time_limit", f"time limit of {time_limit:g} s reached in round {rounds}"
                break
            rounds += 1
            t0 = time.perf_counter()
            status, message = master.solve(left)
            solve_time += time.perf_counter() - t0
            if status != "optimal":
                if status == "infeasible":
                    message = (
                        f"no surface in the dictionary spans boundary {boundary.name!r}: the LP relaxation is "
                        f"infeasible (its relaxation over {int(master.in_region.sum())} region triangles, with every "
                        "quadrangle among them and the frontier columns, is infeasible, reported by HiGHS)"
                    )
                elif status == "time_limit":
                    message = f"time limit of {time_limit:g} s reached in round {rounds}"
                break
            x_master = master.primal()
            t0 = time.perf_counter()
            used = master.used_frontier(x_master, pricing_tolerance)
            price_time += time.perf_counter() - t0
            history.append(
                {
                    "round": rounds,
                    "master_objective": float(master.highs.getInfo().objective_function_value),
                    "region_triangles": int(master.in_region.sum()),
                    "generated_quadrangles": int(master.generated),
                    "leaks": int(len(used)),
                    "simplex_iterations": int(master.simplex_iterations),
                }
            )
            if bar is not None:
                bar.update(1)
                bar.set_postfix_str(
                    f"bound {history[-1]['master_objective']:.8g}, region "
                    f"{history[-1]['region_triangles']} triangles, {len(used)} leaks"
                )
            if len(used):
                t0 = time.perf_counter()
                master.grow(used)
                grow_time += time.perf_counter() - t0
                continue
            # The region's quadrangles left out as dominated are priced here: the final round below
            # skips every quadrangle between region triangles.
            t0 = time.perf_counter()
            duals = master.full_duals(master.duals())
            pool_min, pool_argmin = master.price_pool(duals, -pricing_tolerance)
            price_time += time.perf_counter() - t0
            if pool_min < -pricing_tolerance:
                continue
            final = price_dictionary(
                fans,
                costs,
                duals,
                rhs,
                fixed,
                threshold=-pricing_tolerance,
                mode=final_pricing,
                limit=10_000,
                block_pairs=block_pairs,
                master=master.in_region,
            )
            if pool_min < final.min_reduced_cost:
                final = dataclasses.replace(final, min_reduced_cost=pool_min, argmin=("quadrangle", pool_argmin))
            price_time += final.seconds
            pricing_rounds += 1
            if final.negative_quadrangles.size or final.negative_triangles.size:
                master.add_columns_priced(final.negative_quadrangles, final.negative_triangles)
                continue
            status = "optimal"
            break
        else:
            status, message = "error", f"no convergence in {max_rounds} rounds"
    finally:
        if bar is not None:
            bar.close()
    timings.update({"solve": solve_time, "grow": grow_time, "pricing": price_time})
    kind = master.col_kind.view
    ref = master.col_ref.view
    quad_cols = np.flatnonzero(kind == _KIND_QUADRANGLE)
    order = np.argsort(ref[quad_cols], kind="stable")
    quad_cols = quad_cols[order]
    ids = ref[quad_cols]
    t0 = time.perf_counter()
    model = _restricted_model(fans, costs, boundary, ids, boundary.name)
    timings["model"] = time.perf_counter() - t0
    details: dict[str, Any] = {
        "rounds": rounds,
        "region_triangles": int(master.in_region.sum()),
        "master_rows": int(master.row_flag.size),
        "master_columns": int(master.col_kind.size),
        "generated_quadrangles": int(len(ids)),
        "dominated_quadrangles": master.pooled,
        "dictionary_quadrangles": int(fans.n_quadrangles),
        "quadrangle_ids": ids,
        "simplex_iterations": master.simplex_iterations,
        "final_pricing": final.as_dict() if final is not None else None,
        "pricing_rounds": pricing_rounds,
        "flat_depth": flat_depth,
        "partners_per_leak": partners_per_leak,
        "history": history,
    }
    empty = np.zeros(0, dtype=np.int64)
    result = ColumnGenerationResult(
        status,
        message,
        None,
        None,
        empty,
        empty,
        None,
        timings,
        "row/column generation (HiGHS dual simplex master)",
        model,
        master.simplex_iterations,
        details=details,
    )
    if status == "infeasible":
        result.infeasibility = message
    if status == "optimal":
        # The last round's primal point and full duals: the master has not changed since.
        x = np.zeros(model.n_cols)
        tri_cols = np.flatnonzero(kind == _KIND_TRIANGLE)
        x[ref[tri_cols]] = x_master[tri_cols]
        x[space.n_oriented :] = x_master[quad_cols]
        details["duals"] = duals
        t0 = time.perf_counter()
        result.x = x
        result.objective = float(model.cost @ x)
        result.integrality = check_integrality(model, x, tol=tol)
        timings["check"] = time.perf_counter() - t0
        result.triangles = np.flatnonzero(x[: space.n_oriented] > tol)
        result.quadrangles = np.flatnonzero(x[space.n_oriented :] > tol)
        bound = final.lagrangian_bound
        result.message = (
            f"optimal: {rounds} rounds, region of {details['region_triangles']} triangles, {len(ids)} of "
            f"{fans.n_quadrangles} quadrangles generated; final pricing ({final.mode}) over the whole dictionary "
            f"({final.priced} quadrangles priced, {final.bounded} certified by their edge's bound): "
            f"min reduced cost {final.min_reduced_cost:.3g} >= -{pricing_tolerance:g}, Lagrangian bound "
            f"{bound:.12g} (objective - bound = {result.objective - bound:.3g})"
        )
    timings["total"] = time.perf_counter() - start
    return result


# ====================================================================== ILP
@dataclass(frozen=True)
class ParityCut:
    """A {0, 1/2}-Chvatal-Gomory cut of ``D x = r'``, ``x`` binary, from a set of rows ``S``.

    Adding the rows of ``S`` with multiplier 1/2, the bounds ``x_j <= 1`` (``j``
    in ``F``) and ``-x_j <= 0`` (``j`` in ``O \\ F``) with multiplier 1/2, and
    rounding down gives, after subtracting half the equations again,

        sum_{j in O \\ F} x_j - sum_{j in F} x_j >= 1 - |F|,

    where ``O`` are the columns with an odd number of nonzeros in the rows
    ``S`` and ``|F| + r'(S)`` is odd.  Validity in one line: for binary ``x``
    with ``D x = r'``, ``sum_{O} x_j = r'(S) (mod 2)``, so
    ``sum_{O \\ F} x_j + sum_{F} (1 - x_j)`` is odd, hence ``>= 1``.  ``S`` are
    the rows of an odd cycle of the fractional support (an unbalanced hole of D
    when chordless, ``hole`` says which).  ``columns`` and ``coefficients``
    (+1 / -1) index the model's columns; ``rhs = 1 - |F|``.
    """

    rows: tuple[int, ...]
    columns: tuple[int, ...]
    coefficients: tuple[int, ...]
    rhs: int
    violation: float
    hole: bool

    def activity(self, x: np.ndarray) -> float:
        return float(np.dot(np.asarray(self.coefficients, dtype=float), np.asarray(x)[list(self.columns)]))

    def holds(self, x_int: np.ndarray) -> bool:
        """The cut at an integer point, in integers."""
        value = sum(int(c) * int(x_int[j]) for c, j in zip(self.coefficients, self.columns, strict=True))
        return value >= self.rhs


def parity_cut(model: Model, rows, x: np.ndarray, *, csr=None, hole: bool = False) -> ParityCut:
    """The :class:`ParityCut` of the row set ``rows`` of ``model`` most violated by ``x`` (``F`` chosen optimally).

    >>> from tumcheck.boundary import rectangle
    >>> from tumcheck.solve import build_model, solve_ilp
    >>> space = TriangleSpace((1, 1, 1), 2)
    >>> model = build_model(space, rectangle(space, 1, 1, conormal="up"))
    >>> x = np.round(solve_ilp(model).x).astype(int)
    >>> cut = parity_cut(model, [0, 1, 2], x)
    >>> cut.holds(x), cut.violation <= 0
    (True, True)
    """
    x = np.asarray(x, dtype=np.float64)
    rows = sorted(int(r) for r in rows)
    csr = sp.csr_array(model.matrix.matrix) if csr is None else csr
    counts = np.zeros(model.n_cols, dtype=np.int64)
    np.add.at(counts, csr[rows].indices, 1)
    odd = np.flatnonzero(counts % 2 == 1)
    parity = int(model.rhs[rows].sum()) % 2
    flip = x[odd] > 0.5
    if (int(flip.sum()) + parity) % 2 == 0:
        if not len(odd):  # no odd column and an even right-hand side: the rows give nothing
            return ParityCut(tuple(rows), (), (), 0, 0.0, hole)
        nearest = int(np.argmin(np.abs(2.0 * x[odd] - 1.0)))
        flip[nearest] = ~flip[nearest]
    coefficients = np.where(flip, -1, 1)
    rhs = 1 - int(flip.sum())
    violation = float(rhs - coefficients @ x[odd])
    return ParityCut(tuple(rows), tuple(int(j) for j in odd), tuple(int(c) for c in coefficients), rhs, violation, hole)


def zero_half_cuts(
    model: Model, x: np.ndarray, *, tol: float = DEFAULT_TOLERANCE, max_cuts: int = 500, min_violation: float = 1e-6
) -> list[ParityCut]:
    """Violated :class:`ParityCut` s for the point ``x`` of ``model``, from odd cycles of its fractional support.

    The bipartite graph of D on the fractional columns and the rows they touch
    (:mod:`tumcheck.holes`) is searched for a cycle basis (networkx); every
    basis cycle through an odd number of columns gives a row set ``S``.  For
    each ``S`` the best choice of ``F`` (``x_j > 1/2``, the parity fixed at the
    entry nearest 1/2) is taken and kept when violated by ``min_violation``.
    """
    import networkx as nx

    from tumcheck.holes import hole_cycle

    x = np.asarray(x, dtype=np.float64)
    A = sp.csc_array(model.matrix.matrix)
    fractional = np.flatnonzero((x > tol) & (x < 1 - tol))
    if not len(fractional):
        return []
    graph = nx.Graph()
    sub = A[:, fractional]
    for p, j in enumerate(fractional):
        for i in sub.indices[sub.indptr[p] : sub.indptr[p + 1]]:
            graph.add_edge(("r", int(i)), ("c", int(j)))
    csr = sp.csr_array(A)
    cuts: dict[tuple, ParityCut] = {}
    for cycle in nx.cycle_basis(graph):
        cols = [node[1] for node in cycle if node[0] == "c"]
        if len(cols) % 2 == 0:
            continue
        rows = sorted(node[1] for node in cycle if node[0] == "r")
        cut = parity_cut(model, rows, x, csr=csr, hole=hole_cycle(A, rows, sorted(cols)) is not None)
        if cut.violation > min_violation:
            cuts.setdefault((cut.columns, cut.coefficients), cut)
    ranked = sorted(cuts.values(), key=lambda c: -c.violation)
    return ranked[:max_cuts]


def _highs_for(model: Model, cuts: list[ParityCut], *, integer: bool, time_limit: float | None):
    """A HiGHS instance with ``model`` plus ``cuts`` as rows (``>= rhs``)."""
    import highspy

    highs = new_highs(False, time_limit)
    load_model(highs, model)
    _add_cut_rows(highs, cuts)
    if integer:
        highs.changeColsIntegrality(
            model.n_cols,
            np.arange(model.n_cols, dtype=np.int32),
            np.full(model.n_cols, int(highspy.HighsVarType.kInteger), dtype=np.uint8),
        )
        highs.setOptionValue("mip_rel_gap", 0.0)
        highs.setOptionValue("mip_abs_gap", 0.0)
    else:
        highs.setOptionValue("presolve", "off")
        highs.setOptionValue("simplex_strategy", 1)
    return highs


def _add_cut_rows(highs, cuts: list[ParityCut]) -> None:
    if not cuts:
        return
    starts = np.cumsum([0] + [len(c.columns) for c in cuts[:-1]]).astype(np.int32)
    index = np.concatenate([np.asarray(c.columns, dtype=np.int32) for c in cuts])
    values = np.concatenate([np.asarray(c.coefficients, dtype=np.float64) for c in cuts])
    lower = np.array([c.rhs for c in cuts], dtype=np.float64)
    highs.addRows(len(cuts), lower, np.full(len(cuts), np.inf), len(index), starts, index, values)


def _keep_supported(model_rhs: np.ndarray, fans: EdgeFans, quads: Quadrangles, fixed: np.ndarray) -> np.ndarray:
    """Peel quadrangles that no integer solution can use: mask over ``quads``.

    A triangle outside ``J`` with a flag of ``r' = 0`` and no remaining
    quadrangle there is 0 in every feasible point (its row reads
    ``x_T = sum of those quadrangles``); a quadrangle on such a triangle is 0
    too.  Repeated to a fixpoint.
    """
    space = fans.space
    keep = np.ones(quads.size, dtype=bool)
    is_fixed = np.zeros(space.n_oriented, dtype=bool)
    is_fixed[fixed] = True
    while True:
        cover = np.zeros(3 * space.n_oriented, dtype=np.int64)
        np.add.at(cover, quads.plus_flag[keep], 1)
        np.add.at(cover, quads.minus_flag[keep], 1)
        open_flag = (cover == 0) & (model_rhs == 0)
        dead = open_flag.reshape(-1, 3).any(axis=1) & ~is_fixed
        drop = keep & (dead[quads.plus] | dead[quads.minus])
        if not drop.any():
            return keep
        keep &= ~drop


def _cut_loop(
    model: Model, rounds: int, tol: float, time_limit: float | None
) -> tuple[np.ndarray | None, list[dict], list[tuple[tuple[int, ...], bool]]]:
    """Solve the LP of ``model``, then separate up to ``rounds`` rounds of :func:`zero_half_cuts`.

    Returns the last LP point, the bound after each round and the row sets
    (with their ``hole`` flags) of the cuts added.
    """
    start = time.perf_counter()
    highs = _highs_for(model, [], integer=False, time_limit=time_limit)
    highs.run()
    if highs.getModelStatus().name != "kOptimal":
        return None, [{"round": 0, "bound": None, "cuts": 0}], []
    x = np.asarray(highs.getSolution().col_value)
    log = [{"round": 0, "bound": float(highs.getInfo().objective_function_value), "cuts": 0}]
    rows_found: list[tuple[tuple[int, ...], bool]] = []
    for r in range(1, rounds + 1):
        if time_limit is not None and time.perf_counter() - start > time_limit:
            break
        new = zero_half_cuts(model, x, tol=tol)
        if not new:
            break
        _add_cut_rows(highs, new)
        rows_found.extend((c.rows, c.hole) for c in new)
        highs.run()
        if highs.getModelStatus().name != "kOptimal":
            break
        x = np.asarray(highs.getSolution().col_value)
        log.append(
            {
                "round": r,
                "bound": float(highs.getInfo().objective_function_value),
                "cuts": len(new),
                "holes": sum(c.hole for c in new),
            }
        )
    return x, log, rows_found


def _incumbent(lp, fans: EdgeFans, costs: QuadrangleCosts, boundary, remaining) -> tuple[float, str, list[dict]]:
    """A feasible point of the ILP (8) and its value ``U``, for reduced-cost fixing.

    HiGHS's branch and cut runs on the generated columns whose LP reduced cost
    is at most ``tau`` (all triangle columns kept), ``tau`` doubling from
    ``1e-3 max(1, |LP|)`` until that small ILP is feasible, and at last on all
    generated columns.  Any feasible point of a restricted model, padded with
    zeros, is feasible for (8) (the model has every row), so ``U`` is an upper
    bound of (8) whatever ``tau`` gave it; the branch and cut on the kept
    columns afterwards proves the optimum.
    """
    model, y = lp.model, lp.details["duals"]
    n_tri = fans.space.n_oriented
    reduced = model.cost - model.matrix.matrix.T @ y
    quad_d = reduced[n_tri:]
    ids = lp.details["quadrangle_ids"]
    lagrangian = lp.details["final_pricing"]["lagrangian_bound"]
    tries: list[dict] = []

    def attempt(tau: float) -> tuple[float | None, bool]:
        take = quad_d <= tau
        everything = bool(take.all())
        sub = model if everything else _restricted_model(fans, costs, boundary, ids[take], boundary.name)
        mip = _highs_for(sub, [], integer=True, time_limit=remaining())
        mip.run()
        feasible = int(mip.getInfo().primal_solution_status) == 2
        value = float(mip.getInfo().objective_function_value) if feasible else None
        tries.append({"threshold": float(tau), "quadrangles": int(take.sum()), "value": value})
        return value, everything

    tau = 1e-3 * max(1.0, abs(lp.objective))
    while True:
        value, everything = attempt(tau)
        if value is not None or everything:
            break
        tau *= 2.0
    if value is None:
        return np.inf, "none: the generated columns admit no integer point", tries
    wider = value - lagrangian
    if not everything and (quad_d <= wider).sum() > (quad_d <= tau).sum():
        better, _ = attempt(wider)
        value = min(value, better) if better is not None else value
    last = tries[-1]
    return value, f"branch and cut on the generated columns with d <= {last['threshold']:.3g}", tries


def solve_ilp_colgen(
    space: TriangleSpace,
    boundary,
    energy: str = "willmore",
    *,
    cost: np.ndarray | None = None,
    area_weight: float | None = None,
    drop_flat_folds: bool = False,
    time_limit: float | None = None,
    cuts: bool = True,
    cut_rounds: int = 20,
    progress: bool = False,
    tol: float = DEFAULT_TOLERANCE,
    flat_depth: int = 6,
    partners_per_leak: int = 2,
) -> ColumnGenerationResult:
    """The ILP (8): LP by :func:`solve_colgen`, reduced-cost fixing, root {0, 1/2}-cuts, HiGHS branch and cut.

    1. The LP relaxation by row and column generation gives the duals ``y``
       and the Lagrangian bound ``L = L(y)`` (a lower bound of (8)).  If its
       optimum is integral (exact check) it solves (8).
    2. An incumbent: HiGHS's MIP on the generated columns of small reduced
       cost (:func:`_incumbent`), value ``U`` (a feasible point of (8)).
    3. **Reduced-cost fixing.**  For every binary ``x`` with ``D x = r'``,
       ``c.x = L + sum_j (d_j x_j - min(d_j l_j, d_j u_j))`` and every term is
       ``>= 0``; so ``x_j = 1`` for a column with ``d_j > U - L`` gives
       ``c.x > U``: no solution better than the incumbent uses it (and the
       incumbent's own columns have ``d_j <= U - L``).  A pricing round over the
       whole dictionary with threshold ``U - L`` (plus a 1e-9 margin) lists the
       columns that stay; triangles left without a quadrangle at a flag of
       ``r' = 0`` are peeled (:func:`_keep_supported`).  The reduced ILP has
       the same optimum as (8).
    4. **Root cuts**: rounds of :func:`zero_half_cuts` on the reduced LP,
       re-solved by HiGHS each time; ``details["cuts"]`` records the bound
       after each round.
    5. HiGHS branch and cut on the reduced ILP with the cuts, ``mip_gap = 0``.

    ``details`` holds ``lp_objective``, ``lagrangian_bound``, ``incumbent``,
    ``kept_quadrangles`` / ``dictionary_quadrangles``, ``cut_rounds`` (bound
    and number of cuts per round), ``root_bound``, ``gap_closed`` (the share
    of ``ILP - LP`` closed by the cuts) and the times of each step.
    ``flat_depth`` / ``partners_per_leak`` go to :func:`solve_colgen`.
    """
    import highspy  # noqa: F401  (fail early if missing)

    start = time.perf_counter()

    def remaining() -> float | None:
        return None if time_limit is None else time_limit - (time.perf_counter() - start)

    fans = EdgeFans(space, drop_flat_folds)
    lp = solve_colgen(
        space,
        boundary,
        energy,
        cost=cost,
        area_weight=area_weight,
        drop_flat_folds=drop_flat_folds,
        time_limit=time_limit,
        progress=progress,
        tol=tol,
        flat_depth=flat_depth,
        partners_per_leak=partners_per_leak,
        fans=fans,
    )
    timings = {"lp": lp.timings["total"]}
    details: dict[str, Any] = {"lp_objective": lp.objective, "lp_rounds": lp.details["rounds"]}
    if lp.status != "optimal":
        lp.message = f"LP relaxation: {lp.message}"
        return lp
    lagrangian = lp.details["final_pricing"]["lagrangian_bound"]
    details["lagrangian_bound"] = lagrangian
    if lp.integrality.integral:
        details.update(proof="the LP optimum is integral (exact check), so it solves the ILP", gap_closed=None)
        lp.details.update(details)
        lp.method = "row/column generation; LP optimum integral"
        lp.mip = {"gap": 0.0, "dual_bound": lp.objective, "nodes": 0}
        lp.message = f"optimal ILP: {lp.integrality.message}; " + lp.message
        return lp
    # 2. incumbent: branch and cut on the generated columns of small reduced cost (any feasible point will do)
    t0 = time.perf_counter()
    costs = QuadrangleCosts(fans, energy, cost=cost, area_weight=area_weight)
    upper, incumbent_from, tries = _incumbent(lp, fans, costs, boundary, remaining)
    timings["incumbent"] = time.perf_counter() - t0
    details.update(incumbent=upper, incumbent_from=incumbent_from, incumbent_tries=tries)
    # 3. reduced-cost fixing over the whole dictionary
    t0 = time.perf_counter()
    from tumcheck.boundary import rhs_d

    rhs = rhs_d(boundary)
    gap = upper - lagrangian
    margin = 1e-9 * max(1.0, abs(upper)) + 1e-9
    threshold = gap + margin if np.isfinite(gap) else np.inf
    kept = price_dictionary(
        fans, costs, lp.details["duals"], rhs, boundary.fixed_triangles, threshold=threshold, mode="exact"
    )
    quads = fans.quadrangles(kept.negative_quadrangles)
    alive = _keep_supported(rhs, fans, quads, boundary.fixed_triangles)
    kept_ids = np.sort(kept.negative_quadrangles[alive])
    reduced = _restricted_model(fans, costs, boundary, kept_ids, boundary.name)
    timings["fixing"] = time.perf_counter() - t0
    details.update(
        gap_threshold=threshold,
        priced_below_threshold=int(kept.negative_quadrangles.size),
        kept_quadrangles=int(len(kept_ids)),
        dictionary_quadrangles=int(fans.n_quadrangles),
        fixed_to_zero=int(fans.n_quadrangles - len(kept_ids)),
    )
    # 4. root cuts on the reduced ILP
    t0 = time.perf_counter()
    x_root, rounds_log, rows_found = _cut_loop(reduced, cut_rounds if cuts else 0, tol, remaining())
    root = rounds_log[-1]["bound"]
    x_final = x_root if x_root is not None else np.zeros(reduced.n_cols)
    found = [parity_cut(reduced, r, x_final, hole=h) for r, h in rows_found]
    found = [c for c in found if c.columns]
    timings["cuts"] = time.perf_counter() - t0
    details.update(
        cut_rounds=rounds_log,
        root_bound=root,
        cuts=len(found),
        hole_cuts=sum(c.hole for c in found),
    )
    # 5. branch and cut on the reduced ILP with the cuts
    t0 = time.perf_counter()
    mip = _highs_for(reduced, found, integer=True, time_limit=remaining())
    mip.run()
    timings["mip"] = time.perf_counter() - t0
    info = mip.getInfo()
    status = _MODEL_STATUS.get(mip.getModelStatus().name, "error")
    empty = np.zeros(0, dtype=np.int64)
    result = ColumnGenerationResult(
        status,
        mip.modelStatusToString(mip.getModelStatus()),
        None,
        None,
        empty,
        empty,
        None,
        timings,
        "row/column generation + reduced-cost fixing + {0,1/2}-cuts + HiGHS branch and cut",
        reduced,
        int(info.simplex_iteration_count),
        mip={"gap": float(info.mip_gap), "dual_bound": float(info.mip_dual_bound), "nodes": int(info.mip_node_count)},
        details=details,
    )
    if status == "optimal" or (status == "time_limit" and int(info.primal_solution_status) == 2):
        x = np.asarray(mip.getSolution().col_value)
        result.x = x
        result.objective = float(reduced.cost @ x)
        result.integrality = check_integrality(reduced, x, tol=tol)
        result.triangles = np.flatnonzero(x[: space.n_oriented] > tol)
        result.quadrangles = np.flatnonzero(x[space.n_oriented :] > tol)
    if status == "optimal":
        ilp = result.objective
        lp_value = lp.objective
        details["gap_closed"] = (root - lp_value) / (ilp - lp_value) if ilp - lp_value > 1e-12 else None
        result.message = (
            f"optimal ILP {ilp:.10g} (LP {lp_value:.10g}, root bound with {len(found)} cuts {root:.10g}, "
            f"{'%.1f %%' % (100 * details['gap_closed']) if details['gap_closed'] is not None else 'no'} of the gap "
            f"closed); reduced-cost fixing kept {len(kept_ids)} of {fans.n_quadrangles} quadrangles "
            f"(incumbent {upper:.10g}, threshold {threshold:.6g})"
        )
    timings["total"] = time.perf_counter() - start
    return result
