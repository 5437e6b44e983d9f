"""Pricing over the whole dictionary (tumcheck.colgen.pricing): the exact and bound modes against the full sweep."""

from pathlib import Path

import numpy as np
import pytest

from tumcheck.boundary import parse_boundary
from tumcheck.colgen import (
    EdgeFans,
    QuadrangleCosts,
    price_dictionary,
    solve_colgen,
)
from tumcheck.lattice import TriangleSpace
from tumcheck.solve import build_model

PROOFS = Path(__file__).resolve().parent.parent / "proofs"
SMALL_CERTIFICATES = ["fractional-halves-rect1x1-221.json", "fractional-halves-saddle-222.json"]


def test_final_pricing_bound_mode_agrees_with_the_full_sweep():
    space = TriangleSpace((3, 3, 2), 5)
    boundary = parse_boundary(space, "rect:2x2", "up")
    result = solve_colgen(space, boundary, final_pricing="bound")
    fans = EdgeFans(space)
    costs = QuadrangleCosts(fans)
    from tumcheck.boundary import rhs_d

    args = (fans, costs, result.details["duals"], rhs_d(boundary), boundary.fixed_triangles)
    full = price_dictionary(*args, mode="full")
    bound = price_dictionary(*args, mode="bound")
    assert bound.bounded > 0 and bound.priced + bound.bounded == full.priced
    assert bound.min_reduced_cost <= full.min_reduced_cost + 1e-15
    assert abs(bound.lagrangian_bound - full.lagrangian_bound) <= 1e-9
    assert full.min_reduced_cost >= -1e-9
    # A dual vector that is not optimal shows up as negative reduced costs and a weaker bound.
    shaken = result.details["duals"].copy()
    shaken[np.flatnonzero(shaken)[:5]] -= 1.0
    worse = price_dictionary(fans, costs, shaken, rhs_d(boundary), boundary.fixed_triangles)
    assert worse.min_reduced_cost < -0.5 and worse.lagrangian_bound < full.lagrangian_bound - 1e-6


def _same_pricing(a, b):
    assert a.min_reduced_cost == b.min_reduced_cost
    assert abs(a.lagrangian_bound - b.lagrangian_bound) <= 1e-12 * max(1.0, abs(b.lagrangian_bound))
    assert np.array_equal(np.sort(a.negative_quadrangles), np.sort(b.negative_quadrangles))
    assert np.array_equal(a.negative_triangles, b.negative_triangles)
    # the reported column attains the minimum
    assert a.argmin[0] == b.argmin[0]


@pytest.mark.parametrize(
    "energy, threshold, shake",
    [("willmore", -1e-9, 0.0), ("willmore", 0.7, 0.0), ("willmore", -1e-9, 1.0), ("area", 0.2, 0.5)],
)
def test_exact_pricing_skips_edges_yet_reports_what_the_full_sweep_reports(energy, threshold, shake):
    """Optimal duals, a positive threshold (reduced-cost fixing) and shaken duals (negative columns exist)."""
    from tumcheck.boundary import rhs_d

    space = TriangleSpace((3, 3, 2), 5)
    boundary = parse_boundary(space, "rect:2x2", "up")
    result = solve_colgen(space, boundary, energy)
    y = result.details["duals"].copy()
    if shake:
        rng = np.random.default_rng(7)
        support = np.flatnonzero(y)
        y[rng.choice(support, 20, replace=False)] -= shake
    fans = EdgeFans(space)
    costs = QuadrangleCosts(fans, energy)
    args = (fans, costs, y, rhs_d(boundary), boundary.fixed_triangles)
    full = price_dictionary(*args, threshold=threshold, mode="full")
    exact = price_dictionary(*args, threshold=threshold, mode="exact")
    _same_pricing(exact, full)
    assert exact.priced + exact.bounded == full.priced == fans.n_quadrangles
    # At optimal duals most edges are skipped; with a positive threshold only those whose bound clears it may be
    # (the full sweep's listing, compared above, is what makes any skip sound).
    if threshold < 0:
        assert exact.bounded > 0
    # Both equal the brute-force minimum from D's transpose (fixed triangles sit at their bound and are left out).
    model = build_model(space, boundary, energy)
    reduced = model.cost - model.matrix.matrix.T @ y
    free_triangles = np.setdiff1d(np.arange(space.n_oriented), boundary.fixed_triangles)
    brute = min(float(reduced[space.n_oriented :].min()), float(reduced[free_triangles].min()))
    assert abs(exact.min_reduced_cost - brute) <= 1e-12 * max(1.0, abs(brute))
