"""Optimal faces: exact duals, complete enumeration against direction sampling, exact vertex checks, bad input."""

from fractions import Fraction

import numpy as np
import pytest
import scipy.sparse as sp

from tumcheck.boundary import rectangle
from tumcheck.errors import InputError
from tumcheck.faces import exact_vertex_check, explore_face, face_vertices_exact
from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import LabelledMatrix
from tumcheck.solve import build_model, model_from_matrix, solve_ilp, solve_lp

# Two triangles abc and def joined by the edge cd: the perfect matching polytope's relaxation
# {x >= 0, x(delta(v)) = 1} has the integral vertex {ab, cd, ef} and the fractional one with 1/2 on
# both triangles.  Edges: ab, bc, ca, de, ef, fd, cd; rows: a, b, c, d, e, f.
EDGES = [(0, 1), (1, 2), (2, 0), (3, 4), (4, 5), (5, 3), (2, 3)]


def two_triangles(cost):
    rows = [v for e in EDGES for v in e]
    cols = [j for j, _ in enumerate(EDGES) for _ in range(2)]
    matrix = sp.csc_array((np.ones(len(rows), dtype=np.int8), (rows, cols)), shape=(6, len(EDGES)))
    labelled = LabelledMatrix(matrix, "B", TriangleSpace((1, 1, 1), 2))
    return model_from_matrix(labelled, [1] * 6, cost)


INTEGRAL = {0: Fraction(1), 6: Fraction(1), 4: Fraction(1)}
HALVES = {j: Fraction(1, 2) for j in range(6)}


def test_complete_enumeration_finds_both_vertices_of_a_tied_face():
    face = explore_face(solve_lp(two_triangles([0.0] * 7), keep_basis=True))
    assert face.success and face.method == "complete"
    assert face.objective == 0
    assert {tuple(sorted(v.x.items())) for v in face.vertices} == {
        tuple(sorted(INTEGRAL.items())),
        tuple(sorted(HALVES.items())),
    }
    (fractional,) = face.fractional_vertices
    assert fractional.x == HALVES and fractional.denominators == [2]
    assert face.dimension_bound == 1  # 7 free columns, rank 6


def test_directions_find_the_same_vertices_when_enumeration_is_off():
    face = explore_face(solve_lp(two_triangles([0.0] * 7), keep_basis=True), enumeration_limit=0, directions=5)
    assert face.method == "sampled" and face.n_lps >= 1
    assert {tuple(sorted(v.x.items())) for v in face.vertices} == {
        tuple(sorted(INTEGRAL.items())),
        tuple(sorted(HALVES.items())),
    }


def test_a_cost_on_the_joining_edge_leaves_only_the_fractional_vertex():
    # cd costs 1: the halves (cost 0) are the unique optimum, and the face is a single point.
    face = explore_face(solve_lp(two_triangles([0.0] * 6 + [1.0]), keep_basis=True))
    assert face.objective == 0 and face.complete
    assert [v.x for v in face.vertices] == [HALVES]


def test_exact_duals_use_the_exact_rationals_of_the_float_costs():
    cost = [0.1] * 7  # 0.1 is not 1/10 in float64; the exact objective is 3 * Fraction(0.1)
    face = explore_face(solve_lp(two_triangles(cost), keep_basis=True))
    assert face.objective == 3 * Fraction(0.1) != Fraction(3, 10)
    assert all(v.objective == face.objective for v in face.vertices)


def test_exact_vertex_check_rejects_a_midpoint_and_an_infeasible_point():
    model = two_triangles([0.0] * 7)
    assert exact_vertex_check(model, HALVES) == []
    assert exact_vertex_check(model, INTEGRAL) == []
    midpoint = {j: (INTEGRAL.get(j, 0) + HALVES.get(j, 0)) / 2 for j in range(7)}
    midpoint = {j: v for j, v in midpoint.items() if v}
    assert any("rank" in r for r in exact_vertex_check(model, midpoint))
    broken = {**HALVES, 0: Fraction(1, 3)}
    assert any("row" in r for r in exact_vertex_check(model, broken))


def test_face_vertices_exact_reports_an_empty_face():
    model = two_triangles([0.0] * 7)
    # Fixing ab and bc both to 1 violates row b.
    assert face_vertices_exact(model, np.arange(2, 7), {0: Fraction(1), 1: Fraction(1)}) == ([], 0)


