"""The integer program (8), its LP relaxation (9)/(10) and the minimal-surface LP, solved with HiGHS.

Models (all of the form ``min c.x  s.t.  A x = rhs,  lower <= x <= upper``):

* **eq. (8)/(9)** -- ``formulation="D"``: ``A`` is the flag incidence matrix
  D of Section 4.1 (:func:`tumcheck.matrices.constraint_matrix_d`), ``rhs`` is
  r' (:func:`tumcheck.boundary.rhs_d`), the conormal triangles J are fixed to 1
  by their bounds (eq. 10 with the augmented rows written as bounds), and
  ``c`` is the energy of :func:`tumcheck.energy.objective`.  With integrality
  this is the ILP (8), without it the relaxation (9).
* **Section 2.2** -- ``formulation="B"``: ``A`` is the edge incidence matrix
  B (:func:`tumcheck.matrices.constraint_matrix_b`), ``rhs`` is r of eq. (1)
  (:func:`tumcheck.boundary.rhs_b`), J fixed as in eq. (2) (``fix_conormal``),
  ``c`` the triangle areas: the minimal-surface LP of Sullivan and Grady.

The relaxation is solved by HiGHS's dual simplex (or interior point with
crossover), so the answer is a basic solution, i.e. a vertex of
``P = {A x = rhs, lower <= x <= upper}``; the ILP by HiGHS's branch and cut.
Every answer is then checked in exact arithmetic (:func:`check_integrality`):

* entries within ``tol`` of a bound are rounded to it, the others form the
  fractional support ``F``;
* the columns ``A[:, F]`` must be linearly independent -- decided exactly
  (rational elimination on the rows they touch), which is what makes the point
  a vertex of ``P``;
* the entries on ``F`` are recomputed exactly, as rationals, from
  ``A[:, F] x_F = rhs - A x_rounded``, and the whole exact point is checked to
  satisfy ``A x = rhs`` and the bounds.

"integral" is reported only when ``F`` is empty after that check, i.e. when
the rounded point satisfies ``A x = rhs`` exactly, in integers.

The subpackage, one module per part (each imports only those above it):

* :mod:`~tumcheck.solve.memory` -- memory estimates and the refusal above a limit (:func:`estimate_memory`);
* :mod:`~tumcheck.solve.model` -- the model and its build (:class:`Model`, :func:`build_model`);
* :mod:`~tumcheck.solve.exact` -- exact solves, the integrality check and exact duals (:func:`check_integrality`);
* :mod:`~tumcheck.solve.result` -- what a solve returns (:class:`SolveResult`, :class:`GapReport`);
* :mod:`~tumcheck.solve.highs` -- the HiGHS instance, its run and its answer read back (:func:`new_highs`);
* :mod:`~tumcheck.solve.lp` -- the LP relaxation (:func:`solve_lp`);
* :mod:`~tumcheck.solve.ilp` -- the ILP, the integrality gap, build and solve (:func:`solve_ilp`, :func:`solve`).

Example: the unit square spanned by two triangles in the plane; the conormal
triangles J are the two halves themselves, so the LP is forced and flat.

>>> import numpy as np
>>> from tumcheck.lattice import TriangleSpace
>>> from tumcheck.matrices import constraint_matrix_d
>>> space = TriangleSpace((1, 1, 0), max_edge_sq=2)
>>> D = constraint_matrix_d(space)
>>> p = [space.point_id(c) for c in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]]
>>> J = [space.oriented_id((p[0], p[1], p[2])), space.oriented_id((p[0], p[2], p[3]))]
>>> rhs = np.zeros(D.shape[0], dtype=np.int64)
>>> for T, (u, v) in [(J[0], (p[0], p[1])), (J[0], (p[1], p[2])), (J[1], (p[2], p[3])), (J[1], (p[3], p[0]))]:
...     rhs[3 * T + list(space.triangle_edges[T // 2]).index(space.edge_id(u, v))] = 1
>>> cost = np.ones(D.shape[1])
>>> model = model_from_matrix(D, rhs, cost, fixed=J)
>>> result = solve_lp(model)
>>> result.status, result.objective, result.integrality.integral, result.integrality.vertex_proved
('optimal', 3.0, True, True)
>>> [space.describe_oriented(t) for t in result.triangles]
['T3[(0,0,0)->(1,1,0)->(0,1,0)]', 'T4[(0,0,0)->(1,0,0)->(1,1,0)]']
"""

# Names outside __all__ that other modules import from here are re-exported in the explicit ``as`` form.
from tumcheck.solve.exact import DEFAULT_TOLERANCE as DEFAULT_TOLERANCE
from tumcheck.solve.exact import ExactSolution, IntegralityReport, check_integrality, exact_duals, exact_solve
from tumcheck.solve.highs import load_model as load_model
from tumcheck.solve.highs import new_highs as new_highs
from tumcheck.solve.highs import resolve_with_columns as resolve_with_columns
from tumcheck.solve.highs import run_interruptibly as run_interruptibly
from tumcheck.solve.highs import set_basis, show_solver_log
from tumcheck.solve.highs import solve_arrays as solve_arrays
from tumcheck.solve.ilp import integrality_gap, solve, solve_ilp
from tumcheck.solve.lp import solve_lp
from tumcheck.solve.memory import (
    MemoryEstimate,
    available_memory_gb,
    check_memory,
    estimate_check_memory,
    estimate_memory,
)
from tumcheck.solve.model import BASIS_BASIC as BASIS_BASIC
from tumcheck.solve.model import BASIS_LOWER as BASIS_LOWER
from tumcheck.solve.model import BASIS_NONBASIC as BASIS_NONBASIC
from tumcheck.solve.model import BASIS_UPPER as BASIS_UPPER
from tumcheck.solve.model import BASIS_ZERO as BASIS_ZERO
from tumcheck.solve.model import Model, build_model, model_from_matrix
from tumcheck.solve.result import GapReport, SolveResult
from tumcheck.solve.result import Status as Status

__all__ = [
    "Model",
    "SolveResult",
    "IntegralityReport",
    "GapReport",
    "MemoryEstimate",
    "ExactSolution",
    "build_model",
    "model_from_matrix",
    "solve_lp",
    "solve_ilp",
    "solve",
    "integrality_gap",
    "check_integrality",
    "exact_solve",
    "exact_duals",
    "set_basis",
    "estimate_check_memory",
    "estimate_memory",
    "check_memory",
    "available_memory_gb",
    "show_solver_log",
]
