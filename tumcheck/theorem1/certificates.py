"""Certificates of the walk searches' NOT TU verdicts, each re-checked by the independent verifier."""

from __future__ import annotations

from tumcheck.files import write_text
from tumcheck.matrices import LabelledMatrix
from tumcheck.verdict import TUVerdict


def certificate_of(verdict: TUVerdict, source, **notes) -> dict:
    """The certificate (a dict) of a NOT TU verdict on ``source``, re-checked by the independent verifier.

    The certificate format (``tumcheck.certificate``) names the kind of
    certificate; a walk-search result is an unbalanced hole, so it is stored
    as a ``"holes"`` certificate, with ``found_by`` naming the search that
    found it and ``notes`` (plain data) added to its search statistics.
    Raises ``AssertionError`` if the verifier rejects it.
    """
    import dataclasses

    from tumcheck.certificate import certificate_dict, verify_certificate

    stats = dict(verdict.stats) | {"found_by": f"tumcheck.theorem1 ({verdict.method} search)"} | notes
    method = "holes" if verdict.method == "walks" else verdict.method
    cert = certificate_dict(dataclasses.replace(verdict, method=method, stats=stats), source)
    check = verify_certificate(cert)
    if not check.ok:
        raise AssertionError(f"certificate rejected: {check.reasons}")
    return cert


def certify(verdict: TUVerdict, source: LabelledMatrix, path, **notes) -> dict:
    """Write :func:`certificate_of` as JSON to ``path``, re-check the file, and return what was checked."""
    import json

    from tumcheck.certificate import verify_certificate

    write_text(path, json.dumps(certificate_of(verdict, source, **notes), indent=1) + "\n")
    check = verify_certificate(path)
    if not check.ok:
        raise AssertionError(f"certificate {path} rejected: {check.reasons}")
    return {"path": str(path), "ok": check.ok, "determinant": check.determinant, "checked": check.checked}
