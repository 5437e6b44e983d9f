"""Ties and strict gaps: exact certificates about the optimal face of the relaxation (9).

For the LP ``min c.x`` over ``P = {D x = r', x_J = 1, 0 <= x <= 1}`` and the
ILP over the integer points of ``P``:

* a **tie certificate** proves that a fractional vertex ``x_f`` of ``P`` is
  an LP optimum *and* that the ILP has an integral optimum of the same value:
  ``x_f`` and an integral ``x_i`` are checked to be vertices of ``P`` exactly
  (``D x = r'``, bounds, exact rank of the fractional columns), and a dual
  vector ``y`` has Lagrangian bound ``L(y) = c.x_f = c.x_i`` in rationals
  (:func:`tumcheck.faces.lagrangian_bound`).  Weak duality makes both optimal
  for the LP; ``x_i`` is integral, so the ILP optimum equals the LP optimum:
  the fractional optimum is only a tie, and no integrality gap exists.
* a **strict-gap certificate** proves ``LP optimum < ILP optimum``: a vertex
  ``x*`` and a dual ``y`` with ``L(y) = c.x*`` give the LP optimum; a list of
  {0, 1/2}-cuts (:class:`tumcheck.colgen.ParityCut`: rows ``S``, flipped
  columns ``F``), each re-derived by the checker from ``D`` and ``r'`` (so
  valid for every integer point of ``P``), and multipliers ``(y', mu >= 0)``
  whose Lagrangian bound over ``{l <= x <= u}`` with those cuts is
  ``L' > L(y)``: every integer point of ``P`` costs at least ``L'``.  An
  integral feasible point of cost ``U`` bounds the ILP from above; when
  ``L' = U`` the ILP optimum is proved.

Costs are the exact rationals of the float64 energy (pinned by a SHA-256 of
the cost array) or the hunt's rationals ``N / denominator``.

>>> from tumcheck.verify import KINDS
>>> ("kind", TIE_KIND) in KINDS and ("kind", GAP_KIND) in KINDS
True
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse as sp

from tumcheck.faces import FaceResult, FaceVertex, PlainMatrix, exact_vertex_check, lagrangian_bound, reduced_costs
from tumcheck.instances import cost_digest, face_model, instance_mismatches, matrix_digest
from tumcheck.solve import Model, exact_solve, load_model, new_highs

__all__ = [
    "TIE_KIND",
    "GAP_KIND",
    "tie_certificate",
    "verify_tie_certificate",
    "strict_gap_certificate",
    "verify_strict_gap_certificate",
    "CertificateCheck",
    "close_gap_with_cuts",
    "write_certificate",
    "face_certificates",
    "integral_point_on_face",
]

TIE_KIND = "tumcheck tied fractional LP optimum"
GAP_KIND = "tumcheck strict integrality gap"


@dataclass
class CertificateCheck:
    """Outcome of a verifier: ``ok``, the reasons it failed, and the exact numbers it confirmed."""

    ok: bool
    reasons: list[str] = field(default_factory=list)
    lp_optimum: Fraction | None = None
    ilp_lower_bound: Fraction | None = None
    ilp_upper_bound: Fraction | None = None
    n_fractional: int = 0
    denominators: list[int] = field(default_factory=list)


# ================================================================ helpers
def _instance(model: Model, spec: dict | None, cost: Sequence[Fraction] | None = None) -> dict:
    if spec is None:  # an explicit model: the matrix, r, J and the exact costs written out
        A = sp.csc_array(model.matrix.matrix)
        return {
            "explicit": {
                "shape": list(A.shape),
                "indptr": A.indptr.tolist(),
                "indices": A.indices.tolist(),
                "data": A.data.astype(int).tolist(),
                "rhs": model.rhs.astype(int).tolist(),
                "fixed": model.fixed.tolist(),
                "cost": [str(c) for c in cost],
            }
        }
    return {
        "spec": spec,
        "n_rows": model.n_rows,
        "n_cols": model.n_cols,
        "nnz": int(model.matrix.matrix.nnz),
        "matrix_sha256": matrix_digest(model),
        "rhs_rows": np.flatnonzero(model.rhs).tolist(),
        "fixed_columns": model.fixed.tolist(),
    }


def _cost_record(model: Model, spec: dict | None) -> dict:
    if spec is None:
        return {"kind": "explicit exact rationals (instance.explicit.cost)"}
    kind = (spec.get("perturbation") or {}).get("kind", "none")
    if kind == "none":
        return {"kind": "float64 energy, exact rationals of the float64 values", "sha256": cost_digest(model.cost)}
    return {"kind": "hunt rationals N / denominator", "spec": spec.get("perturbation"), "seed": spec.get("seed", 0)}


def _rebuild(certificate: dict) -> tuple[Model | None, list[Fraction] | None, list[str]]:
    """The model and exact costs of a certificate's instance, rebuilt from its spec and checked against it."""
    instance = certificate["instance"]
    if "explicit" in instance:
        return (*_explicit_model(instance["explicit"]), [])
    model, cost = face_model(instance["spec"])
    reasons = instance_mismatches(model, instance, certificate["cost"].get("sha256"))
    return (None, None, reasons) if reasons else (model, cost, [])


