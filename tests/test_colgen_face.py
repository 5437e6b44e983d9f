"""Faces through column generation: exact outside pricing, the exact simplex past float ties, certificates."""

import json
from fractions import Fraction

import numpy as np
import pytest

from tumcheck.boundary import parse_boundary
from tumcheck.colgen.certificates import exact_outside_pricing
from tumcheck.colgen.costs import QuadrangleCosts
from tumcheck.colgen.face import explore_colgen_face
from tumcheck.colgen.fans import EdgeFans
from tumcheck.exact_simplex import exact_primal_simplex
from tumcheck.faces import exact_cost, exact_vertex_check, explore_face, reduced_costs
from tumcheck.lattice import TriangleSpace
from tumcheck.solve import build_model, solve_lp
from tumcheck.verify import verify


def _full_outside(space, boundary, y, ids):
    """Negative and zero counts and the least reduced cost of the full model's quadrangles outside ``ids``."""
    full = build_model(space, boundary)
    d = reduced_costs(full, exact_cost(full), y)
    outside = np.setdiff1d(np.arange(full.n_cols - space.n_oriented), ids)
    values = [d[space.n_oriented + q] for q in outside.tolist()]
    return sum(v < 0 for v in values), sum(v == 0 for v in values), min(values)


@pytest.mark.parametrize("shake", [0, 1, 2])
def test_exact_outside_pricing_agrees_with_the_full_models_reduced_costs(shake):
    space = TriangleSpace((3, 3, 1), max_edge_sq=3)
    boundary = parse_boundary(space, "rect:1x1+1+1@0", "up")
    found = explore_colgen_face(space, boundary)
    assert found.certified
    y = list(found.face.dual)
    rng = np.random.default_rng(shake)
    for i in rng.choice(len(y), size=40 * shake, replace=False):
        y[i] += Fraction(int(rng.integers(-5, 6)), 7)  # other duals: some quadrangles go negative
    fans = EdgeFans(space)
    pricing = exact_outside_pricing(fans, QuadrangleCosts(fans), y, found.quadrangle_ids)
    negative, zero, least = _full_outside(space, boundary, y, found.quadrangle_ids)
    assert (pricing.negative, pricing.zero, pricing.least) == (negative, zero, least)
    assert pricing.negative_ids.size == negative
    assert pricing.proves_optimal == (negative == 0)
    if shake:
        assert negative > 0  # the check can fail


def test_exact_simplex_reaches_the_exact_optimum_from_another_costs_basis():
    space = TriangleSpace((2, 2, 1), 2)
    model = build_model(space, parse_boundary(space, "rect:2x2", "up"))
    rng = np.random.default_rng(3)
    other = solve_lp(model.with_cost(model.cost + rng.random(model.n_cols) * 5), keep_basis=True)
    cost = exact_cost(model)
    result = exact_primal_simplex(model, other.basis, cost)
    assert result.optimal and result.pivots > 0
    assert exact_vertex_check(model, result.x) == []
    truth = explore_face(solve_lp(model, keep_basis=True), dual_only=True)
    assert result.objective == truth.objective


def test_exact_simplex_gives_up_honestly_when_out_of_pivots():
    space = TriangleSpace((2, 2, 1), 2)
    model = build_model(space, parse_boundary(space, "rect:2x2", "up"))
    other = solve_lp(model.with_cost(model.cost + np.arange(model.n_cols) % 7), keep_basis=True)
    result = exact_primal_simplex(model, other.basis, exact_cost(model), max_pivots=0)
    assert not result.optimal and result.objective is None and "pivots" in result.message


@pytest.mark.heavy
def test_colgen_tie_certificate_is_verified_and_tampering_is_caught(tmp_path):
    from tumcheck.cli import main

    out = tmp_path / "cg"
    argv = ["solve", "--shape", "3", "3", "1", "--max-edge-sq", "6", "--boundary", "rect:1x1+1+1@0"]
    argv += ["--conormal", "outward", "--method", "colgen", "--explore-face", "10", "--no-gap", "--out", str(out)]
    assert main(argv) == 0
    path = out / "tie-0.json"
    assert verify(path).ok
    cert = json.loads(path.read_text())
    assert cert["instance"]["spec"]["method"] == "colgen"
    dropped = dict(cert, instance=dict(cert["instance"], spec=dict(cert["instance"]["spec"])))
    dropped["instance"]["spec"]["quadrangle_ids"] = cert["instance"]["spec"]["quadrangle_ids"][1:]
    check = verify(dropped)
    assert not check.ok and any("matrix_sha256" in r for r in check.reasons)  # another restricted model


def test_a_colgen_certificates_dual_must_price_the_rest_of_the_dictionary():
    from tumcheck.ties import _outside_reasons

    spec = {"shape": [3, 3, 1], "max_edge_sq": 3, "boundary": "rect:1x1+1+1@0", "conormal": "up"}
    space = TriangleSpace((3, 3, 1), max_edge_sq=3)
    found = explore_colgen_face(space, parse_boundary(space, spec["boundary"], spec["conormal"]))
    spec.update(method="colgen", quadrangle_ids=found.quadrangle_ids.tolist())
    assert _outside_reasons(spec, list(found.face.dual)) == []
    shaken = [v - 1 for v in found.face.dual]  # every quadrangle's reduced cost drops by 2
    assert "price negative" in _outside_reasons(spec, shaken)[0]


def test_colgen_face_task_agrees_with_the_full_models_face():
    from tumcheck.fig5 import face_hunt_data, face_task

    spec = {"shape": [3, 3, 1], "max_edge_sq": 3, "boundary": "rect:1x1+1+1@0", "conormal": "up", "energy": "willmore"}
    full = face_task(spec)
    colgen = face_task({**spec, "method": "colgen"})
    assert colgen["face_of_full_polytope"] and colgen["colgen"]["outside_pricing"]["negative"] == 0
    assert colgen["n_cols"] == full["n_cols"] and colgen["colgen"]["restricted_columns"] < full["n_cols"]
    assert colgen["face"]["objective"] == full["face"]["objective"]  # the same exact LP optimum
    data = face_hunt_data([{"spec": spec, "result": colgen}])
    (row,) = data["instances"]
    assert row["method"] == "colgen" and row["certified"] and row["ilp_equals_lp"]
    uncertified = dict(colgen, face_of_full_polytope=False)
    (row,) = face_hunt_data([{"spec": spec, "result": uncertified}])["instances"]
    assert not row["ilp_equals_lp"]  # a restricted face proves nothing about the whole LP uncertified


def test_the_huge_face_hunt_level_goes_through_column_generation():
    from tumcheck.fig5 import face_specs
    from tumcheck.lattice import TriangleSpace

    specs = face_specs("huge")
    assert specs and all(s["method"] == "colgen" and s["energy"] == "willmore" for s in specs)
    space = TriangleSpace(tuple(specs[0]["shape"]), specs[0]["max_edge_sq"])
    counts = space.dictionary_counts()
    assert 2 * counts.n_triangles + counts.sum_k_sq >= 10_000_000  # oriented triangles and quadrangles: the columns
