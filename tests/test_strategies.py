"""The hypothesis strategies, and counterexample searches driven by them."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tumcheck.boundary import rhs_b, rhs_d
from tumcheck.certificate import verify_certificate
from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import constraint_matrix_d
from tumcheck.strategies import (
    boundaries,
    certificate_for,
    shrunk_counterexample,
    spaces_with_subdictionaries,
    subdictionaries,
    ternary_matrices,
    triangle_spaces,
)
from tumcheck.theorem1 import odd_hole_search, subdictionary_lower_bound

CUBE = TriangleSpace((1, 1, 1), 2)


def d_is_tu(sub) -> bool:
    return odd_hole_search(sub).verdict == "TU"


def test_hypothesis_falsifies_d_of_subdictionaries_is_tu():
    """The property "D of a random sub-dictionary is TU" fails; its shrunk example is a verified certificate."""
    shrunk = shrunk_counterexample(subdictionaries(CUBE), d_is_tu, seed=0)
    assert shrunk is not None, "hypothesis did not falsify the property"
    assert not d_is_tu(shrunk)
    # Shrinking reaches the proven minimum of 5 oriented triangles here.
    assert len(shrunk.oriented) == subdictionary_lower_bound(False) == 5
    cert = certificate_for(shrunk)
    assert verify_certificate(cert).ok
    assert cert["submatrix"]["size"] == 9 and cert["search"]["stats"]["subdictionary"] == shrunk.oriented.tolist()


@pytest.mark.heavy
def test_hypothesis_falsifies_it_without_flat_folds_too():
    shrunk = shrunk_counterexample(subdictionaries(CUBE, drop_flat_folds=True), d_is_tu, seed=0)
    assert shrunk is not None and not d_is_tu(shrunk)
    # The shrinker need not reach the minimum (6); it cannot go below it.
    assert len(shrunk.oriented) >= subdictionary_lower_bound(True)
    assert verify_certificate(certificate_for(shrunk)).ok


def test_hypothesis_falsifies_ternary_matrices_are_tu():
    from tumcheck.determinants import exhaustive_tu

    shrunk = shrunk_counterexample(ternary_matrices(max_rows=3, max_cols=3), lambda m: exhaustive_tu(m).is_tu, seed=0)
    assert shrunk is not None
    cert = certificate_for(shrunk)
    assert cert["matrix"]["source"] == "inline" and cert["submatrix"]["size"] == 2
    assert verify_certificate(cert).ok


def test_a_true_property_is_not_falsified():
    assert shrunk_counterexample(ternary_matrices(), lambda m: m.ndim == 2, max_examples=30) is None


@settings(max_examples=20, deadline=None)
@given(spaces_with_subdictionaries(triangle_spaces(max_extent=1), drop_flat_folds=st.booleans()))
def test_subdictionary_matrix_is_a_submatrix_of_the_space(sub):
    full = constraint_matrix_d(sub.space, sub.drop_flat_folds).matrix
    assert np.array_equal(sub.matrix.toarray(), full[sub.rows][:, sub.cols].toarray())
    assert np.all(sub.matrix[:, : sub.oriented.size].sum(axis=0) == 3)


@settings(max_examples=20, deadline=None)
@given(st.data())
def test_boundaries_fit_the_space(data):
    space = data.draw(triangle_spaces(max_extent=2, planar=False))
    boundary = data.draw(boundaries(space))
    assert set(np.unique(rhs_b(boundary)).tolist()) <= {-1, 0, 1}
    assert int(rhs_d(boundary).sum()) == boundary.n_segments
    assert np.all(boundary.fixed_triangles < space.n_oriented)


@settings(max_examples=30, deadline=None)
@given(ternary_matrices(min_rows=2, max_rows=4, max_cols=3, values=(0, 1)))
def test_ternary_matrices_respect_their_bounds(m):
    assert 2 <= m.shape[0] <= 4 and 1 <= m.shape[1] <= 3
    assert set(np.unique(m).tolist()) <= {0, 1}


def test_planar_and_solid_spaces():
    from hypothesis import find

    assert find(triangle_spaces(planar=True), lambda s: True).shape[2] == 0
    assert min(find(triangle_spaces(planar=False), lambda s: True).shape) >= 1
