"""Row/column generation for the LP (tumcheck.colgen.lp, .master) against the HiGHS path on the full model."""

import json
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from tumcheck.boundary import parse_boundary, rectangle
from tumcheck.colgen import (
    DEFAULT_FLAT_DEPTH,
    DEFAULT_PARTNERS_PER_LEAK,
    EdgeFans,
    solve_colgen,
    solve_ilp_colgen,
)
from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.solve import build_model, solve_lp

PROOFS = Path(__file__).resolve().parent.parent / "proofs"
SMALL_CERTIFICATES = ["fractional-halves-rect1x1-221.json", "fractional-halves-saddle-222.json"]


# ------------------------------------------------------ LP cross-checks
CASES = [
    ((2, 2, 1), 2, "rect:2x2", "up", "willmore", False),
    ((2, 2, 1), 3, "rect:1x1+1+1", "up", "willmore", False),
    ((2, 2, 2), 3, "rect:2x2", "inward", "willmore", False),
    ((2, 2, 2), 3, "circle:1", "up", "willmore", True),
    ((3, 3, 1), 3, "rect:2x2", "up", "willmore+area", False),
    ((2, 2, 2), 2, "loops:2x2@0:2", "toward", "willmore", False),
    ((3, 2, 1), 5, "rect:2x1+1+0", "up", "area", False),
]


@pytest.mark.parametrize("shape, max_edge_sq, spec, conormal, energy, drop", CASES)
def test_column_generation_matches_highs_on_the_full_model(shape, max_edge_sq, spec, conormal, energy, drop):
    space = TriangleSpace(shape, max_edge_sq)
    boundary = parse_boundary(space, spec, conormal)
    full = solve_lp(build_model(space, boundary, energy, drop_flat_folds=drop))
    mine = solve_colgen(space, boundary, energy, drop_flat_folds=drop)
    assert full.status == mine.status == "optimal"
    assert abs(mine.objective - full.objective) <= 1e-9 * max(1.0, abs(full.objective))
    assert mine.integrality.vertex_proved and mine.integrality.feasible
    assert mine.integrality.integral == full.integrality.integral
    final = mine.details["final_pricing"]
    assert final["mode"] == "exact" and final["min_reduced_cost"] >= -1e-9
    # every quadrangle is priced or certified by its edge's bound
    assert final["priced_quadrangles"] + final["bounded_quadrangles"] == EdgeFans(space, drop).n_quadrangles
    assert abs(final["lagrangian_bound"] - mine.objective) <= 1e-9 * max(1.0, abs(mine.objective))
    # The answer lives on the restricted model: its columns are the model's, and the quadrangles are real ones.
    ids = mine.details["quadrangle_ids"]
    assert mine.model.n_cols == space.n_oriented + len(ids) == len(mine.x)
    if "willmore" in energy:  # with zero quadrangle costs (area) every frontier is free and all are generated
        assert mine.details["generated_quadrangles"] < space.quadrangles(drop).size


@pytest.mark.parametrize("name", SMALL_CERTIFICATES)
def test_fractional_certificates_are_reproduced(name):
    from tumcheck.fig5 import hunt_model

    certificate = json.loads((PROOFS / name).read_text())
    model, numerators, denominator = hunt_model(certificate["spec"])
    mine = solve_colgen(model.space, model.boundary, cost=numerators / denominator)
    exact = float(Fraction(certificate["objective"]))
    assert mine.status == "optimal" and abs(mine.objective - exact) <= 1e-9 * exact
    # The certified ILP gap means no optimal vertex is integral: the one found must be fractional, and proved.
    report = mine.integrality
    assert report.vertex_proved and not report.integral and report.exact_values


def test_unspannable_boundary_is_infeasible():
    space = TriangleSpace((4, 4, 0), 2)
    boundary = parse_boundary(space, "rect:2x2+1+1", "outward")
    result = solve_colgen(space, boundary, drop_flat_folds=True)
    assert result.status == "infeasible" and result.x is None
    assert "no surface in the dictionary spans" in result.message
    assert solve_colgen(space, boundary).status == "optimal"  # with flat folds it is spannable


