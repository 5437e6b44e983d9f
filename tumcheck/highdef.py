"""The hemisphere experiment: proven discrete Willmore optima beside the smooth hemisphere.

The *hemisphere problem* is a digitized circle of radius ``R``
(:func:`tumcheck.boundary.circle`) in the plane ``z = 0`` of the box
``(2R, 2R, R)``, with conormal ``up``: the surface must leave the curve
vertically, as a round hemisphere of radius ``R`` does.  Eq. (5) of the paper
approximates ``W = ∫ ((k1 + k2) / 2)^2 dA`` (the normalization and the sphere
table are in :mod:`tumcheck.energy`: refined icospheres settle near
``1.015 * 4 pi``), so the smooth reference is ``W = 2 pi`` for a hemisphere of
any radius.  The squares ``rect:4x4`` and ``rect:8x8`` with ``up`` conormals
have no closed-form smooth minimizer; their optima are listed beside the
hemisphere's without a reference.

:func:`reproduce_highdef` solves the ILP (8) of the small instances here (the
full model in HiGHS; an integral LP optimum solves the ILP), writes each
optimum's certificate (:mod:`tumcheck.optimality`) to ``certificates/``,
re-checks the shipped certificates of larger instances
(``proofs/optimal-*.json`` of a checkout), and writes ``highdef.md`` and
``hemisphere.png`` (the optimum over ``2 pi`` against ``R``).  The README's
high-definition table has the instances that take minutes.

>>> row = solve_case("rect:2x2", (2, 2, 1), 5)
>>> row["ilp"], row["proven"], row["ratio"]
(17.0, True, None)
>>> round(solve_case("circle:2", (4, 4, 2), 5)["ratio"], 3)
6.048
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Sequence
from pathlib import Path

from tumcheck.boundary import parse_boundary
from tumcheck.files import write_text
from tumcheck.lattice import TriangleSpace
from tumcheck.methods import solve_by_method
from tumcheck.optimality import (
    describe,
    optimality_certificate,
    verify_optimality_certificate,
    write_optimality_certificate,
)

__all__ = [
    "SMOOTH_HEMISPHERE",
    "HIGHDEF_CASES",
    "solve_case",
    "shipped_rows",
    "write_highdef_markdown",
    "plot_hemisphere",
    "reproduce_highdef",
]

#: ``∫ ((k1 + k2) / 2)^2 dA`` on a round hemisphere of any radius (``k1 = k2 = 1 / R``, area ``2 pi R^2``).
SMOOTH_HEMISPHERE = 2 * math.pi
#: ``(boundary, box, max_edge_sq)`` solved by :func:`reproduce_highdef`: about 30 s on one core.
HIGHDEF_CASES: list[tuple[str, tuple[int, int, int], int]] = [
    ("circle:2", (4, 4, 2), 5),
    ("circle:3", (6, 6, 3), 5),
    ("circle:2", (4, 4, 2), 9),
    ("rect:4x4", (4, 4, 2), 5),
    ("rect:4x4", (4, 4, 2), 9),
]
_PROOFS = Path(__file__).resolve().parents[1] / "proofs"  # beside the package in a checkout


def _ratio(boundary: str, value: float | None) -> float | None:
    return None if value is None or not boundary.startswith("circle") else value / SMOOTH_HEMISPHERE


def _name(boundary: str, shape: Sequence[int], max_edge_sq: int) -> str:
    return f"{boundary.replace(':', '')}-{'x'.join(map(str, shape))}-k{max_edge_sq}"


def solve_case(boundary: str, shape: Sequence[int], max_edge_sq: int, out: str | Path | None = None) -> dict:
    """Solve one instance's ILP (8) with conormal ``up`` and certify it; with ``out``, write the certificate.

    Returns plain data: the instance, its columns, the ILP optimum (``None``
    if not optimal), ``ratio`` (optimum / ``2 pi`` for a circle, else
    ``None``), ``proven`` (the certificate's verdict), the certificate's line
    and file, and the seconds taken.
    """
    start = time.perf_counter()
    space = TriangleSpace(tuple(shape), max_edge_sq)
    result = solve_by_method(space, parse_boundary(space, boundary, "up"), ilp=True, gap=False)
    spec = {"shape": list(shape), "max_edge_sq": max_edge_sq, "boundary": boundary, "conormal": "up"}
    row = {
        "boundary": boundary,
        "shape": list(shape),
        "max_edge_sq": max_edge_sq,
        "columns": result.model.n_cols,
        "ilp": result.objective if result.status == "optimal" else None,
        "proven": False,
        "certified": result.message,
        "certificate": None,
        "source": "solved here (HiGHS, full model)",
    }
    if result.status == "optimal":
        certificate = optimality_certificate(result, spec)
        row.update(proven=bool(certificate["optimal"] and certificate["point"]["integral"]))
        row["certified"] = describe(certificate)
        if out is not None:
            path = Path(out) / "certificates" / f"{_name(boundary, shape, max_edge_sq)}.json"
            row["certificate"] = str(write_optimality_certificate(certificate, path).relative_to(out))
    row["ratio"] = _ratio(boundary, row["ilp"])
    row["seconds"] = round(time.perf_counter() - start, 2)
    return row


def shipped_rows(proofs: str | Path = _PROOFS, out: str | Path | None = None) -> list[dict]:
    """One row per shipped certificate ``proofs/optimal-*.json``, each re-checked now (``[]`` without them);
    with ``out``, a copy goes to ``out/certificates/`` (so that a report links, and re-checks, its own)."""
    rows = []
    for path in sorted(Path(proofs).glob("optimal-*.json")):
        start = time.perf_counter()
        certificate = json.loads(path.read_text())
        if out is not None:
            copy = Path(out) / "certificates" / path.name
            copy.parent.mkdir(parents=True, exist_ok=True)
            write_text(copy, path.read_text())
            path = copy
        check = verify_optimality_certificate(certificate)
        spec = certificate["instance"]["spec"]
        value = float(check.objective) if check.ok and check.objective is not None else None
        rows.append(
            {
                "boundary": spec["boundary"],
                "shape": spec["shape"],
                "max_edge_sq": spec["max_edge_sq"],
                "columns": certificate["instance"]["n_cols"],
                "ilp": value,
                "ratio": _ratio(spec["boundary"], value),
                "proven": bool(check.ok and check.optimal and check.integral),
                "certified": describe(certificate) if check.ok else "REJECTED: " + "; ".join(check.reasons),
                "certificate": str(path.relative_to(out)) if out is not None else str(path),
                "source": f"shipped certificate proofs/{path.name}, re-checked now",
                "seconds": round(time.perf_counter() - start, 2),
            }
        )
    return rows


def write_highdef_markdown(rows: list[dict], path: str | Path, picture: str | None = None) -> Path:
    """The table of optima, one line of proof per row, and the picture."""
    lines = [
        "# High definition: proven discrete optima against the smooth hemisphere",
        "",
        "The hemisphere problem: a digitized circle of radius R in the plane z = 0 of the box (2R, 2R, R), "
        "conormal up. Eq. (5) approximates ∫((k1 + k2)/2)² dA, which is 2π on a round hemisphere of any radius "
        "(tumcheck.energy, its sphere table). The squares have no smooth reference. Every optimum below is the "
        "ILP (8)'s, proven by an optimality certificate re-checked exactly (integral point, exact dual bound).",
        "",
        "| boundary | box | max_edge_sq | columns | ILP (8) | / 2π | proven | seconds | how |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        value = "-" if r["ilp"] is None else f"{r['ilp']:.6g}"
        ratio = "no smooth reference" if r["ratio"] is None else f"{r['ratio']:.3f}"
        lines.append(
            f"| {r['boundary']} | {tuple(r['shape'])} | {r['max_edge_sq']} | {r['columns']:,} | {value} | {ratio} "
            f"| {'yes' if r['proven'] else 'NO'} | {r['seconds']:.1f} | {r['source']} |"
        )
    lines.append("")
    for r in rows:
        link = f" ([{Path(r['certificate']).name}]({r['certificate']}))" if r["certificate"] else ""
        lines.append(
            f"- **{r['boundary']}, {tuple(r['shape'])}, max_edge_sq {r['max_edge_sq']}**{link}: {r['certified']}."
        )
    if picture:
        lines += ["", f"![the hemisphere's proven discrete optimum over 2π against the radius]({picture})", ""]
    return write_text(Path(path), "\n".join(lines) + "\n")


def plot_hemisphere(rows: list[dict], path: str | Path) -> Path:
    """The proven hemisphere optima over ``2 pi`` against the radius, one line per ``max_edge_sq``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    circles = [r for r in rows if r["ratio"] is not None and r["proven"]]
    for m in sorted({r["max_edge_sq"] for r in circles}):
        points = sorted(
            (int(r["boundary"].split(":")[1].split("+")[0]), r["ratio"]) for r in circles if r["max_edge_sq"] == m
        )
        ax.plot(*zip(*points, strict=True), "o-", label=f"discrete optimum, max_edge_sq {m}")
    ax.axhline(1.0, color="k", lw=0.8, ls="--", label="round hemisphere (2π)")
    ax.set_xlabel("radius R (lattice units)")
    ax.set_ylabel("Willmore energy / 2π")
    radii = sorted({int(r["boundary"].split(":")[1].split("+")[0]) for r in circles})
    if radii:
        ax.set_xticks(radii)
    ax.set_title("hemisphere: proven discrete optimum against the round one")
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def reproduce_highdef(
    out: str | Path,
    *,
    cases: Sequence[tuple[str, Sequence[int], int]] | None = None,
    proofs: str | Path | None = _PROOFS,
    progress: bool = False,
) -> dict:
    """``tumcheck reproduce highdef``: solve and certify ``cases`` (default :data:`HIGHDEF_CASES`), re-check the
    shipped certificates under ``proofs`` (``None``: none), write ``highdef.md``, ``highdef.json`` and
    ``hemisphere.png`` into ``out``."""
    from tqdm import tqdm

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cases = HIGHDEF_CASES if cases is None else cases
    rows = []
    bar = tqdm(cases, desc="highdef", unit="ILP", disable=not progress, leave=False)
    for boundary, shape, m in bar:
        bar.set_postfix_str(f"{boundary} max_edge_sq {m}")
        rows.append(solve_case(boundary, shape, m, out))
    if proofs is not None:
        rows.extend(shipped_rows(proofs, out))
    picture = plot_hemisphere(rows, out / "hemisphere.png").name
    write_text(out / "highdef.json", json.dumps(rows, indent=1))
    markdown = write_highdef_markdown(rows, out / "highdef.md", picture)
    return {"rows": rows, "markdown": str(markdown), "picture": str(out / picture)}
