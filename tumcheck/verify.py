"""One entry point that re-checks every certificate tumcheck writes.

Each kind of certificate has its own checker in the module that owns the
claim (:func:`tumcheck.certificate.verify_certificate` for "NOT TU",
:func:`tumcheck.fig5.verify_fractional_certificate` for a fractional LP
optimum, :func:`tumcheck.ties.verify_tie_certificate` for a tie,
:func:`tumcheck.ties.verify_strict_gap_certificate` for a strict gap,
:func:`tumcheck.optimality.verify_optimality_certificate` for an optimal
solution of ``tumcheck solve``);
:func:`verify` reads the file once, recognizes the kind from its
``schema`` / ``kind`` field and hands it to that checker.  The answer is a
:class:`Verification`: the claim that was confirmed (or rejected), the checks
that passed and the reasons for a rejection.

This module sits at the top of the data flow (it imports the checkers; none of
them imports it), so a new kind is one entry in :data:`KINDS`.

>>> from tumcheck.verify import verify
>>> print(verify({"schema": "something else"}).message)
REJECTED: not a tumcheck certificate (no known schema or kind: expected one of schema='tumcheck-certificate', ...)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tumcheck.errors import InputError

__all__ = ["Verification", "verify", "KINDS", "certificate_kind"]


@dataclass
class Verification:
    """The outcome of :func:`verify`.

    ``ok`` is True iff every check of the certificate's kind passed; ``kind``
    names the kind that was recognized (``None`` if none was); ``claim`` is
    the statement a passing certificate proves, in one line; ``checked`` lists
    what was verified and ``reasons`` each failed check.
    """

    ok: bool
    kind: str | None = None
    claim: str = ""
    checked: list[str] = field(default_factory=list)
    reasons: list[str] = field(default_factory=list)

    @property
    def message(self) -> str:
        if self.ok:
            return f"OK: {self.claim}"
        return "REJECTED: " + (self.reasons[0] if self.reasons else "no check passed")


def _verify_not_tu(cert: dict, path: Path | None) -> Verification:
    from tumcheck.certificate import verify_certificate

    check = verify_certificate(path if path is not None else cert)
    return Verification(
        ok=check.ok,
        kind="NOT TU",
        claim=f"NOT TU confirmed, the submatrix has determinant {check.determinant}",
        checked=list(check.checked),
        reasons=list(check.reasons),
    )


def _verify_fractional(cert: dict, path: Path | None) -> Verification:
    from tumcheck.fig5 import verify_fractional_certificate

    try:
        check = verify_fractional_certificate(cert)
    except (KeyError, TypeError, ValueError) as exc:
        return Verification(ok=False, kind="fractional LP optimum", reasons=[f"malformed certificate: {exc!r}"])
    claim = (
        f"fractional optimal vertex confirmed: {check.n_fractional} fractional entries, "
        f"support rank {check.support_rank}, objective {check.objective} (exact)"
    )
    return Verification(
        ok=check.ok,
        kind="fractional LP optimum",
        claim=claim,
        checked=["vertex, feasibility, exact rank of the fractional support, exact dual and Lagrangian bound"]
        if check.ok
        else [],
        reasons=list(check.reasons),
    )


def _verify_tu(cert: dict, path: Path | None) -> Verification:
    from tumcheck.tu_certificate import verify_tu_certificate

    check = verify_tu_certificate(path if path is not None else cert)
    trusted = f" (CMR; nodes of type {', '.join(check.trusted)} trusted)" if check.trusted else ""
    return Verification(
        ok=check.ok,
        kind="TU",
        claim=f"TU confirmed: every block of the 1-sum decomposition re-checked{trusted}",
        checked=list(check.checked),
        reasons=list(check.reasons),
    )


def _verify_tie(cert: dict, path: Path | None) -> Verification:
    from tumcheck.ties import verify_tie_certificate

    kind = "tied fractional LP optimum"
    try:
        check = verify_tie_certificate(cert)
    except (KeyError, TypeError, ValueError) as exc:
        return Verification(ok=False, kind=kind, reasons=[f"malformed certificate: {exc!r}"])
    claim = (
        f"tie confirmed: a fractional optimal vertex ({check.n_fractional} fractional entries, denominators "
        f"{check.denominators}) and an integral vertex of the same value {float(check.lp_optimum):.12g} (exact); "
        "the ILP optimum equals the LP optimum"
        if check.ok
        else ""
    )
    return Verification(
        ok=check.ok,
        kind=kind,
        claim=claim,
        checked=["both vertices (D x = r', bounds, exact rank), exact dual with L(y) = c.x of both"]
        + (
            ["the model is restricted (column generation): every quadrangle outside it priced >= 0 exactly by y"]
            if (cert.get("instance", {}).get("spec") or {}).get("method") == "colgen"
            else []
        )
        if check.ok
        else [],
        reasons=list(check.reasons),
    )


def _verify_strict_gap(cert: dict, path: Path | None) -> Verification:
    from tumcheck.ties import verify_strict_gap_certificate

    kind = "strict integrality gap"
    try:
        check = verify_strict_gap_certificate(cert)
    except (KeyError, TypeError, ValueError) as exc:
        return Verification(ok=False, kind=kind, reasons=[f"malformed certificate: {exc!r}"])
    claim = ""
    if check.ok:
        upper = (
            "" if check.ilp_upper_bound is None else f", an integral solution costs {float(check.ilp_upper_bound):.12g}"
        )
        claim = (
            f"strict gap confirmed: LP optimum {float(check.lp_optimum):.12g} < ILP lower bound "
            f"{float(check.ilp_lower_bound):.12g} (exact){upper}"
        )
    return Verification(
        ok=check.ok,
        kind=kind,
        claim=claim,
        checked=["LP vertex and exact dual, each {0,1/2}-cut re-derived, exact bound with the cuts"]
        if check.ok
        else [],
        reasons=list(check.reasons),
    )


def _verify_optimality(cert: dict, path: Path | None) -> Verification:
    from tumcheck.optimality import describe, verify_optimality_certificate

    kind = "optimality certificate"
    try:
        check = verify_optimality_certificate(cert)
    except InputError:
        raise  # the instance cannot be rebuilt here (e.g. refused by its memory estimate): not a verdict
    except (KeyError, TypeError, ValueError) as exc:
        return Verification(ok=False, kind=kind, reasons=[f"malformed certificate: {exc!r}"])
    claim = describe(cert) if check.ok else ""
    return Verification(
        ok=check.ok, kind=kind, claim=claim, checked=check.checked if check.ok else [], reasons=list(check.reasons)
    )


#: ``(field, value) -> checker``; a checker takes the parsed certificate and
#: the file it came from (``None`` for a dict) and returns a Verification.
KINDS: dict[tuple[str, str], Callable[[dict, Path | None], Verification]] = {
    ("schema", "tumcheck-certificate"): _verify_not_tu,
    ("kind", "tumcheck fractional LP optimum"): _verify_fractional,
    ("kind", "tumcheck TU certificate"): _verify_tu,
    ("kind", "tumcheck tied fractional LP optimum"): _verify_tie,
    ("kind", "tumcheck strict integrality gap"): _verify_strict_gap,
    ("kind", "tumcheck optimality certificate"): _verify_optimality,
}


def certificate_kind(cert: Any) -> tuple[str, str] | None:
    """The :data:`KINDS` key a parsed certificate belongs to, or ``None``."""
    if not isinstance(cert, dict):
        return None
    for key in KINDS:
        if cert.get(key[0]) == key[1]:
            return key
    return None


def verify(path_or_dict: str | Path | dict) -> Verification:
    """Re-check one certificate of any kind tumcheck writes (see the module docstring).

    Raises :class:`tumcheck.errors.InputError` only when a file cannot be read as JSON, or when the instance of
    an optimality certificate cannot be rebuilt on this machine (its memory estimate, named in the message).
    """
    from tumcheck.certificate import read_certificate

    path = None
    if isinstance(path_or_dict, dict):
        cert = path_or_dict
    else:
        path = Path(path_or_dict)
        cert = read_certificate(path)
    key = certificate_kind(cert)
    if key is None:
        known = ", ".join(f"{k}={v!r}" for k, v in KINDS)
        return Verification(
            ok=False, reasons=[f"not a tumcheck certificate (no known schema or kind: expected one of {known})"]
        )
    return KINDS[key](cert, path)