def _outside_reasons(spec: dict, y: list[Fraction]) -> list[str]:
    """A column generation certificate's model is restricted: its dual must price the rest of the dictionary
    (:func:`tumcheck.colgen.certificates.exact_outside_pricing`) for ``L(y)`` to bound the whole LP."""
    from tumcheck.colgen.certificates import exact_outside_pricing
    from tumcheck.instances import colgen_restricted_model

    _, fans, costs, ids = colgen_restricted_model(spec)
    pricing = exact_outside_pricing(fans, costs, y, ids)
    if pricing.proves_optimal:
        return []
    return [f"{pricing.negative} quadrangles outside the restricted model price negative: not optimal for D"]


def _explicit_model(data: dict) -> tuple[Model, list[Fraction]]:
    """A model written out in a certificate (any integer matrix; labels are plain indices)."""
    matrix = sp.csc_array(
        (np.asarray(data["data"], dtype=np.int64), np.asarray(data["indices"]), np.asarray(data["indptr"])),
        shape=tuple(data["shape"]),
    )
    cost = [Fraction(c) for c in data["cost"]]
    if len(cost) != matrix.shape[1] or len(data["rhs"]) != matrix.shape[0]:
        raise ValueError("explicit instance: cost or rhs length does not match the matrix")
    labelled = PlainMatrix(matrix, kind="explicit")
    model = Model(
        labelled,
        np.asarray(data["rhs"], dtype=np.int64),
        np.array([float(c) for c in cost]),
        np.unique(np.asarray(data["fixed"], dtype=np.int64)),
        "B",
    )
    return model, cost


def _vector(data: dict) -> dict[int, Fraction]:
    return {int(j): Fraction(v) for j, v in data.items() if Fraction(v) != 0}


def _dual(data: dict, n: int) -> list[Fraction]:
    y = [Fraction(0)] * n
    for i, v in data.items():
        y[int(i)] = Fraction(v)
    return y


def _text(x: dict[int, Fraction]) -> dict[str, str]:
    return {str(j): str(v) for j, v in sorted(x.items()) if v != 0}


def _objective(cost: Sequence[Fraction], x: dict[int, Fraction]) -> Fraction:
    return sum((cost[j] * v for j, v in x.items()), Fraction(0))


