"""Objective weights of the linear program (8): Willmore, area and general curvature energies.

The edge-based mean curvature of Polthier (the paper's eq. 3) at an edge ``e``
shared by two triangles is

    H(e) = |e| cos(theta_e / 2) N_e,

with ``theta_e`` the interior dihedral angle (``pi`` for a flat pair) and
``N_e`` the unit normal bisecting the two triangle normals.  It is the
gradient of the area of the two triangles when the edge is moved, which gives
the form used here, valid for every pair including the ones folded flat onto
each other: for the quadrangle ``(plus T, minus S)`` on the edge vector
``e = v - u`` (``T`` induces ``u -> v``, ``S`` induces ``v -> u``, unit
normals ``n_T``, ``n_S``)

    H(e) = e x (n_T - n_S) / 2,   |H(e)|^2 = |e|^2 cos^2(theta_e / 2),
    cos^2(theta_e / 2) = (1 - n_T . n_S) / 2.

The pointwise version is ``H_pw(e) = 3 H(e) / A_e`` with ``A_e = A_T + A_S``;
the energy ``int phi(x, n, H) dA`` becomes (eq. 4/6)

    sum over quadrangles of (A_e / 3) phi(x_e, N_e, H_pw(e))
      + sum over triangles of phi~(T, N_T),

and the Willmore energy (eq. 5/7, ``phi = |H_pw|^2``), with one column per
unordered quadrangle, has the weight

    3 |e|^2 / (A_T + A_S) * cos^2(theta_e / 2)

(flat pair: 0; pair folded flat: ``3 |e|^2 / A_e``).  All lengths and areas
are physical (``spacing`` times the lattice coordinates), so the Willmore
weights do not depend on the spacing, and the area weights scale with its
square.  Every function is vectorized over quadrangles.

For lattice spaces the normal products are taken in exact integers
(``(b - a) x (c - a)`` of the lattice points), so a flat pair weighs exactly
0, a right-angle fold exactly ``3 |e|^2 / (2 A_e)``, and a pair folded flat
is recognized exactly (its ``bisecting_normal`` row is NaN).

References: the paper's Section 2.3 and eqs. (3)-(7); K. Polthier, "Polyhedral
surfaces of constant mean curvature" (2002) for ``H(e)``; M. Wardetzky et al.,
"Discrete quadratic curvature energies" (2007) for ``H_pw``.

Measured values on icospheres
-----------------------------
Icosahedron subdivided ``k`` times (each triangle into four), vertices
projected onto the unit sphere; :func:`mesh_willmore_energy` (eq. 5) beside
the smooth Willmore energy ``int (k1 + k2)^2 dA = 16 pi = 50.2655`` of a
sphere, the paper's convention ``H = k1 + k2``:

=====  ======  =========  =============  ==============
``k``  faces   eq. (5)    eq. (5) / 4pi  eq. (5) / 16pi
=====  ======  =========  =============  ==============
0      20      13.2317    1.05294        0.263236
1      80      12.8583    1.02323        0.255808
2      320     12.7698    1.01619        0.254047
3      1280    12.7552    1.01503        0.253758
4      5120    12.7561    1.01510        0.253775
5      20480   12.7586    1.01530        0.253825
6      81920   12.7604    1.01544        0.253860
=====  ======  =========  =============  ==============

The sum settles near ``12.76``, about ``1.015 * 4 pi``: a quarter of ``16 pi``,
not ``16 pi``.  On an equilateral mesh ``H_pw(e)`` measures the normal
curvature across ``e`` (``1 / R`` on a sphere of radius ``R``), not
``k1 + k2 = 2 / R``, so eq. (5) on spheres approximates ``int ((k1 + k2) / 2)^2 dA``;
the remaining 1.5 % comes from the unequal triangles of the icosphere (the
limit depends on the mesh: as the paper says, pointwise convergence of
discrete mean curvature is not guaranteed).  ``tests/test_energy.py``
re-computes this table.

Example
-------
A right-angle fold over a unit edge, triangle areas 1/2 each:
``3 * 1 / (1/2 + 1/2) * 1/2 = 1.5``.

>>> import numpy as np
>>> vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
>>> faces = np.array([[0, 1, 2], [1, 0, 3]])
>>> float(mesh_willmore_energy(vertices, faces))
1.5
>>> float(mesh_willmore_energy(2.5 * vertices, faces))
1.5
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cached_property
from typing import Literal

import numpy as np

from tumcheck.errors import InputError
from tumcheck.lattice import Quadrangles, TriangleSpace

__all__ = [
    "QuadrangleGeometry",
    "quadrangle_geometry",
    "willmore_weights",
    "area_weights",
    "general_weights",
    "objective",
    "polthier_mean_curvature",
    "pointwise_mean_curvature",
    "mesh_geometry",
    "mesh_willmore_energy",
    "mesh_area",
    "mesh_general_energy",
]

EdgePhi = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
TrianglePhi = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _rowdot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("ij,ij->i", a, b)


class QuadrangleGeometry:
    """Geometry of pairs of adjacent, consistently oriented triangles.

    Built from tables (coordinates may be exact integers, multiplied by
    ``scale`` to get physical units):

    * ``edge_start`` and ``edge_vector`` ``(m, 3)``: start point ``u`` and
      vector ``v - u`` of each edge in its canonical direction;
    * ``face_cross`` ``(f, 3)``: ``(b - a) x (c - a)`` of each oriented face
      ``a -> b -> c`` (twice the area times the unit normal);
    * per quadrangle, ``edge``, ``plus`` (the face inducing ``u -> v``) and
      ``minus`` (the face inducing ``v -> u``).

    Arrays, one row per quadrangle, all in physical units and computed on
    first use: ``edge_length``, ``area_sum`` (``A_T + A_S``), ``cos_half_sq``
    (``(1 - n_T . n_S) / 2``), ``flat_fold`` (the two faces folded flat onto
    each other), ``bisecting_normal`` (NaN rows for flat folds), ``midpoint``,
    ``polthier`` (eq. 3), ``pointwise`` (``3 H(e) / A_e``) and
    ``willmore_weight``.

    >>> g = QuadrangleGeometry(
    ...     edge_start=[[0, 0, 0]], edge_vector=[[1, 0, 0]],
    ...     face_cross=[[0, 0, 1], [0, 1, 0]], edge=[0], plus=[0], minus=[1])
    >>> g.cos_half_sq.tolist(), g.polthier.tolist()
    ([0.5], [[0.0, -0.5, -0.5]])
    """

    def __init__(
        self,
        edge_start: np.ndarray,
        edge_vector: np.ndarray,
        face_cross: np.ndarray,
        edge: np.ndarray,
        plus: np.ndarray,
        minus: np.ndarray,
        scale: float = 1.0,
        flat_tolerance: float = 1e-12,
    ) -> None:
        self.edge_start = np.asarray(edge_start)
        self.edge_vector = np.asarray(edge_vector)
        self.face_cross = np.asarray(face_cross)
        self.edge = np.asarray(edge, dtype=np.int64)
        self.plus = np.asarray(plus, dtype=np.int64)
        self.minus = np.asarray(minus, dtype=np.int64)
        self.scale = float(scale)
        self.flat_tolerance = float(flat_tolerance)
        self._exact = np.issubdtype(self.face_cross.dtype, np.integer)

    @property
    def size(self) -> int:
        return int(self.edge.shape[0])

    # Per-table quantities (small: one row per edge or face).
    @cached_property
    def _face_cross_sq(self) -> np.ndarray:
        return np.einsum("ij,ij->i", self.face_cross, self.face_cross)

    @cached_property
    def face_area(self) -> np.ndarray:
        """Physical area of every face of the table."""
        return 0.5 * self.scale**2 * np.sqrt(self._face_cross_sq.astype(float))

    @cached_property
    def face_normal(self) -> np.ndarray:
        """Unit normal of every face of the table."""
        return self.face_cross / np.sqrt(self._face_cross_sq.astype(float))[:, None]

    # Per-quadrangle quantities.
    @cached_property
    def _normal_products(self) -> tuple[np.ndarray, np.ndarray]:
        """``N_T . N_S`` and ``|N_T| |N_S|`` of the raw cross products (exact for lattice input)."""
        dot = _rowdot(self.face_cross[self.plus], self.face_cross[self.minus])
        norms_sq = self._face_cross_sq[self.plus] * self._face_cross_sq[self.minus]
        # sqrt of an integer perfect square below 2**53 is exact, so parallel
        # lattice normals give norms == |dot| exactly.
        return dot.astype(float), np.sqrt(norms_sq.astype(float))

    @cached_property
    def edge_length(self) -> np.ndarray:
        vec = self.edge_vector.astype(float)
        return self.scale * np.sqrt(_rowdot(vec, vec))[self.edge]

    @cached_property
    def area_sum(self) -> np.ndarray:
        return self.face_area[self.plus] + self.face_area[self.minus]

    @cached_property
    def cos_half_sq(self) -> np.ndarray:
        dot, norms = self._normal_products
        return np.clip((norms - dot) / (2.0 * norms), 0.0, 1.0)

    @cached_property
    def flat_fold(self) -> np.ndarray:
        """True where the two faces lie folded flat onto each other (``n_T = -n_S``)."""
        dot, norms = self._normal_products
        if self._exact:
            return (dot < 0) & (norms == -dot)
        return self.cos_half_sq > 1.0 - self.flat_tolerance

    @cached_property
    def bisecting_normal(self) -> np.ndarray:
        """``N_e``: the unit vector along ``n_T + n_S``; NaN rows where it is undefined (flat folds)."""
        total = self.face_normal[self.plus] + self.face_normal[self.minus]
        length = np.sqrt(_rowdot(total, total))
        with np.errstate(invalid="ignore", divide="ignore"):
            out = total / length[:, None]
        out[self.flat_fold] = np.nan
        return out

    @cached_property
    def midpoint(self) -> np.ndarray:
        """``x_e``: the physical midpoint of each quadrangle's edge."""
        start = self.edge_start.astype(float)[self.edge]
        return self.scale * (start + 0.5 * self.edge_vector.astype(float)[self.edge])

    @cached_property
    def polthier(self) -> np.ndarray:
        """Polthier's mean curvature vector ``H(e) = |e| cos(theta/2) N_e = e x (n_T - n_S) / 2`` (eq. 3)."""
        difference = self.face_normal[self.plus] - self.face_normal[self.minus]
        return 0.5 * self.scale * np.cross(self.edge_vector.astype(float)[self.edge], difference)

    @cached_property
    def pointwise(self) -> np.ndarray:
        """The pointwise mean curvature ``H_pw(e) = 3 H(e) / A_e``."""
        return 3.0 * self.polthier / self.area_sum[:, None]

    @cached_property
    def willmore_weight(self) -> np.ndarray:
        """``3 |e|^2 / (A_T + A_S) * cos^2(theta/2)`` (eq. 5 per unordered quadrangle)."""
        return 3.0 * self.edge_length**2 / self.area_sum * self.cos_half_sq


