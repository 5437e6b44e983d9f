"""The TU phase table: cells, their proofs and certificates, the Markdown, the command."""

import json

import pytest

from tumcheck.certificate import verify_certificate
from tumcheck.errors import InputError
from tumcheck.phase import phase_cell, phase_specs, phase_table


def cell(shape, k, matrix, drop=False, **extra):
    return phase_cell({"shape": list(shape), "max_edge_sq": k, "matrix": matrix, "drop_flat_folds": drop} | extra)


def test_square_cells_with_cmr_cross_check():
    b = cell((1, 1, 0), 2, "B", cmr=True)
    d = cell((1, 1, 0), 2, "D", cmr=False)
    f = cell((1, 1, 0), 2, "D", True, cmr=True)
    assert (b["rows"], b["cols"], d["rows"], d["cols"], f["cols"]) == (6, 8, 24, 32, 12)
    assert b["verdict"] == "TU" and b["cmr"]["verdict"] == "TU" and b["proof"]
    assert f["verdict"] == "TU" and f["cmr"]["verdict"] == "TU"
    assert d["verdict"] == "NOT TU" and d["violator_size"] == 9 and d["minimal"]
    assert verify_certificate(d["certificate"]).ok


def test_empty_cells_are_tu():
    c = cell((1, 1, 1), 1, "D")
    assert (c["rows"], c["cols"], c["verdict"]) == (0, 0, "TU") and "empty" in c["proof"]


def test_cube_cells():
    b = cell((1, 1, 1), 2, "B", cmr=True)
    assert b["verdict"] == "NOT TU" and b["violator_size"] == 6 and b["cmr"]["verdict"] == "NOT TU"
    f = cell((1, 1, 1), 3, "D", True, cmr=False)
    assert f["violator_size"] == 11 and verify_certificate(f["certificate"]).ok


def test_cells_are_plain_data_and_ignore_the_seed():
    a = cell((1, 1, 1), 2, "D", cmr=False, seed=7)
    b = cell((1, 1, 1), 2, "D", cmr=False, seed=8)
    json.dumps(a)
    strip = lambda c: {k: v for k, v in c.items() if "seconds" not in k and k != "certificate"}  # noqa: E731
    assert strip(a) == strip(b)
    assert a["certificate"] == b["certificate"]


@pytest.mark.parametrize("bad", [{"shape": [1, 1]}, {"matrix": "C"}, {"max_edge_sq": "x"}])
def test_bad_specs_are_named(bad):
    spec = {"shape": [1, 1, 1], "max_edge_sq": 2, "matrix": "D"} | bad
    with pytest.raises((InputError, ValueError), match="shape|matrix|max_edge_sq"):
        phase_cell(spec)


def test_specs_cover_the_paper_spaces():
    specs = phase_specs()
    assert len(specs) == 4 * 5 * 3
    assert {tuple(s["shape"]) for s in specs} == {(1, 1, 0), (1, 1, 1), (2, 2, 1), (2, 2, 2)}


def test_small_table_written_with_verified_certificates(tmp_path):
    cells = phase_table(tmp_path, shapes=[(1, 1, 0), (1, 1, 1)], max_edge_sqs=[1, 2], cmr=False)
    assert len(cells) == 12
    text = (tmp_path / "phase-table.md").read_text()
    assert "| (1, 1, 1) | 2 | 24 x 64 | [NOT TU (6, min)]" in text
    records = json.loads((tmp_path / "phase-table.json").read_text())
    linked = [r["certificate"] for r in records if r["certificate"]]
    assert len(linked) == 4
    for name in linked:
        assert verify_certificate(tmp_path / name).ok


def test_phase_table_command(tmp_path):
    from tumcheck.cli import main

    code = main(["reproduce", "phase-table", "--out", str(tmp_path), "--shapes", "1x1x0", "--max-edge-sq", "2",
                 "--cmr", "always", "--no-progress"])  # fmt: skip
    assert code == 0
    assert "| (1, 1, 0) | 2 | 6 x 8 | TU; CMR TU" in (tmp_path / "phase-table.md").read_text()


@pytest.mark.heavy
def test_full_phase_table(tmp_path):
    """All 60 cells: decided, no disagreement with CMR where it answered, certificates verified."""
    cells = phase_table(tmp_path)
    assert all(c["verdict"] in ("TU", "NOT TU") for c in cells)
    for c in cells:
        if c["cmr"] and c["cmr"]["verdict"] in ("TU", "NOT TU"):
            assert c["cmr"]["verdict"] == c["verdict"], c
    tu = {
        (tuple(c["shape"]), c["max_edge_sq"], c["matrix"], c["drop_flat_folds"]) for c in cells if c["verdict"] == "TU"
    }
    assert all(k == 1 or shape == (1, 1, 0) for shape, k, _, _ in tu)


def test_unknown_cmr_option_is_named():
    import pytest

    from tumcheck.errors import InputError
    from tumcheck.phase import phase_cell

    with pytest.raises(InputError, match="cmr='never'"):
        phase_cell({"shape": [1, 1, 0], "max_edge_sq": 2, "matrix": "D", "cmr": "never"})
