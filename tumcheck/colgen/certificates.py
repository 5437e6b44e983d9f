"""Certificates: the restricted model a column generation answer lives on.

The answer of :func:`tumcheck.colgen.solve_colgen` is the master point on a
*restricted* model of (9): all triangle columns and the generated quadrangle
columns, with every row of D.  It is a vertex of that model, the face of the
full polytope where the other columns are 0, hence a vertex of the full
polytope; :func:`tumcheck.solve.check_integrality` proves it exactly, as on
the HiGHS path, and the final pricing round (:mod:`tumcheck.colgen.pricing`)
proves that no other column can improve it.

>>> from tumcheck.boundary import rectangle
>>> from tumcheck.colgen.costs import QuadrangleCosts
>>> from tumcheck.colgen.fans import EdgeFans
>>> from tumcheck.lattice import TriangleSpace
>>> space = TriangleSpace((1, 1, 1), max_edge_sq=2)
>>> fans = EdgeFans(space)
>>> model = restricted_model(fans, QuadrangleCosts(fans), rectangle(space, 1, 1, conormal="up"), np.arange(5), "r")
>>> model.n_cols == space.n_oriented + 5, model.n_rows == 3 * space.n_oriented
(True, True)
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
import scipy.sparse as sp

from tumcheck.colgen.costs import QuadrangleCosts
from tumcheck.colgen.fans import DEFAULT_BLOCK_PAIRS, EdgeFans, PairBlock
from tumcheck.errors import InputError
from tumcheck.matrices import LabelledMatrix
from tumcheck.solve import Model, model_from_matrix

__all__ = ["restricted_model", "exact_outside_pricing", "OutsidePricing"]


def restricted_model(fans: EdgeFans, costs: QuadrangleCosts, boundary, ids: np.ndarray, name: str) -> Model:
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


@dataclass
class OutsidePricing:
    """Exact reduced costs of every quadrangle outside a restricted model, for an exact dual ``y``.

    ``quadrangles``: those priced (the dictionary's minus the model's);
    ``negative`` / ``zero``: how many have exact reduced cost ``< 0`` / ``= 0``
    (``negative_ids``: the canonical ids of the negative ones);
    ``least``: the least exact reduced cost among them (``None`` if there is
    none), at canonical quadrangle id ``argmin``; ``negative_sum``: the exact
    sum of the negative ones (what they lower the Lagrangian bound by); ``exact_edges``: edges whose
    quadrangles were priced in rationals (those touching a flag with
    ``y != 0``); on every other edge ``d_q = c_q`` exactly.
    """

    quadrangles: int
    negative: int
    zero: int
    least: Fraction | None
    argmin: int
    exact_edges: int
    seconds: float
    negative_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    negative_sum: Fraction = Fraction(0)

    @property
    def proves_optimal(self) -> bool:
        """No column outside has a negative reduced cost: ``L(y)`` over the whole dictionary equals the model's."""
        return self.negative == 0

    def summary(self) -> str:
        least = "none" if self.least is None else f"{float(self.least):.6g}"
        verdict = (
            "the restricted optimum is optimal for the whole dictionary, exactly"
            if self.proves_optimal
            else "NOT proved optimal for the whole dictionary"
        )
        whole = (
            "no other zero: the restricted face is the whole optimal face"
            if self.zero == 0
            else f"{self.zero} zero outside: the restricted face is the face x_q = 0 of the optimal face at those"
        )
        return (
            f"exact pricing of the {self.quadrangles} quadrangles outside the restricted model "
            f"({self.exact_edges} edges in rationals, {self.seconds:.1f} s): {self.negative} negative, least "
            f"{least}; {verdict}; {whole}"
        )

    def as_dict(self) -> dict:
        return {
            "quadrangles": self.quadrangles,
            "negative": self.negative,
            "zero": self.zero,
            "least": None if self.least is None else str(self.least),
            "argmin": self.argmin,
            "exact_edges": self.exact_edges,
            "proves_optimal": self.proves_optimal,
            "seconds": self.seconds,
        }


def _exact_float_integers(values: np.ndarray) -> tuple[np.ndarray, int]:
    """Finite float64 ``values`` as Python integers ``N`` (object array) and ``e <= 0`` with ``values = N 2^e``."""
    mantissa, exponent = np.frexp(values)
    integer = np.ldexp(mantissa, 53).astype(np.int64)
    exponent = exponent.astype(np.int64) - 53
    exponent[integer == 0] = 0
    low = min(0, int(exponent.min(initial=0)))
    return np.left_shift(integer.astype(object), (exponent - low).astype(object)), low


