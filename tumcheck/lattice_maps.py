"""The lattice maps of a box: its symmetries that keep the vertical, acting on points, triangles and flags.

A map ``(x, y, z) -> (M (x, y) + t, z)`` with ``M`` one of the eight signed
permutation matrices of the plane (the dihedral group of the square) takes the
box ``{0..nx} x {0..ny} x {0..nz}`` onto itself when ``t`` moves the image back
into it and, for the four that swap ``x`` and ``y``, when ``nx == ny``
(:func:`lattice_maps`).  It permutes the lattice points, hence the oriented
triangles of a :class:`~tumcheck.lattice.TriangleSpace` closed under it
(:func:`triangle_map`; a reflection reverses orientations, so it is composed
with the reversal of every oriented triangle) and their flags, the sides
``(T, e)`` that index the rows of D (:func:`flag_map`).  Nothing here looks at a
model: :mod:`tumcheck.symmetry` keeps the maps under which a model is exactly
invariant, :mod:`tumcheck.orbit_lp` and :mod:`tumcheck.colgen.orbits` those
that keep an instance's data.  See Bödi, Herr and Joswig, "Algorithms for
highly symmetric linear and integer programs", *Math. Program.* 137 (2013),
for the orbit LPs these maps feed.

>>> from tumcheck.lattice import TriangleSpace
>>> space = TriangleSpace((2, 2, 1), 2)
>>> quarter = lattice_maps(space)["rotate 90"]
>>> triangles = triangle_map(space, quarter, False)
>>> bool((triangles >= 0).all()), len(group_closure([(quarter, False)]))  # the quarter turns: a group of 4
(True, 4)
>>> flags = flag_map(space, quarter, triangles)
>>> bool(np.array_equal(np.sort(flags), np.arange(3 * space.n_oriented)))  # a permutation of the flags
True
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from tumcheck.lattice import SIDE_VERTICES, TriangleSpace

__all__ = ["flag_map", "group_closure", "largest_group_order", "lattice_maps", "permutation_orbits", "triangle_map"]

# The maps (x, y) -> M (x, y) + t of the square [0, n]^2 onto itself (t follows from M and the box).
_SQUARE_MAPS = {
    "rotate 90": ((0, -1), (1, 0)),
    "rotate 180": ((-1, 0), (0, -1)),
    "rotate 270": ((0, 1), (-1, 0)),
    "mirror x": ((-1, 0), (0, 1)),
    "mirror y": ((1, 0), (0, -1)),
    "mirror x=y": ((0, 1), (1, 0)),
    "mirror x=-y": ((0, -1), (-1, 0)),
}


def largest_group_order(space: TriangleSpace) -> int:
    """The order of the largest group of lattice symmetries a model in ``space`` can have.

    Eight for a square footprint (the dihedral group of the square), four for a
    rectangle: every symmetry :func:`tumcheck.symmetry.model_symmetries` finds is one of these.

    >>> largest_group_order(TriangleSpace((4, 4, 2), 5)), largest_group_order(TriangleSpace((4, 2, 2), 5))
    (8, 4)
    """
    nx, ny, _ = space.shape
    return 8 if nx == ny else 4


def lattice_maps(space: TriangleSpace) -> dict[str, np.ndarray]:
    """The point permutations of the box's symmetries that keep the vertical (not the identity).

    All seven of a square footprint (``nx == ny``), else the three that keep a
    rectangle.  Each is an int64 array: point id -> image point id.

    >>> sorted(lattice_maps(TriangleSpace((2, 1, 1), 2)))
    ['mirror x', 'mirror y', 'rotate 180']
    >>> lattice_maps(TriangleSpace((2, 2, 0), 2))["rotate 90"][:3].tolist()  # (0,0) -> (2,0), (0,1) -> (1,0), ...
    [6, 3, 0]
    """
    nx, ny, _ = space.shape
    pts = space.points
    maps = {}
    for name, (row0, row1) in _SQUARE_MAPS.items():
        M = np.array([row0, row1], dtype=np.int64)
        if nx != ny and M[0, 1] != 0:
            continue  # swaps x and y: only for a square footprint
        # M maps the box onto the box moved by -shift: the least corner of the image goes back to 0.
        shift = -np.minimum(0, M @ np.array([nx, 0])) - np.minimum(0, M @ np.array([0, ny]))
        xy = pts[:, :2] @ M.T + shift
        maps[name] = np.asarray(space.point_id(np.column_stack([xy, pts[:, 2]])), dtype=np.int64)
    return maps


def triangle_map(
    space: TriangleSpace, point_map: np.ndarray, reverse: bool, oriented: np.ndarray | None = None
) -> np.ndarray:
    """Oriented triangle id -> image id (``-1`` where the image is not in the dictionary), for all or ``oriented``."""
    vertices = point_map[space.oriented_vertices(oriented)]
    if reverse:
        vertices = vertices[:, [0, 2, 1]]
    return space.oriented_ids(vertices)


def flag_map(
    space: TriangleSpace,
    point_map: np.ndarray,
    triangle_map: np.ndarray | None,
    flags: np.ndarray | None = None,
    *,
    image_triangles: np.ndarray | None = None,
) -> np.ndarray:
    """Flag id ``3 T + k`` -> image flag (the image triangle's side on the image edge), for every flag or ``flags``.

    The image side is the one opposite the image of the corner opposite side ``k``.  The image triangles
    come from ``triangle_map`` (indexed by triangle id), or are given for ``flags`` as ``image_triangles``.
    """
    flags = np.arange(3 * space.n_oriented) if flags is None else np.asarray(flags, dtype=np.int64)
    tri, side = flags // 3, flags % 3
    opposite = 3 - SIDE_VERTICES.sum(axis=1)  # the corner not on each side
    side_opposite = np.argsort(opposite)  # the side opposite each corner
    corner = space.triangles[tri // 2, opposite[side]]
    image = triangle_map[tri] if image_triangles is None else np.asarray(image_triangles, dtype=np.int64)
    image_corners = space.triangles[image // 2]
    position = np.argmax(image_corners == point_map[corner][:, None], axis=1)
    return 3 * image + side_opposite[position]


def group_closure(maps: list[tuple[np.ndarray, bool]]) -> list[tuple[np.ndarray, bool]]:
    """Every composition of the given point maps (with their orientation flags): the group they generate."""
    group = list(maps)
    grew = True
    while grew:
        grew = False
        for p, r in list(group):
            for q, t in list(group):
                composed = (p[q], r != t)
                if not any(composed[1] == u and np.array_equal(composed[0], v) for v, u in group):
                    group.append(composed)
                    grew = True
    return group


def permutation_orbits(maps: list[np.ndarray], n: int) -> np.ndarray:
    """The orbit label of each of ``0..n-1`` under the group the permutations ``maps`` generate.

    >>> permutation_orbits([np.array([1, 0, 2, 4, 3])], 5).tolist()
    [0, 0, 1, 2, 2]
    """
    if not maps:
        return np.arange(n, dtype=np.int64)
    source = np.concatenate([np.arange(n)] * len(maps))
    target = np.concatenate(maps)
    graph = sp.coo_array((np.ones(len(source), dtype=np.int8), (source, target)), shape=(n, n))
    _, labels = connected_components(graph, directed=True, connection="weak")
    return labels.astype(np.int64)
