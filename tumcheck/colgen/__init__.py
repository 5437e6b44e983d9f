"""The LP relaxation (9) by row and column generation over a dictionary that is never listed.

The paper (Section 4.4) asks for a solver that uses the structure of D: every
triangle column has three ``+1``, every quadrangle column two ``-1``, both in
flags ``(T, e)`` on one edge.  On an edge ``e`` with ``k_e`` triangles the
quadrangles are the ``k_e x k_e`` pairs (plus orientation, minus orientation),
so they, their weights and their reduced costs can be generated on the fly,
edge block by edge block, from the :class:`~tumcheck.lattice.TriangleSpace`
alone (:class:`EdgeFans`, :class:`QuadrangleCosts`): memory grows with the
triangles, not with the ``sum_e k_e**2`` quadrangles.

The subpackage, one module per part:

* :mod:`~tumcheck.colgen.fans` -- the quadrangles edge by edge (:class:`EdgeFans`, :func:`full_d_bytes`);
* :mod:`~tumcheck.colgen.costs` -- their weights on the fly (:class:`QuadrangleCosts`);
* :mod:`~tumcheck.colgen.pricing` -- reduced costs over the whole dictionary (:func:`price_dictionary`);
* :mod:`~tumcheck.colgen.master` -- the relaxed master in HiGHS;
* :mod:`~tumcheck.colgen.region` -- how the region grows at a leak;
* :mod:`~tumcheck.colgen.orbits` -- the instance's lattice symmetries, on whose orbits the master is solved;
* :mod:`~tumcheck.colgen.certificates` -- the restricted model the answer lives on;
* :mod:`~tumcheck.colgen.lp` -- the loop and its stopping proof (:func:`solve_colgen`);
* :mod:`~tumcheck.colgen.cuts` -- {0, 1/2}-cuts (:class:`ParityCut`, :func:`zero_half_cuts`);
* :mod:`~tumcheck.colgen.ilp` -- the ILP pipeline (:func:`solve_ilp_colgen`).

The package depends on :mod:`tumcheck.solve` (models, the HiGHS loader, the
exact integrality check) and nothing in :mod:`tumcheck.solve` depends on it;
:mod:`tumcheck.methods` chooses between the two.

Master problem
--------------
A *region* ``R`` of oriented triangles (at first the conormal triangles ``J``)
carries the rows of its flags; every flag ``b`` outside ``R`` gets a fixed
dual ``y_hat_b``, the **extension** (below).  The master
(:mod:`~tumcheck.colgen.master`) holds the columns among the region's
triangles and one **frontier column** per flag ``f`` of ``R``, cost ``m_f`` =
the least ``w_q + y_hat_b`` over the quadrangles ``q`` joining ``f`` to a flag
``b`` of a triangle outside ``R``, standing for all those quadrangles at once
with the outside rows dropped.  Its dual satisfies ``y_f >= -m_f``, so every
quadrangle leaving ``R`` has reduced cost ``w_q + y_f + y_hat_b >= m_f + y_f
>= 0``.  A frontier column with ``x > 0`` (a leak) says where the surface
leaves ``R``; the region grows there (:mod:`~tumcheck.colgen.region`) and
HiGHS re-solves from the previous basis.

The extension must be feasible for the columns that lie wholly outside:
``y_hat_1 + y_hat_2 + y_hat_3 <= c_T`` for an outside triangle and
``w_q + y_hat_a + y_hat_b >= 0`` for an outside quadrangle.  Then the master
is a **relaxation** of eq. (9): for a feasible ``x`` of (9), multiply each
outside row (right-hand side 0) by ``y_hat`` and sum, which gives
``sum_leaving y_hat_b x_q = sum_T (y_hat_1 + y_hat_2 + y_hat_3) x_T -
sum_outside (y_hat_a + y_hat_b) x_q <= sum_T c_T x_T + sum_outside w_q x_q``;
so putting on the frontier column of ``f`` the flow of ``x`` from ``f`` to
the outside costs no more than ``x`` itself.  ``extension="area"`` (the
default) takes ``y_hat = c_T / 3`` on each flag of ``T``: the outside
triangles then price at exactly 0, the outside quadrangles at ``w_q + (c_a
+ c_b) / 3 >= 0``, and a leak costs at least a third of the area weight of
the triangle it enters, where ``y_hat = 0`` (``extension="zero"``) let it
enter a flat sheet for free.

Stopping proof
--------------
When no frontier column is used, a **final pricing round** streams over every edge of the
dictionary with ``y`` = the master's duals on ``R`` and the extension elsewhere and
computes the reduced cost ``d_q = w_q + y_a + y_b`` of every quadrangle
(HiGHS's convention ``d = c - A^T y``; D has ``-1`` in both rows of a
quadrangle) and ``d_T = c_T - y_{3T} - y_{3T+1} - y_{3T+2}`` of every triangle.
If the minimum is ``>= -pricing_tolerance`` then the master point, padded with
zeros, is feasible for (9) (no frontier column in use, every row outside ``R``
reads ``0 = 0``), ``y`` is dual feasible for all of (9) within the tolerance and
complementary to it (every column outside has ``x = 0``), so the point is
optimal for (9).  The round also returns
the Lagrangian bound ``L(y) = y.r' + sum_j min(d_j l_j, d_j u_j)`` over all
columns, a lower bound on (9) for any ``y``.  An edge needs no enumeration
when its bound ``d_q >= (least weight) + (min y_plus + min y_minus)`` is
``>= 0`` (the Willmore and area weights are ``>= 0``; with ``y_hat >= 0``
outside ``R`` this holds for most edges) and not below the least reduced cost found
elsewhere: its quadrangles can change neither the minimum nor the bound.  The
default ``final_pricing="exact"`` skips exactly those and reports the same
minimum, column and bound as ``"full"``, which enumerates every quadrangle;
``"bound"`` also skips edges that might hold the minimum and reports a lower
bound of it (:func:`price_dictionary`).

Growth and limits
-----------------
The frontier cost ignores what lies behind the outside triangle beyond its
extension.  With the Willmore energy alone every triangle costs 0, so the
extension is 0 and a flat continuation costs nothing: a surface can leak into
a flat sheet for free.  Growing along flat continuations at each leak
(``flat_depth`` > 0) therefore follows the flat sheets leaving the surface to
the walls of the box: on the 4 x 4 square with conormal ``up`` at
``max_edge_sq`` 9 the region is 20,068 triangles in ``(6, 6, 2)`` and 28,381
in ``(8, 8, 2)`` with ``flat_depth=6, partners_per_leak=2``.  The default,
``flat_depth=0, partners_per_leak=4`` (the four cheapest partners of each
leak and nothing more), keeps it at 5,571 and 5,754: the region reaches two
or three lattice steps beyond the square and then stops growing with the box.
It takes more rounds (61 and 64 against 15), each a warm-started dual simplex
of a master a few times smaller; no setting measured is fastest everywhere,
and this one is within 1.33x of the fastest on each benchmark instance
(``bench/bench_colgen.py --growth-sweep``).  What any rule could still gain
is bounded by an oracle that hands the master its final region before the
first solve (``bench/probe_region_oracle.py``): one or two rounds then, and
2.2-2.9x less time on the box and scaled ladders and ``circle:3`` at
``max_edge_sq`` 9, most of it in the warm re-solves of the growth.  With an
area term the extension prices those leaks: on the beyond-memory space ``(4, 4, 16)`` at
``max_edge_sq`` 36 (1.6e9 quadrangles, square ``inward``,
``willmore+area``) the region is about 2,500 triangles after 2 rounds, against
about 190,000 after 41 rounds with ``extension="zero"``.

Duals outside the region
------------------------
For the Willmore energy alone no fixed extension helps: an outside triangle
needs ``y_hat_1 + y_hat_2 + y_hat_3 <= 0``, so a positive dual on the flag a
leak enters must be paid by negative ones, which its flat partners must
answer with positive ones (``y_hat_a + y_hat_b >= 0`` when ``w_q = 0``): the
demand is carried across the sheet rather than absorbed, and a *gauge*
``y_hat = +-(psi(head) - psi(tail))`` from a potential ``psi`` on the
lattice points lies in the kernel of D's transpose (it changes no reduced
cost, and put into the frontier costs it gives an equivalent master).
``bench/probe_extended_duals.py`` measures three extensions of a restricted
master's duals (no frontier columns) on the headline instance: ``0``,
greedy demand propagation, and one potential per oriented lattice plane
(difference constraints, Bellman-Ford).  None proves the optimum on regions
of 54, 1,284 or 10,397 triangles around the optimum's support (least
reduced cost -1.5 / -0.79 / -0.18 for the best of the three).  Yet a proof
with ``y_hat = 0`` on a much smaller region exists:
``bench/probe_compact_duals.py`` solves for the optimal dual of the full
model with the least distance-weighted L1 norm, and it is nonzero on 1,031
of the 34,872 triangles of that instance (2,375 of 88,952 in ``(6, 6, 2)``),
against the 2,116 (5,571) the region grows to by default (4,060 and 20,068
with flat continuation).  So for this energy the
limit is the relaxation's free leaks, which guide the growth, not the zero
extension of the proof.

The answer is the master point on a *restricted* model (all triangle columns,
the generated quadrangle columns): it is a vertex of that model, the face of
the full polytope where the other columns are 0, hence a vertex of the full
polytope; :func:`tumcheck.solve.check_integrality` proves it exactly, as on
the HiGHS path.

Symmetric instances
-------------------
When the boundary, the fixed triangles and the costs are invariant under
lattice maps of the box (the rotations of a centred square or circle; the
reflections fail on the conormal triangles, which lean along the curve), the
region is kept invariant and the master is solved as its orbit LP
(:mod:`~tumcheck.colgen.orbits`, ``symmetry=True``, the default): about a
quarter of the rows and columns under the four rotations.  The final pricing
uses the master's dual spread over each orbit, which is a dual of the whole
master, so the proof above is unchanged.  The symmetric optimum averages
optimal vertices; the answer is a vertex of the LP on its support (a 0/1 point
of the optimal face as cheap when that vertex is fractional), proven as
above.  On ``(8, 8, 2)`` with the square ``rect:8x8`` the master is 59,866
columns against 243,286, and column generation takes 1.06 s against 4.4 s
(README, performance table).  An instance without symmetry runs the plain
master; detecting that costs about 10 ms.

Example
-------
>>> from tumcheck.boundary import rectangle
>>> from tumcheck.lattice import TriangleSpace
>>> space = TriangleSpace((2, 2, 1), max_edge_sq=2)
>>> result = solve_colgen(space, rectangle(space, 2, 2, conormal="up"))
>>> result.status, round(result.objective, 9), result.integrality.integral
('optimal', 18.0, True)
>>> result.details["final_pricing"]["min_reduced_cost"] >= -1e-9
True
"""

from tumcheck.colgen.certificates import restricted_model
from tumcheck.colgen.costs import QuadrangleCosts
from tumcheck.colgen.cuts import ParityCut, parity_cut, zero_half_cuts
from tumcheck.colgen.fans import EdgeFans, FanBlock, PairBlock, full_d_bytes
from tumcheck.colgen.ilp import solve_ilp_colgen
from tumcheck.colgen.lp import ColumnGenerationResult, solve_colgen
from tumcheck.colgen.pricing import PricingRound, price_dictionary
from tumcheck.colgen.region import DEFAULT_FLAT_DEPTH, DEFAULT_PARTNERS_PER_LEAK, MAX_PARTNERS_PER_LEAK

__all__ = [
    "ColumnGenerationResult",
    "EdgeFans",
    "FanBlock",
    "PairBlock",
    "QuadrangleCosts",
    "PricingRound",
    "price_dictionary",
    "full_d_bytes",
    "restricted_model",
    "solve_colgen",
    "DEFAULT_FLAT_DEPTH",
    "DEFAULT_PARTNERS_PER_LEAK",
    "MAX_PARTNERS_PER_LEAK",
    "ParityCut",
    "parity_cut",
    "zero_half_cuts",
    "solve_ilp_colgen",
]
