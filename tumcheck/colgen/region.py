"""Region growth: which outside triangles join the master when the surface leaves the region.

The master (:mod:`tumcheck.colgen.master`) holds the rows of a *region* of
oriented triangles.  Each region flag ``f`` keeps a candidate list: its
:data:`CANDIDATES` cheapest partners outside the region (the quadrangles
joining ``f`` to a triangle outside, by weight plus the extension of the
partner, :mod:`tumcheck.colgen.master`).  The head of the list sets
the cost of the flag's frontier column; when that column carries flow (a
*leak*), the ``partners_per_leak`` cheapest candidates join the region
(:meth:`CandidateLists.picks`), with the triangles reached from them by flat
continuations (weight 0, up to ``flat_depth`` steps, :func:`flat_closure`).
Lists whose head joins the region move on (:meth:`CandidateLists.advance`);
a list that runs dry while more partners exist is enumerated again.

``flat_depth`` and ``partners_per_leak`` change the path, never the optimum
or its proof (:func:`check_growth` validates them).

>>> from tumcheck.colgen.costs import QuadrangleCosts
>>> from tumcheck.colgen.fans import EdgeFans
>>> from tumcheck.lattice import TriangleSpace
>>> fans = EdgeFans(TriangleSpace((2, 2, 1), max_edge_sq=2))
>>> closure, _, _ = flat_closure(fans, QuadrangleCosts(fans), np.zeros(fans.space.n_oriented, bool), [0], 0)
>>> closure.tolist()
[0]
"""

from __future__ import annotations

import numpy as np

from tumcheck.colgen.costs import QuadrangleCosts
from tumcheck.colgen.fans import EdgeFans, PairBlock
from tumcheck.errors import InputError

__all__ = [
    "CANDIDATES",
    "DEFAULT_FLAT_DEPTH",
    "DEFAULT_PARTNERS_PER_LEAK",
    "MAX_PARTNERS_PER_LEAK",
    "GrowingArray",
    "CandidateLists",
    "flat_closure",
    "check_growth",
]

# Each region flag keeps its CANDIDATES cheapest outside partners (the candidate lists), so at most that
# many join per leak.
CANDIDATES = 8
MAX_PARTNERS_PER_LEAK = CANDIDATES
# The one default growth: the four cheapest partners of each leak, no flat continuation.  Measured against
# seven other settings on seven instances (README, performance table): within 1.33x of the fastest setting
# everywhere, where flat continuation (6, 2) was up to 4.47x slower in boxes wider than the boundary.
DEFAULT_FLAT_DEPTH = 0
DEFAULT_PARTNERS_PER_LEAK = 4


class GrowingArray:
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


def check_growth(flat_depth: int, partners_per_leak: int) -> None:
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


def flat_closure(
    fans: EdgeFans, costs: QuadrangleCosts, in_region: np.ndarray, triangles, flat_depth: int, orbits=None
) -> tuple[np.ndarray, list[np.ndarray], list[tuple[PairBlock, np.ndarray, np.ndarray]]]:
    """``triangles`` outside the region and the outside triangles reached from them by up to ``flat_depth``
    flat continuations (quadrangles of weight ``<= 0``).

    Returns the sorted new triangles, and per level the flags enumerated and their partners
    ``(pairs, partner triangle, weight)``, which the master reuses for its columns and candidate lists.
    With ``orbits`` (:class:`~tumcheck.colgen.orbits.MasterOrbits`; ``triangles`` closed under the group)
    each level is closed under the group and only its orbit representatives' flags are enumerated: the
    other members' partners are their images.
    """
    batch = np.unique(np.asarray(triangles, dtype=np.int64))
    batch = batch[~in_region[batch]]
    levels: list[np.ndarray] = []
    blocks: list[tuple[PairBlock, np.ndarray, np.ndarray]] = []
    if not len(batch):
        return batch, levels, blocks
    is_member = np.zeros(len(in_region), dtype=bool)
    for depth in range(flat_depth + 1):
        is_member[batch] = True
        enumerated = batch if orbits is None else batch[orbits.is_representative(batch)]
        flags = (3 * enumerated[:, None] + np.arange(3)).ravel()
        pairs = fans.partners(flags)
        cost = costs.pair_costs(pairs)
        plus_role = fans.flag_positions(flags)[1][pairs.source]
        partner = np.where(plus_role, pairs.minus, pairs.plus)
        levels.append(flags)
        blocks.append((pairs, partner, cost))
        if depth == flat_depth:
            break
        flat = partner[(cost <= 0.0) & ~in_region[partner] & ~is_member[partner]]
        batch = np.unique(flat)
        if orbits is not None and len(batch):
            batch = orbits.close(batch)
            batch = batch[~is_member[batch]]
        if not len(batch):
            break
    return np.flatnonzero(is_member), levels, blocks


