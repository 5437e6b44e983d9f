"""The Theorem 1 reproduction: ``theorem1.md``, its pictures and certificates (``tumcheck reproduce theorem1``).

:func:`reproduce_theorem1` puts the parts together: the printed Table 1
(:mod:`~tumcheck.theorem1.table1`), the rebuilt configurations
(:mod:`~tumcheck.theorem1.fig4`, drawn by :mod:`~tumcheck.theorem1.pictures`),
the minimal violators and sub-dictionaries (:mod:`~tumcheck.theorem1.minimal`),
every NOT TU claim written as a checked certificate
(:mod:`~tumcheck.theorem1.certificates`).
"""

from __future__ import annotations

from pathlib import Path

from tumcheck.lattice import TriangleSpace
from tumcheck.matrices import constraint_matrix_b, constraint_matrix_d
from tumcheck.theorem1.certificates import certify
from tumcheck.theorem1.fig4 import (
    Fig4Configuration,
    _label_number,
    configuration_verdict,
    fan_configuration_verdict,
    smallest_embedding,
)
from tumcheck.theorem1.minimal import MINIMAL_CASES, minimal_violator, smallest_subdictionary
from tumcheck.theorem1.pictures import draw_configuration, draw_triangles
from tumcheck.theorem1.table1 import PRINTED_TABLE_NOTES, printed_table_facts
from tumcheck.verdict import TUVerdict


def _matrix_markdown(config: Fig4Configuration) -> list[str]:
    cert = config.certificate
    heads = [config.col_name(c) for c in cert.cols]
    lines = ["| row \\ column | " + " | ".join(heads) + " | row sum |", "|---" * (len(heads) + 2) + "|"]
    for r, entries in zip(cert.rows, cert.entries, strict=True):
        cells = [f"{v:+d}" if v else "." for v in entries]
        lines.append(f"| {config.row_name(r)} | " + " | ".join(cells) + f" | {sum(entries)} |")
    lines.append("| column sum | " + " | ".join(str(s) for s in cert.col_sums) + f" | **{cert.total}** |")
    return lines


def _configuration_markdown(config: Fig4Configuration, cert_path: str, picture: str, fan_tu: TUVerdict | None):
    cert = config.certificate
    walk = " -> ".join(
        f"{config.labels[t]} ({config.edge_labels[int(config.space.triangle_edges[t // 2, a])]} in, "
        f"{config.edge_labels[int(config.space.triangle_edges[t // 2, b])]} out)"
        for t, a, b in config.hole.walk
    )
    lines = [
        f"Space: `{config.space}`, `drop_flat_folds={config.drop_flat_folds}` "
        f"(D is {3 * config.space.n_oriented} x {constraint_matrix_d(config.space, config.drop_flat_folds).shape[1]}).",
        "",
        f"![Rebuilt Fig. 4 configuration: T1, T5, T9 in colour, e1, e2, e3 thick, normals as arrows]({picture})",
        "",
        "| label | oriented triangle (cyclic vertex order) | role |",
        "|---|---|---|",
    ]
    columns = set(config.hole.triangles)
    for t, name in sorted(config.labels.items(), key=lambda kv: _label_number(kv[1])):
        role = "fan (paper's name)" if name in ("T1", "T5", "T9") else ""
        role = (role + ", " if role else "") + ("triangle column" if t in columns else "quadrangles only")
        lines.append(f"| {name} | {config.describe_triangle(t)} | {role} |")
    lines += ["", "| edge | endpoints |", "|---|---|"]
    for e, name in sorted(config.edge_labels.items(), key=lambda kv: (kv[1][0], int(kv[1][1:]))):
        u, v = config.space.edges[e]
        lines.append(f"| {name} | {config.space.describe_point(u)} - {config.space.describe_point(v)} |")
    lines += [
        "",
        f"Walk of the triangle columns: {walk} -> back to {config.labels[config.hole.walk[0][0]]}.",
        "",
        *_matrix_markdown(config),
        "",
        f"Every row and column sum is even (the submatrix is Eulerian); the entry sum is **{cert.total}**, "
        f"which is {cert.total % 4} mod 4, so Camion's criterion fails; the exact determinant "
        f"(fraction-free Bareiss, re-checked with sympy by the verifier) is **{cert.determinant}**. "
        f"Certificate: [`{Path(cert_path).name}`]({cert_path}) (`tumcheck verify {Path(cert_path).name}`).",
    ]
    if fan_tu is not None:
        lines += [
            "",
            f"The paper's literal configuration in this space -- the rows of all flags on e1, e2, e3, the "
            f"columns T1, T5, T9 and all quadrangles on e1, e2, e3 -- is **{fan_tu.verdict}** "
            f"({fan_tu.message}), as the fan lemma says.",
        ]
    return lines


