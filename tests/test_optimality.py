"""Optimality certificates (tumcheck.optimality): written by `tumcheck solve`, re-checked by `tumcheck verify`."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from test_fig5 import SMALL_SPEC

from tumcheck.boundary import parse_boundary
from tumcheck.cli import main
from tumcheck.lattice import TriangleSpace
from tumcheck.optimality import (
    check_optimality_certificate,
    describe,
    lagrangian_lower_bound,
    optimality_certificate,
    verify_optimality_certificate,
)
from tumcheck.solve import build_model, integrality_gap, solve_lp
from tumcheck.verify import verify

SQUARE = {"shape": [2, 2, 1], "max_edge_sq": 5, "boundary": "rect:2x2", "conormal": "up"}
# A seeded perturbation of the Willmore costs whose LP optimum is half-integral, with LP < ILP.
HUNT = SMALL_SPEC


def _model(spec):
    space = TriangleSpace(tuple(spec["shape"]), spec["max_edge_sq"])
    boundary = parse_boundary(space, spec["boundary"], spec["conormal"])
    return build_model(space, boundary, spec.get("energy", "willmore"), area_weight=spec.get("area_weight"))


@pytest.fixture(scope="module")
def square():
    lp = solve_lp(_model(SQUARE))
    return lp, optimality_certificate(lp, SQUARE)


def test_an_integral_optimum_is_certified_and_verified_from_its_spec(square):
    lp, cert = square
    assert cert["optimal"] and cert["point"]["integral"] and cert["problem"] == "LP relaxation (9)"
    check = verify_optimality_certificate(json.loads(json.dumps(cert)))
    assert check.ok and check.integral and check.optimal
    assert 0 <= check.gap <= 1e-9 * check.objective
    assert check.objective == sum(Fraction(float(lp.model.cost[j])) for j in np.flatnonzero(lp.x > 0.5))
    assert verify(cert).ok and verify(cert).kind == "optimality certificate"


def test_the_bound_is_a_lower_bound_for_any_dual(square):
    """Weak duality, exactly: a shaken dual still bounds the optimum from below, and its bound is recomputed."""
    lp, _ = square
    model = lp.model
    rng = np.random.default_rng(0)
    for _ in range(3):
        k = rng.integers(-(2**20), 2**20, size=model.n_rows)
        bound, negative = lagrangian_lower_bound(model, k, 20)
        assert bound <= Fraction(float(lp.objective)) + Fraction(1, 10**6) and negative > 0


@pytest.mark.parametrize(
    ("field", "change", "reason"),
    [
        ("objective", lambda c: c.update(objective="18"), "recorded objective"),
        ("point", lambda c: c["point"]["support"].pop(next(iter(c["point"]["support"]))), "not in P"),
        ("point", lambda c: c["point"]["support"].update({"0": "1/2"}), "not in P"),
        ("dual", lambda c: c["dual"]["numerators"].update({"0": 2**45}), "recorded lower_bound"),
        ("instance", lambda c: c["instance"]["spec"].update(max_edge_sq=4), "n_cols"),
        ("instance", lambda c: c["instance"]["spec"].update(boundary="rect:1x1+0+0"), "r' differs"),
        ("instance", lambda c: c["instance"]["spec"].update(boundary="rect:2x2+0+0@1"), "cannot be built"),
    ],
)
def test_tampering_is_caught(square, field, change, reason):
    _, cert = square
    tampered = json.loads(json.dumps(cert))
    change(tampered)
    check = verify_optimality_certificate(tampered)
    assert not check.ok and any(reason in r for r in check.reasons), check.reasons


def test_a_claimed_optimum_that_the_bound_does_not_reach_is_rejected(square):
    _, cert = square
    tampered = json.loads(json.dumps(cert))
    tampered["dual"]["numerators"] = {}  # y = 0: L is the fixed columns' cost, far below c.x
    model = _model(SQUARE)
    bound, _ = lagrangian_lower_bound(model, np.zeros(model.n_rows, dtype=np.int64), 40)
    tampered["lower_bound"] = str(bound)
    tampered["gap"] = str(Fraction(tampered["objective"]) - bound)
    check = check_optimality_certificate(tampered, model)
    assert not check.ok and "exceeds the tolerance" in check.reasons[0]


def test_a_fractional_vertex_and_an_ilp_with_a_gap():
    """The LP's fractional vertex is certified optimal; the ILP's point only within the integrality gap."""
    from tumcheck.fig5 import hunt_model

    model = hunt_model(HUNT)[0]
    lp = solve_lp(model)
    assert not lp.integrality.integral
    cert = optimality_certificate(lp, HUNT)
    assert cert["optimal"] and not cert["point"]["integral"]
    check = verify_optimality_certificate(cert)  # rebuilt with the hunt's perturbed costs
    assert check.ok and not check.integral and "vertex by exact rank" in check.checked[0]
    gap, ilp = integrality_gap(model, lp)
    ilp.dual = lp.dual
    cert = optimality_certificate(ilp, HUNT)
    check = verify_optimality_certificate(cert)
    assert check.ok and check.integral and not check.optimal
    assert float(check.gap) == pytest.approx(gap.absolute, abs=1e-8) and gap.absolute > 1e-6
    assert "not certified" in cert["solver_note"]


def test_cli_solve_writes_a_certificate_that_verify_rechecks(tmp_path, capsys):
    out = tmp_path / "sq"
    argv = ["solve", "--shape", "2", "2", "1", "--max-edge-sq", "5", "--boundary", "rect:2x2", "--conormal", "up"]
    assert main([*argv, "--ilp", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "certified: ILP (8): an integral point of cost 17" in printed and "optimal within" in printed
    assert main(["verify", str(out / "certificate.json")]) == 0
    assert "OK: ILP (8): an integral point of cost 17" in capsys.readouterr().out
    cert = json.loads((out / "certificate.json").read_text())
    cert["point"]["support"].popitem()
    (out / "bad.json").write_text(json.dumps(cert))
    assert main(["verify", str(out / "bad.json")]) == 1
    assert capsys.readouterr().out.startswith("REJECTED: the point is not in P")


def test_cli_colgen_certificate_prices_the_whole_dictionary(tmp_path, capsys):
    out = tmp_path / "cg"
    argv = ["solve", "--shape", "3", "3", "1", "--max-edge-sq", "6", "--boundary", "rect:1x1+1+1@0"]
    assert main([*argv, "--conormal", "outward", "--method", "colgen", "--no-gap", "--out", str(out)]) == 0
    assert "certified: LP relaxation (9): an integral point" in capsys.readouterr().out
    path = out / "certificate.json"
    check = verify_optimality_certificate(path)
    assert check.ok and check.optimal and "outside the restricted model" in check.checked[1]
    cert = json.loads(path.read_text())
    assert cert["instance"]["spec"]["method"] == "colgen"
    # The restricted model's duals with a flag's dual raised: quadrangles outside now price negative.
    row = max(cert["dual"]["numerators"], key=lambda i: abs(cert["dual"]["numerators"][i]))
    cert["dual"]["numerators"][row] += 2**44
    check = verify_optimality_certificate(cert)
    assert not check.ok and any("recorded lower_bound" in r for r in check.reasons)


def test_a_rebuild_too_large_for_this_machine_is_refused_up_front(square, capsys, tmp_path):
    _, cert = square
    big = json.loads(json.dumps(cert))
    big["instance"]["spec"].update(shape=[200, 200, 200], max_edge_sq=9)
    path = tmp_path / "big.json"
    path.write_text(json.dumps(big))
    assert main(["verify", str(path)]) == 2
    err = capsys.readouterr().err
    assert "refusing to build: estimated" in err and len(err.strip().splitlines()) == 1


def test_colgen_ilp_from_branch_and_cut_is_bounded_by_its_lp_relaxation():
    """Willmore + 0.1 area around an outward unit square: every optimal LP vertex is fractional, LP < ILP."""
    from tumcheck.colgen import solve_ilp_colgen

    spec = {"shape": [3, 3, 3], "max_edge_sq": 5, "boundary": "rect:1x1+1+1@1", "conormal": "outward"}
    spec.update(energy="willmore+area", area_weight=0.1)
    space = TriangleSpace((3, 3, 3), 5)
    boundary = parse_boundary(space, spec["boundary"], spec["conormal"])
    ilp = solve_ilp_colgen(space, boundary, "willmore+area", area_weight=0.1)
    assert ilp.status == "optimal" and ilp.mip["nodes"] >= 0 and ilp.dual is not None
    spec.update(method="colgen", quadrangle_ids=ilp.details["quadrangle_ids"].tolist())
    cert = optimality_certificate(ilp, spec)
    check = verify_optimality_certificate(cert)
    assert check.ok and check.integral and not check.optimal
    assert float(check.lower_bound) == pytest.approx(22.4657564991, abs=1e-8)  # the LP optimum (README)
    assert "not certified" in cert["solver_note"]


def test_a_spec_that_does_not_rebuild_the_result_is_refused():
    from tumcheck.colgen import solve_colgen

    space = TriangleSpace((2, 2, 1), 5)
    lp = solve_colgen(space, parse_boundary(space, "rect:2x2", "up"))
    spec = dict(SQUARE, method="colgen", quadrangle_ids=lp.details["quadrangle_ids"].tolist(), energy="area")
    with pytest.raises(ValueError, match="does not rebuild"):
        optimality_certificate(lp, spec)


SHIPPED = sorted((Path(__file__).resolve().parent.parent / "proofs").glob("optimal-*.json"))


# What each shipped certificate proves (README, "The Willmore ILP at high definition").
SHIPPED_OPTIMA = {
    "optimal-hemisphere-r3-k9.json": (9_868_208, 40.6210628235),  # HiGHS's LP on the full model
    "optimal-hemisphere-r4-k5.json": (3_257_300, 68.0),  # the orbit LP, then its face (--method symmetric)
    "optimal-hemisphere-r5-k5.json": (6_704_108, 77.7831872045),  # the orbit LP, then its face (--method symmetric)
}


def test_the_shipped_optimality_certificates_are_there():
    assert [p.name for p in SHIPPED] == sorted(SHIPPED_OPTIMA)


@pytest.mark.heavy
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_a_shipped_optimality_certificate_is_verified(path):
    """The hemisphere of radius 3 at max_edge_sq 9 (9.9 M columns), of radii 4 and 5 at 5 (3.3, 6.7 M): ILP optima."""
    check = verify(path)
    assert check.ok and check.kind == "optimality certificate", check.reasons
    cert = json.loads(path.read_text())
    assert cert["problem"] == "ILP (8)" and cert["point"]["integral"] and cert["optimal"]
    columns, value = SHIPPED_OPTIMA[path.name]
    assert cert["instance"]["n_cols"] == columns and round(cert["objective_float"], 10) == value


def test_a_run_stopped_by_its_time_limit_certifies_the_bound_of_its_dual(square):
    """Any dual bounds the LP from below: the certificate of a stopped run holds the bound alone."""
    from dataclasses import replace

    lp, _ = square
    stopped = replace(lp, status="time_limit", message="time limit", x=None, integrality=None, dual=lp.dual / 2)
    cert = optimality_certificate(stopped, SQUARE)
    assert cert["point"] is None and cert["objective"] is None and not cert["optimal"]
    check = verify_optimality_certificate(json.loads(json.dumps(cert)))
    assert check.ok and check.objective is None and len(check.checked) == 1
    assert check.lower_bound < Fraction(17) and check.lower_bound == Fraction(cert["lower_bound"])
    tampered = dict(cert, lower_bound=str(Fraction(cert["lower_bound"]) + 1))
    assert not verify_optimality_certificate(tampered).ok


def test_a_b_formulation_optimum_is_certified_under_its_own_name(tmp_path, capsys):
    out = tmp_path / "b"
    argv = ["solve", "--shape", "2", "2", "1", "--max-edge-sq", "3", "--boundary", "rect:2x2", "--conormal", "up"]
    assert main([*argv, "--formulation", "B", "--energy", "area", "--out", str(out)]) == 0
    assert "certified: LP relaxation of B x = r: an integral point of cost 12" in capsys.readouterr().out
    check = verify_optimality_certificate(out / "certificate.json")
    assert check.ok and check.optimal and check.objective == 12


def test_column_generation_stopped_early_certifies_its_best_masters_bound():
    """Stopped after each round in turn, column generation's extended duals bound the LP, exactly and tightly."""
    from tumcheck.colgen import solve_colgen

    space = TriangleSpace((4, 4, 2), 5)
    boundary = parse_boundary(space, "rect:4x4", "up")
    optimum = solve_colgen(space, boundary)
    assert optimum.status == "optimal" and optimum.details["rounds"] >= 3
    bounds = []
    for rounds in range(1, optimum.details["rounds"]):
        stopped = solve_colgen(space, boundary, max_rounds=rounds)
        assert stopped.status == "iteration_limit" and stopped.x is None and stopped.dual is not None
        spec = dict(SQUARE, shape=[4, 4, 2], boundary="rect:4x4", energy="willmore", method="colgen")
        spec["quadrangle_ids"] = stopped.details["quadrangle_ids"].tolist()
        cert = optimality_certificate(stopped, spec)
        check = verify_optimality_certificate(json.loads(json.dumps(cert)))
        assert check.ok and cert["point"] is None and "outside the restricted model" in check.checked[0]
        # The bound is the best master's optimum (a relaxation of (9)), up to the solver's tolerances.
        assert float(check.lower_bound) == pytest.approx(stopped.details["lower_bound"], abs=1e-8)
        assert check.lower_bound <= Fraction(optimum.objective) + Fraction(1, 10**9)
        bounds.append(check.lower_bound)
    # The best master so far only improves, and the first rounds' bounds are far from the optimum.
    assert bounds == sorted(bounds) and bounds[0] < Fraction(optimum.objective) - 1


def test_a_stopped_dual_far_from_feasible_is_raised_by_coordinate_ascent(square):
    """A noisy dual (many negative reduced costs) bounds little; polished, it bounds more, and still soundly."""
    from dataclasses import replace

    lp, _ = square
    noisy = lp.dual + np.random.default_rng(1).normal(0, 0.01, lp.dual.size)
    stopped = replace(lp, status="time_limit", message="time limit", x=None, integrality=None, dual=noisy)
    cert = optimality_certificate(stopped, SQUARE)
    polish = cert["polish"]
    solver_bound, bound = Fraction(polish["solver_bound"]), Fraction(cert["lower_bound"])
    assert polish["rows_moved"] > 0 and solver_bound < bound <= Fraction(17)
    assert bound > Fraction(15) > Fraction(4) > solver_bound  # 3.41 raised to 15.96
    check = verify_optimality_certificate(json.loads(json.dumps(cert)))
    assert check.ok and check.lower_bound == bound
    assert "raised from 3.4" in describe(cert) and "coordinate ascent" in describe(cert)
