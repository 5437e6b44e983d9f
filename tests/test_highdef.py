"""The hemisphere experiment (tumcheck.highdef): solved, certified, tabled and drawn."""

import json

import pytest

from tumcheck.highdef import SMOOTH_HEMISPHERE, reproduce_highdef, shipped_rows
from tumcheck.optimality import verify_optimality_certificate


def test_reproduce_highdef_certifies_every_optimum(tmp_path):
    cases = [("circle:2", (4, 4, 2), 5), ("rect:2x2", (2, 2, 1), 5)]
    summary = reproduce_highdef(tmp_path, cases=cases, proofs=None)
    circle, square = summary["rows"]
    assert circle["proven"] and circle["ilp"] == pytest.approx(38.0) and square["ilp"] == pytest.approx(17.0)
    assert circle["ratio"] == pytest.approx(38.0 / SMOOTH_HEMISPHERE) and square["ratio"] is None
    for row in summary["rows"]:
        check = verify_optimality_certificate(tmp_path / row["certificate"])
        assert check.ok and check.optimal and check.integral
    text = (tmp_path / "highdef.md").read_text()
    assert "| circle:2 | (4, 4, 2) | 5 | 302,240 | 38 | 6.048 | yes |" in text
    assert "no smooth reference" in text and "![" in text and (tmp_path / "hemisphere.png").stat().st_size > 0
    assert json.loads((tmp_path / "highdef.json").read_text())[0]["boundary"] == "circle:2"


def test_a_tampered_shipped_certificate_is_reported_not_proven(tmp_path):
    proofs = tmp_path / "proofs"
    proofs.mkdir()
    reproduce_highdef(tmp_path / "run", cases=[("rect:2x2", (2, 2, 1), 5)], proofs=None)
    cert = json.loads((tmp_path / "run" / "certificates" / "rect2x2-2x2x1-k5.json").read_text())
    cert["objective"] = "18"
    (proofs / "optimal-tampered.json").write_text(json.dumps(cert))
    (row,) = shipped_rows(proofs)
    assert not row["proven"] and row["ilp"] is None and row["certified"].startswith("REJECTED: the recorded objective")


@pytest.mark.heavy
def test_cli_reproduce_highdef(tmp_path, capsys):
    from tumcheck.cli import main

    assert main(["reproduce", "highdef", "--out", str(tmp_path), "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "circle:3 in (6, 6, 3), max_edge_sq 9: ILP 40.62106282 = 6.465 x 2π, proven (shipped" in printed
    assert "circle:4 in (8, 8, 4), max_edge_sq 5: ILP 68 = 10.823 x 2π, proven (shipped" in printed
    assert "circle:5 in (10, 10, 5), max_edge_sq 5: ILP 77.7831872 = 12.380 x 2π, proven (shipped" in printed
    for name in ("optimal-hemisphere-r3-k9.json", "optimal-hemisphere-r4-k5.json", "optimal-hemisphere-r5-k5.json"):
        assert (tmp_path / "certificates" / name).exists()
