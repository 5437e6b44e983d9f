"""Hypothesis strategies for triangle spaces, sub-dictionaries, boundaries and ternary matrices.

`Hypothesis <https://hypothesis.readthedocs.io>`_ draws random examples from
*strategies* and, when a property fails, *shrinks* the failing example to a
minimal one.  For total unimodularity that is a counterexample search with a
built-in minimizer: state "this family of matrices is TU", let hypothesis
falsify it, and turn the shrunk example into a certificate that
``tumcheck verify`` re-checks.  The strategies here are public and compose
(``st.builds``, ``.flatmap``, ``.filter``):

* :func:`triangle_spaces` -- small :class:`~tumcheck.lattice.TriangleSpace` s;
* :func:`subdictionaries` -- subsets of a space's oriented triangles, as
  :class:`~tumcheck.matrices.SubDictionary` (D restricted to them: their flags,
  their triangle columns and the quadrangles between them);
  :func:`spaces_with_subdictionaries` draws the space too;
* :func:`boundaries` -- rectangle boundaries with conormals inside a space;
* :func:`ternary_matrices` -- dense ``{-1, 0, 1}`` numpy matrices.

:func:`shrunk_counterexample` runs a property over a strategy and returns the
shrunk falsifying example (or ``None`` if hypothesis finds none), and
:func:`certificate_for` turns a non-TU example into a verified certificate.

Recipe: search your own family of matrices
------------------------------------------
1. Write a strategy that draws a member of the family -- plain parameters with
   ``st.builds``, or the matrix itself (a numpy array or ``scipy.sparse``
   matrix); shrinking works best when smaller parameters mean smaller matrices.
2. Pick a decision procedure returning a :class:`~tumcheck.verdict.TUVerdict`:
   :func:`tumcheck.determinants.exhaustive_tu` (any small matrix),
   :func:`tumcheck.cmr.cmr_tu` (any matrix, slower), :func:`tumcheck.holes.find_unbalanced_hole`
   (fast certificates; it never proves TU), or the walk searches of
   :mod:`tumcheck.theorem1` for D and B.
3. Let hypothesis falsify "the verdict is TU" with :func:`shrunk_counterexample`;
   fix a ``seed`` to make the search reproducible.
4. Certify the shrunk example with :func:`certificate_for` and keep the JSON:
   :func:`tumcheck.certificate.verify_certificate` re-checks it from scratch.

For instance, are all matrices with two nonzeros per column (signed graphs) TU?

>>> import numpy as np
>>> from hypothesis import strategies as st
>>> from tumcheck.determinants import exhaustive_tu
>>> def incidence(columns):  # one column per (row a, row b, sign a, sign b)
...     m = np.zeros((4, len(columns)), dtype=np.int64)
...     for j, (a, b, s, t) in enumerate(columns):
...         m[a, j], m[b, j] = s, t
...     return m
>>> column = st.tuples(st.integers(0, 3), st.integers(0, 3), st.sampled_from([1, -1]), st.sampled_from([1, -1]))
>>> family = st.lists(column.filter(lambda c: c[0] != c[1]), min_size=1, max_size=6).map(incidence)
>>> example = shrunk_counterexample(family, lambda m: exhaustive_tu(m).verdict == "TU", seed=1)
>>> cert = certificate_for(example)
>>> cert["submatrix"]["size"], cert["submatrix"]["determinant"] in (-2, 2)
(2, True)

No: hypothesis shrinks to two parallel edges of opposite sign patterns, a
2 x 2 submatrix with determinant +-2.

The same with sub-dictionaries of the unit square: hypothesis finds a set of
oriented triangles whose D is not TU and shrinks it to 5 of them, the proven
minimum (``proofs/theorem-1.md``, Proposition 6):

>>> from tumcheck.lattice import TriangleSpace
>>> from tumcheck.walks import odd_hole_search
>>> space = TriangleSpace((1, 1, 0), 2)
>>> sub = shrunk_counterexample(subdictionaries(space), lambda s: odd_hole_search(s).verdict == "TU", seed=0)
>>> len(sub.oriented), certificate_for(sub)["submatrix"]["size"]
(5, 9)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from hypothesis import strategies as st

from tumcheck.lattice import TriangleSpace

__all__ = [
    "triangle_spaces",
    "subdictionaries",
    "spaces_with_subdictionaries",
    "boundaries",
    "ternary_matrices",
    "shrunk_counterexample",
    "certificate_for",
]


def triangle_spaces(
    *, max_extent: int = 2, max_edge_sq: tuple[int, int] = (2, 5), planar: bool | None = None
) -> st.SearchStrategy[TriangleSpace]:
    """Triangle spaces with extents ``0..max_extent`` and ``max_edge_sq`` in the given range.

    ``planar=True`` keeps ``nz = 0``, ``planar=False`` makes all extents
    positive; spaces without triangles are left out.  Shrinks towards small
    boxes and small ``max_edge_sq``.

    >>> from hypothesis import find
    >>> space = find(triangle_spaces(), lambda s: True)
    >>> sorted(space.shape), space.max_edge_sq
    ([0, 1, 1], 2)
    """
    low = 1 if planar is False else 0
    z = st.just(0) if planar else st.integers(low, max_extent)
    return st.builds(
        lambda nx, ny, nz, k: TriangleSpace((nx, ny, nz), k),
        st.integers(low, max_extent),
        st.integers(low, max_extent),
        z,
        st.integers(*max_edge_sq),
    ).filter(lambda space: space.n_triangles > 0)


def subdictionaries(
    space: TriangleSpace,
    *,
    min_size: int = 1,
    max_size: int | None = None,
    drop_flat_folds: bool | st.SearchStrategy[bool] = False,
):
    """Sub-dictionaries of ``space``: sets of its oriented triangles, as :class:`~tumcheck.matrices.SubDictionary`.

    Drawn as a list of distinct oriented ids, so hypothesis shrinks towards
    fewer triangles with smaller ids.  ``drop_flat_folds`` may be a strategy.

    >>> from hypothesis import find
    >>> find(subdictionaries(TriangleSpace((1, 1, 0), 2), min_size=2), lambda s: True).oriented.tolist()
    [0, 1]
    """
    from tumcheck.matrices import subdictionary_d

    n = space.n_oriented
    upper = n if max_size is None else min(max_size, n)
    flags = drop_flat_folds if isinstance(drop_flat_folds, st.SearchStrategy) else st.just(bool(drop_flat_folds))
    ids = st.lists(st.integers(0, n - 1), min_size=min_size, max_size=upper, unique=True)
    return st.builds(lambda chosen, drop: subdictionary_d(space, chosen, drop), ids, flags)


def spaces_with_subdictionaries(
    spaces: st.SearchStrategy[TriangleSpace] | None = None, *, drop_flat_folds: bool | st.SearchStrategy[bool] = False
):
    """A space from ``spaces`` (default :func:`triangle_spaces`), then a sub-dictionary of it."""
    spaces = spaces if spaces is not None else triangle_spaces()
    return spaces.flatmap(lambda space: subdictionaries(space, drop_flat_folds=drop_flat_folds))


@st.composite
def boundaries(draw, space: TriangleSpace, conormals: Sequence[str] = ("inward", "up", "down")):
    """Axis-aligned rectangle boundaries inside ``space`` (:func:`tumcheck.boundary.rectangle`).

    Width, height, corner and height ``z`` are drawn to fit the box; the
    conormal keyword from ``conormals``, keeping only those the rule can
    satisfy there (``"up"`` needs room above, ``"down"`` below).  Needs
    ``nx, ny >= 1``.

    >>> from hypothesis import find
    >>> from tumcheck.boundary import rhs_d
    >>> b = find(boundaries(TriangleSpace((2, 2, 1), 2)), lambda b: True)
    >>> b.name, int(rhs_d(b).sum())
    ('rect:1x1+0+0@0', 4)
    """
    from hypothesis import assume

    from tumcheck.boundary import rectangle
    from tumcheck.errors import InputError

    nx, ny, nz = space.shape
    if nx < 1 or ny < 1:
        raise InputError(f"{space} has no room for a rectangle (needs nx, ny >= 1)")
    width = draw(st.integers(1, nx))
    height = draw(st.integers(1, ny))
    x0 = draw(st.integers(0, nx - width))
    y0 = draw(st.integers(0, ny - height))
    z = draw(st.integers(0, nz))
    usable = [c for c in conormals if not (c == "up" and z == nz) and not (c == "down" and z == 0)]
    if not usable:
        raise InputError(f"no conormal among {tuple(conormals)} fits a rectangle at z={z} in {space}")
    conormal = draw(st.sampled_from(usable))
    try:
        return rectangle(space, width, height, origin=(x0, y0, z), conormal=conormal)
    except InputError:
        # The dictionary may lack the triangle the rule asks for: reject the draw.
        assume(False)


def ternary_matrices(
    *, min_rows: int = 1, max_rows: int = 6, min_cols: int = 1, max_cols: int = 6, values: Sequence[int] = (-1, 0, 1)
) -> st.SearchStrategy[np.ndarray]:
    """Dense integer matrices with entries from ``values`` (default ``{-1, 0, 1}``), shrinking towards 0.

    >>> from hypothesis import find
    >>> m = find(ternary_matrices(), lambda m: m.shape == (2, 2) and abs(round(np.linalg.det(m))) == 2)
    >>> sorted(np.abs(m).ravel().tolist())
    [1, 1, 1, 1]
    """
    ordered = sorted(set(int(v) for v in values), key=lambda v: (abs(v), v))  # shrink towards 0, then -1
    shapes = st.tuples(st.integers(min_rows, max_rows), st.integers(min_cols, max_cols))
    return shapes.flatmap(
        lambda shape: st.lists(
            st.lists(st.sampled_from(ordered), min_size=shape[1], max_size=shape[1]),
            min_size=shape[0],
            max_size=shape[0],
        ).map(lambda rows: np.array(rows, dtype=np.int64).reshape(shape))
    )


def shrunk_counterexample(
    strategy: st.SearchStrategy,
    holds: Callable[[Any], bool],
    *,
    max_examples: int = 200,
    seed: int | None = 0,
) -> Any | None:
    """Let hypothesis falsify ``holds`` over ``strategy``; return the shrunk counterexample, or None.

    Runs the property ``holds(example)`` as a hypothesis test (no example
    database, no deadline; ``seed`` fixes the search) and returns the example
    hypothesis reports after shrinking, i.e. the last one it ran that failed.
    """
    from hypothesis import HealthCheck, given, settings
    from hypothesis import seed as fix_seed

    failing: list = []

    @settings(
        max_examples=max_examples,
        database=None,
        deadline=None,
        suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow, HealthCheck.data_too_large],
    )
    @given(strategy)
    def prop(example):
        if not holds(example):
            failing.append(example)
            raise _Falsified

    if seed is not None:
        prop = fix_seed(seed)(prop)
    try:
        prop()
    except _Falsified:
        return failing[-1]
    return None


class _Falsified(AssertionError):
    """Raised by the property of :func:`shrunk_counterexample` on a failing example."""


def certificate_for(example: Any, *, verdict=None) -> dict:
    """A verified certificate (dict) that ``example`` is not TU.

    ``example`` is a :class:`~tumcheck.matrices.SubDictionary` (certified
    against the whole space's D, with the sub-dictionary recorded in the
    search statistics), a :class:`~tumcheck.matrices.LabelledMatrix`, or any
    matrix (stored inline).  Without a ``verdict`` one is computed: the walk
    search for a sub-dictionary, :func:`~tumcheck.determinants.exhaustive_tu`
    otherwise.  Raises ``AssertionError`` if the example is TU or the
    independent verifier rejects the certificate.
    """
    from tumcheck.certificate import certificate_dict, verify_certificate
    from tumcheck.matrices import SubDictionary
    from tumcheck.theorem1 import certificate_of
    from tumcheck.walks import odd_hole_search

    if isinstance(example, SubDictionary):
        verdict = verdict or odd_hole_search(example)
        if verdict.verdict != "NOT TU":
            raise AssertionError(f"the example is not a counterexample: {verdict.message}")
        return certificate_of(verdict, example.full, subdictionary=example.oriented.tolist())
    from tumcheck.determinants import exhaustive_tu

    verdict = verdict or exhaustive_tu(example)
    if verdict.verdict != "NOT TU":
        raise AssertionError(f"the example is not a counterexample: {verdict.message}")
    cert = certificate_dict(verdict, example)
    check = verify_certificate(cert)
    if not check.ok:
        raise AssertionError(f"certificate rejected: {check.reasons}")
    return cert