def reproduce_theorem1(
    out_dir,
    *,
    confirm: bool = False,
    time_limit: float | None = None,
    confirm_time_limit: float | None = 1800.0,
    progress: bool = False,
) -> dict:
    """Write the Theorem 1 reproduction to ``out_dir`` and return a summary (plain data plus paths).

    Files: ``theorem1.md`` (the summary), ``fig4.png`` and
    ``fig4-no-flat-folds.png`` (the rebuilt configurations),
    ``subdictionary*.png`` (the smallest non-TU sub-dictionaries) and
    ``certificates/*.json`` (every NOT TU claim, each re-checked by
    :func:`tumcheck.certificate.verify_certificate` as it is written).  With
    ``confirm`` the minimal violators are also confirmed by the exhaustive
    search below their size, each within ``confirm_time_limit`` seconds (here:
    under a minute per case for the cube with ``max_edge_sq=2``, 11 and 21
    minutes for D with ``max_edge_sq=3`` with and without flat folds; a search
    cut off by the limit is reported with the order it completed).
    """
    from tqdm import tqdm

    out = Path(out_dir)
    certs = out / "certificates"
    certs.mkdir(parents=True, exist_ok=True)
    bar = tqdm(total=4, desc="theorem 1", disable=not progress, leave=False)
    summary: dict = {"out": str(out), "configurations": [], "minimal": [], "subdictionaries": []}
    facts = printed_table_facts()
    md = [
        "# Theorem 1: D is not totally unimodular",
        "",
        "Reproduction of Section 4.2 (Theorem 1, Fig. 4, Table 1) of Schoenemann, Masnou and Cremers, "
        "with checkable certificates. Proofs: `proofs/theorem-1.md`.",
        "",
        "## The printed Table 1",
        "",
        PRINTED_TABLE_NOTES.format(
            rows=facts["printed_size"][0],
            cols=facts["printed_size"][1],
            needed=facts["rows_needed"],
            no_edge=", ".join(facts["no_common_edge"]),
            odd=", ".join(facts["odd_rows"]),
            total=facts["entry_sum"],
        ),
    ]
    for drop, stem in ((False, "fig4"), (True, "fig4-no-flat-folds")):
        config, log = smallest_embedding(drop_flat_folds=drop, time_limit=time_limit)
        bar.update()
        if config is None:
            md += [f"## Rebuilt configuration (drop_flat_folds={drop})", "", "None found in the spaces tried.", ""]
            continue
        source = constraint_matrix_d(config.space, drop_flat_folds=drop)
        verdict = configuration_verdict(config)
        cert = certify(verdict, source, certs / f"theorem-1-{stem}.json", drop_flat_folds=drop)
        picture = draw_configuration(config, out / f"{stem}.png")
        try:
            fan_tu = fan_configuration_verdict(config)
        except ImportError:  # CMR is a test extra
            fan_tu = None
        chosen = next(
            i
            for i, e in enumerate(log)
            if e["result"].startswith("configuration") and tuple(e["shape"]) == tuple(config.space.shape)
            and e["max_edge_sq"] == config.space.max_edge_sq
        )  # fmt: skip
        smaller = [entry for entry in log[:chosen] if entry["result"] != "no triangles"]
        md += [
            f"## Rebuilt configuration{' without flat folds' if drop else ''}",
            "",
            f"Smallest space: `shape={tuple(config.space.shape)}`, `max_edge_sq={config.space.max_edge_sq}` "
            f"({len(log)} candidate spaces tried in order; those with triangles before it: "
            + ("; ".join(f"{tuple(e['shape'])}, k={e['max_edge_sq']}: {e['result']}" for e in smaller) or "none")
            + ").",
            "",
            *_configuration_markdown(config, f"certificates/{Path(cert['path']).name}", f"{stem}.png", fan_tu),
            "",
        ]
        summary["configurations"].append(
            {
                "drop_flat_folds": drop,
                "shape": list(config.space.shape),
                "max_edge_sq": config.space.max_edge_sq,
                "size": config.size,
                "entry_sum": config.entry_sum,
                "determinant": config.certificate.determinant,
                "certificate": cert["path"],
                "picture": picture,
                "fan_configuration": None if fan_tu is None else fan_tu.verdict,
            }
        )
    md += [
        "## Minimal violators",
        "",
        "Smallest violating square submatrix (every smaller one has determinant 0 or +-1). Holes are the only "
        "minimal violators (proofs/theorem-1.md, Lemma 2), and the walk search is complete size by size"
        + ("; the exhaustive search of `tumcheck.determinants` is run below each size as well." if confirm else ".")
        + "",
        "",
        "| matrix | space | drop_flat_folds | size | det | general bound | proof | seconds | certificate |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, kind, shape, k, drop in MINIMAL_CASES:
        row = minimal_violator(
            kind, shape, k, drop, confirm=confirm, time_limit=time_limit, confirm_time_limit=confirm_time_limit
        )
        verdict = row.pop("verdict")
        cert_path = None
        if verdict.verdict == "NOT TU":
            space = TriangleSpace(shape, k)
            source = constraint_matrix_d(space, drop) if kind == "D" else constraint_matrix_b(space)
            cert_path = certify(verdict, source, certs / f"theorem-1-minimal-{name}.json")["path"]
        proof = row["proof"]
        if "exhaustive" in row:
            ex = row["exhaustive"]
            if ex["confirms"]:
                proof += f"; exhaustive search: no violator below {row['size']} ({ex['seconds']:.0f} s)"
            else:
                proof += f"; exhaustive search stopped at its time limit: none up to {ex['max_size']}"
        md.append(
            f"| {kind} | {tuple(shape)}, k={k} | {'' if kind == 'B' else drop} | {row['size']} | {row['determinant']} "
            f"| {row['general_bound']} | {proof} | {row['seconds']:.2f} | "
            + (f"[`{Path(cert_path).name}`](certificates/{Path(cert_path).name})" if cert_path else "")
            + " |"
        )
        summary["minimal"].append(row | {"name": name, "certificate": cert_path})
    bar.update()
    md += [
        "",
        "## Smallest sub-dictionaries with D not TU",
        "",
        "Fewest oriented triangles whose D (rows: their flags; columns: them and their quadrangles) is not TU. "
        "The lower bound is proved in proofs/theorem-1.md (Proposition 6); each listed set also has D TU "
        "after removing any one triangle (checked).",
        "",
    ]
    for drop, shape, stem in ((False, (1, 1, 0), "subdictionary"), (True, (1, 1, 1), "subdictionary-no-flat-folds")):
        space = TriangleSpace(shape, 2)
        result = smallest_subdictionary(space, drop_flat_folds=drop)
        labels = {t: f"S{i + 1}" for i, t in enumerate(result["oriented"])}
        columns = set(result["hole"].triangles)
        picture = draw_triangles(
            space,
            labels,
            out / f"{stem}.png",
            title=f"{space}: {result['size']} oriented triangles, D not TU (triangle columns opaque)",
            highlight=columns,
        )
        verdict = result["verdict"]
        cert_path = certify(
            verdict,
            constraint_matrix_d(space, drop),
            certs / f"theorem-1-{stem}.json",
            subdictionary=[int(t) for t in result["oriented"]],
        )["path"]
        md += [
            f"### {'Without' if drop else 'With'} flat folds: {result['size']} oriented triangles "
            f"(lower bound {result['lower_bound']}; {'optimal' if result['optimal'] else 'not shown optimal'})",
            "",
            f"![Smallest non-TU sub-dictionary {'without' if drop else 'with'} flat folds: triangle columns opaque]"
            f"({stem}.png)",
            "",
            "| label | oriented triangle | in the odd hole |",
            "|---|---|---|",
            *[
                f"| {labels[t]} | {' -> '.join(space.describe_point(v) for v in space.oriented_vertices(t))} | "
                + ("triangle column" if t in columns else "quadrangles only")
                + " |"
                for t in result["oriented"]
            ],
            "",
            f"{verdict.message}; every subset with one triangle fewer: "
            f"{'TU' if result['subsets_tu'] else 'NOT all TU'}. Certificate: "
            f"[`{Path(cert_path).name}`](certificates/{Path(cert_path).name}).",
            "",
        ]
        summary["subdictionaries"].append(
            {
                "drop_flat_folds": drop,
                "shape": list(shape),
                "max_edge_sq": 2,
                "size": result["size"],
                "optimal": result["optimal"],
                "oriented": [int(t) for t in result["oriented"]],
                "certificate": cert_path,
                "picture": picture,
            }
        )
    bar.update()
    md += [
        "## Monotonicity",
        "",
        "A quadrangle is determined by its two triangles, so D of a sub-dictionary is a submatrix of D of "
        "any dictionary containing it: every certificate above stays a certificate in every triangle space "
        "whose dictionary contains (a congruent copy of) its triangles -- any box containing the shape, "
        "with any larger max_edge_sq (proofs/theorem-1.md, Proposition 7). The flat-fold-free certificates "
        "hold for D with or without flat folds; the others need the flat folds.",
        "",
    ]
    path = out / "theorem1.md"
    path.write_text("\n".join(md) + "\n")
    bar.update()
    bar.close()
    summary["markdown"] = str(path)
    return summary