def test_lattice_face_vertices_are_optimal_and_integral_for_a_cup():
    space = TriangleSpace((2, 2, 1), 2)
    model = build_model(space, rectangle(space, 2, 2, conormal="up"))
    lp = solve_lp(model, keep_basis=True)
    face = explore_face(lp, directions=3)
    assert face.success and face.objective == Fraction(18)
    assert all(v.integral for v in face.vertices)
    assert face.summary().splitlines()[0] == face.message


def test_bad_input_is_one_line_with_the_reason():
    space = TriangleSpace((2, 2, 1), 2)
    model = build_model(space, rectangle(space, 2, 2, conormal="up"))
    with pytest.raises(InputError, match="needs the optimal basis"):
        explore_face(solve_lp(model))
    with pytest.raises(InputError, match="not an ILP"):
        explore_face(solve_ilp(model))
    infeasible = model_from_matrix(two_triangles([0.0] * 7).matrix, [3, 1, 1, 1, 1, 1], [0.0] * 7)
    with pytest.raises(InputError, match="optimal LP result; this one is infeasible"):
        explore_face(solve_lp(infeasible, keep_basis=True))
    with pytest.raises(InputError, match="SolveResult"):
        explore_face({"status": "optimal"})


def test_face_task_records_the_listed_fields():
    from tumcheck.fig5 import face_task

    spec = {"shape": [3, 3, 1], "max_edge_sq": 3, "boundary": "rect:1x1+1+1@0", "conormal": "up", "energy": "willmore"}
    result = face_task(spec)
    assert result["status"] == "optimal" and result["n_cols"] == 12000
    face = result["face"]
    for key in ("n_free", "support", "vertices", "fractional_vertices", "complete", "dimension_bound"):
        assert key in face
    assert face["success"] and face["vertices"] >= 1 and result["solve_seconds"] >= 0


def test_cli_solve_explore_face(capsys, tmp_path):
    from tumcheck.cli import main

    argv = ["solve", "--shape", "2", "2", "1", "--max-edge-sq", "2", "--boundary", "rect:2x2", "--conormal", "up"]
    assert main([*argv, "--explore-face", "3", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "optimal face explored by" in out and "distinct, " in out and "LP optimum (exact): 18" in out
    assert main([*argv, "--explore-face", "3", "--ilp"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--explore-face" in err[0]


def test_cli_sweep_hunt_faces_builds_the_face_grid():
    from tumcheck.cli import build_parser
    from tumcheck.cli.sweep import _sweep_of

    args = build_parser().parse_args(["sweep", "hunt", "--faces", "--out", "unused"])
    sweep = _sweep_of(args)
    assert sweep.name == "hunt-faces" and all("energy" in s for s in sweep.specs)
    assert {s.get("area_weight") for s in sweep.specs} == {None, 0.1, 1.0}


def test_the_fig5_unperturbed_data_backs_its_write_up():
    import json
    import re
    from pathlib import Path

    proofs = Path(__file__).resolve().parent.parent / "proofs"
    data = json.loads((proofs / "data" / "fig5-unperturbed.json").read_text())
    explored = [r for r in data["instances"] if r.get("face")]
    assert explored and all(r["status"] in ("optimal", "uncertified") for r in explored)
    # An "ILP = LP" row is backed by an integral optimal vertex on an exactly determined (and, through
    # column generation, certified) face.
    for r in explored:
        if r["ilp_equals_lp"]:
            assert r["face"]["success"] and r["face"]["integral_vertices"] > 0 and r.get("certified", True)
    for level, totals in data["levels"].items():
        rows = [r for r in explored if r["level"] == level]
        assert totals["faces_explored"] == len(rows)
        assert totals["with_fractional_vertex"] == sum(r["face"]["fractional_vertices"] > 0 for r in rows)
    assert any(r["n_cols"] >= 10_000_000 and r.get("certified") for r in explored)  # the hunt reaches 10 M
    text = (proofs / "fig5-unperturbed.md").read_text()
    assert "data/fig5-unperturbed.json" in text and "is reproduced" in text
    # Every certificate the write-up names exists; a fractional face without an integral vertex found is
    # the strict gap, whose certificate is for that very instance.
    for name in re.findall(r"`((?:tie|gap)-[\w-]+\.json)`", text):
        assert (proofs / name).exists(), name
    fractional = [r for r in explored if r["face"]["fractional_vertices"]]
    assert fractional
    gaps = {
        json.dumps(json.loads(p.read_text())["instance"].get("spec"), sort_keys=True) for p in proofs.glob("gap-*.json")
    }
    for r in fractional:
        if not r["ilp_equals_lp"]:
            assert json.dumps(r["spec"], sort_keys=True) in gaps
