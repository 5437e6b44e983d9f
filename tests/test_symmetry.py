"""The orbit LP (tumcheck.symmetry): exact invariance checks, the same optimum, the ordinary certificate."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tumcheck.boundary import parse_boundary
from tumcheck.cli import main
from tumcheck.lattice import TriangleSpace
from tumcheck.optimality import optimality_certificate, verify_optimality_certificate
from tumcheck.solve import build_model, solve_lp
from tumcheck.symmetry import lattice_maps, model_symmetries, orbit_model, solve_symmetric


def _model(shape, max_edge_sq, boundary, conormal="up", energy="willmore", **options):
    space = TriangleSpace(shape, max_edge_sq)
    return build_model(space, parse_boundary(space, boundary, conormal), energy, **options)


def test_every_lattice_map_is_a_permutation_of_the_box():
    space = TriangleSpace((3, 3, 1), 2)
    for name, point_map in lattice_maps(space).items():
        assert sorted(point_map.tolist()) == list(range(space.n_points)), name
        assert np.array_equal(space.points[point_map][:, 2], space.points[:, 2]), name  # the vertical is kept


@pytest.mark.parametrize(
    "case",
    [((4, 4, 2), 5, "circle:2"), ((4, 4, 2), 5, "rect:4x4"), ((3, 3, 2), 5, "rect:1x1+1+1@1")],
    ids=["circle", "square", "small square"],
)
def test_the_orbit_lp_has_the_full_lps_optimum_and_a_certified_vertex(case):
    shape, max_edge_sq, boundary = case
    model = _model(shape, max_edge_sq, boundary)
    group = model_symmetries(model)
    assert group.names[:3] == ["rotate 90", "rotate 180", "rotate 270"]
    assert group.n_column_orbits < model.n_cols / 3.5
    full = solve_lp(model)
    result = solve_symmetric(model, gap=False, group=group)
    assert result.status == "optimal" and result.objective == pytest.approx(full.objective, rel=1e-9)
    assert result.integrality.vertex_proved
    spec = {"shape": list(shape), "max_edge_sq": max_edge_sq, "boundary": boundary, "conormal": "up"}
    cert = optimality_certificate(result, spec)
    check = verify_optimality_certificate(json.loads(json.dumps(cert)))
    assert check.ok and check.optimal
    # The dual is symmetric: constant on every row orbit.
    dual = result.dual
    for orbit in range(0, group.n_row_orbits, max(1, group.n_row_orbits // 50)):
        assert np.ptp(dual[group.row_orbit == orbit]) == 0


def test_the_orbit_lp_is_the_reduction_of_the_module_docstring():
    model = _model((2, 2, 1), 5, "rect:2x2")
    group = model_symmetries(model)
    reduced = orbit_model(model, group)
    assert reduced.matrix.shape == (group.n_row_orbits, group.n_column_orbits)
    assert reduced.column_sizes.sum() == model.n_cols and reduced.row_sizes.sum() == model.n_rows
    assert reduced.cost.sum() == pytest.approx(model.cost.sum())
    # The orbit average of a point of P satisfies the orbit rows, at the same cost.
    x = solve_lp(model).x
    z = np.bincount(group.column_orbit, weights=x) / reduced.column_sizes
    assert np.abs(reduced.matrix @ z - reduced.rhs).max() < 1e-9
    assert reduced.cost @ z == pytest.approx(model.cost @ x, rel=1e-12)


def test_a_model_without_symmetry_is_solved_all_the_same():
    model = _model((3, 3, 1), 5, "rect:2x3")  # a 2 x 3 rectangle in a 3 x 3 box: no lattice map keeps it
    group = model_symmetries(model)
    assert group.names == [] and group.n_column_orbits == model.n_cols
    assert all("not invariant" in reason or "not a column" in reason for reason in group.rejected.values())
    result = solve_symmetric(model, gap=False, group=group)
    assert result.objective == pytest.approx(solve_lp(model).objective, rel=1e-9)


def test_costs_that_break_the_symmetry_are_caught():
    model = _model((4, 4, 2), 5, "circle:2")
    cost = model.cost.copy()
    cost[model.n_triangle_columns + 7] += 1e-9  # one quadrangle, slightly dearer
    group = model_symmetries(model.with_cost(cost))
    assert group.names == [] and group.rejected["rotate 90"] == "the costs are not invariant"


def test_a_fractional_optimum_goes_on_to_branch_and_cut():
    """Willmore + 0.1 area around an outward unit square: every optimal LP vertex is fractional, LP < ILP."""
    model = _model((3, 3, 3), 5, "rect:1x1+1+1@1", "outward", "willmore+area", area_weight=0.1)
    lp = solve_symmetric(model, gap=False)
    assert lp.status == "optimal" and not lp.integrality.integral and lp.integrality.vertex_proved
    assert lp.objective == pytest.approx(22.4657564991, abs=1e-8)  # the LP optimum (README)
    integer = solve_symmetric(model, ilp=True)
    assert integer.status == "optimal" and integer.integrality.integral and integer.mip["nodes"] >= 0
    assert round(integer.objective, 5) == 22.55333  # the ILP optimum (README), above the LP's
    assert integer.gap is not None and integer.gap.lp_objective == pytest.approx(lp.objective, rel=1e-9)


def test_a_time_limit_returns_a_result_not_an_exception():
    model = _model((4, 4, 2), 5, "circle:2")
    result = solve_symmetric(model, time_limit=0.0)
    assert result.status == "time_limit" and result.x is None and "time limit" in result.message


def test_cli_symmetric_method_writes_the_ordinary_certificate(tmp_path, capsys):
    out = tmp_path / "sym"
    argv = ["solve", "--shape", "4", "4", "2", "--max-edge-sq", "5", "--boundary", "circle:2", "--conormal", "up"]
    assert main([*argv, "--method", "symmetric", "--ilp", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert (
        "orbit LP of 4 lattice symmetries" in printed and "certified: ILP (8): an integral point of cost 38" in printed
    )
    assert main(["verify", str(out / "certificate.json")]) == 0
    assert capsys.readouterr().out.startswith("OK: ILP (8)")
    assert main([*argv, "--method", "symmetric", "--formulation", "B"]) == 2
    assert "method 'symmetric' solves the D formulation" in capsys.readouterr().err


def test_reflections_compose_with_the_reversal_of_orientations():
    """Inward conormals around a square: a group of order 4 with two mirrors (the diagonals), and the same LP."""
    model = _model((2, 2, 1), 5, "rect:2x2", "inward")
    group = model_symmetries(model)
    assert group.names == ["rotate 180", "mirror x=y", "mirror x=-y"] and group.order == 4
    assert set(group.rejected) == {"rotate 90", "rotate 270", "mirror x", "mirror y"}
    result = solve_symmetric(model, gap=False, group=group)
    assert result.objective == pytest.approx(solve_lp(model).objective, rel=1e-9)
    assert verify_optimality_certificate(
        optimality_certificate(
            result, {"shape": [2, 2, 1], "max_edge_sq": 5, "boundary": "rect:2x2", "conormal": "inward"}
        )
    ).ok


def test_the_memory_estimate_falls_with_the_groups_order_and_is_checked_again_once_the_group_is_known():
    from tumcheck.errors import InputError
    from tumcheck.methods import solve_by_method
    from tumcheck.solve import estimate_memory
    from tumcheck.symmetry import estimate_symmetric_memory, largest_group_order

    space = TriangleSpace((4, 4, 2), 5)
    sizes = [estimate_symmetric_memory(space, order).gigabytes for order in (1, 2, 4, 8)]
    assert sizes == sorted(sizes, reverse=True) and largest_group_order(space) == 8
    assert estimate_symmetric_memory(space).gigabytes == sizes[-1]
    assert sizes[0] > estimate_memory(space).gigabytes > sizes[-1]  # order 1 is the full LP, kept beside its model
    boundary = parse_boundary(space, "circle:2", "up")  # 4 rotations: the mirrors are rejected
    between = (sizes[2] + sizes[3]) / 2
    with pytest.raises(InputError, match=r"refusing to build: estimated .* about 0\.\d\d GB, above the limit"):
        solve_by_method(space, boundary, method="symmetric", max_memory=between)
    assert solve_by_method(space, boundary, method="symmetric", max_memory=sizes[2] * 1.01).objective == 38.0


def test_branch_and_cut_on_the_full_model_is_refused_when_it_does_not_fit():
    from tumcheck.errors import InputError
    from tumcheck.solve import estimate_memory
    from tumcheck.symmetry import estimate_symmetric_memory

    model = _model((3, 3, 3), 5, "rect:1x1+1+1@1", "outward", "willmore+area", area_weight=0.1)
    fits = estimate_symmetric_memory(model.space, order=1).gigabytes
    assert fits < estimate_memory(model.space, ilp=True).gigabytes
    assert solve_symmetric(model, gap=False, max_memory=fits).status == "optimal"  # the LP alone fits
    with pytest.raises(InputError, match="refusing to build"):
        solve_symmetric(model, ilp=True, max_memory=fits)


def test_cli_symmetric_method_refuses_a_space_too_large_with_its_estimate(capsys):
    argv = ["solve", "--shape", "10", "10", "5", "--max-edge-sq", "13", "--boundary", "circle:5", "--conormal", "up"]
    assert main([*argv, "--method", "symmetric", "--max-memory", "24"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and "refusing to build" in lines[0] and "above the limit of 24 GB" in lines[0]