# ------------------------------------------------------------ lattice spaces
def _all_quadrangles(space: TriangleSpace, quads: Quadrangles | None) -> Quadrangles:
    return space.quadrangles() if quads is None else quads


def quadrangle_geometry(space: TriangleSpace, quads: Quadrangles | None = None) -> QuadrangleGeometry:
    """The :class:`QuadrangleGeometry` of quadrangles of a triangle space (all of them by default).

    Normals are the exact integer cross products of the lattice points; lengths
    and areas are scaled by ``space.spacing``.

    >>> space = TriangleSpace(shape=(1, 1, 0), max_edge_sq=2)
    >>> g = quadrangle_geometry(space)
    >>> g.size, sorted(set(g.cos_half_sq.tolist()))
    (24, [0.0, 1.0])
    """
    quads = _all_quadrangles(space, quads)
    points = space.points
    edges = space.edges
    return QuadrangleGeometry(
        edge_start=points[edges[:, 0]],
        edge_vector=points[edges[:, 1]] - points[edges[:, 0]],
        face_cross=space.integer_normals(),
        edge=quads.edge,
        plus=quads.plus,
        minus=quads.minus,
        scale=space.spacing,
    )


def willmore_weights(space: TriangleSpace, quads: Quadrangles | None = None) -> np.ndarray:
    """Willmore weight ``3 |e|^2 / (A_T + A_S) cos^2(theta/2)`` of each quadrangle (eq. 5/7).

    >>> space = TriangleSpace(shape=(1, 1, 1), max_edge_sq=2)
    >>> w = willmore_weights(space)
    >>> w.shape, float(w.min())
    ((384,), 0.0)
    """
    return quadrangle_geometry(space, quads).willmore_weight


