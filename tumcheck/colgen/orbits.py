"""Lattice symmetries inside column generation: the group of an instance, and the orbits the master works on.

An instance whose boundary, fixed triangles and costs are invariant under a
lattice map of the box (:func:`tumcheck.lattice_maps.lattice_maps`; a reflection
composed with the reversal of orientations) has an LP relaxation (9) that is
invariant too, and so has every master over an invariant region
(:mod:`tumcheck.colgen.master`).  The master is then solved as its **orbit
LP** (Bödi, Herr and Joswig, *Math. Program.* 137, 2013, Sec. 2; the notation
of :mod:`tumcheck.symmetry`): one row per flag orbit ``R``, one column per
column orbit ``O`` (represented by one member ``j``), with coefficient
``(|O| / |R|) sum_(i in R) A[i, j]`` and cost ``|O| c_j``; its dual ``y_R``
spread as ``y_i = y_R / |R|`` is the master's symmetric dual, and its optimum
the master's.  So the master shrinks by about the group's order, and the
region grows by whole orbits.

Nothing of this is trusted by the proof: the final pricing prices every
quadrangle of the dictionary with the spread dual, and the answer is a vertex
found on the support of the spread point (:func:`vertex_on_support`),
checked exactly like any other.  The costs of every quadrangle that enters
the master are compared bit for bit with their images'
(:class:`SymmetryBroken` otherwise, and column generation starts again
without the group).

>>> from tumcheck.boundary import parse_boundary, rhs_d
>>> from tumcheck.colgen.costs import QuadrangleCosts
>>> from tumcheck.colgen.fans import EdgeFans
>>> from tumcheck.lattice import TriangleSpace
>>> space = TriangleSpace((4, 4, 2), 5)
>>> boundary = parse_boundary(space, "rect:4x4", "up")
>>> fans = EdgeFans(space)
>>> costs = QuadrangleCosts(fans)
>>> elements, rejected = instance_group(space, rhs_d(boundary), boundary.fixed_triangles, costs.triangle, {})
>>> orbits = MasterOrbits(fans, costs, elements)
>>> orbits.names, orbits.order
(['rotate 90', 'rotate 180', 'rotate 270'], 4)
>>> rep, size = orbits.triangle_orbits(boundary.fixed_triangles)
>>> len(np.unique(rep)), set(size.tolist())
(4, {4})
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tumcheck.colgen.costs import QuadrangleCosts
from tumcheck.colgen.fans import EdgeFans, PairBlock
from tumcheck.lattice import TriangleSpace
from tumcheck.lattice_maps import flag_map, group_closure, lattice_maps, triangle_map
from tumcheck.solve import Model, solve_arrays

__all__ = ["GroupElement", "instance_group", "image_pairs", "MasterOrbits", "SymmetryBroken", "vertex_on_support"]


class SymmetryBroken(Exception):
    """A map of the group fails on a quadrangle met while generating: its name and why."""

    def __init__(self, name: str, reason: str) -> None:
        super().__init__(f"{name}: {reason}")
        self.name, self.reason = name, reason


@dataclass
class GroupElement:
    """One map of the group: its name, its point map and whether it reverses orientations.

    Its triangle and flag permutations follow from those (:func:`tumcheck.lattice_maps.triangle_map`,
    :func:`~tumcheck.lattice_maps.flag_map`).  Column generation needs them only on the triangles and flags
    it meets (:meth:`triangle_image`, :meth:`flag_image`); the orbit LP on all of them (:attr:`triangle_map`,
    :attr:`flag_map`, each computed once).
    """

    name: str
    point_map: np.ndarray
    reverse: bool
    checked: bool  # a generator, checked explicitly (the others are its compositions)
    space: TriangleSpace = field(repr=False, compare=False, default=None)
    _triangles: np.ndarray | None = field(repr=False, compare=False, default=None)
    _flags: np.ndarray | None = field(repr=False, compare=False, default=None)

    def triangle_image(self, triangles: np.ndarray) -> np.ndarray:
        """The image of each of ``triangles`` (``-1`` where it is not in the dictionary)."""
        triangles = np.asarray(triangles, dtype=np.int64)
        if self._triangles is not None:
            return self._triangles[triangles]
        return triangle_map(self.space, self.point_map, self.reverse, triangles)

    def flag_image(self, flags: np.ndarray) -> np.ndarray:
        """The image of each of ``flags`` (their triangles' images must be in the dictionary)."""
        flags = np.asarray(flags, dtype=np.int64)
        if self._flags is not None:
            return self._flags[flags]
        return flag_map(self.space, self.point_map, None, flags, image_triangles=self.triangle_image(flags // 3))

    @property
    def triangle_map(self) -> np.ndarray:
        """The oriented triangle permutation of the whole space."""
        if self._triangles is None:
            self._triangles = triangle_map(self.space, self.point_map, self.reverse)
        return self._triangles

    @property
    def flag_map(self) -> np.ndarray:
        """The flag permutation of the whole space."""
        if self._flags is None:
            self._flags = flag_map(self.space, self.point_map, self.triangle_map)
        return self._flags


def instance_group(
    space: TriangleSpace,
    rhs: np.ndarray,
    fixed: np.ndarray,
    triangle_cost: np.ndarray,
    dropped: dict[str, str],
    whole: bool = True,
) -> tuple[list[GroupElement], dict[str, str]]:
    """The lattice maps that keep the instance's triangle data, closed under composition; and why the others fail.

    The boundary's flags and the fixed triangles are checked first, on their own (most maps fail there, and
    cheaply).  With ``whole`` every triangle's image and cost is checked too, and each kept map carries its
    whole triangle permutation (a composed map's by composition).  Without it (column generation) only the
    boundary is checked here: :class:`MasterOrbits` checks each triangle the master meets and raises
    :class:`SymmetryBroken` on the first that breaks a map, so a space of millions of triangles is never
    mapped whole for a region of a few thousand.
    """
    elements: list[GroupElement] = []
    rejected: dict[str, str] = {}
    accepted: list[tuple[np.ndarray, bool]] = []
    fixed_sorted = np.sort(fixed)
    boundary_flags = np.flatnonzero(rhs)
    # (point map, reversal, element) of every kept map, for compositions.
    known: list[tuple[np.ndarray, bool, GroupElement]] = []
    for name, point_map in lattice_maps(space).items():
        reverse = name.startswith("mirror")
        composed = any(reverse == r and np.array_equal(point_map, p) for p, r in accepted)
        element = GroupElement(name, point_map, reverse, not composed, space)
        if composed:
            if whole:
                factors = next(
                    (
                        (a, b)
                        for a in [(np.arange(len(space.points)), False, None), *known]
                        for b in [(np.arange(len(space.points)), False, None), *known]
                        if (a[1] != b[1]) == reverse and np.array_equal(a[0][b[0]], point_map)
                    ),
                    None,
                )
                if factors is not None:
                    identity = np.arange(space.n_oriented)
                    tri_a = identity if factors[0][2] is None else factors[0][2].triangle_map
                    tri_b = identity if factors[1][2] is None else factors[1][2].triangle_map
                    element._triangles = tri_a[tri_b]
        else:
            if name in dropped:
                rejected[name] = dropped[name]
                continue
            # The boundary's triangles alone first: most maps fail there.
            near = np.unique(np.concatenate([boundary_flags // 3, fixed]))
            near_image = triangle_map(space, point_map, reverse, near)
            if (near_image < 0).any():
                rejected[name] = "a triangle's image is not in the dictionary"
                continue
            image = flag_map(
                space,
                point_map,
                None,
                boundary_flags,
                image_triangles=near_image[np.searchsorted(near, boundary_flags // 3)],
            )
            if not np.array_equal(rhs[image], rhs[boundary_flags]):
                rejected[name] = "the right-hand side is not invariant"
                continue
            if not np.array_equal(np.sort(near_image[np.searchsorted(near, fixed)]), fixed_sorted):
                rejected[name] = "the fixed triangles are not invariant"
                continue
            if whole:
                triangle_perm = element.triangle_map
                if (triangle_perm < 0).any():
                    rejected[name] = "a triangle's image is not in the dictionary"
                    continue
                if not np.array_equal(triangle_cost[triangle_perm], triangle_cost):
                    rejected[name] = "a triangle's cost is not invariant"
                    continue
            # A permutation that keeps r on its support keeps it everywhere.
            accepted = group_closure(accepted + [(point_map, reverse)])
        known.append((point_map, reverse, element))
        elements.append(element)
    return elements, rejected


def image_pairs(fans: EdgeFans, block: PairBlock, flag_perm: np.ndarray | GroupElement) -> tuple[PairBlock, bool]:
    """The quadrangles of ``block`` under a flag permutation (an array, or a :class:`GroupElement`'s images
    of just the block's flags), and whether every image is a quadrangle."""
    if isinstance(flag_perm, GroupElement):
        a, b = flag_perm.flag_image(block.plus_flag), flag_perm.flag_image(block.minus_flag)
    else:
        a, b = flag_perm[block.plus_flag], flag_perm[block.minus_flag]
    pos_a, plus_a = fans.flag_positions(a)
    pos_b, plus_b = fans.flag_positions(b)
    plus_pos = np.where(plus_a, pos_a, pos_b)
    minus_pos = np.where(plus_a, pos_b, pos_a)
    edge = fans.position_edge[plus_pos]
    valid = bool(np.all(plus_a != plus_b) and np.array_equal(fans.position_edge[minus_pos], edge))
    plus, minus = fans.plus_triangle[plus_pos], fans.minus_triangle[minus_pos]
    start, k = fans.start[edge], fans.k[edge]
    ids = fans.quad_start[edge] + (plus_pos - start) * k + (minus_pos - start)
    # Built here, not by the fans: they would drop flat folds, and the image of a kept pair is kept anyway.
    image = PairBlock(
        edge, plus, minus, 3 * plus + fans.side[plus_pos], 3 * minus + fans.side[minus_pos], ids, block.source
    )
    return image, valid


def _orbit_of(images: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per column of ``images`` (one row per group element, the identity first): the least image and how many
    distinct images there are (the orbit's size)."""
    ordered = np.sort(images, axis=0)
    return ordered[0], 1 + (np.diff(ordered, axis=0) != 0).sum(axis=0)


class MasterOrbits:
    """The group of an instance acting on triangles, flags and quadrangles (module docstring).

    ``elements`` are the group's maps other than the identity (:func:`instance_group`).
    """

    def __init__(self, fans: EdgeFans, costs: QuadrangleCosts, elements: list[GroupElement]) -> None:
        self.fans, self.costs, self.elements = fans, costs, elements
        self.order = len(elements) + 1
        self.names = [e.name for e in elements]

    def images(self, triangles: np.ndarray) -> np.ndarray:
        """The images of ``triangles`` under the identity and every element, one row each.

        Raises :class:`SymmetryBroken` when an image is not in the dictionary or its cost differs, bit for bit.
        """
        triangles = np.asarray(triangles, dtype=np.int64)
        rows = [triangles]
        cost = self.costs.triangle
        for element in self.elements:
            image = element.triangle_image(triangles)
            if (image < 0).any():
                raise SymmetryBroken(element.name, "a triangle's image is not in the dictionary")
            if not np.array_equal(cost[image], cost[triangles]):
                raise SymmetryBroken(element.name, "a triangle's cost is not invariant")
            rows.append(image)
        return np.stack(rows)

    def close(self, triangles: np.ndarray) -> np.ndarray:
        """Every image of ``triangles``, sorted."""
        return np.unique(self.images(triangles))

    def triangle_orbits(self, triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each triangle's orbit representative (the least id) and the orbit's size."""
        return _orbit_of(self.images(triangles))

    def flag_orbits(self, flags: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each flag's orbit representative (the least id: a flag of the triangle representative) and size."""
        flags = np.asarray(flags, dtype=np.int64)
        return _orbit_of(np.stack([flags] + [e.flag_image(flags) for e in self.elements]))

    def is_representative(self, triangles: np.ndarray) -> np.ndarray:
        return self.triangle_orbits(triangles)[0] == triangles

    def quadrangle_orbits(self, block: PairBlock, cost: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each quadrangle's orbit key (the least canonical id among its images) and the orbit's size.

        Raises :class:`SymmetryBroken` when an image is not a quadrangle or its cost differs, bit for bit.
        """
        key = block.ids.copy()
        stabilizer = np.ones(block.size, dtype=np.int64)
        for element in self.elements:
            image, valid = image_pairs(self.fans, block, element)
            if not valid:
                raise SymmetryBroken(element.name, "a quadrangle's image is not a quadrangle")
            if not np.array_equal(self.costs.pair_costs(image), cost):
                raise SymmetryBroken(element.name, "a quadrangle's cost is not invariant")
            np.minimum(key, image.ids, out=key)
            stabilizer += image.ids == block.ids
        return key, self.order // stabilizer

    def spread_quadrangles(self, ids: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Every member of the orbits of quadrangles ``ids``, sorted, each with its representative's value."""
        ids = np.asarray(ids, dtype=np.int64)
        q = self.fans.quadrangles(ids)
        block = PairBlock(
            q.edge, q.plus, q.minus, 3 * q.plus + q.plus_side, 3 * q.minus + q.minus_side, ids, np.arange(len(ids))
        )
        members = [ids] + [image_pairs(self.fans, block, e)[0].ids for e in self.elements]
        all_ids, first = np.unique(np.concatenate(members), return_index=True)
        return all_ids, np.tile(np.asarray(values, dtype=np.float64), self.order)[first]

    def spread_triangles(self, triangles: np.ndarray, values: np.ndarray, n: int) -> np.ndarray:
        """A vector over all ``n`` oriented triangles: each orbit member of ``triangles`` gets its value."""
        x = np.zeros(n)
        for element in [None, *self.elements]:
            x[triangles if element is None else element.triangle_image(triangles)] = values
        return x


def _solve_on(model: Model, columns: np.ndarray, integral: bool, time_limit: float | None):
    """HiGHS on ``model`` with every column outside ``columns`` at 0: (status message, values on ``columns``).

    The LP by the dual simplex (:func:`tumcheck.solve.solve_arrays`), then, with ``integral``, branch and cut
    from it.
    """
    A = model.matrix.matrix.tocsc()[:, columns]
    rows = np.flatnonzero(np.diff(A.tocsr().indptr))
    A = A.tocsr()[rows].tocsc()
    rhs = model.rhs[rows].astype(np.float64)
    status, message, _, x, _, _, highs = solve_arrays(
        A,
        rhs,
        model.cost[columns],
        model.lower[columns],
        model.upper[columns],
        time_limit=time_limit,
        verbose=False,
        label="",
        progress=False,
    )
    if not integral:
        return message, x if status == "optimal" else None
    n = len(columns)
    highs.changeColsIntegrality(n, np.arange(n, dtype=np.int32), np.ones(n, np.uint8))
    highs.setOptionValue("mip_rel_gap", 0.0)
    highs.run()
    found = int(highs.getInfo().primal_solution_status) == 2
    return highs.modelStatusToString(highs.getModelStatus()), np.asarray(
        highs.getSolution().col_value
    ) if found else None


def vertex_on_support(
    model: Model, x: np.ndarray, tol: float, dual: np.ndarray | None = None, face_tolerance: float = 1e-7
) -> tuple[np.ndarray | None, str]:
    """A vertex of ``model`` no costlier than the feasible point ``x``: the LP on the columns where ``x > tol``.

    Setting the other columns to their lower bound 0 is a face of the polytope, so a vertex of that LP is a
    vertex of ``model``'s; ``x`` lies in it, so its optimum costs at most ``c.x``.  When that vertex is
    fractional and ``dual`` is given, a 0/1 point as cheap is looked for (HiGHS's branch and cut, 30 s at
    most) on the columns of reduced cost at most ``face_tolerance``: a symmetric optimum averages optimal
    vertices, and every 0/1 point of the polytope is a vertex.  Returns the vertex over all columns (``None``
    if HiGHS finds none) and what was done.
    """
    support = np.flatnonzero(x > tol)
    message, values = _solve_on(model, support, False, None)
    if values is None:
        return None, message
    vertex = np.zeros(model.n_cols)
    vertex[support] = values
    if dual is not None and np.abs(values - np.round(values)).max(initial=0.0) > tol:
        objective = float(model.cost @ vertex)
        reduced = model.cost - model.matrix.matrix.T @ dual
        face = np.flatnonzero((reduced <= face_tolerance) | (x > tol))
        _, point = _solve_on(model, face, True, 30.0)
        if point is not None:
            point = np.round(point)
            if float(model.cost[face] @ point) <= objective + tol * max(1.0, abs(objective)):
                vertex = np.zeros(model.n_cols)
                vertex[face] = point
                return vertex, f"{message}; a 0/1 point on the optimal face as cheap as the vertex"
        message += "; no 0/1 point on the optimal face as cheap"
    return vertex, message
