"""Lattice triangle spaces: the dictionary of the paper (Section 2.1).

A :class:`TriangleSpace` holds the lattice points of the box
``{0..nx} x {0..ny} x {0..nz}`` and every triangle whose vertices are three
distinct, non-collinear lattice points with all three squared edge lengths at
most ``max_edge_sq`` (compared exactly, in integers).  Physical coordinates are
``spacing * integer coordinates`` (the paper's epsilon).

Canonical ids (all of them lexicographic, so they never depend on the order
of generation):

* **points**: ``id = (x * (ny + 1) + y) * (nz + 1) + z``, which is the
  lexicographic order of ``(x, y, z)``.
* **edges** (unoriented): pairs ``u < v`` of point ids that are a side of at
  least one dictionary triangle, sorted by ``(u, v)``.  The canonical
  orientation of edge ``(u, v)`` is ``u -> v``.
* **triangles** (unoriented): triples ``a < b < c``, sorted by ``(a, b, c)``;
  their sides are numbered ``0: (a, b)``, ``1: (b, c)``, ``2: (a, c)``.
* **oriented triangles**: ``2 * t`` is ``a -> b -> c`` and ``2 * t + 1`` is the
  reverse ``a -> c -> b``.
* **flags** (the rows of D): the pair (oriented triangle ``T``, side ``k``) has
  id ``3 * T + k``.
* **quadrangles**: for each edge, every pair of an oriented triangle that
  induces the canonical orientation on it (``plus``) and one that reverses it
  (``minus``); sorted by ``(edge, plus, minus)``.  Their number is
  ``sum_e k_e**2`` with ``k_e`` the number of unoriented triangles on ``e``.

Example
-------
>>> space = TriangleSpace(shape=(1, 1, 1), max_edge_sq=2)
>>> space.n_points, space.n_triangles, space.n_oriented, space.n_edges
(8, 32, 64, 24)
>>> space.quadrangles().size
384
>>> space.quadrangles(drop_flat_folds=True).size
240
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

__all__ = ["TriangleSpace", "Quadrangles", "DictionaryCounts", "SIDE_VERTICES"]

# Local side k of triangle (a, b, c): the vertex positions it joins.
SIDE_VERTICES = np.array([[0, 1], [1, 2], [0, 2]], dtype=np.int64)
# Sign with which oriented triangle 2t + s induces the canonical orientation of
# its side k: a->b->c runs a->b (+), b->c (+), c->a (-); the reverse flips all.
_SIDE_SIGNS = np.array([[1, 1, -1], [-1, -1, 1]], dtype=np.int8)


def _lex_positive(offsets: np.ndarray) -> np.ndarray:
    """Mask of integer vectors that are lexicographically greater than 0."""
    x, y, z = offsets[:, 0], offsets[:, 1], offsets[:, 2]
    return (x > 0) | ((x == 0) & (y > 0)) | ((x == 0) & (y == 0) & (z > 0))


def _ball_offsets(max_edge_sq: int, shape: tuple[int, int, int]) -> np.ndarray:
    """Lexicographically positive integer vectors d with |d|^2 <= max_edge_sq that fit the box."""
    radius = int(np.floor(np.sqrt(max_edge_sq)))
    ranges = [np.arange(-min(radius, n), min(radius, n) + 1) for n in shape]
    grid = np.stack(np.meshgrid(*ranges, indexing="ij"), axis=-1).reshape(-1, 3)
    grid = grid[(grid**2).sum(axis=1) <= max_edge_sq]
    return grid[_lex_positive(grid)].astype(np.int64)


def _placements(shape: np.ndarray, *offset_sets: np.ndarray) -> np.ndarray:
    """For each row, the number of lattice points p with p and p + every offset (and p itself) in the box."""
    stacked = np.stack([np.zeros_like(offset_sets[0]), *offset_sets])
    span = stacked.max(axis=0) - stacked.min(axis=0)
    return np.maximum(shape + 1 - span, 0).prod(axis=1)


@dataclass(frozen=True)
class DictionaryCounts:
    """Sizes of a triangle space's dictionary, from :meth:`TriangleSpace.dictionary_counts`."""

    n_triangles: int
    n_edges_bound: int
    sum_k_sq: int

    @property
    def n_oriented(self) -> int:
        return 2 * self.n_triangles