def exact_outside_pricing(
    fans: EdgeFans,
    costs: QuadrangleCosts,
    y: Sequence[Fraction] | tuple[np.ndarray, int],
    inside: np.ndarray,
    *,
    block_pairs: int = DEFAULT_BLOCK_PAIRS,
    settled_edges: bool = True,
    edges: np.ndarray | None = None,
) -> OutsidePricing:
    """Price every quadrangle not in ``inside`` (canonical ids) exactly for the rational row duals ``y``.

    ``y`` is a sequence of rationals, or ``(k, K)`` for the dyadic dual ``k 2^-K`` (int64 ``k``).

    ``d_q = c_q + y_a + y_b`` (D has ``-1`` in the flag rows ``a``, ``b`` of
    quadrangle ``q``), with ``c_q`` the exact rational of its float64 cost.
    On an edge none of whose flags has ``y != 0``, ``d_q = c_q``, and the
    costs are checked against ``0`` directly.  Elsewhere ``d_q`` is computed
    with Python integers over the common denominator of ``y`` and the costs
    (vectorized over object arrays).  Together with an exact proof that the
    restricted model's point is optimal for ``y`` there
    (:func:`tumcheck.faces.explore_face`), ``negative == 0`` proves it optimal
    for the whole dictionary; ``zero`` counts the other columns of the full
    optimal face.  ``settled_edges=False`` skips the edges where ``d_q = c_q``
    (none of them can be negative when the costs are not): ``negative`` and
    ``least`` are then those of the other edges, ``zero`` and ``quadrangles``
    count only them (a quick round of a certification loop).  ``edges``
    prices only those edges (the caller has proved the others nonnegative);
    the counts are then those of the edges priced.

    >>> from tumcheck.boundary import parse_boundary
    >>> from tumcheck.lattice import TriangleSpace
    >>> space = TriangleSpace((1, 1, 1), max_edge_sq=2)
    >>> fans = EdgeFans(space)
    >>> y = [Fraction(0)] * (3 * space.n_oriented)
    >>> p = exact_outside_pricing(fans, QuadrangleCosts(fans), y, np.arange(10))
    >>> p.quadrangles, p.negative, p.exact_edges, p.zero == int((QuadrangleCosts(fans).pair_costs(
    ...     fans.quadrangles(np.arange(10, fans.n_quadrangles))) == 0).sum())
    (374, 0, 0, True)
    """
    start = time.perf_counter()
    space = fans.space
    if isinstance(y, tuple):  # a dyadic dual (k, K): y = k 2^-K with int64 k, no Fraction per row
        numerators = np.asarray(y[0], dtype=np.int64)
        common = 1 << int(y[1])
        dual_nonzero = numerators != 0
        numerators = numerators.astype(object)
    else:
        common = math.lcm(*{v.denominator for v in y if v})
        numerators = np.array([v.numerator * (common // v.denominator) for v in y], dtype=object)
        dual_nonzero = np.array([bool(v) for v in y], dtype=bool)
    if len(numerators) != 3 * space.n_oriented:
        raise InputError(f"y has {len(numerators)} entries for the {3 * space.n_oriented} rows of D")
    inside = np.unique(np.asarray(inside, dtype=np.int64))
    edge_of_position = np.repeat(np.arange(space.n_edges, dtype=np.int64), fans.k)
    flags = np.concatenate([3 * fans.plus_triangle + fans.side, 3 * fans.minus_triangle + fans.side])
    touched = np.zeros(space.n_edges, dtype=bool)
    touched[np.concatenate([edge_of_position, edge_of_position])[dual_nonzero[flags]]] = True
    if costs.lower_bound < 0:
        touched[:] = True  # negative costs: no edge is settled by its costs alone
    nonempty = fans.k > 0
    if edges is not None:
        chosen = np.zeros(space.n_edges, dtype=bool)
        chosen[np.asarray(edges, dtype=np.int64)] = True
        nonempty &= chosen
    priced = negative = zero = 0
    least: Fraction | None = None
    argmin = -1
    negative_ids: list[np.ndarray] = []
    negative_sum = Fraction(0)

    def outside(fan) -> tuple[np.ndarray, np.ndarray]:
        c = costs.fan_costs(fan)
        ids = fan.ids
        keep = np.isfinite(c)
        if inside.size:
            position = np.minimum(np.searchsorted(inside, ids), inside.size - 1)
            keep &= inside[position] != ids
        return c, keep

    settled = np.flatnonzero(nonempty & ~touched) if settled_edges else np.zeros(0, dtype=np.int64)
    for fan in fans.fan_blocks(settled, block_pairs):
        c, keep = outside(fan)
        values = c[keep]
        priced += values.size
        zero += int((values == 0).sum())
        if values.size:
            i = int(np.argmin(values))
            if least is None or Fraction(float(values[i])) < least:
                least, argmin = Fraction(float(values[i])), int(fan.ids[keep][i])
            negative += int((values < 0).sum())
            negative_ids.append(fan.ids[keep][values < 0])
            negative_sum += sum((Fraction(float(v)) for v in values[values < 0]), Fraction(0))
    for fan in fans.fan_blocks(np.flatnonzero(nonempty & touched), block_pairs):
        c, keep = outside(fan)
        if not keep.any():
            continue
        dual = numerators[fan.plus_flag][:, :, None] + numerators[fan.minus_flag][:, None, :]
        cost, low = _exact_float_integers(c[keep])
        # d_q * common * 2^-low = cost_int * common + (y_a + y_b) * common * 2^-low, all integers
        scaled = cost * common + dual[keep] * (1 << -low)
        priced += scaled.size
        negative += int((scaled < 0).sum())
        negative_ids.append(fan.ids[keep][scaled < 0])
        negative_sum += Fraction(int(np.sum(scaled[scaled < 0], initial=0)), common << -low)
        zero += int((scaled == 0).sum())
        i = int(np.argmin(scaled))
        value = Fraction(int(scaled[i]), common << -low)
        if least is None or value < least:
            least, argmin = value, int(fan.ids[keep][i])
    exact_edges = int((nonempty & touched).sum())
    found = np.concatenate(negative_ids) if negative_ids else np.zeros(0, dtype=np.int64)
    return OutsidePricing(
        priced,
        negative,
        zero,
        least,
        argmin,
        exact_edges,
        time.perf_counter() - start,
        np.sort(found.astype(np.int64)),
        negative_sum,
    )
