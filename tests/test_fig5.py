"""The Fig. 5 series, the hunt task, and the exact certificates of fractional optima under proofs/."""

import copy
import json
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from tumcheck.errors import InputError
from tumcheck.fig5 import (
    FIG5_CASES,
    certify_fractional,
    fig5_series,
    hunt_boundary,
    hunt_cost,
    hunt_model,
    hunt_specs,
    hunt_task,
    verify_fractional_certificate,
)
from tumcheck.lattice import TriangleSpace
from tumcheck.solve import build_model

PROOFS = sorted((Path(__file__).resolve().parent.parent / "proofs").glob("fractional-*.json"))
SMALL_SPEC = {
    "shape": [2, 2, 1],
    "max_edge_sq": 3,
    "boundary": "rect:1x1+1+1",
    "conormal": "up",
    "perturbation": {"kind": "relative", "scale": 1.0},
    "seed": 0,
}


def test_there_are_certificates_to_check():
    assert len(PROOFS) >= 1


@pytest.mark.parametrize("path", [p for p in PROOFS if p.stat().st_size < 200_000], ids=lambda p: p.name)
def test_certificate_re_verifies(path):
    certificate = json.loads(path.read_text())
    check = verify_fractional_certificate(certificate)
    assert check.ok, check.reasons
    assert check.n_fractional == len(certificate["fractional"]) > 0
    assert check.support_rank == check.n_fractional
    assert check.objective == Fraction(certificate["objective"])
    # The ILP optimum recorded beside it is strictly worse: a genuine integrality gap.
    assert certificate["ilp"]["ilp_status"] == "optimal"
    assert certificate["ilp"]["ilp_objective"] > float(check.objective) + 1e-6


@pytest.mark.heavy
@pytest.mark.parametrize("path", [p for p in PROOFS if p.stat().st_size >= 200_000], ids=lambda p: p.name)
def test_large_certificate_re_verifies(path):
    check = verify_fractional_certificate(path)
    assert check.ok, check.reasons


@pytest.fixture(scope="module")
def small_certificate():
    smallest = min(PROOFS, key=lambda p: p.stat().st_size, default=None)
    return json.loads(smallest.read_text()) if smallest else certify_fractional(SMALL_SPEC)


def _tampered(certificate, edit):
    changed = copy.deepcopy(certificate)
    edit(changed)
    return verify_fractional_certificate(changed)


def test_tampered_dual_is_rejected(small_certificate):
    def bump_dual(c):
        row = next(iter(c["dual"]))
        c["dual"][row] = str(Fraction(c["dual"][row]) + Fraction(1, 7))

    check = _tampered(small_certificate, bump_dual)
    assert not check.ok and any("Lagrangian bound" in r or "reduced cost" in r for r in check.reasons)


def test_tampered_vertex_is_rejected(small_certificate):
    def shift_vertex(c):
        col = next(iter(c["fractional"]))
        c["vertex"][col] = "1/3"

    check = _tampered(small_certificate, shift_vertex)
    assert not check.ok and any("D x =" in r for r in check.reasons)


def test_tampered_cost_is_rejected(small_certificate):
    def cheaper(c):
        j = int(next(iter(c["fractional"])))
        c["cost"]["numerators"][j] -= 1000

    check = _tampered(small_certificate, cheaper)
    assert not check.ok


def test_certificate_for_another_instance_is_rejected(small_certificate):
    def other_space(c):
        c["instance"]["max_edge_sq"] = 2

    check = _tampered(small_certificate, other_space)
    assert not check.ok and any("differs" in r or "entries for" in r for r in check.reasons)


def test_certify_then_verify_round_trip():
    certificate = certify_fractional(SMALL_SPEC, ilp_time_limit=120)
    assert verify_fractional_certificate(json.loads(json.dumps(certificate))).ok
    assert certificate["fractional"] and all(v["value"] == "1/2" for v in certificate["fractional"].values())


def test_integral_instance_is_not_certified():
    spec = dict(SMALL_SPEC, perturbation={"kind": "none", "scale": 0.0})
    with pytest.raises(ValueError, match="nothing to certify"):
        certify_fractional(spec)


# ------------------------------------------------------------------ hunt
def test_hunt_task_is_plain_data_and_deterministic():
    first = hunt_task(SMALL_SPEC)
    second = hunt_task(SMALL_SPEC)
    json.dumps(first)
    timing = ("seconds", "build_seconds", "solve_seconds")
    assert {k: v for k, v in first.items() if k not in timing} == {k: v for k, v in second.items() if k not in timing}
    assert first["status"] == "optimal" and not first["integral"] and first["vertex_proved"]
    assert first["n_fractional"] == 45 and first["fractional_values"] == ["1/2"]