@dataclass(frozen=True)
class Quadrangles:
    """Quadrangles (pairs of adjacent oriented triangles) of a triangle space.

    Parallel arrays, one entry per quadrangle, in canonical order
    ``(edge, plus, minus)``: ``edge`` is the shared unoriented edge, ``plus``
    the oriented triangle inducing the edge's canonical orientation, ``minus``
    the one reversing it; ``plus_side`` and ``minus_side`` are the local side
    numbers of ``edge`` in them, so the D rows are ``3 * plus + plus_side``
    and ``3 * minus + minus_side``.
    """

    edge: np.ndarray
    plus: np.ndarray
    minus: np.ndarray
    plus_side: np.ndarray
    minus_side: np.ndarray

    @property
    def size(self) -> int:
        return int(self.edge.shape[0])

    @property
    def plus_flag(self) -> np.ndarray:
        """D row ids ``(plus, edge)``."""
        return 3 * self.plus + self.plus_side

    @property
    def minus_flag(self) -> np.ndarray:
        """D row ids ``(minus, edge)``."""
        return 3 * self.minus + self.minus_side

    def take(self, index: np.ndarray) -> Quadrangles:
        """The quadrangles at ``index`` (a mask or integer array), order kept."""
        return Quadrangles(
            self.edge[index],
            self.plus[index],
            self.minus[index],
            self.plus_side[index],
            self.minus_side[index],
        )