# ==================================================================== tie
def tie_certificate(face: FaceResult, spec: dict | None, fractional: FaceVertex, integral: FaceVertex) -> dict:
    """A tie certificate from an explored face: a fractional and an integral optimal vertex, the exact dual.

    ``spec`` is the instance's :func:`tumcheck.fig5.face_model` spec (the
    checker rebuilds it), or ``None`` to write the model out explicitly.
    """
    from tumcheck import __version__

    model = face.model
    if integral.fractional or not fractional.fractional:
        raise ValueError("a tie needs one fractional and one integral vertex")
    return {
        "kind": TIE_KIND,
        "version": __version__,
        "statement": (
            "x_fractional and x_integral are vertices of P = {D x = r', x_J = 1, 0 <= x <= 1}; the dual y has "
            "Lagrangian bound L(y) = y.r' + sum_j min(d_j l_j, d_j u_j), d = cost - D^T y, equal to cost.x of both: "
            "both are LP optima, and the ILP optimum equals the LP optimum (the fractional optimum is a tie)"
        ),
        "instance": _instance(model, spec, face.cost),
        "cost": _cost_record(model, spec),
        "fractional_vertex": _text(fractional.x),
        "integral_vertex": _text(integral.x),
        "dual": {str(i): str(v) for i, v in enumerate(face.dual) if v != 0},
        "objective": str(face.objective),
        "objective_float": float(face.objective),
        "fractional_entries": {
            str(j): {"value": str(v), "label": model.col_label(j)} for j, v in sorted(fractional.fractional.items())
        },
        "face": face.as_dict(),
    }


def integral_point_on_face(face: FaceResult, *, time_limit: float | None = 120.0) -> FaceVertex | None:
    """An integral point of the face (HiGHS branch and cut on the free columns), checked exactly, or ``None``.

    Every integral point of ``P`` is a vertex of ``P``; one on the optimal face
    is an ILP optimum of the LP's value.  ``None`` when HiGHS finds none in
    ``time_limit`` (that alone proves nothing).
    """
    import highspy

    model = face.model
    highs = new_highs(False, time_limit)
    load_model(highs, model)
    off = np.setdiff1d(np.arange(model.n_cols), face.free)
    values = np.zeros(model.n_cols)
    values[face.ones] = 1.0
    if len(off):
        highs.changeColsBounds(len(off), off.astype(np.int32), values[off], values[off])
    highs.changeColsIntegrality(
        model.n_cols,
        np.arange(model.n_cols, dtype=np.int32),
        np.full(model.n_cols, int(highspy.HighsVarType.kInteger), dtype=np.uint8),
    )
    highs.run()
    if highs.getModelStatus().name != "kOptimal":
        return None
    x = np.asarray(highs.getSolution().col_value)
    point = {int(j): Fraction(1) for j in np.flatnonzero(np.round(x) == 1)}
    objective = _objective(face.cost, point)
    if exact_vertex_check(model, point) or objective != face.objective:
        return None
    return FaceVertex(point, objective, ["branch and cut on the face"])


def face_certificates(face: FaceResult, spec: dict | None, *, time_limit: float | None = 120.0) -> list[dict]:
    """A tie certificate for each fractional optimal vertex of an explored face, when an integral optimum exists.

    The integral vertex is one found on the face, or an integral point of the
    face found by :func:`integral_point_on_face`.  Returns ``[]`` when the face
    has no fractional vertex or no integral point was found (then no tie is
    claimed; :func:`strict_gap_certificate` is the certificate to try).
    """
    if not face.success or not face.fractional_vertices:
        return []
    integral = (
        face.integral_vertices[0] if face.integral_vertices else integral_point_on_face(face, time_limit=time_limit)
    )
    if integral is None:
        return []
    return [tie_certificate(face, spec, vertex, integral) for vertex in face.fractional_vertices]


def verify_tie_certificate(certificate: dict | str | Path) -> CertificateCheck:
    """Re-check a tie certificate from scratch, exactly (see the module docstring)."""
    if not isinstance(certificate, dict):
        certificate = json.loads(Path(certificate).read_text())
    model, cost, reasons = _rebuild(certificate)
    if model is None:
        return CertificateCheck(False, reasons)
    xf = _vector(certificate["fractional_vertex"])
    xi = _vector(certificate["integral_vertex"])
    for name, x in (("fractional vertex", xf), ("integral vertex", xi)):
        reasons.extend(f"{name}: {r}" for r in exact_vertex_check(model, x))
    fractional = {j: v for j, v in xf.items() if v.denominator != 1}
    if not fractional:
        reasons.append("the fractional vertex has no fractional entry")
    if any(v.denominator != 1 for v in xi.values()):
        reasons.append("the integral vertex has a fractional entry")
    y = _dual(certificate["dual"], model.n_rows)
    bound = lagrangian_bound(model, y, reduced_costs(model, cost, y))
    of, oi = _objective(cost, xf), _objective(cost, xi)
    if of != bound:
        reasons.append(f"cost.x_fractional - L(y) = {float(of - bound):.3g} != 0: not proved optimal")
    spec = certificate["instance"].get("spec") or {}
    if spec.get("method") == "colgen":
        reasons.extend(_outside_reasons(spec, y))
    if oi != bound:
        reasons.append(f"cost.x_integral - L(y) = {float(oi - bound):.3g} != 0: not a tie")
    if str(bound) != certificate["objective"]:
        reasons.append("the recorded objective differs from L(y)")
    return CertificateCheck(
        not reasons,
        reasons,
        bound,
        bound if not reasons else None,
        oi,
        len(fractional),
        sorted({v.denominator for v in fractional.values()}),
    )