def area_weights(space: TriangleSpace) -> np.ndarray:
    """Physical area of each oriented triangle (``spacing**2`` times the lattice area).

    >>> area_weights(TriangleSpace(shape=(1, 1, 0), max_edge_sq=2, spacing=0.5)).tolist()[:2]
    [0.125, 0.125]
    """
    cross = space.integer_normals()
    return 0.5 * space.spacing**2 * np.sqrt(np.einsum("ij,ij->i", cross, cross).astype(float))


def _check_values(values: np.ndarray, n: int, what: str, describe: Callable[[int], str]) -> np.ndarray:
    values = np.asarray(values, dtype=float)
    if values.shape != (n,):
        raise InputError(f"{what} must return one value per item, shape ({n},), got shape {values.shape}")
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        i = int(bad[0])
        raise InputError(f"{what} returned {values[i]} for {describe(i)} ({bad.size} non-finite values in all)")
    return values


def _general_weights(
    geometry: QuadrangleGeometry,
    triangle_coordinates: np.ndarray,
    phi: EdgePhi,
    phi_triangle: TrianglePhi | None,
    describe_quadrangle: Callable[[int], str],
    describe_triangle: Callable[[int], str],
) -> tuple[np.ndarray, np.ndarray]:
    values = phi(geometry.midpoint, geometry.bisecting_normal, geometry.pointwise)
    values = _check_values(values, geometry.size, "phi", describe_quadrangle)
    quadrangle_weights = geometry.area_sum / 3.0 * values
    n_faces = geometry.face_cross.shape[0]
    if phi_triangle is None:
        return np.zeros(n_faces), quadrangle_weights
    tri = phi_triangle(triangle_coordinates, geometry.face_normal)
    return _check_values(tri, n_faces, "phi_triangle", describe_triangle), quadrangle_weights


