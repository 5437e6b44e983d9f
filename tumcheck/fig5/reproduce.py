"""``tumcheck reproduce fig5``: the series, the optimal faces of its cases, optionally a hunt and certificates.

:func:`reproduce_fig5` runs the series (:mod:`tumcheck.fig5.series`), explores the optimal face of each
unperturbed case (:mod:`tumcheck.fig5.face_hunt`), runs a hunt level (:mod:`tumcheck.fig5.hunt`) and certifies
the smallest fractional optima it finds (:mod:`tumcheck.fig5.certificates`), all tabled in ``fig5.md``.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tumcheck.errors import InputError
from tumcheck.fig5.certificates import write_fractional_certificate
from tumcheck.fig5.face_hunt import _explore_spec, draw_face_pair
from tumcheck.fig5.hunt import hunt_specs, run_hunt
from tumcheck.fig5.series import FIG5_CASES, fig5_series


def _series_faces(cases: Sequence[dict], rows: list[dict], out: Path, max_columns: int, progress: bool) -> list[dict]:
    """The optimal face of each unperturbed series case (:func:`face_task`), appended to ``fig5.md``."""
    results = []
    for case, row in zip(cases, rows, strict=True):
        if "perturbation" in case:
            continue
        if row["n_cols"] > max_columns:
            results.append({"name": case["name"], "explored": False, "n_cols": row["n_cols"]})
            continue
        if progress:
            print(f"fig5: optimal face of {case['name']} ...", flush=True)
        _, lp, face, task = _explore_spec({k: v for k, v in case.items() if k != "name"})
        task["pictures"] = draw_face_pair(lp, face, out, case["name"]) if face is not None and face.success else []
        results.append({"name": case["name"], "explored": "face" in task, **task})
    lines = [
        "",
        "## Optimal faces (unperturbed energy)",
        "",
        "Exact duals from the optimal basis, the face's free columns, and its vertices "
        "(`tumcheck.faces.explore_face`; every vertex checked exactly).",
        "",
        "| case | columns | LP optimum | free columns | dim <= | vertices | fractional | denominators | how |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        if not r["explored"]:
            lines.append(
                f"| {r['name']} | {r['n_cols']} | - | - | - | - | - | - | not explored (> {max_columns} columns) |"
            )
            continue
        f = r["face"]
        how = "complete enumeration" if f["complete"] else f"sampled ({f['n_lps']} LPs)"
        if not f["success"]:
            how = f["message"]
        lines.append(
            f"| {r['name']} | {r['n_cols']} | {f['objective_float']} | {f['n_free']} | {f['dimension_bound']} "
            f"| {f['vertices']} | {f['fractional_vertices']} | {f['denominators'] or '-'} | {how} |"
        )
    pictured = [r for r in results if r.get("pictures")]
    if pictured:
        r = next((r for r in pictured if r["face"]["fractional_vertices"]), pictured[0])
        fractional = r["face"]["fractional_vertices"]
        lines += [
            "",
            f"Two optimal vertices of the face of **{r['name']}**, same exact objective {r['face']['objective']}: "
            + (
                "a fractional one beside an integral one."
                if fractional
                else "no fractional vertex was found on "
                "any face explored, so these are two distinct integral optima (a tie between surfaces)."
            ),
            "",
        ]
        for k, picture in enumerate(r["pictures"]):
            kind = "fractional" if fractional and k == 0 else "integral"
            caption = f"{r['name']}: {kind} optimal vertex, objective {r['face']['objective_float']:.12g}"
            lines += [f"![{caption}]({picture})", ""]  # a paragraph each: a captioned figure in the report
    with open(out / "fig5.md", "a") as md:
        md.write("\n".join(lines) + "\n")
    (out / "faces.json").write_text(json.dumps(results, indent=1, default=str))
    return results


def reproduce_fig5(
    out: str | Path,
    *,
    cases: Sequence[str] | None = None,
    hunt: str | None = None,
    seeds: int = 4,
    certify: int = 0,
    time_limit: float | None = None,
    progress: bool = True,
    faces: bool = True,
    face_max_columns: int = 200_000,
) -> dict:
    """``tumcheck reproduce fig5``: the series, optionally a hunt, optionally certificates of what it found.

    ``cases`` selects cases of :data:`FIG5_CASES` by name; ``hunt`` is a
    :func:`hunt_specs` level (``None``: no hunt); ``certify`` certificates are
    written to ``out/proofs/`` for the smallest fractional optima found.
    With ``faces`` the optimal face of each unperturbed case of up to
    ``face_max_columns`` columns is explored (:func:`face_task`) and tabled
    in ``fig5.md`` under "Optimal faces"; larger cases are listed as not explored.
    """
    out = Path(out)
    chosen = list(FIG5_CASES)
    if cases:
        names = {c["name"]: c for c in FIG5_CASES}
        unknown = [n for n in cases if n not in names]
        if unknown:
            raise InputError(f"unknown fig5 case {unknown[0]!r}: expected one of {', '.join(names)}")
        chosen = [names[n] for n in cases]
    rows = fig5_series(out, chosen, time_limit=time_limit, progress=progress)
    summary: dict[str, Any] = {"series": rows, "markdown": str(out / "fig5.md")}
    if faces:
        summary["faces"] = _series_faces(chosen, rows, out, face_max_columns, progress)
    if hunt:
        found = run_hunt(hunt_specs(hunt, seeds=range(seeds)), out / "hunt", progress=progress)
        summary["hunt"] = {
            "level": hunt,
            "text": str(found),
            "lps_solved": found.lps_solved,
            "fractional": [f["spec"] for f in found.fractional],
            "largest_space": found.largest_space,
            "largest_n_cols": found.largest_n_cols,
        }
        certificates = []
        smallest = sorted(found.fractional, key=lambda f: (f["result"]["n_cols"], f["result"]["n_fractional"]))
        for k, item in enumerate(smallest[:certify]):
            path = write_fractional_certificate(item["spec"], out / "proofs" / f"fractional-{k}.json")
            certificates.append(str(path))
        summary["certificates"] = certificates
        with open(out / "fig5.md", "a") as md:
            md.write(f"\n## Hunt ({hunt})\n\n{found}\n\n")
            for f in found.fractional:
                s, r = f["spec"], f["result"]
                md.write(
                    f"- shape {tuple(s['shape'])}, max_edge_sq {s['max_edge_sq']}, {s['boundary']} ({s['conormal']}), "
                    f"perturbation {s['perturbation']}, seed {s['seed']}: {r['n_fractional']} fractional entries, "
                    f"values {', '.join(r['fractional_values'][:8])}\n"
                )
            for path in certificates:
                link = Path(path).resolve().relative_to(out.resolve()).as_posix()
                md.write(f"- certificate: [{link}]({link}) (check it with `tumcheck verify {path}`)\n")
    return summary