# ============================================================= strict gap
def _cut_from_rows(model: Model, rows: Sequence[int], flipped: Sequence[int]) -> tuple[dict[int, int], int] | None:
    """The {0,1/2}-cut of rows ``S`` with flipped set ``F``: ``(coefficients by column, rhs)``, or None if invalid.

    ``O`` = columns with an odd number of nonzeros in the rows ``S``;
    ``F`` must lie in ``O`` with ``|F| + r'(S)`` odd; the cut is
    ``sum_{O \\ F} x_j - sum_F x_j >= 1 - |F|`` (valid for binary ``x`` with ``D x = r'``).
    """
    csr = sp.csr_array(model.matrix.matrix)
    rows = sorted(set(int(r) for r in rows))
    if not rows or rows[0] < 0 or rows[-1] >= model.n_rows:
        return None
    counts = np.zeros(model.n_cols, dtype=np.int64)
    sub = csr[rows]
    np.add.at(counts, sub.indices, np.abs(sub.data.astype(np.int64)) % 2)
    odd = set(np.flatnonzero(counts % 2 == 1).tolist())
    flipped = set(int(j) for j in flipped)
    if not flipped <= odd or (len(flipped) + int(model.rhs[rows].sum())) % 2 != 1:
        return None
    return {j: (-1 if j in flipped else 1) for j in sorted(odd)}, 1 - len(flipped)


def _cut_lagrangian(
    model: Model, cost: Sequence[Fraction], y: Sequence[Fraction], cuts: list[tuple[dict[int, int], int]], mu
) -> Fraction:
    """``y.r' + mu.h + sum_j min(d_j l_j, d_j u_j)`` with ``d = c - D^T y - G^T mu`` (needs ``mu >= 0``)."""
    d = reduced_costs(model, cost, y)
    for (coefficients, _), m in zip(cuts, mu, strict=True):
        if m:
            for j, a in coefficients.items():
                d[j] -= a * m
    bound = lagrangian_bound(model, y, d)
    return bound + sum((m * h for (_, h), m in zip(cuts, mu, strict=True)), Fraction(0))


def close_gap_with_cuts(model: Model, cost: Sequence[Fraction], x: np.ndarray, *, rounds: int = 20) -> dict[str, Any]:
    """Add {0,1/2}-cuts (:func:`tumcheck.colgen.zero_half_cuts`) round by round and re-solve; exact bound at the end.

    Returns the rounds' LP values, the cuts (row sets and flipped columns),
    the final point and an exact Lagrangian bound ``L'`` of the LP with the
    cuts from the final basis (``None`` if its exact duals could not be
    formed), valid for every integer point of ``P``.
    """
    from tumcheck.colgen import zero_half_cuts

    highs = new_highs(False)
    load_model(highs, model)
    highs.setOptionValue("presolve", "off")
    cuts: list = []
    history = []
    for _ in range(rounds):
        new = [c for c in zero_half_cuts(model, x) if c.columns]
        if not new:
            break
        for cut in new:
            cols = np.asarray(cut.columns, dtype=np.int32)
            highs.addRow(float(cut.rhs), np.inf, len(cols), cols, np.asarray(cut.coefficients, dtype=np.float64))
        cuts.extend(new)
        highs.run()
        if highs.getModelStatus().name != "kOptimal":
            break
        x = np.asarray(highs.getSolution().col_value, dtype=np.float64)
        history.append(float(highs.getInfo().objective_function_value))
    records = [
        {"rows": list(c.rows), "flipped": [j for j, a in zip(c.columns, c.coefficients, strict=True) if a < 0]}
        for c in cuts
    ]
    bound = y = mu = None
    if cuts:
        y, mu = _exact_cut_duals(model, cost, highs, cuts)
        if y is not None:
            exact_cuts = [_cut_from_rows(model, r["rows"], r["flipped"]) for r in records]
            bound = _cut_lagrangian(model, cost, y, exact_cuts, mu)
    return {"history": history, "cuts": records, "x": x, "bound": bound, "dual": y, "mu": mu}


