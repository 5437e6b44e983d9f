"""Every TU certificate under proofs/ passes the independent verifier, and the proofs cite them."""

import json
import re
from pathlib import Path

import pytest

from tumcheck.certificate import SCHEMA, verify_certificate

PROOFS = Path(__file__).resolve().parent.parent / "proofs"
# proofs/fractional-*.json are certificates of fractional LP optima (another format), re-checked by the solver's tests;
# proofs/gap-*.json and tie-*.json (strict gaps, ties) by tests/test_ties.py; optimal-*.json (optimal solutions)
# by tests/test_optimality.py.
OTHER_KINDS = ("fractional-", "gap-", "tie-", "fig5-unperturbed-data", "optimal-")


def certificates() -> list[Path]:
    return sorted(p for p in PROOFS.glob("*.json") if not p.name.startswith(OTHER_KINDS))


def test_the_theorem_1_certificates_are_there():
    names = {p.name for p in certificates()}
    assert {"theorem-1-fig4.json", "theorem-1-fig4-no-flat-folds.json"} <= names
    assert len([n for n in names if n.startswith("theorem-1-")]) == 10


@pytest.mark.parametrize("path", certificates(), ids=lambda p: p.name)
def test_certificate_is_accepted_by_the_verifier(path):
    cert = json.loads(path.read_text())
    assert cert.get("schema") == SCHEMA, f"{path.name} is not a tumcheck certificate"
    check = verify_certificate(path)
    assert check.ok, f"{path.name} rejected: {check.reasons}"
    assert check.determinant not in (-1, 0, 1)


def test_theorem_1_cites_exactly_its_certificates():
    text = (PROOFS / "theorem-1.md").read_text()
    cited = set(re.findall(r"theorem-1-[\w-]+\.json", text))
    present = {p.name for p in certificates() if p.name.startswith("theorem-1-")}
    assert cited == present
    assert "hole-lemma.md" in text


def test_a_tampered_certificate_is_rejected(tmp_path):
    """The test above can fail: the verifier rejects a changed entry."""
    cert = json.loads((PROOFS / "theorem-1-fig4.json").read_text())
    cert["submatrix"]["entries"][0][0] = -cert["submatrix"]["entries"][0][0]
    path = tmp_path / "tampered.json"
    path.write_text(json.dumps(cert))
    assert not verify_certificate(path).ok


@pytest.mark.heavy
def test_the_certificates_are_reproduced(tmp_path):
    """Rerunning the reproduction gives the same submatrices (rows, columns, entries) as the stored files."""
    from tumcheck.theorem1 import reproduce_theorem1

    reproduce_theorem1(tmp_path)
    for path in sorted((tmp_path / "certificates").glob("*.json")):
        new, old = json.loads(path.read_text()), json.loads((PROOFS / path.name).read_text())
        for key in ("rows", "columns", "entries", "determinant"):
            assert new["submatrix"][key] == old["submatrix"][key], (path.name, key)
