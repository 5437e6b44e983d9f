"""The orbit LP built from the lattice (tumcheck.orbit_lp): the same orbits and optimum, and a certificate."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest

import tumcheck.orbit_lp
from tumcheck.boundary import parse_boundary, rhs_d
from tumcheck.cli import main
from tumcheck.colgen.costs import QuadrangleCosts
from tumcheck.colgen.fans import EdgeFans
from tumcheck.colgen.pricing import price_dictionary
from tumcheck.errors import InputError
from tumcheck.lattice import TriangleSpace
from tumcheck.orbit_lp import estimate_orbit_memory, solve_orbit_lp
from tumcheck.solve import build_model, solve_lp
from tumcheck.symmetry import model_symmetries


@pytest.mark.parametrize(
    "case",
    [
        ((4, 4, 2), 5, "circle:2", "up", "willmore"),  # the rotations
        ((4, 4, 2), 5, "rect:4x4", "inward", "willmore+area"),  # rotate 180 and the two diagonal mirrors
        ((4, 2, 2), 5, "rect:4x2", "up", "willmore"),  # a rectangle: rotate 180 alone
    ],
    ids=["rotations", "mirrors", "rectangle"],
)
def test_the_streamed_orbits_are_the_full_models_and_so_is_the_optimum(case):
    shape, max_edge_sq, boundary, conormal, energy = case
    space = TriangleSpace(shape, max_edge_sq)
    bd = parse_boundary(space, boundary, conormal)
    model = build_model(space, bd, energy)
    group = model_symmetries(model)
    result = solve_orbit_lp(space, bd, energy)
    details = result.details
    assert details["symmetries"] == group.names and details["rejected_symmetries"] == group.rejected
    assert (details["column_orbits"], details["row_orbits"]) == (group.n_column_orbits, group.n_row_orbits)
    full = solve_lp(model)
    assert result.status == "optimal" and abs(result.objective - full.objective) <= 1e-9 * max(1, full.objective)
    assert result.integrality.vertex_proved
    # The answer lives on the face's restricted model: every triangle and the face's quadrangles.
    assert result.model.n_cols == space.n_oriented + details["face_quadrangles"] < model.n_cols


def test_an_orbit_answer_is_certified_over_the_whole_dictionary_and_a_wrong_dual_is_caught(tmp_path):
    argv = ["solve", "--shape", "4", "4", "2", "--max-edge-sq", "5", "--boundary", "circle:2", "--conormal", "up"]
    assert main([*argv, "--method", "orbits", "--ilp", "--out", str(tmp_path)]) == 0
    path = tmp_path / "certificate.json"
    certificate = json.loads(path.read_text())
    assert certificate["optimal"] and certificate["instance"]["spec"]["method"] == "orbits"
    assert main(["verify", str(path)]) == 0
    # Lower one listed flag dual by 1: quadrangles on that flag now price negative and the bound falls below
    # the objective, which the exact pricing (inside the restricted model and outside it) must see.
    numerators = certificate["dual"]["numerators"]
    row = next(iter(numerators))
    numerators[row] = int(numerators[row]) - 2 ** int(certificate["dual"]["scale_bits"])
    path.write_text(json.dumps(certificate))
    assert main(["verify", str(path)]) != 0


def test_a_cost_that_breaks_a_map_drops_it_and_the_optimum_is_still_the_full_lps(monkeypatch):
    class Skewed(QuadrangleCosts):
        """Willmore costs plus 1e-3 on every seventh quadrangle: the rotations no longer keep them."""

        def pair_costs(self, pairs):
            return super().pair_costs(pairs) + 1e-3 * (pairs.ids % 7 == 0)

        def fan_costs(self, fan):
            return super().fan_costs(fan) + 1e-3 * (fan.ids % 7 == 0)

    monkeypatch.setattr(tumcheck.orbit_lp, "QuadrangleCosts", Skewed)
    space = TriangleSpace((4, 4, 2), 5)
    bd = parse_boundary(space, "circle:2", "up")
    result = solve_orbit_lp(space, bd)
    assert result.details["symmetries"] == [] or "rotate 90" not in result.details["symmetries"]
    assert "a quadrangle's cost is not invariant" in result.details["rejected_symmetries"].values()
    model = build_model(space, bd)
    n = space.n_oriented
    skewed = model.cost.copy()
    skewed[n:] += 1e-3 * (np.arange(model.n_cols - n) % 7 == 0)
    full = solve_lp(model.with_cost(skewed))
    assert result.status == "optimal" and abs(result.objective - full.objective) <= 1e-9 * full.objective


def test_an_unspannable_boundary_is_infeasible_with_the_reason():
    space = TriangleSpace((4, 4, 0), 2)
    boundary = parse_boundary(space, "rect:2x2+1+1", "outward")
    result = solve_orbit_lp(space, boundary, drop_flat_folds=True)
    assert result.status == "infeasible" and result.x is None and result.objective is None
    assert "no surface in the dictionary spans" in result.message and result.infeasibility == result.message
    assert solve_orbit_lp(space, boundary).status == "optimal"  # with flat folds it is spannable


def test_a_space_too_large_is_refused_up_front_with_its_estimate(capsys):
    space = TriangleSpace((10, 10, 5), 13)
    estimate = estimate_orbit_memory(space)
    assert estimate.gigabytes > 20 > estimate_orbit_memory(TriangleSpace((8, 8, 4), 9)).gigabytes
    small = TriangleSpace((4, 4, 2), 5)
    with pytest.raises(InputError, match="GB"):
        solve_orbit_lp(small, parse_boundary(small, "circle:2", "up"), max_memory=0.01)
    argv = ["solve", "--shape", "10", "10", "5", "--max-edge-sq", "13", "--boundary", "circle:5", "--conormal", "up"]
    assert main([*argv, "--method", "orbits", "--max-memory", "4"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "GB" in err[0]
    # The box allows 8 maps, the conormal triangles keep 4: refused as soon as the group is known, before the
    # 253 M quadrangles are streamed (the memory limit set so that 8 maps would fit and 4 would not).
    started = time.perf_counter()
    assert main([*argv, "--method", "orbits", "--drop-flat-folds", "--max-memory", "30"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "GB" in err[0] and "limit of 30 GB" in err[0]
    assert time.perf_counter() - started < 60


def test_a_time_limit_returns_a_proven_bound_never_an_exception(tmp_path):
    argv = ["solve", "--shape", "6", "6", "3", "--max-edge-sq", "5", "--boundary", "circle:3", "--conormal", "up"]
    rc = main([*argv, "--method", "orbits", "--time-limit", "1", "--quiet", "--out", str(tmp_path)])
    certificate = json.loads((tmp_path / "certificate.json").read_text())
    assert main(["verify", str(tmp_path / "certificate.json")]) == 0
    if rc == 1:  # stopped (the usual case): a bound below the optimum 45.4082, and no point
        assert certificate["point"] is None and 0 < certificate["lower_bound_float"] <= 45.4083
    else:  # a fast machine finished within the second: then it is the optimum, certified
        assert rc == 0 and certificate["optimal"]


@pytest.mark.parametrize("method", ["orbits", "symmetric"])
@pytest.mark.parametrize("option", [["--formulation", "B"], ["--lp-method", "ipm"], ["--explore-face", "2"]])
def test_options_the_orbit_methods_cannot_honour_are_one_line_before_anything_runs(capsys, method, option):
    argv = ["solve", "--shape", "2", "2", "1", "--max-edge-sq", "2", "--boundary", "rect:2x2", "--conormal", "up"]
    assert main([*argv, "--method", method, *option]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and len(captured.err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "case",
    [
        ((4, 4, 2), 5, "circle:2", "up", "willmore", True),
        ((4, 4, 2), 5, "rect:4x4", "inward", "willmore+area", False),
        ((4, 2, 2), 5, "rect:4x2", "up", "willmore", True),
    ],
    ids=["rotations", "mirrors", "rectangle"],
)
@pytest.mark.parametrize("fraction", [0.3, 0.02], ids=["feasible-start", "infeasible-start"])
def test_sifting_reaches_the_full_orbit_lps_optimum_from_its_cheapest_columns(case, fraction):
    shape, max_edge_sq, boundary, conormal, energy, too_few_at_2_percent = case
    space = TriangleSpace(shape, max_edge_sq)
    bd = parse_boundary(space, boundary, conormal)
    full = solve_orbit_lp(space, bd, energy)
    sifted = solve_orbit_lp(space, bd, energy, sifting=fraction)
    assert sifted.status == "optimal" and sifted.integrality.vertex_proved
    assert abs(sifted.objective - full.objective) <= 1e-9 * max(1.0, full.objective)
    record = sifted.details["sifting"]
    assert sifted.details["column_orbits"] == full.details["column_orbits"]
    assert 0 < record["start_columns"] < full.details["column_orbits"] == record["start_columns"] + record["held_back"]
    assert record["entered"] <= record["held_back"]
    # The symmetric dual it ends with proves the optimum over the whole dictionary: its Lagrangian bound, every
    # column priced, is the objective (every held-back orbit prices out).
    fans = EdgeFans(space)
    costs = QuadrangleCosts(fans, energy)
    priced = price_dictionary(fans, costs, sifted.dual, rhs_d(bd), bd.fixed_triangles, mode="full")
    assert abs(priced.lagrangian_bound - full.objective) <= 1e-7 * max(1.0, full.objective)
    # 2 % of the columns (and those at the conormal triangles) span no surface: they double until they do.
    assert (record["infeasible_rounds"] > 0) == (fraction == 0.02 and too_few_at_2_percent)


def test_sifting_is_refused_when_the_doubled_start_would_not_fit():
    space = TriangleSpace((4, 4, 2), 5)
    bd = parse_boundary(space, "circle:2", "up")
    start = estimate_orbit_memory(space, 4, 0.02).gigabytes
    assert estimate_orbit_memory(space, 4, 0.04).gigabytes > start + 1e-4
    # The start fits, the doubled start (its infeasible first LP needs more columns) does not.
    with pytest.raises(InputError, match="refusing to build"):
        solve_orbit_lp(space, bd, sifting=0.02, max_memory=start + 1e-5)


def test_a_sifted_answer_is_certified_and_bad_fractions_are_one_line(tmp_path, capsys):
    argv = ["solve", "--shape", "4", "4", "2", "--max-edge-sq", "5", "--boundary", "circle:2", "--conormal", "up"]
    assert main([*argv, "--method", "orbits", "--sift", "--ilp", "--out", str(tmp_path)]) == 0  # the default fraction
    certificate = json.loads((tmp_path / "certificate.json").read_text())
    assert certificate["optimal"] and main(["verify", str(tmp_path / "certificate.json")]) == 0
    capsys.readouterr()
    for bad in (["--method", "orbits", "--sift", "0"], ["--method", "orbits", "--sift", "1.5"], ["--sift", "0.3"]):
        assert main([*argv, *bad]) == 2
        captured = capsys.readouterr()
        assert captured.out == "" and len(captured.err.strip().splitlines()) == 1 and "sift" in captured.err