def test_hunt_task_reports_bad_boundaries():
    result = hunt_task({"shape": [1, 1, 0], "max_edge_sq": 2, "boundary": "rect:1x1", "conormal": "up", "seed": 0})
    assert result["status"] == "bad_input" and "conormal 'up'" in result["message"]


def test_hunt_costs_are_seeded_and_exact():
    model, numerators, denominator = hunt_model(SMALL_SPEC)
    space = TriangleSpace(tuple(SMALL_SPEC["shape"]), SMALL_SPEC["max_edge_sq"])
    plain = build_model(space, hunt_boundary(space, SMALL_SPEC["boundary"], SMALL_SPEC["conormal"]))
    w = plain.cost
    assert denominator == 10**6 and (model.cost == numerators / denominator).all()
    assert (hunt_cost(plain, SMALL_SPEC["perturbation"], 0) == numerators).all()  # same seed, same cost
    assert (hunt_cost(plain, SMALL_SPEC["perturbation"], 1) != numerators).any()
    # Relative perturbations keep zero weights at zero and stay within [0, 2] times the weight.
    assert (numerators[w == 0] == 0).all()
    assert (numerators >= 0).all() and (numerators <= 2 * w * denominator + 1).all()
    additive = hunt_cost(plain, {"kind": "additive", "scale": 0.1}, 0)
    assert (additive >= np.round(w * denominator)).all() and (additive[w == 0] > 0).any()
    with pytest.raises(InputError, match="unknown perturbation kind"):
        hunt_cost(plain, {"kind": "gaussian", "scale": 1.0}, 0)


def test_hunt_grid_levels():
    small = hunt_specs("small", seeds=range(2))
    assert small and all(
        {"shape", "max_edge_sq", "boundary", "conormal", "perturbation", "seed"} <= s.keys() for s in small
    )
    unperturbed = [s for s in small if s["perturbation"]["kind"] == "none"]
    assert unperturbed and all(s["seed"] == 0 for s in unperturbed)
    with pytest.raises(InputError, match="unknown hunt level"):
        hunt_specs("huge")


def test_saddle_boundary_is_not_planar():
    space = TriangleSpace((2, 2, 2), 3)
    boundary = hunt_boundary(space, "saddle:2", "above")
    z = space.points[boundary.segment_points.ravel()][:, 2]
    assert z.min() == 0 and z.max() == 1
    with pytest.raises(InputError, match="unknown conormal rule"):
        hunt_boundary(space, "saddle:2", "sideways")


# ---------------------------------------------------------------- series
def test_series_of_the_two_smallest_cases(tmp_path):
    cases = [c for c in FIG5_CASES if c["name"] in ("flat-2x2", "cup-2x2")]
    rows = fig5_series(tmp_path, cases)
    flat, cup = rows
    assert flat["status"] == cup["status"] == "optimal"
    assert flat["integral"] and cup["integral"] and flat["vertex_proved"]
    assert abs(flat["objective"]) < 1e-9 and cup["objective"] > 0
    assert flat["mesh"]["euler_characteristic"] == 1 and flat["mesh"]["boundary_matches"] is True
    for row in rows:
        for key in ("picture", "obj", "ply"):
            assert (tmp_path / row[key]).stat().st_size > 0
    text = (tmp_path / "fig5.md").read_text()
    assert "| flat-2x2 |" in text and "integral" in text
    assert json.loads((tmp_path / "fig5.json").read_text())[1]["name"] == "cup-2x2"


def test_cli_reproduce_fig5(tmp_path, capsys):
    from tumcheck.cli import main

    assert main(["reproduce", "fig5", "--out", str(tmp_path), "--cases", "flat-2x2", "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "flat-2x2" in out and "integral" in out and (tmp_path / "flat-2x2.png").exists()
    assert main(["reproduce", "fig5", "--out", str(tmp_path), "--cases", "nope", "--no-progress"]) == 2


def test_cli_solve_writes_surface_and_reports(tmp_path, capsys):
    from tumcheck.cli import main

    args = ["solve", "--shape", "2", "2", "1", "--max-edge-sq", "3", "--boundary", "rect:1x1+1+1", "--conormal", "up"]
    assert main([*args, "--out", str(tmp_path), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "integral: every entry" in out and "expected 1248 rows x 5120 columns" in out
    data = json.loads((tmp_path / "result.json").read_text())
    assert data["integral"] and data["mesh"]["boundary_matches"]
    for name in ("surface.obj", "surface.ply", "surface.png"):
        assert (tmp_path / name).exists()
    assert main([*args, "--max-memory", "0.01", "--quiet"]) == 2
    assert "refusing to build: estimated" in capsys.readouterr().err
    space = ["solve", "--shape", "4", "4", "0", "--max-edge-sq", "2", "--drop-flat-folds"]
    assert main([*space, "--boundary", "rect:2x2+1+1", "--conormal", "outward", "--quiet"]) == 1
    assert "infeasible" in capsys.readouterr().out