def test_bad_input_and_limits():
    space = TriangleSpace((2, 2, 1), 2)
    other = TriangleSpace((2, 2, 1), 3)
    with pytest.raises(InputError, match="belongs to"):
        solve_colgen(space, rectangle(other, 2, 2, conormal="up"))
    with pytest.raises(InputError, match="final_pricing"):
        solve_colgen(space, rectangle(space, 2, 2, conormal="up"), final_pricing="partial")
    stopped = solve_colgen(space, rectangle(space, 2, 2, conormal="up"), time_limit=0.0)
    assert stopped.status == "time_limit" and stopped.objective is None
    for bad in ({"flat_depth": -1}, {"flat_depth": 1.5}, {"flat_depth": True}):
        with pytest.raises(InputError, match="flat_depth"):
            solve_colgen(space, rectangle(space, 2, 2, conormal="up"), **bad)
    for bad in ({"partners_per_leak": 0}, {"partners_per_leak": 9}):
        with pytest.raises(InputError, match="partners_per_leak"):
            solve_colgen(space, rectangle(space, 2, 2, conormal="up"), **bad)
        with pytest.raises(InputError, match="partners_per_leak"):
            solve_ilp_colgen(space, rectangle(space, 2, 2, conormal="up"), **bad)


def test_dominated_quadrangles_left_out_of_the_master_price_nonnegative():
    # A region quadrangle with w_q >= m_a + m_b (the two flags' frontier costs) stays out of the master; the
    # frontier columns bound the duals, so its reduced cost is >= 0. Check that over the whole dictionary,
    # independently of the pool's own check, from the final duals.
    space = TriangleSpace((3, 3, 2), 5)
    boundary = parse_boundary(space, "rect:2x2", "up")
    result = solve_colgen(space, boundary)
    assert result.details["dominated_quadrangles"] > 0
    quads = space.quadrangles()
    y = result.details["duals"]
    cost = build_model(space, boundary).cost[space.n_oriented :]
    reduced = cost + y[3 * quads.plus + quads.plus_side] + y[3 * quads.minus + quads.minus_side]
    in_master = np.zeros(quads.size, dtype=bool)
    in_master[result.details["quadrangle_ids"]] = True
    assert reduced[~in_master].min() >= -1e-9
    assert result.details["final_pricing"]["min_reduced_cost"] <= reduced[~in_master].min() + 1e-12
    assert abs(result.objective - solve_lp(build_model(space, boundary)).objective) <= 1e-9 * result.objective


def test_history_the_master_bound_climbs_to_the_optimum():
    # Each grown master is a relaxation of the previous one's relaxation target, so with costs >= 0 its
    # optimum never falls; the last one has no leak and is the LP optimum.
    space = TriangleSpace((3, 3, 2), 5)
    result = solve_colgen(space, parse_boundary(space, "rect:2x2", "up"))
    history = result.details["history"]
    assert len(history) == result.details["rounds"] >= 2
    bounds = [entry["master_objective"] for entry in history]
    assert all(later >= earlier - 1e-9 for earlier, later in zip(bounds, bounds[1:], strict=False))
    assert abs(bounds[-1] - result.objective) <= 1e-9 * max(1.0, abs(result.objective))
    assert history[-1]["leaks"] == 0 and all(entry["leaks"] > 0 for entry in history[:-1])
    regions = [entry["region_triangles"] for entry in history]
    assert regions == sorted(regions) and regions[-1] == result.details["region_triangles"]


@pytest.mark.parametrize("flat_depth, partners_per_leak", [(0, 1), (0, 4), (1, 8), (12, 2)])
def test_growth_parameters_change_the_path_not_the_optimum_or_its_proof(flat_depth, partners_per_leak):
    space = TriangleSpace((3, 3, 2), 5)
    boundary = parse_boundary(space, "rect:2x2", "up")
    reference = solve_colgen(space, boundary, flat_depth=6, partners_per_leak=2)
    mine = solve_colgen(space, boundary, flat_depth=flat_depth, partners_per_leak=partners_per_leak)
    assert mine.status == "optimal"
    assert abs(mine.objective - reference.objective) <= 1e-9 * max(1.0, abs(reference.objective))
    assert mine.details["final_pricing"]["min_reduced_cost"] >= -1e-9
    assert (mine.details["flat_depth"], mine.details["partners_per_leak"]) == (flat_depth, partners_per_leak)
    if flat_depth == 0:  # no flat continuation: the region grows by the leaks' own partners only, less than with 6
        assert mine.details["region_triangles"] < reference.details["region_triangles"]


