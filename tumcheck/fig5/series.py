"""The Fig. 5 series: the cases of :data:`FIG5_CASES`, in increasing richness of the triangle space.

:func:`fig5_case` solves one case and writes its picture, meshes and optimality certificate, with the exact
integrality report and, where the LP optimum is fractional, the ILP beside it (integrality gap);
:func:`fig5_series` runs the cases into a folder and :func:`write_series_markdown` tables them.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tumcheck.instances import hunt_boundary, hunt_model, space_of
from tumcheck.optimality import describe, optimality_certificate, write_optimality_certificate
from tumcheck.solve import build_model, integrality_gap, solve_lp

# The series, in increasing richness of the triangle space.
FIG5_CASES: list[dict[str, Any]] = [
    {"name": "flat-2x2", "shape": [2, 2, 1], "max_edge_sq": 2, "boundary": "rect:2x2", "conormal": "inward"},
    {"name": "cup-2x2", "shape": [2, 2, 1], "max_edge_sq": 2, "boundary": "rect:2x2", "conormal": "up"},
    {"name": "cup-2x2-rich", "shape": [2, 2, 2], "max_edge_sq": 3, "boundary": "rect:2x2", "conormal": "up"},
    {"name": "tube-2x2", "shape": [2, 2, 2], "max_edge_sq": 3, "boundary": "loops:2x2@0:2", "conormal": "toward"},
    {"name": "saddle-2", "shape": [2, 2, 2], "max_edge_sq": 3, "boundary": "saddle:2", "conormal": "centroid"},
    {"name": "dome-circle", "shape": [4, 4, 2], "max_edge_sq": 5, "boundary": "circle:2", "conormal": "up"},
    {"name": "cup-4x4", "shape": [4, 4, 2], "max_edge_sq": 9, "boundary": "rect:4x4", "conormal": "up"},
    # The face hunt's tie (proofs/tie-outward-square-331-k6-*.json): unperturbed Willmore energy, fractional
    # optimal vertices (halves) on the optimal face beside integral ones of the same exact value.
    {
        "name": "tie-outward-square",
        "shape": [3, 3, 1],
        "max_edge_sq": 6,
        "boundary": "rect:1x1+1+1@0",
        "conormal": "outward",
    },
    # What the hunt found (proofs/fractional-halves-circle-332.json, proofs/fractional-halves-saddle-222.json):
    # not the Willmore energy but its weights times seeded factors in [0.8, 1.2] and [0, 2].
    {
        "name": "dome-perturbed",
        "shape": [3, 3, 2],
        "max_edge_sq": 5,
        "boundary": "circle:1.5+1.5+1.5",
        "conormal": "up",
        "perturbation": {"kind": "relative", "scale": 0.2},
        "seed": 3,
    },
    {
        "name": "saddle-perturbed",
        "shape": [2, 2, 2],
        "max_edge_sq": 3,
        "boundary": "saddle:2",
        "conormal": "above",
        "perturbation": {"kind": "relative", "scale": 1.0},
        "seed": 3,
    },
]


def fig5_case(
    case: dict,
    out: str | Path,
    *,
    time_limit: float | None = None,
    ilp_time_limit: float | None = 300.0,
    progress: bool = False,
) -> dict:
    """Solve one case of the series and write its picture, mesh and statistics into ``out``.

    Returns plain data: sizes, times, objective, the integrality report (how
    many fractional entries, which exact values), mesh statistics, file names,
    the optimality certificate written to ``out/certificates/NAME.json``
    (:mod:`tumcheck.optimality`) and, when fractional, the ILP comparison.  A case with a ``perturbation``
    (and ``seed``) uses the hunt's exact cost (:func:`hunt_model`).
    """
    from tumcheck.surface import SurfaceMesh, mesh_statistics, render_png, write_mesh

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    if "perturbation" in case:
        model, _, _ = hunt_model(case)
        space, boundary = model.space, model.boundary
    else:
        space = space_of(case)
        boundary = hunt_boundary(space, case["boundary"], case.get("conormal", "inward"))
        model = build_model(space, boundary, case.get("energy", "willmore"), progress=progress)
    lp = solve_lp(model, time_limit=time_limit, progress=progress)
    report = lp.integrality
    row: dict[str, Any] = {
        "name": case["name"],
        "shape": list(space.shape),
        "max_edge_sq": space.max_edge_sq,
        "boundary": boundary.name,
        "conormal": case.get("conormal", "inward"),
        "energy": model.energy if "perturbation" not in case else f"{model.energy}, perturbed {case['perturbation']}",
        "n_rows": model.n_rows,
        "n_cols": model.n_cols,
        "n_triangle_columns": model.n_triangle_columns,
        "n_quadrangle_columns": model.n_cols - model.n_triangle_columns,
        "build_seconds": model.timings["build"],
        "solve_seconds": lp.timings.get("solve", 0.0),
        "status": lp.status,
        "message": lp.message,
        "objective": lp.objective,
        "integral": bool(report and report.integral),
        "vertex_proved": bool(report and report.vertex_proved),
        "n_fractional": len(report.exact_values) if report else None,
        "fractional_values": [str(v) for v in report.distinct_values] if report else [],
        "check": report.message if report else None,
    }
    if lp.x is not None:
        mesh = SurfaceMesh.from_result(lp)
        stats = mesh_statistics(mesh)
        row["mesh"] = stats.as_dict()
        row["mesh_summary"] = str(stats)
        verdict = "integral" if row["integral"] else f"{row['n_fractional']} fractional entries (red)"
        title = f"{case['name']}: {boundary.name}, {space}\nobjective {lp.objective:.4f}, {verdict}"
        row["picture"] = render_png(mesh, out / f"{case['name']}.png", title=title).name
        row["obj"] = write_mesh(mesh, out / f"{case['name']}.obj").name
        row["ply"] = write_mesh(mesh, out / f"{case['name']}.ply").name
    if lp.status == "optimal" and lp.dual is not None and report is not None:
        # The LP optimum's certificate (point checked in integers, exact dual bound), re-checked by the report.
        certificate = optimality_certificate(lp, {k: v for k, v in case.items() if k != "name"})
        path = write_optimality_certificate(certificate, out / "certificates" / f"{case['name']}.json")
        row["certificate"] = str(path.relative_to(out))
        row["certified"] = describe(certificate)
    if lp.status == "optimal" and report is not None and not report.integral:
        gap, _ = integrality_gap(model, lp, time_limit=ilp_time_limit, progress=progress)
        row["gap"] = gap.as_dict()
    return row


def _result_text(row: dict) -> str:
    if row["status"] != "optimal":
        return row["status"]
    if row["integral"]:
        return "integral"
    return f"FRACTIONAL: {row['n_fractional']} entries, values {', '.join(row['fractional_values'])}"


def write_series_markdown(rows: list[dict], path: str | Path) -> Path:
    """The series as a Markdown table plus one line of detail per case."""
    lines = [
        "# Fig. 5 series: LP relaxation (9) at increasing richness",
        "",
        "| case | space | boundary | energy | rows x cols | build s | solve s | objective | result | mesh |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        objective = "-" if r["objective"] is None else f"{r['objective']:.6g}"
        result = _result_text(r)
        mesh = r.get("mesh", {})
        mesh_text = (
            f"chi={mesh.get('euler_characteristic')}, {mesh.get('components')} comp., "
            f"{mesh.get('self_intersections')} self-int."
            if mesh
            else "-"
        )
        lines.append(
            f"| {r['name']} | {tuple(r['shape'])}, max_edge_sq {r['max_edge_sq']} | {r['boundary']} ({r['conormal']}) "
            f"| {r['energy']} "
            f"| {r['n_rows']} x {r['n_cols']} | {r['build_seconds']:.2f} | {r['solve_seconds']:.2f} | {objective} "
            f"| {result} | {mesh_text} |"
        )
    lines.append("")
    for r in rows:
        lines.append(f"- **{r['name']}**: {r['check']}.")
        if "certified" in r:
            lines.append(f"  Certified ([{r['certificate']}]({r['certificate']})): {r['certified']}.")
        if "picture" in r:
            lines.append(f"  Mesh: {r.get('mesh_summary')}.")
        if "gap" in r:
            g = r["gap"]
            lines.append(f"  Integrality gap: {_gap_text(g)}.")
    # Pictures in blocks of their own (the report shows each as a captioned figure).
    pictures = [r for r in rows if "picture" in r]
    if pictures:
        lines += ["", "### Pictures", ""]
        for r in pictures:
            objective = "infeasible" if r.get("objective") is None else f"objective {r['objective']:.6g}"
            lines += [f"![{r['name']}: {objective}, {_result_text(r)}]({r['picture']})", ""]
    path = Path(path)
    path.write_text("\n".join(lines) + "\n")
    return path


def fig5_series(
    out: str | Path,
    cases: Sequence[dict] | None = None,
    *,
    time_limit: float | None = None,
    ilp_time_limit: float | None = 300.0,
    progress: bool = False,
) -> list[dict]:
    """Run the series (default :data:`FIG5_CASES`) into ``out``: pictures, meshes, ``fig5.json``, ``fig5.md``.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as out:
    ...     rows = fig5_series(out, FIG5_CASES[:1])
    ...     files = sorted(p.name for p in Path(out).iterdir())
    >>> rows[0]["integral"], rows[0]["objective"], rows[0]["certificate"], files[:4]
    (True, 0.0, 'certificates/flat-2x2.json', ['certificates', 'fig5.json', 'fig5.md', 'flat-2x2.obj'])
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    from tqdm import tqdm

    rows = []
    bar = tqdm(cases or FIG5_CASES, desc="fig5 series", unit="case", disable=not progress, leave=False)
    for case in bar:
        bar.set_postfix_str(case["name"])
        rows.append(fig5_case(case, out, time_limit=time_limit, ilp_time_limit=ilp_time_limit, progress=False))
    (out / "fig5.json").write_text(json.dumps(rows, indent=1, default=str))
    write_series_markdown(rows, out / "fig5.md")
    return rows


def _gap_text(gap: dict) -> str:
    """One line for a :class:`GapReport` dict: values to 7 digits, the gap absolute and relative to the ILP."""
    lp, ilp = gap["lp_objective"], gap["ilp_objective"]
    if lp is None or ilp is None:
        return f"LP {lp}, ILP {ilp} ({gap['ilp_status']})"
    relative = gap.get("relative_gap")
    relative_text = "" if relative is None else f", {100 * relative:.2f} % of the ILP value"
    return (
        f"LP {lp:.7g}, ILP {ilp:.7g} ({gap['ilp_status']}), gap {gap['gap']:.4g} absolute{relative_text}; "
        f"LP {gap['lp_time']:.2f} s, ILP {gap['ilp_time']:.2f} s"
    )