def general_weights(
    space: TriangleSpace,
    quads: Quadrangles | None,
    phi: EdgePhi,
    phi_triangle: TrianglePhi | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Weights of ``int phi(x, n, H) dA`` (eq. 4/6): ``(triangle_weights, quadrangle_weights)``.

    ``phi(x_e, N_e, H_pw)`` receives arrays of shape ``(n_quadrangles, 3)`` --
    edge midpoints, bisecting unit normals (NaN rows for flat folds) and
    pointwise mean curvature vectors -- and returns ``n_quadrangles`` values;
    the quadrangle weight is ``(A_e / 3) * phi``.  ``phi_triangle(T, N_T)``
    receives the vertex coordinates of every oriented triangle in cyclic
    order, shape ``(n_oriented, 3, 3)``, and their unit normals, and returns
    the triangle weights (zero when omitted).  Non-finite values raise
    :class:`~tumcheck.errors.InputError` naming the first offending item.

    With ``phi = |H_pw|^2`` this is the Willmore energy:

    >>> space = TriangleSpace(shape=(1, 1, 1), max_edge_sq=2)
    >>> _, q = general_weights(space, None, lambda x, n, h: (h**2).sum(axis=1))
    >>> bool(np.allclose(q, willmore_weights(space)))
    True
    """
    quads = _all_quadrangles(space, quads)
    geometry = quadrangle_geometry(space, quads)
    coords = space.coordinates(space.oriented_vertices())

    def describe_quadrangle(q: int) -> str:
        plus, minus = space.describe_oriented(quads.plus[q]), space.describe_oriented(quads.minus[q])
        return f"quadrangle {q} {{{plus} | {minus}}}"

    def describe_triangle(t: int) -> str:
        return f"triangle {space.describe_oriented(t)}"

    return _general_weights(geometry, coords, phi, phi_triangle, describe_quadrangle, describe_triangle)


def objective(
    space: TriangleSpace,
    quads: Quadrangles | None = None,
    energy: Literal["willmore", "area", "willmore+area"] = "willmore",
    area_weight: float = 1.0,
) -> np.ndarray:
    """The cost vector ``w`` of eq. (8) in D's column order: oriented triangles, then quadrangles.

    ``"willmore"``: zero on triangles, :func:`willmore_weights` on quadrangles;
    ``"area"``: ``area_weight`` times :func:`area_weights` on triangles, zero
    on quadrangles; ``"willmore+area"``: both.

    >>> space = TriangleSpace(shape=(1, 1, 0), max_edge_sq=2)
    >>> w = objective(space, energy="willmore+area", area_weight=2.0)
    >>> w.shape, w[:space.n_oriented].tolist()[:2]
    ((32,), [1.0, 1.0])
    """
    quads = _all_quadrangles(space, quads)
    if energy not in ("willmore", "area", "willmore+area"):
        raise InputError(f"unknown energy {energy!r}: expected 'willmore', 'area' or 'willmore+area'")
    if not np.isfinite(area_weight) or area_weight < 0:
        raise InputError(f"area_weight={area_weight!r} must be a finite non-negative number")
    triangle_part = np.zeros(space.n_oriented)
    quadrangle_part = np.zeros(quads.size)
    if "area" in energy:
        triangle_part = area_weight * area_weights(space)
    if "willmore" in energy:
        quadrangle_part = willmore_weights(space, quads)
    return np.concatenate([triangle_part, quadrangle_part])


def polthier_mean_curvature(space: TriangleSpace, quads: Quadrangles | None = None) -> np.ndarray:
    """Polthier's edge mean curvature vector ``|e| cos(theta/2) N_e`` of each quadrangle (eq. 3), physical units.

    >>> space = TriangleSpace(shape=(1, 1, 0), max_edge_sq=2)
    >>> float(np.abs(polthier_mean_curvature(space)).max())  # flat, or folded flat onto itself
    1.0
    """
    return quadrangle_geometry(space, quads).polthier


def pointwise_mean_curvature(space: TriangleSpace, quads: Quadrangles | None = None) -> np.ndarray:
    """The pointwise mean curvature vector ``3 |e| / A_e cos(theta/2) N_e`` of each quadrangle.

    It scales as ``1 / spacing``:

    >>> a = pointwise_mean_curvature(TriangleSpace((1, 1, 1), 2, spacing=1.0))
    >>> b = pointwise_mean_curvature(TriangleSpace((1, 1, 1), 2, spacing=0.5))
    >>> bool(np.allclose(b, 2 * a))
    True
    """
    return quadrangle_geometry(space, quads).pointwise


# ------------------------------------------------------------- any meshes
def _mesh_arrays(vertices, faces) -> tuple[np.ndarray, np.ndarray]:
    vertices = np.asarray(vertices, dtype=float)
    faces = np.asarray(faces)
    if vertices.ndim != 2 or vertices.shape[1] != 3:
        raise InputError(f"vertices must have shape (n, 3), got {vertices.shape}")
    if not np.all(np.isfinite(vertices)):
        raise InputError(f"vertex {int(np.flatnonzero(~np.isfinite(vertices).all(axis=1))[0])} is not finite")
    if faces.ndim != 2 or faces.shape[1] != 3 or not np.issubdtype(faces.dtype, np.integer):
        raise InputError(f"faces must be integer vertex indices of shape (m, 3), got {faces.dtype} {faces.shape}")
    faces = faces.astype(np.int64)
    out_of_range = np.flatnonzero(((faces < 0) | (faces >= len(vertices))).any(axis=1))
    if out_of_range.size:
        f = int(out_of_range[0])
        raise InputError(f"face {f} {faces[f].tolist()} refers to a vertex outside 0..{len(vertices) - 1}")
    repeated = np.flatnonzero(
        (faces[:, 0] == faces[:, 1]) | (faces[:, 1] == faces[:, 2]) | (faces[:, 0] == faces[:, 2])
    )
    if repeated.size:
        f = int(repeated[0])
        raise InputError(f"face {f} {faces[f].tolist()} repeats a vertex")
    return vertices, faces


def mesh_geometry(vertices, faces) -> QuadrangleGeometry:
    """The :class:`QuadrangleGeometry` of the interior edges of an oriented triangle mesh.

    ``faces`` are vertex index triples in cyclic order; every edge must lie on
    one face (boundary, no quadrangle) or on two faces that induce opposite
    orientations on it.  Non-manifold edges, inconsistently oriented
    neighbours and degenerate faces raise :class:`~tumcheck.errors.InputError`.

    >>> g = mesh_geometry([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2], [0, 2, 3]])
    >>> g.size, g.willmore_weight.tolist()
    (1, [0.0])
    """
    vertices, faces = _mesh_arrays(vertices, faces)
    n_vertices = len(vertices)
    p = vertices[faces]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    degenerate = np.flatnonzero(np.einsum("ij,ij->i", cross, cross) == 0)
    if degenerate.size:
        f = int(degenerate[0])
        raise InputError(f"face {f} {faces[f].tolist()} is degenerate (zero area)")
    # Half-edges a->b, b->c, c->a of every face.
    tail = faces.ravel()
    head = faces[:, [1, 2, 0]].ravel()
    face_of = np.repeat(np.arange(len(faces), dtype=np.int64), 3)
    low, high = np.minimum(tail, head), np.maximum(tail, head)
    forward = tail < head  # runs in the canonical direction low -> high
    keys, edge_of, counts = np.unique(low * n_vertices + high, return_inverse=True, return_counts=True)
    crowded = np.flatnonzero(counts > 2)
    if crowded.size:
        e = int(crowded[0])
        u, v = divmod(int(keys[e]), n_vertices)
        shared = face_of[edge_of == e].tolist()
        raise InputError(f"edge ({u}, {v}) lies on {counts[e]} faces {shared}: the mesh is not a manifold")
    interior = counts[edge_of] == 2
    order = np.lexsort((~forward, edge_of))
    order = order[interior[order]]
    pairs = order.reshape(-1, 2)  # per interior edge: (forward half-edge, backward half-edge) if consistent
    same_direction = forward[pairs[:, 0]] == forward[pairs[:, 1]]
    if np.any(same_direction):
        a, b = pairs[int(np.flatnonzero(same_direction)[0])]
        u, v = divmod(int(keys[edge_of[a]]), n_vertices)
        raise InputError(
            f"faces {int(face_of[a])} and {int(face_of[b])} induce the same orientation on edge ({u}, {v}): "
            "the mesh is not consistently oriented"
        )
    edge_ids = edge_of[pairs[:, 0]]
    u, v = keys // n_vertices, keys % n_vertices
    return QuadrangleGeometry(
        edge_start=vertices[u],
        edge_vector=vertices[v] - vertices[u],
        face_cross=cross,
        edge=edge_ids,
        plus=face_of[pairs[:, 0]],
        minus=face_of[pairs[:, 1]],
    )


def mesh_willmore_energy(vertices, faces) -> float:
    """Discrete Willmore energy (eq. 5) of an oriented triangle mesh: the sum over interior edges.

    >>> mesh_willmore_energy([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    0.0
    """
    return float(mesh_geometry(vertices, faces).willmore_weight.sum())


def mesh_area(vertices, faces) -> float:
    """Total area of a triangle mesh.

    >>> mesh_area([[0, 0, 0], [2, 0, 0], [0, 3, 0]], [[0, 1, 2]])
    3.0
    """
    vertices, faces = _mesh_arrays(vertices, faces)
    p = vertices[faces]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    return float(0.5 * np.sqrt(np.einsum("ij,ij->i", cross, cross)).sum())


def mesh_general_energy(vertices, faces, phi: EdgePhi, phi_triangle: TrianglePhi | None = None) -> float:
    """The energy (eq. 4/6) of an oriented triangle mesh for a vectorized ``phi`` (see :func:`general_weights`).

    >>> v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> mesh_general_energy(v, [[0, 1, 2], [1, 0, 3]], lambda x, n, h: (h**2).sum(axis=1))
    1.5
    """
    vertices, faces = _mesh_arrays(vertices, faces)
    geometry = mesh_geometry(vertices, faces)
    triangle_weights, quadrangle_weights = _general_weights(
        geometry,
        vertices[faces],
        phi,
        phi_triangle,
        lambda q: f"the edge of faces {int(geometry.plus[q])} and {int(geometry.minus[q])}",
        lambda f: f"face {f}",
    )
    return float(triangle_weights.sum() + quadrangle_weights.sum())