def test_default_region_stops_growing_with_the_box():
    """The square in a box wider than it: the default growth's region saturates where (6, 2) follows flat sheets."""
    regions, optima = {}, []
    for shape in ((4, 4, 2), (5, 5, 2)):
        space = TriangleSpace(shape, 5)
        boundary = parse_boundary(space, "rect:2x2", "up")
        for growth in ((DEFAULT_FLAT_DEPTH, DEFAULT_PARTNERS_PER_LEAK), (6, 2)):
            result = solve_colgen(space, boundary, flat_depth=growth[0], partners_per_leak=growth[1])
            assert result.status == "optimal"
            regions[shape, growth] = result.details["region_triangles"]
            optima.append(result.objective)
    assert max(optima) - min(optima) <= 1e-9 * max(optima)
    default = (DEFAULT_FLAT_DEPTH, DEFAULT_PARTNERS_PER_LEAK)
    assert regions[(5, 5, 2), default] <= 1.1 * regions[(4, 4, 2), default]
    assert regions[(5, 5, 2), (6, 2)] > 1.3 * regions[(4, 4, 2), (6, 2)]
    assert regions[(5, 5, 2), default] < regions[(5, 5, 2), (6, 2)] / 2


# ------------------------------------------------------------- heavy
@pytest.mark.heavy
def test_benchmark_instance_matches_highs():
    space = TriangleSpace((4, 4, 2), 9)
    boundary = parse_boundary(space, "rect:4x4", "up")
    full = solve_lp(build_model(space, boundary))
    mine = solve_colgen(space, boundary)
    assert abs(mine.objective - full.objective) <= 1e-9 * full.objective
    assert mine.integrality.integral == full.integrality.integral
    final = mine.details["final_pricing"]
    assert final["priced_quadrangles"] + final["bounded_quadrangles"] == 1802544
    assert final["bounded_quadrangles"] > 1_000_000  # most edges lie where y = 0


# ------------------------------------------------------------------- CLI
def test_cli_solve_method_colgen_agrees_with_highs(capsys):
    from tumcheck.cli import main

    argv = ["solve", "--shape", "2", "2", "1", "--max-edge-sq", "3", "--boundary", "rect:1x1+1+1", "--conormal", "up"]
    objectives = {}
    for method in ("highs", "colgen"):
        assert main(argv + ["--method", method, "--quiet"]) == 0
        out = capsys.readouterr().out
        line = next(x for x in out.splitlines() if x.startswith("objective:"))
        objectives[method] = float(line.split()[1])
        assert "integral:" in out
    assert "final pricing (exact) over the whole dictionary" in out
    assert objectives["colgen"] == pytest.approx(objectives["highs"], rel=1e-9)
    assert main(argv + ["--method", "colgen", "--ilp", "--quiet"]) == 0
    assert "proven optimal" in capsys.readouterr().out
    assert main(argv + ["--method", "colgen", "--lp-method", "ipm"]) == 2
    assert "dual simplex only" in capsys.readouterr().err
    assert main(argv + ["--method", "colgen", "--flat-depth", "0", "--partners-per-leak", "4", "--quiet"]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.startswith("objective:"))
    assert float(line.split()[1]) == pytest.approx(objectives["highs"], rel=1e-9)
    assert main(argv + ["--flat-depth", "0"]) == 2
    assert "--flat-depth steers column generation" in capsys.readouterr().err
    assert main(argv + ["--method", "colgen", "--partners-per-leak", "9"]) == 2
    assert "--partners-per-leak 9: must be from 1 to 8" in capsys.readouterr().err


def test_negative_costs_far_away_are_found_by_the_final_pricing_round():
    # Costs below 0 break the relaxation argument (outside columns are no longer >= 0); the final pricing
    # round over the whole dictionary must find them and the answer must still be the full LP's.
    space = TriangleSpace((3, 2, 2), 3)
    boundary = parse_boundary(space, "rect:1x1", "up")
    model = build_model(space, boundary)
    cost = model.cost.copy()
    rng = np.random.default_rng(3)
    far = space.n_oriented + rng.choice(space.quadrangles().size, size=40, replace=False)
    cost[far] = -0.25
    full = solve_lp(model.with_cost(cost))
    mine = solve_colgen(space, boundary, cost=cost)
    assert full.status == mine.status == "optimal"
    assert abs(mine.objective - full.objective) <= 1e-9 * max(1.0, abs(full.objective))
    assert mine.details["final_pricing"]["min_reduced_cost"] >= -1e-9
    assert mine.details["pricing_rounds"] >= 2  # the first dictionary-wide pass found the negative columns


