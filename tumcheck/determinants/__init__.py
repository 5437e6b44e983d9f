"""Exact determinants, and exhaustive or randomized searches for a violating minor.

A matrix is *totally unimodular* (TU) if every square submatrix has
determinant 0, +1 or -1 (Schrijver, *Theory of Linear and Integer
Programming*, Wiley 1986, Ch. 19).  A *violating minor* is a square submatrix
whose determinant is not in {-1, 0, 1}; it certifies that the matrix is not TU.

Determinants are computed exactly by fraction-free Bareiss elimination on
Python integers (:func:`bareiss_determinant`); nothing here uses floating
point.

The subpackage, one module per part (each imports only those above it):

* :mod:`~tumcheck.determinants.exact` -- exact determinants (:func:`bareiss_determinant`, :func:`hole_determinant`);
* :mod:`~tumcheck.determinants.certificates` -- violating minors as certificates (:func:`submatrix_certificate`);
* :mod:`~tumcheck.determinants.graph` -- the reductions below and the components left (:class:`SearchGraph`);
* :mod:`~tumcheck.determinants.clock` -- the time limit of a search;
* :mod:`~tumcheck.determinants.squares` -- the candidate squares (:func:`eulerian_squares`, :func:`random_squares`);
* :mod:`~tumcheck.determinants.search` -- the searches that test them (:func:`search_exhaustive`);
* :mod:`~tumcheck.determinants.decision` -- the verdicts (:func:`exhaustive_tu`, :func:`minor_search`).

Which submatrices need to be looked at
--------------------------------------
Call a square matrix *minimally non-TU* if its determinant is not in
{-1, 0, 1} but every proper square submatrix has determinant in {-1, 0, 1}.
A smallest violating minor of any matrix is minimally non-TU.  Call a matrix
*Eulerian* if all its row and column sums are even.

**Lemma.** Let ``A`` be an ``n x n`` minimally non-TU matrix with entries in
{-1, 0, 1}.  Then (a) ``det A = +-2``; (b) ``A`` is Eulerian; (c) the entry sum
of ``A`` is 2 mod 4; (d) the bipartite row/column graph of ``A`` (an edge per
nonzero entry) is connected.  Conversely, (e) every Eulerian square 0/+-1
matrix with nonzero determinant has an even determinant.

*Proof.* (a) By induction on ``n``; ``n = 1`` is impossible since the entries
are in {-1, 0, 1}.  For ``n = 2``, ``|ad - bc| >= 2`` forces ``ad = -bc = +-1``:
all four entries are +-1 (with an odd number of -1).  For ``n > 2``, permute
rows and columns and multiply a row by -1 so that ``a_11 = 1`` (this keeps
minimality and changes the determinant at most in sign).  Pivoting on it
gives ``C' = C - c r`` (``c``: rest of column 1, ``r``: rest of row 1, ``C``:
the rest), whose minors are ``det C'[I, J] = det A[{1} + I, {1} + J]``; in
particular its entries are 2 x 2 minors of ``A``.  So ``C'`` is a minimally
non-TU 0/+-1 matrix of order ``n - 1`` with ``det C' = det A``.
(b) The cofactors of ``A`` are ``(n-1)``-minors, so ``adj A`` has entries in
{-1, 0, 1}, and by (a) ``A^-1 = adj A / det A`` has entries in {0, +-1/2}.
Over GF(2), ``det A`` is even while some cofactor is odd (``adj A != 0``), so
``A`` has rank ``n - 1`` over GF(2): a one-dimensional kernel.  For column
``x = A^-1 e_j``, ``A (2x) = 2 e_j`` gives ``A y = 0`` over GF(2) with ``y != 0``
the support of ``x``; so all columns of ``A^-1`` have the same support, and
as ``A^-1`` has no zero row, that support is everything: ``A 1 = 0`` over
GF(2), i.e. every row sum of ``A`` is even.  ``A^T`` gives the columns.
(c) Induction as in (a): ``n = 2`` has sum +-2.  Multiplying a row by -1
changes the sum by twice the (even, by (b)) row sum, so not mod 4.  With
``R`` and ``K`` the sums of row 1 and column 1 (even by (b)),
``sum C' = sum C - (K - 1)(R - 1)`` and ``sum A = 1 + (R - 1) + (K - 1) + sum C``,
so ``sum A - sum C' = R K = 0 mod 4``, and ``sum C' = 2 mod 4`` by induction.
(d) If the graph were disconnected, ``det A`` would be 0 or a product of
determinants of proper square diagonal blocks, all in {-1, 0, 1}.
(e) The rows of an Eulerian matrix sum to 0 over GF(2), so its determinant
is even.  QED.

Hence a matrix with entries in {-1, 0, 1} has a violating minor of order at
most ``k`` iff it has a *connected Eulerian* square submatrix of order at most
``k`` with nonzero determinant (and that determinant is then even).  The
exhaustive search below enumerates exactly these, size by size, after three
reductions that no smallest violator can be affected by:

* rows and columns that are zero, or parallel (equal up to sign) to an earlier
  one, are dropped (a minor using two parallel lines is 0; one using a
  dropped line equals +- one using its representative);
* the *2-core* of the row/column graph is kept (an Eulerian submatrix without
  zero lines has all degrees >= 2);
* the rest is split into connected components, each searched alone (a minor of
  a block-diagonal matrix is a product of minors of its blocks).

Within a component, connected vertex sets are enumerated once each with the
ESU algorithm (S. Wernicke, IEEE/ACM TCBB 3(4), 2006), pruned as soon as some
chosen row or column can no longer reach an even degree (see
:func:`eulerian_squares`).  The exhaustive Camion search in
:mod:`tumcheck.camion` walks the same candidates and tests (c) instead.

Example
-------
The vertex/edge incidence matrix of a triangle (an odd cycle) is not TU:

>>> triangle = [[1, 1, 0], [0, 1, 1], [1, 0, 1]]
>>> bareiss_determinant(triangle)
2
>>> result = exhaustive_tu(triangle)
>>> result.verdict, result.certificate.determinant
('NOT TU', 2)
>>> exhaustive_tu([[1, -1, 0], [0, 1, -1]]).verdict
'TU'
"""