def _exact_cut_duals(model: Model, cost, highs, cuts) -> tuple[list[Fraction] | None, list[Fraction] | None]:
    """Exact ``(y, mu)`` from HiGHS's basis of the LP with cut rows: basic columns have zero reduced cost."""
    basis = highs.getBasis()
    col = np.array([int(s) for s in basis.col_status], dtype=np.int8)
    row = np.array([int(s) for s in basis.row_status], dtype=np.int8)
    m = model.n_rows
    G = sp.lil_array((len(cuts), model.n_cols), dtype=np.int64)
    for k, cut in enumerate(cuts):
        for j, a in zip(cut.columns, cut.coefficients, strict=True):
            G[k, j] = a
    full = sp.vstack([sp.csr_array(model.matrix.matrix, dtype=np.int64), sp.csr_array(G)]).tocsc()
    basic_cols = np.flatnonzero(col == 1)
    free_rows = np.flatnonzero(row != 1)
    if len(basic_cols) != len(free_rows):
        return None, None
    exact = exact_solve(full[free_rows][:, basic_cols].T, [cost[j] for j in basic_cols])
    if exact.solution is None:
        return None, None
    dual = [Fraction(0)] * (m + len(cuts))
    for i, v in zip(free_rows.tolist(), exact.solution, strict=True):
        dual[i] = v
    return dual[:m], dual[m:]


def strict_gap_certificate(
    spec: dict | None,
    *,
    model: Model | None = None,
    cost: Sequence[Fraction] | None = None,
    rounds: int = 20,
    ilp_time_limit: float | None = 600.0,
) -> dict:
    """Solve ``spec``'s LP, prove its optimum exactly, add {0,1/2}-cuts and prove ``ILP >= L' > LP``.

    Raises ``ValueError`` when the cuts do not lift the exact bound above the
    LP optimum (no strict gap is proved).  The ILP is solved by HiGHS for
    the upper bound ``U`` (an integral feasible point, checked exactly).
    """
    from tumcheck import __version__
    from tumcheck.faces import explore_face
    from tumcheck.solve import solve_ilp, solve_lp

    if spec is not None:
        model, cost = face_model(spec)
    elif model is None or cost is None:
        raise ValueError("strict_gap_certificate needs a spec, or a model and its exact cost")
    cost = [Fraction(c) for c in cost]
    lp = solve_lp(model, keep_basis=True)
    face = explore_face(lp, cost=cost, directions=0, coordinate=False)
    if not face.success:
        raise ValueError(f"the LP optimum is not proved exactly: {face.message}")
    closed = close_gap_with_cuts(model, cost, lp.x, rounds=rounds)
    bound = closed["bound"]
    if bound is None or bound <= face.objective or any(m < 0 for m in closed["mu"]):
        raise ValueError(f"the cuts prove no bound above the LP optimum (bound {bound}, LP {face.objective})")
    ilp = solve_ilp(model, time_limit=ilp_time_limit)
    integral = None
    if ilp.x is not None and ilp.integrality is not None and ilp.integrality.integral:
        integral = {int(j): Fraction(1) for j in np.flatnonzero(np.round(ilp.x) == 1)}
    start = face.vertices[0]
    return {
        "kind": GAP_KIND,
        "version": __version__,
        "statement": (
            "x_lp is a vertex of P with cost.x_lp = L(y) (the LP optimum); every cut is the {0,1/2}-cut of its "
            "rows S and flipped columns F, valid for the integer points of P; the multipliers (y', mu >= 0) give "
            "the Lagrangian bound L' of the LP with the cuts, a lower bound on the ILP, and L' > L(y)"
        ),
        "instance": _instance(model, spec, cost),
        "cost": _cost_record(model, spec),
        "lp_vertex": _text(start.x),
        "lp_dual": {str(i): str(v) for i, v in enumerate(face.dual) if v != 0},
        "lp_optimum": str(face.objective),
        "cuts": closed["cuts"],
        "cut_dual": {str(i): str(v) for i, v in enumerate(closed["dual"]) if v != 0},
        "cut_multipliers": [str(m) for m in closed["mu"]],
        "ilp_lower_bound": str(bound),
        "integral_solution": _text(integral) if integral else None,
        "ilp_upper_bound": str(_objective(cost, integral)) if integral else None,
        "ilp_status": ilp.status,
        "cut_rounds": closed["history"],
        "gap": {
            "lp": float(face.objective),
            "lower": float(bound),
            "upper": float(_objective(cost, integral)) if integral else None,
        },
    }