@dataclass(frozen=True)
class TriangleSpace:
    """The dictionary of lattice triangles in a box (see the module docstring).

    Parameters
    ----------
    shape : (nx, ny, nz)
        Extents of the box; a 0 extent gives a plane or a line.
    max_edge_sq : int
        Largest allowed squared edge length, in lattice units (``2`` admits
        edges up to ``sqrt(2)``).
    spacing : float
        The lattice spacing ``h`` (the paper's epsilon); physical coordinates
        are ``h`` times the integer ones.

    >>> TriangleSpace(shape=(1, 1, 0), max_edge_sq=2).n_triangles
    4
    """

    shape: tuple[int, int, int]
    max_edge_sq: int
    spacing: float = 1.0
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        shape = tuple(self.shape)
        if len(shape) != 3:
            raise ValueError(f"shape must have 3 extents (nx, ny, nz), got {self.shape!r}")
        for axis, extent in zip("xyz", shape, strict=True):
            if int(extent) != extent or extent < 0:
                raise ValueError(f"shape extent n{axis}={extent!r} must be a non-negative integer")
        if int(self.max_edge_sq) != self.max_edge_sq or self.max_edge_sq < 1:
            raise ValueError(f"max_edge_sq={self.max_edge_sq!r} must be a positive integer")
        if not self.spacing > 0:
            raise ValueError(f"spacing={self.spacing!r} must be positive")
        object.__setattr__(self, "shape", tuple(int(n) for n in shape))
        object.__setattr__(self, "max_edge_sq", int(self.max_edge_sq))

    # ----------------------------------------------------------------- points
    @property
    def n_points(self) -> int:
        nx, ny, nz = self.shape
        return (nx + 1) * (ny + 1) * (nz + 1)

    def point_id(self, coords: np.ndarray | tuple[int, int, int]) -> np.ndarray | int:
        """Canonical id(s) of integer lattice coordinates (no bounds check)."""
        c = np.asarray(coords, dtype=np.int64)
        _, ny, nz = self.shape
        ids = (c[..., 0] * (ny + 1) + c[..., 1]) * (nz + 1) + c[..., 2]
        return int(ids) if ids.ndim == 0 else ids

    def contains(self, coords: np.ndarray | tuple[int, int, int]) -> np.ndarray | bool:
        """Whether integer coordinates lie in the box."""
        c = np.asarray(coords, dtype=np.int64)
        inside = np.all((c >= 0) & (c <= np.asarray(self.shape)), axis=-1)
        return bool(inside) if inside.ndim == 0 else inside

    @cached_property
    def points(self) -> np.ndarray:
        """Integer coordinates of all points, shape ``(n_points, 3)``, row = id."""
        nx, ny, nz = self.shape
        grid = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), np.arange(nz + 1), indexing="ij")
        return np.stack(grid, axis=-1).reshape(-1, 3).astype(np.int64)

    # -------------------------------------------------------------- triangles
    @cached_property
    def triangles(self) -> np.ndarray:
        """Vertex ids ``(a, b, c)``, ``a < b < c``, of the unoriented triangles, sorted."""
        shape = np.asarray(self.shape, dtype=np.int64)
        offsets = _ball_offsets(self.max_edge_sq, self.shape)
        # Templates (d1, d2) with 0 < d1 < d2 lexicographically: the anchor a is
        # then the smallest vertex and b = a + d1 < c = a + d2.
        i, j = np.triu_indices(len(offsets), k=1)
        d1, d2 = offsets[i], offsets[j]
        keep = ((d2 - d1) ** 2).sum(axis=1) <= self.max_edge_sq
        keep &= np.any(np.cross(d1, d2) != 0, axis=1)
        d1, d2 = d1[keep], d2[keep]
        # Anchor box per template: a + d1 and a + d2 must stay inside [0, shape].
        low = np.maximum(0, -np.minimum(d1, d2))
        high = shape - np.maximum(0, np.maximum(d1, d2))
        extent = np.maximum(high - low + 1, 0)
        counts = extent.prod(axis=1)
        template = np.repeat(np.arange(len(d1)), counts)
        # Local anchor index within each template's box, decoded mixed-radix.
        local = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        ext = extent[template]
        az = local % ext[:, 2]
        ay = (local // ext[:, 2]) % ext[:, 1]
        ax = local // (ext[:, 2] * ext[:, 1])
        anchor = low[template] + np.stack([ax, ay, az], axis=1)
        a = self.point_id(anchor)
        b = self.point_id(anchor + d1[template])
        c = self.point_id(anchor + d2[template])
        order = np.lexsort((c, b, a))
        return np.stack([a[order], b[order], c[order]], axis=1)

    def dictionary_counts(self) -> DictionaryCounts:
        """The dictionary's sizes counted from its templates, without enumerating a triangle.

        A triangle template is a pair of offsets ``(d1, d2)``; its number of
        placements in the box is a product of per-axis extents.  ``sum_e k_e**2``
        counts ordered pairs of triangles on a common edge: each triangle with
        itself on its three sides, plus, for every edge offset ``d`` and two
        distinct apex offsets ``w != w'``, the placements of ``{0, d, w, w'}``.
        The work grows with the number of templates (``max_edge_sq``), not with
        the box, so it answers at once for spaces far too large to build.
        ``n_edges_bound`` counts every lattice segment short enough to be a
        side; it is an upper bound on :attr:`n_edges` (exact in the interior).

        >>> space = TriangleSpace(shape=(2, 2, 1), max_edge_sq=3)
        >>> counts = space.dictionary_counts()
        >>> counts.n_triangles == space.n_triangles
        True
        >>> counts.sum_k_sq == int((space.edge_triangle_counts().astype(int) ** 2).sum())
        True
        >>> TriangleSpace((200, 200, 200), 9).dictionary_counts().sum_k_sq > 10**11   # instant, nothing built
        True
        """
        shape = np.asarray(self.shape, dtype=np.int64)
        offsets = _ball_offsets(self.max_edge_sq, self.shape)
        if offsets.size == 0:
            return DictionaryCounts(0, 0, 0)
        i, j = np.triu_indices(len(offsets), k=1)
        d1, d2 = offsets[i], offsets[j]
        keep = ((d2 - d1) ** 2).sum(axis=1) <= self.max_edge_sq
        keep &= np.any(np.cross(d1, d2) != 0, axis=1)
        n_triangles = int(_placements(shape, np.zeros_like(d1[keep]), d1[keep], d2[keep]).sum())
        n_edges_bound = int(_placements(shape, np.zeros_like(offsets), offsets).sum())
        both_signs = np.concatenate([offsets, -offsets])
        pairs = 0
        for d in offsets:
            # Apex offsets w from the edge's first point: both sides short enough, not on the edge's line.
            w = both_signs[((both_signs - d) ** 2).sum(axis=1) <= self.max_edge_sq]
            w = w[np.any(np.cross(w, d) != 0, axis=1)]
            if len(w) < 2:
                continue
            a, b = np.nonzero(~np.eye(len(w), dtype=bool))
            base = np.broadcast_to(d, (a.size, 3))
            pairs += int(_placements(shape, base, w[a], w[b]).sum())
        return DictionaryCounts(n_triangles, n_edges_bound, 3 * n_triangles + pairs)

    @property
    def n_triangles(self) -> int:
        return int(self.triangles.shape[0])

    @property
    def n_oriented(self) -> int:
        return 2 * self.n_triangles

    def oriented_vertices(self, oriented: np.ndarray | int | None = None) -> np.ndarray:
        """Vertex ids of oriented triangles in their cyclic order, shape ``(n, 3)``."""
        ids = np.arange(self.n_oriented) if oriented is None else np.asarray(oriented, dtype=np.int64)
        tri = self.triangles[ids // 2]
        reverse = (ids % 2 == 1)[..., None]
        return np.where(reverse, tri[..., [0, 2, 1]], tri)

    def oriented_id(self, vertices: tuple[int, int, int] | np.ndarray) -> int:
        """Id of the oriented triangle with the given cyclic vertex order (point ids).

        Raises ``KeyError`` naming the triangle if it is not in the dictionary.
        """
        v = [int(x) for x in vertices]
        if len(v) != 3 or len(set(v)) != 3:
            raise KeyError(f"triangle {tuple(v)} does not have three distinct vertices")
        a, b, c = sorted(v)
        t = self.triangle_id((a, b, c))
        # A cyclic rotation of (a, b, c) keeps the orientation.
        start = v.index(a)
        rotated = v[start:] + v[:start]
        return 2 * t + (0 if rotated[1] == b else 1)

    def oriented_ids(self, vertices: np.ndarray) -> np.ndarray:
        """Ids of the oriented triangles with these cyclic vertex orders (point ids, shape ``(n, 3)``), ``-1``
        for each that is not in the dictionary: the vectorized :meth:`oriented_id`.

        >>> space = TriangleSpace((1, 1, 0), 2)
        >>> t = space.oriented_vertices([0, 1])
        >>> space.oriented_ids(np.vstack([t, t[:, [1, 2, 0]], [[0, 1, 1]]])).tolist()
        [0, 1, 0, 1, -1]
        """
        vertices = np.asarray(vertices, dtype=np.int64).reshape(-1, 3)
        if self.n_triangles == 0:
            return np.full(len(vertices), -1, dtype=np.int64)
        ordered = np.sort(vertices, axis=1)
        keys = self._key3(ordered[:, 0], ordered[:, 1], ordered[:, 2])
        position = np.minimum(np.searchsorted(self._triangle_keys, keys), self.n_triangles - 1)
        found = self._triangle_keys[position] == keys
        # Orientation 0 is a -> b -> c: the vertex after the smallest is the middle one.
        smallest = np.argmin(vertices, axis=1)
        after = vertices[np.arange(len(vertices)), (smallest + 1) % 3]
        return np.where(found, 2 * position + (after != ordered[:, 1]), -1)

    def triangle_id(self, vertices: tuple[int, int, int]) -> int:
        """Id of the unoriented triangle with these vertex ids; ``KeyError`` if absent."""
        a, b, c = sorted(int(x) for x in vertices)
        tri = self.triangles
        pos = int(np.searchsorted(self._triangle_keys, self._key3(a, b, c)))
        if pos < len(tri) and tuple(tri[pos]) == (a, b, c):
            return pos
        coords = [tuple(int(x) for x in self.points[p]) if 0 <= p < self.n_points else p for p in (a, b, c)]
        raise KeyError(f"triangle with vertices {coords} is not in the dictionary {self}")

    def _key3(self, a, b, c):
        n = self.n_points
        return (np.asarray(a, dtype=np.int64) * n + b) * n + c

    @cached_property
    def _triangle_keys(self) -> np.ndarray:
        t = self.triangles
        return self._key3(t[:, 0], t[:, 1], t[:, 2])

    # ------------------------------------------------------------------ edges
    @cached_property
    def _edge_data(self) -> tuple[np.ndarray, np.ndarray]:
        tri = self.triangles
        u = tri[:, SIDE_VERTICES[:, 0]]
        v = tri[:, SIDE_VERTICES[:, 1]]
        keys = u * self.n_points + v
        unique, inverse = np.unique(keys.ravel(), return_inverse=True)
        edges = np.stack([unique // self.n_points, unique % self.n_points], axis=1)
        return edges, inverse.reshape(-1, 3)

    @property
    def edges(self) -> np.ndarray:
        """Vertex ids ``(u, v)``, ``u < v``, of the unoriented edges, sorted."""
        return self._edge_data[0]

    @property
    def n_edges(self) -> int:
        return int(self.edges.shape[0])

    @property
    def triangle_edges(self) -> np.ndarray:
        """Edge ids of the sides ``0, 1, 2`` of each unoriented triangle, shape ``(n_triangles, 3)``."""
        return self._edge_data[1]

    def edge_id(self, u: int, v: int) -> int:
        """Id of the unoriented edge between point ids ``u`` and ``v``; ``KeyError`` if absent."""
        lo, hi = sorted((int(u), int(v)))
        keys = self.edges[:, 0] * self.n_points + self.edges[:, 1]
        pos = int(np.searchsorted(keys, lo * self.n_points + hi))
        if pos < len(keys) and keys[pos] == lo * self.n_points + hi:
            return pos
        raise KeyError(
            f"segment {tuple(self.points[lo])} -> {tuple(self.points[hi])} is not an edge of the dictionary"
            if 0 <= lo < self.n_points and 0 <= hi < self.n_points
            else f"segment between point ids {lo} and {hi} is outside the box"
        )

    def side_signs(self, oriented: np.ndarray | None = None) -> np.ndarray:
        """+1 / -1: whether oriented triangle ``T`` induces the canonical orientation of its side ``k``.

        Shape ``(n, 3)``.
        """
        ids = np.arange(self.n_oriented) if oriented is None else np.asarray(oriented, dtype=np.int64)
        return _SIDE_SIGNS[ids % 2]

    def edge_triangle_counts(self) -> np.ndarray:
        """``k_e``: the number of unoriented triangles on each edge."""
        return np.bincount(self.triangle_edges.ravel(), minlength=self.n_edges)

    # ------------------------------------------------------------ quadrangles
    def quadrangles(self, drop_flat_folds: bool = False) -> Quadrangles:
        """All quadrangles of the space (see :class:`Quadrangles`).

        With ``drop_flat_folds`` the pairs whose interior dihedral angle is 0
        (the two triangles folded flat onto each other: a triangle with its own
        reverse, or two coplanar triangles on the same side of the edge) are
        left out; for them the bisecting normal is undefined.
        """
        key = ("quadrangles", bool(drop_flat_folds))
        if key not in self._cache:
            quads = self._all_quadrangles()
            if drop_flat_folds:
                quads = quads.take(~self.flat_fold_mask(quads))
            self._cache[key] = quads
        return self._cache[key]

    def _all_quadrangles(self) -> Quadrangles:
        # Flags (t, k) of the unoriented triangles, id 3t + k, grouped by edge
        # (a stable sort keeps them in triangle order within an edge).
        edge_of_flag = self.triangle_edges.ravel()
        order = np.argsort(edge_of_flag, kind="stable")
        tri, side = np.divmod(order, 3)
        # Orientation 2t + s induces the edge's canonical direction iff its
        # side sign is +1; the positive orientation's sign is _SIDE_SIGNS[0].
        reversed_by_positive = _SIDE_SIGNS[0][side] < 0
        plus_tri = 2 * tri + reversed_by_positive
        minus_tri = 2 * tri + ~reversed_by_positive
        k = np.bincount(edge_of_flag, minlength=self.n_edges)
        edge_sorted = edge_of_flag[order]
        # Each flag is the plus member of k_e quadrangles (one per minus flag
        # of its edge): repeat it k_e times; the minus index then runs over the
        # edge's block of flags.
        reps = k[edge_sorted]
        p = np.repeat(np.arange(order.size, dtype=np.int64), reps)
        block_start = np.cumsum(k) - k
        m = np.arange(p.size, dtype=np.int64) - np.repeat(np.cumsum(reps) - reps - block_start[edge_sorted], reps)
        return Quadrangles(edge_sorted[p], plus_tri[p], minus_tri[m], side[p], side[m])

    def flat_fold_mask(self, quads: Quadrangles) -> np.ndarray:
        """True for quadrangles whose two triangles lie folded flat (interior dihedral angle 0).

        Exact integer test: the third vertices lie in one half-plane bounded by
        the edge, i.e. the integer normals of the two unoriented triangles are
        parallel and the third vertices are on the same side.
        """
        edges = self.edges[quads.edge]
        apex_plus = self._apex(quads.plus // 2, quads.plus_side)
        apex_minus = self._apex(quads.minus // 2, quads.minus_side)
        pts = self.points
        base = pts[edges[:, 0]]
        direction = pts[edges[:, 1]] - base
        wp = pts[apex_plus] - base
        wm = pts[apex_minus] - base
        np_ = np.cross(direction, wp)
        nm = np.cross(direction, wm)
        parallel = np.all(np.cross(np_, nm) == 0, axis=1)
        same_side = np.einsum("ij,ij->i", np_, nm) > 0
        return parallel & same_side

    def _apex(self, tri: np.ndarray, side: np.ndarray) -> np.ndarray:
        """Vertex of unoriented triangle ``tri`` opposite its side ``side``."""
        opposite = np.array([2, 0, 1], dtype=np.int64)
        return self.triangles[tri, opposite[side]]

    # -------------------------------------------------------------- geometry
    def coordinates(self, point_ids: np.ndarray) -> np.ndarray:
        """Physical coordinates (``spacing`` times the integer ones)."""
        return self.spacing * self.points[np.asarray(point_ids)].astype(float)

    def integer_normals(self, oriented: np.ndarray | None = None) -> np.ndarray:
        """Integer normals ``(b - a) x (c - a)`` of oriented triangles ``a -> b -> c`` (length = 2 area / h^2)."""
        verts = self.oriented_vertices(oriented)
        p = self.points
        return np.cross(p[verts[..., 1]] - p[verts[..., 0]], p[verts[..., 2]] - p[verts[..., 0]])

    def describe_point(self, point: int) -> str:
        return "(" + ",".join(str(int(c)) for c in self.points[point]) + ")"

    def describe_oriented(self, oriented: int) -> str:
        """Readable label of an oriented triangle, e.g. ``T12[(0,0,0)->(1,0,0)->(0,1,0)]``."""
        verts = self.oriented_vertices(int(oriented))
        return f"T{int(oriented)}[" + "->".join(self.describe_point(v) for v in verts) + "]"

    def describe_edge(self, edge: int) -> str:
        u, v = self.edges[int(edge)]
        return f"e{int(edge)}[{self.describe_point(u)}-{self.describe_point(v)}]"

    def describe_flag(self, flag: int) -> str:
        """Readable label of the D row ``(T, e)`` with id ``3 * T + k``."""
        oriented, side = divmod(int(flag), 3)
        edge = self.triangle_edges[oriented // 2, side]
        return f"({self.describe_oriented(oriented)}, {self.describe_edge(edge)})"

    def __str__(self) -> str:
        nx, ny, nz = self.shape
        return f"TriangleSpace(shape=({nx}, {ny}, {nz}), max_edge_sq={self.max_edge_sq})"