# Names outside __all__ that other modules import from here are re-exported in the explicit ``as`` form.
from tumcheck.determinants.certificates import entry_violation, submatrix_certificate
from tumcheck.determinants.clock import SearchTimeout as SearchTimeout
from tumcheck.determinants.decision import EXHAUSTIVE_MAX_VERTICES, exhaustive_refusal, exhaustive_tu, minor_search
from tumcheck.determinants.decision import check_positive_int as check_positive_int
from tumcheck.determinants.decision import reduced_away_verdict as reduced_away_verdict
from tumcheck.determinants.decision import trivial_verdict as trivial_verdict
from tumcheck.determinants.exact import bareiss_determinant, hole_determinant
from tumcheck.determinants.graph import Block as Block
from tumcheck.determinants.graph import SearchGraph
from tumcheck.determinants.search import SearchOutcome as SearchOutcome
from tumcheck.determinants.search import Test as Test
from tumcheck.determinants.search import nonsingular as nonsingular
from tumcheck.determinants.search import search_exhaustive as search_exhaustive
from tumcheck.determinants.search import search_random as search_random
from tumcheck.determinants.search import search_stats as search_stats
from tumcheck.determinants.search import violating as violating
from tumcheck.determinants.squares import eulerian_squares as eulerian_squares
from tumcheck.determinants.squares import random_squares as random_squares

__all__ = [
    "bareiss_determinant",
    "hole_determinant",
    "entry_violation",
    "minor_search",
    "exhaustive_tu",
    "submatrix_certificate",
    "SearchGraph",
    "EXHAUSTIVE_MAX_VERTICES",
    "exhaustive_refusal",
]