def verify_strict_gap_certificate(certificate: dict | str | Path) -> CertificateCheck:
    """Re-check a strict-gap certificate from scratch, exactly (see the module docstring)."""
    if not isinstance(certificate, dict):
        certificate = json.loads(Path(certificate).read_text())
    model, cost, reasons = _rebuild(certificate)
    if model is None:
        return CertificateCheck(False, reasons)
    x = _vector(certificate["lp_vertex"])
    reasons.extend(f"LP vertex: {r}" for r in exact_vertex_check(model, x))
    y = _dual(certificate["lp_dual"], model.n_rows)
    lp_bound = lagrangian_bound(model, y, reduced_costs(model, cost, y))
    if _objective(cost, x) != lp_bound:
        reasons.append("cost.x_lp != L(y): the LP optimum is not proved")
    cuts = []
    for k, record in enumerate(certificate["cuts"]):
        cut = _cut_from_rows(model, record["rows"], record["flipped"])
        if cut is None:
            reasons.append(f"cut {k} is not a {{0,1/2}}-cut of its rows (F outside the odd columns or wrong parity)")
            return CertificateCheck(False, reasons, lp_bound)
        cuts.append(cut)
    mu = [Fraction(m) for m in certificate["cut_multipliers"]]
    if len(mu) != len(cuts) or any(m < 0 for m in mu):
        reasons.append("the cut multipliers must be one per cut and >= 0")
        return CertificateCheck(False, reasons, lp_bound)
    y2 = _dual(certificate["cut_dual"], model.n_rows)
    lower = _cut_lagrangian(model, cost, y2, cuts, mu)
    if str(lower) != certificate["ilp_lower_bound"]:
        reasons.append("the recorded ILP lower bound differs from the recomputed L'")
    if not lower > lp_bound:
        reasons.append(f"L' = {float(lower):.12g} is not above the LP optimum {float(lp_bound):.12g}: no strict gap")
    upper = None
    if certificate.get("integral_solution"):
        xi = _vector(certificate["integral_solution"])
        problems = exact_vertex_check(model, xi)
        if problems or any(v.denominator != 1 for v in xi.values()):
            reasons.append("integral solution: " + (problems[0] if problems else "not integral"))
        else:
            upper = _objective(cost, xi)
            if upper < lower:
                reasons.append("the integral solution costs less than the lower bound: the bound is wrong")
    return CertificateCheck(not reasons, reasons, lp_bound, lower, upper, sum(v.denominator != 1 for v in x.values()))


def write_certificate(certificate: dict, path: str | Path) -> Path:
    """Re-verify ``certificate`` with its kind's checker, then write it as compact JSON (never half-written)."""
    check = (verify_tie_certificate if certificate["kind"] == TIE_KIND else verify_strict_gap_certificate)(certificate)
    if not check.ok:
        raise ValueError("certificate failed its own re-check: " + "; ".join(check.reasons))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(certificate, separators=(",", ":")) + "\n")
    tmp.replace(path)
    return path
