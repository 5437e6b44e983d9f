"""The optimal face of an LP relaxation: exact duals, the face's free columns, and its vertices.

For ``min c.x  s.t.  A x = r,  l <= x <= u`` (:class:`tumcheck.solve.Model`)
and any dual vector ``y``, with reduced costs ``d = c - A^T y``, every
feasible ``x`` satisfies

    c.x = L(y) + sum_j d_j (x_j - b_j),   L(y) = y.r + sum_j min(d_j l_j, d_j u_j),

where ``b_j`` is ``l_j`` if ``d_j > 0`` and ``u_j`` if ``d_j < 0``; every term
of the sum is ``>= 0``.  So ``L(y)`` is a lower bound (weak duality), and when
a feasible ``x*`` reaches it, ``y`` is optimal and the **optimal face** is
exactly

    F = {x in P : x_j = b_j for every j with d_j != 0}.

:func:`explore_face` takes an optimal simplex basis (``solve_lp(...,
keep_basis=True)``), computes ``y`` exactly from it (``B^T y = c_B`` in
rationals, with the costs taken as the exact rationals of their float64
values, or as given; :func:`tumcheck.rational.refined_solve` does it for
large bases), proves ``c.x* = L(y)`` in rationals (when floating point broke
a tie the wrong way, :func:`tumcheck.exact_simplex.exact_primal_simplex`
first finishes the simplex method in rationals), fixes the columns
with ``d_j != 0`` at ``b_j`` and finds the vertices of ``F``:

* **complete enumeration** when ``F`` is small: the equations on the free
  columns are solved exactly for a basis of them (RREF over QQ), which
  leaves ``F`` as a polytope in ``k`` free coordinates with ``2 n_free``
  inequalities; every ``k``-subset of them is tried (:func:`face_vertices_exact`),
  so every vertex is found;
* otherwise **directions**: minimize ``w.x`` over ``F`` for ``w = +-e_j`` for
  each free column and for seeded random ``w``, each LP warm-started by
  HiGHS from the current basis with the model kept loaded and only the costs
  changed.  The vertices found are a sample.

Every vertex found is checked exactly: ``A x = r`` and the bounds in
rationals, the vertex property by the exact rank of its fractional columns
(:func:`tumcheck.solve.check_integrality`), and ``c.x = L(y)``.

>>> from tumcheck.lattice import TriangleSpace
>>> from tumcheck.boundary import rectangle
>>> from tumcheck.solve import build_model, solve_lp
>>> space = TriangleSpace((2, 2, 1), 2)
>>> model = build_model(space, rectangle(space, 2, 2, conormal="inward"))
>>> face = explore_face(solve_lp(model, keep_basis=True))
>>> face.success, face.objective, face.method, len(face.vertices), len(face.fractional_vertices)
(True, Fraction(0, 1), 'complete', 1, 0)
>>> cup = build_model(space, rectangle(space, 2, 2, conormal="up"))  # many tied cups of energy 18
>>> face = explore_face(solve_lp(cup, keep_basis=True))
>>> face.method, len(face.vertices), len(face.fractional_vertices), face.dimension_bound, len(face.free)
('sampled', 15, 0, 8, 80)
"""

from tumcheck.faces.exact import (
    DEFAULT_ENUMERATION_LIMIT,
    PlainMatrix,
    exact_cost,
    exact_vertex_check,
    face_vertices_exact,
    lagrangian_bound,
    reduced_costs,
    restrict_to_face,
)
from tumcheck.faces.explore import explore_face
from tumcheck.faces.results import FaceResult, FaceVertex

__all__ = [
    "FaceResult",
    "FaceVertex",
    "explore_face",
    "exact_cost",
    "reduced_costs",
    "lagrangian_bound",
    "exact_vertex_check",
    "face_vertices_exact",
    "DEFAULT_ENUMERATION_LIMIT",
    "restrict_to_face",
    "PlainMatrix",
]
