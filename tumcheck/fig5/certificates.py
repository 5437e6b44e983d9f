"""Exact certificates of a fractional LP optimum, and their re-check from scratch.

:func:`certify_fractional` solves a hunt spec and records the instance, the exact cost vector, the HiGHS basis,
the exact rational vertex and an exact rational dual recomputed from the basis, whose Lagrangian bound equals the
vertex's objective (a proof of optimality by weak duality); :func:`verify_fractional_certificate` rebuilds the
instance and checks every claim exactly (:class:`FractionalCheck`); :func:`write_fractional_certificate` does
both and writes the JSON.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np

from tumcheck.faces import reduced_costs  # the one exact reduced-cost routine
from tumcheck.files import write_text
from tumcheck.instances import hunt_boundary, hunt_model, instance_mismatches, matrix_digest
from tumcheck.lattice import TriangleSpace
from tumcheck.solve import Model, build_model, exact_duals, integrality_gap, solve_lp


def certify_fractional(spec: dict, *, ilp_time_limit: float | None = 600.0) -> dict:
    """Solve a hunt spec, and certify its fractional optimum exactly; returns the certificate dict.

    Steps: exact cost ``N / denominator``; HiGHS dual simplex with the basis
    kept; the exact vertex from the fractional support
    (:func:`~tumcheck.solve.check_integrality`); exact duals ``y`` from the
    basis (:func:`~tumcheck.solve.exact_duals`); the Lagrangian bound
    ``y.r' + sum_j min(d_j l_j, d_j u_j)`` with ``d = c - D^T y`` must equal
    ``c.x*``.  The ILP optimum (HiGHS, floating point) is recorded for the
    integrality gap.  Raises ``ValueError`` if the LP optimum is integral or a
    check fails.
    """
    from tumcheck import __version__

    model, numerators, denominator = hunt_model(spec)
    lp = solve_lp(model, keep_basis=True)
    if lp.status != "optimal":
        raise ValueError(f"LP status {lp.status}: {lp.message}")
    report = lp.integrality
    if report.integral or not report.vertex_proved:
        raise ValueError(f"nothing to certify: {report.message}")
    cost = [Fraction(int(n), denominator) for n in numerators]
    y = exact_duals(model, lp.basis, cost)
    vertex = report.exact_vector(lp.x)
    check = _check_optimality(model, cost, vertex, y)
    if not check.ok:
        raise ValueError("exact optimality check failed: " + "; ".join(check.reasons))
    gap, ilp = integrality_gap(model, lp, time_limit=ilp_time_limit)
    col_status, row_status = lp.basis
    boundary = model.boundary
    return {
        "kind": "tumcheck fractional LP optimum",
        "version": __version__,
        "statement": (
            "x is a vertex of P = {D x = r', x_J = 1, 0 <= x <= 1} with fractional entries, and it minimizes "
            "cost.x over P: y is a dual solution whose Lagrangian bound y.r' + sum_j min(d_j l_j, d_j u_j), "
            "d = cost - D^T y, equals cost.x"
        ),
        "spec": spec,
        "instance": {
            "shape": list(model.space.shape),
            "max_edge_sq": model.space.max_edge_sq,
            "boundary": boundary.name,
            "drop_flat_folds": bool(spec.get("drop_flat_folds", False)),
            "n_rows": model.n_rows,
            "n_cols": model.n_cols,
            "nnz": int(model.matrix.matrix.nnz),
            "matrix_sha256": matrix_digest(model),
            "rhs_rows": np.flatnonzero(model.rhs).tolist(),
            "fixed_columns": model.fixed.tolist(),
        },
        "cost": {"denominator": denominator, "numerators": numerators.tolist()},
        "vertex": {str(j): str(v) for j, v in vertex.items()},
        "fractional": {
            str(j): {"value": str(v), "label": model.col_label(j)} for j, v in sorted(report.exact_values.items())
        },
        "basis": {
            "columns": np.flatnonzero(col_status == 1).tolist(),
            "rows": np.flatnonzero(row_status == 1).tolist(),
        },
        "dual": {str(i): str(v) for i, v in enumerate(y) if v != 0},
        "objective": str(check.objective),
        "objective_float": float(check.objective),
        "ilp": {**gap.as_dict(), "note": "ILP solved by HiGHS branch and cut in floating point (not certified)"},
        "ilp_solution_triangles": ilp.triangles.tolist() if ilp.x is not None else None,
    }


@dataclass
class FractionalCheck:
    """Outcome of :func:`verify_fractional_certificate`: ``ok`` and the reasons it failed (if any)."""

    ok: bool
    reasons: list[str]
    objective: Fraction | None = None
    n_fractional: int = 0
    support_rank: int | None = None


def _check_optimality(
    model: Model, cost: Sequence[Fraction], vertex: dict[int, Fraction], y: Sequence[Fraction]
) -> FractionalCheck:
    """Exact primal feasibility of ``vertex`` and equality of ``cost.x`` with the Lagrangian bound of ``y``."""
    reasons = []
    lower, upper = model.lower, model.upper
    x = [Fraction(0)] * model.n_cols
    for j, v in vertex.items():
        x[j] = v
    bad = [j for j in range(model.n_cols) if not lower[j] <= x[j] <= upper[j]]
    if bad:
        reasons.append(f"x[{bad[0]}] = {x[bad[0]]} is outside its bounds ({len(bad)} columns)")
    A = model.matrix.matrix.tocsr()
    for i in range(model.n_rows):
        lo, hi = A.indptr[i], A.indptr[i + 1]
        activity = sum((int(a) * x[j] for j, a in zip(A.indices[lo:hi], A.data[lo:hi], strict=True)), Fraction(0))
        if activity != int(model.rhs[i]):
            reasons.append(f"row {model.row_label(i)}: D x = {activity}, r' = {int(model.rhs[i])}")
            break
    d = reduced_costs(model, cost, y)
    bound = sum((y[i] * int(model.rhs[i]) for i in np.flatnonzero(model.rhs)), Fraction(0))
    bound += sum((min(dj * int(lower[j]), dj * int(upper[j])) for j, dj in enumerate(d) if dj), Fraction(0))
    objective = sum((cost[j] * v for j, v in vertex.items()), Fraction(0))
    if bound != objective:
        reasons.append(f"Lagrangian bound {bound} differs from cost.x = {objective} (difference {objective - bound})")
    n_fractional = sum(1 for v in vertex.values() if 0 < v < 1)
    return FractionalCheck(not reasons, reasons, objective, n_fractional)


def verify_fractional_certificate(certificate: dict | str | Path) -> FractionalCheck:
    """Re-check a fractional-optimum certificate from scratch, exactly.

    Rebuilds D, r' and J from the instance (lattice, matrices, boundary) and
    checks: the matrix digest and the recorded r', J; the cost is the stored
    exact rational vector; the vertex satisfies ``D x = r'``, ``x_J = 1``,
    ``0 <= x <= 1`` exactly and has fractional entries; the fractional support
    columns are linearly independent (exact rank with sympy), so it is a
    vertex; the stored dual ``y`` satisfies the basis equations (basic
    columns have zero reduced cost, basic rows zero dual) and its Lagrangian
    bound equals ``cost.x``, so the vertex is optimal.

    >>> spec = {"shape": [2, 2, 1], "max_edge_sq": 3, "boundary": "rect:1x1+1+1", "conormal": "up",
    ...         "perturbation": {"kind": "relative", "scale": 1.0}, "seed": 0}
    >>> check = verify_fractional_certificate(certify_fractional(spec))
    >>> check.ok, check.n_fractional, check.support_rank, check.objective
    (True, 45, 45, Fraction(9035893, 1000000))
    """
    from sympy import ZZ
    from sympy.polys.matrices import DomainMatrix

    if not isinstance(certificate, dict):
        certificate = json.loads(Path(certificate).read_text())
    reasons: list[str] = []
    spec = certificate["spec"]
    instance = certificate["instance"]
    space = TriangleSpace(tuple(instance["shape"]), int(instance["max_edge_sq"]))
    boundary = hunt_boundary(space, spec["boundary"], spec.get("conormal", "inward"))
    model = build_model(space, boundary, spec.get("energy", "willmore"), "D", bool(instance["drop_flat_folds"]))
    reasons.extend(instance_mismatches(model, instance))
    if reasons:
        return FractionalCheck(False, reasons)
    denominator = int(certificate["cost"]["denominator"])
    numerators = certificate["cost"]["numerators"]
    if len(numerators) != model.n_cols:
        return FractionalCheck(False, [f"cost has {len(numerators)} entries for {model.n_cols} columns"])
    cost = [Fraction(int(n), denominator) for n in numerators]
    vertex = {int(j): Fraction(v) for j, v in certificate["vertex"].items()}
    y = [Fraction(0)] * model.n_rows
    for i, v in certificate["dual"].items():
        y[int(i)] = Fraction(v)
    check = _check_optimality(model, cost, vertex, y)
    reasons.extend(check.reasons)
    if check.objective is not None and str(check.objective) != certificate["objective"]:
        reasons.append(f"objective {check.objective} differs from the recorded {certificate['objective']}")
    support = sorted(j for j, v in vertex.items() if 0 < v < 1)
    if not support:
        reasons.append("the vertex has no fractional entry")
    if sorted(int(j) for j in certificate["fractional"]) != support:
        reasons.append("the listed fractional entries differ from the vertex's")
    A = model.matrix.matrix
    rank = None
    if support:
        sub = A[:, support].tocsc()
        rows = np.unique(sub.indices)
        dense = sub[rows].toarray().astype(np.int64)
        rank = DomainMatrix.from_list(dense.tolist(), ZZ).convert_to(ZZ).rank()
        if rank != len(support):
            reasons.append(f"fractional support columns have rank {rank} < {len(support)}: not a vertex")
    basic_cols = certificate["basis"]["columns"]
    basic_rows = certificate["basis"]["rows"]
    if len(basic_cols) + len(basic_rows) != model.n_rows:
        reasons.append(f"basis has {len(basic_cols)} + {len(basic_rows)} members for {model.n_rows} rows")
    if not set(support) <= set(basic_cols):
        reasons.append("a fractional entry is not basic")
    if any(y[i] != 0 for i in basic_rows):
        reasons.append("a basic row has a nonzero dual")
    d = reduced_costs(model, cost, y)
    nonzero_basic = [j for j in basic_cols if d[j] != 0]
    if nonzero_basic:
        reasons.append(f"basic column {nonzero_basic[0]} has reduced cost {d[nonzero_basic[0]]} != 0")
    return FractionalCheck(not reasons, reasons, check.objective, len(support), rank)


def write_fractional_certificate(spec: dict, path: str | Path, *, ilp_time_limit: float | None = 600.0) -> Path:
    """Certify the fractional optimum of ``spec`` (:func:`certify_fractional`), re-verify it, write JSON."""
    certificate = certify_fractional(spec, ilp_time_limit=ilp_time_limit)
    check = verify_fractional_certificate(certificate)
    if not check.ok:
        raise ValueError("certificate failed its own re-check: " + "; ".join(check.reasons))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text(path, json.dumps(certificate, indent=None, separators=(",", ":")) + "\n")
    return path