def test_every_master_is_a_relaxation_and_the_last_one_is_exact():
    """With costs >= 0 each master optimum is a lower bound of (9); the final one equals it."""
    space = TriangleSpace((3, 3, 2), 5)
    boundary = parse_boundary(space, "rect:2x2+1+1", "up")
    full = solve_lp(build_model(space, boundary))
    result = solve_colgen(space, boundary, flat_depth=0, partners_per_leak=1)
    bounds = [entry["master_objective"] for entry in result.details["history"]]
    assert len(bounds) > 1 and all(b <= full.objective + 1e-9 for b in bounds)
    assert bounds[-1] == pytest.approx(full.objective, rel=1e-9)
    assert result.details["lower_bound"] == pytest.approx(full.objective, rel=1e-9)


# ------------------------------------------------------ duals outside the region
AREA_CASES = [
    ((3, 3, 2), 5, "rect:2x2", "up", "willmore+area", 1.0),
    ((3, 3, 2), 5, "rect:2x2", "inward", "willmore+area", 0.25),
    ((2, 2, 2), 3, "circle:1", "up", "willmore+area", 3.0),
    ((3, 2, 1), 5, "rect:2x1+1+0", "up", "area", 1.0),
]


@pytest.mark.parametrize("shape, max_edge_sq, spec, conormal, energy, weight", AREA_CASES)
def test_area_extension_is_a_dual_proof_over_the_whole_dictionary(shape, max_edge_sq, spec, conormal, energy, weight):
    # Outside the region every flag carries a third of its triangle's cost. Check, independently of the
    # pricing code, that these duals are feasible for every column of the full model and that their
    # Lagrangian bound meets the objective; and that both extensions give HiGHS's optimum.
    space = TriangleSpace(shape, max_edge_sq)
    boundary = parse_boundary(space, spec, conormal)
    model = build_model(space, boundary, energy, area_weight=weight)
    full = solve_lp(model)
    results = {
        extension: solve_colgen(space, boundary, energy, area_weight=weight, extension=extension)
        for extension in ("area", "zero")
    }
    for result in results.values():
        assert result.status == "optimal"
        assert abs(result.objective - full.objective) <= 1e-9 * max(1.0, abs(full.objective))
    area = results["area"]
    y = area.details["duals"]
    outside = np.repeat(~np.isin(np.arange(space.n_oriented), area.details["region"]), 3)
    assert outside.any() or energy == "area"  # with free quadrangles this small box is generated whole
    np.testing.assert_allclose(y[outside], np.repeat(model.cost[: space.n_oriented] / 3, 3)[outside], rtol=0, atol=0)
    matrix = model.matrix.matrix.tocsc().astype(np.float64)
    reduced = model.cost - matrix.T @ y
    free = np.ones(model.n_cols, dtype=bool)
    free[model.fixed] = False
    used = np.zeros(model.n_cols, dtype=bool)  # columns at their upper bound may price below 0
    used[area.triangles] = True
    used[space.n_oriented + area.details["quadrangle_ids"][area.quadrangles]] = True
    assert reduced[free & ~used].min() >= -1e-9
    bound = y @ model.rhs + reduced[model.fixed].sum() + np.minimum(reduced[free], 0).sum()
    assert abs(bound - area.objective) <= 1e-9 * max(1.0, abs(area.objective))


def test_area_extension_keeps_the_region_near_the_surface():
    # Leaks now cost a third of the outside triangle's area, so fewer triangles join (README, performance).
    space = TriangleSpace((4, 4, 4), 9)
    boundary = parse_boundary(space, "rect:4x4", "inward")
    regions = {
        extension: solve_colgen(space, boundary, "willmore+area", extension=extension).details["region_triangles"]
        for extension in ("area", "zero")
    }
    assert regions["area"] < regions["zero"] / 2


def test_unknown_extension_is_refused():
    space = TriangleSpace((2, 2, 1), 2)
    with pytest.raises(InputError, match="extension"):
        solve_colgen(space, rectangle(space, 2, 2, conormal="up"), extension="geometric")
