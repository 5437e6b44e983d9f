"""Complete searches for the smallest unbalanced holes of D and B, by closed walks of triangles.

Theorem 1 of the paper (Section 4.2) shows that D is not totally unimodular;
this module finds, in a real lattice triangle space, the *smallest* submatrices
that violate total unimodularity, exactly, and proves that none is smaller.
The proofs are in ``proofs/hole-lemma.md`` and ``proofs/theorem-1.md``; the
lemmas are quoted here briefly.

Holes are the only minimal violators
------------------------------------
A square 0/+-1 matrix is *minimally non-TU* if its determinant is not in
{-1, 0, 1} but every proper square submatrix's is.  Such a matrix has
determinant +-2 and is Eulerian (every row and column has an even number of
nonzeros; ``tumcheck.determinants``, Lemma; Camion 1965).  Every column of B
and of D has at most three nonzeros, so in a minimally non-TU submatrix every
column has exactly two; counting nonzeros, every row has exactly two as well,
and connectedness leaves a single cycle: a **hole** (``proofs/hole-lemma.md``).
So B, D and every sub-dictionary's D are TU exactly when they have no
unbalanced hole, and the smallest violating submatrix is the shortest
unbalanced hole.

Holes of D are twisted closed walks
-----------------------------------
Going around a hole of D, the triangle columns ``T_1, ..., T_t`` form a closed
walk: ``T_i`` is entered through the row (flag) of one side and left through
another, and a *connector* of ``L_i >= 1`` quadrangle columns on the shared
edge ``e_i`` leads to ``T_{i+1}``.  The quadrangles on an edge pair opposite
orientations, so ``L_i`` is odd iff ``T_i`` and ``T_{i+1}`` induce opposite
orientations on ``e_i``.  The hole has ``k = t + sum L_i`` columns and entry
sum ``2 (t - sum L_i)``, so it is unbalanced iff ``k`` is odd, iff an odd
number of steps join equally oriented triangles: the walk is *twisted* like a
Moebius band.  Twisted walks need ``t >= 4`` (``proofs/hole-lemma.md``,
Proposition 3); a walk of 4 is twisted only if it passes from a triangle to its
own reverse (a *bounce*), whose one-column connector is a flat fold.  Hence
every violator of D has size >= 9, and >= 11 with ``drop_flat_folds``
(``proofs/theorem-1.md``, Proposition 5).

Searching by walks (method ``"walks"``)
---------------------------------------
:func:`odd_hole_search` works on the *walk graph*: states are flags
``(T, a)`` (``T`` entered through side ``a``); a step leaves ``T`` by another
side ``b`` and enters any other triangle ``S`` on that edge, costing ``1 +
d(T_b, S_c)`` (one triangle column plus the shortest quadrangle path on the
edge).  Every hole is a closed walk of equal or larger cost, with the parity of
its size, so

* no odd closed walk (a strongly connected component of the parity double
  cover containing both copies of a state) proves TU;
* the cheapest odd closed walk is a lower bound on the size of any violator;
* an exact depth-first search over walks, deepening the size bound from the
  proven lower bound, pruned by exact distances in the double cover and
  realized with vertex-disjoint connectors, finds a smallest hole; every hole
  it returns has its determinant recomputed exactly.

:func:`b_hole_search` does the same for B, whose holes are twisted cycles of
distinct triangles (Moebius strips; the shortest are the 5-vertex ones).

Example
-------
>>> from tumcheck.lattice import TriangleSpace
>>> v = odd_hole_search(TriangleSpace((1, 1, 0), 2))
>>> v.verdict, v.certificate.size, v.certificate.determinant in (-2, 2), v.stats["minimal"]
('NOT TU', 9, True, True)
>>> odd_hole_search(TriangleSpace((1, 1, 0), 2), drop_flat_folds=True).verdict
'TU'
"""

from tumcheck.walks.b_holes import b_hole_search, twisted_walk_types
from tumcheck.walks.d_holes import find_odd_holes, general_lower_bound, odd_hole_search, smallest_hole_from
from tumcheck.walks.graph import Deadline, DHole, WalkGraph

__all__ = [
    "WalkGraph",
    "DHole",
    "odd_hole_search",
    "find_odd_holes",
    "smallest_hole_from",
    "Deadline",
    "general_lower_bound",
    "b_hole_search",
    "twisted_walk_types",
]
