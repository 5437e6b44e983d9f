"""``tumcheck verify``: re-check a certificate of any kind (:func:`tumcheck.verify.verify`); status 1 if rejected."""

from __future__ import annotations


def _add_verify(sub) -> None:
    p = sub.add_parser(
        "verify",
        help="re-check a certificate of any kind independently (exit status 1 if rejected)",
        description="Re-check a certificate that tumcheck wrote, without trusting the program that wrote it. "
        "NOT TU: the matrix is rebuilt from its provenance (generator parameters, file digest or inline entries), "
        "the submatrix re-extracted, its determinant recomputed exactly (sympy) and every recorded fact compared. "
        "Fractional LP optimum: D, r' and the fixed columns are rebuilt from the instance, the rational vertex is "
        "checked for feasibility, the vertex property by exact rank, and optimality by the exact dual and its "
        "Lagrangian bound. Optimal solution (tumcheck solve --out): the model is rebuilt, the point checked in "
        "integers and the dual's Lagrangian bound computed exactly. Exit status 0 if confirmed, 1 if rejected (the "
        "first failed check is printed), 2 if the file cannot be read or its instance is too large to rebuild here.",
    )
    p.add_argument("certificate", metavar="CERT.json")
    p.set_defaults(run=_run_verify)


def _run_verify(args) -> int:
    from tumcheck.verify import verify

    check = verify(args.certificate)
    if check.ok:
        print(check.message)
        for item in check.checked:
            print(f"  checked: {item}")
        return 0
    print(f"REJECTED: {check.reasons[0]}")
    for reason in check.reasons[1:]:
        print(f"  also: {reason}")
    return 1