class CandidateLists:
    """Per master row: the ``CANDIDATES`` cheapest outside partners of its flag, and a pointer to the head."""

    def __init__(self, fans: EdgeFans, costs: QuadrangleCosts, extension: np.ndarray | None = None) -> None:
        self.fans, self.costs = fans, costs
        # The outside dual of each triangle's flags (:mod:`tumcheck.colgen.master`): a partner behind a
        # quadrangle costs its weight plus this.
        self.extension = np.zeros(fans.space.n_oriented) if extension is None else extension
        self.triangle = GrowingArray(np.int64, width=CANDIDATES, fill=-1)
        self.cost = GrowingArray(np.float64, width=CANDIDATES, fill=np.inf)
        self.pointer = GrowingArray(np.int64)
        self.complete = GrowingArray(bool)

    def extend(self, n: int) -> None:
        """Room for ``n`` new rows (empty lists)."""
        self.triangle.extend(np.full((n, CANDIDATES), -1))
        self.cost.extend(np.full((n, CANDIDATES), np.inf))
        self.pointer.extend(np.zeros(n, dtype=np.int64))
        self.complete.extend(np.zeros(n, dtype=bool))

    def fill(
        self, rows: np.ndarray, pairs: PairBlock, partner: np.ndarray, cost: np.ndarray, in_region: np.ndarray
    ) -> None:
        """Store the ``CANDIDATES`` cheapest partners outside the region of each row (``pairs.source`` indexes
        ``rows``), by weight ``cost`` plus the partner's :attr:`extension`."""
        outside = ~in_region[partner]
        source, partner = pairs.source[outside], partner[outside]
        cost = cost[outside] + self.extension[partner]
        # By source, then cost (ties in any fixed order): a quicksort on cost, then a stable sort on source,
        # a radix sort when it fits in 16 bits; three times faster than lexsort here.
        order = np.argsort(cost)
        narrow = source[order].astype(np.uint16) if len(rows) <= np.iinfo(np.uint16).max else source[order]
        order = order[np.argsort(narrow, kind="stable")]
        source, partner, cost = source[order], partner[order], cost[order]
        counts = np.bincount(source, minlength=len(rows))
        rank = np.arange(len(source)) - (np.cumsum(counts) - counts)[source]
        keep = rank < CANDIDATES
        self.triangle.data[rows] = -1
        self.cost.data[rows] = np.inf
        self.triangle.data[rows[source[keep]], rank[keep]] = partner[keep]
        self.cost.data[rows[source[keep]], rank[keep]] = cost[keep]
        self.pointer.data[rows] = 0
        self.complete.data[rows] = counts <= CANDIDATES

    def advance(self, rows: np.ndarray, row_flag: np.ndarray, in_region: np.ndarray) -> None:
        """Move the pointers of ``rows`` past partners that joined the region; refill lists that ran dry."""
        active = rows
        while len(active):
            pointer = self.pointer.data[active]
            tri = self.triangle.data[active, np.minimum(pointer, CANDIDATES - 1)]
            inside = (pointer < CANDIDATES) & (tri >= 0) & in_region[np.maximum(tri, 0)]
            self.pointer.data[active[inside]] += 1
            active = active[inside]
        # Lists run dry while more partners exist: enumerate those rows again.
        pointer = self.pointer.data[rows]
        refill = rows[(pointer >= CANDIDATES) & ~self.complete.data[rows]]
        if len(refill):
            flags = row_flag[refill]
            pairs = self.fans.partners(flags)
            plus_role = self.fans.flag_positions(flags)[1][pairs.source]
            partner = np.where(plus_role, pairs.minus, pairs.plus)
            self.fill(refill, pairs, partner, self.costs.pair_costs(pairs), in_region)

    def head(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The cheapest outside partner of each row, its weight plus extension, and whether it exists."""
        pointer = self.pointer.data[rows]
        tri = self.triangle.data[rows, np.minimum(pointer, CANDIDATES - 1)]
        cost = self.cost.data[rows, np.minimum(pointer, CANDIDATES - 1)]
        return tri, cost, (pointer < CANDIDATES) & (tri >= 0)

    def picks(self, rows: np.ndarray, count: int) -> np.ndarray:
        """The ``count`` cheapest outside partners of each row (from the head on), as triangle ids."""
        pointer = self.pointer.data[rows]
        last = CANDIDATES - 1
        triangles = np.concatenate([self.triangle.data[rows, np.minimum(pointer + i, last)] for i in range(count)])
        return triangles[triangles >= 0]
