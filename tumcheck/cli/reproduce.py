"""``tumcheck reproduce``: a result of the paper into an output folder, one target per result.

The targets: ``theorem1``, ``phase-table``, ``fig5``, ``highdef`` and ``all`` (the HTML report of them all).
"""

from __future__ import annotations

from pathlib import Path

# Each reproduction target registers ``_add_reproduce_<name>(targets)`` in this list.
_REPRODUCE_TARGETS: list = []


def _add_reproduce(sub) -> None:
    p = sub.add_parser("reproduce", help="reproduce a result of the paper into an output folder")
    targets = p.add_subparsers(dest="target", required=True)
    for add in _REPRODUCE_TARGETS:
        add(targets)


def _add_reproduce_theorem1(targets) -> None:
    p = targets.add_parser("theorem1", help="Theorem 1: the Fig. 4 / Table 1 counterexample, minimal violators")
    p.add_argument("--out", required=True, help="output folder (theorem1.md, pictures, certificates/)")
    p.add_argument("--confirm", action="store_true", help="also confirm minimality by exhaustive search (minutes)")
    p.add_argument("--time-limit", type=float, help="seconds per search")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=_run_reproduce_theorem1)


def _run_reproduce_theorem1(args) -> int:
    from tumcheck.theorem1 import reproduce_theorem1

    summary = reproduce_theorem1(
        args.out, confirm=args.confirm, time_limit=args.time_limit, progress=not args.no_progress
    )
    for c in summary["configurations"]:
        print(
            f"Fig. 4 rebuilt (drop_flat_folds={c['drop_flat_folds']}): shape {tuple(c['shape'])}, "
            f"max_edge_sq {c['max_edge_sq']}: {c['size']} x {c['size']} Eulerian submatrix, "
            f"entry sum {c['entry_sum']}, det {c['determinant']} -> NOT TU ({c['certificate']})"
        )
    for m in summary["minimal"]:
        flat = "" if m["drop_flat_folds"] is None else f", drop_flat_folds={m['drop_flat_folds']}"
        print(f"smallest violator of {m['matrix']} {tuple(m['shape'])}, k={m['max_edge_sq']}{flat}: {m['size']}")
    print(f"wrote {summary['markdown']}")
    return 0


_REPRODUCE_TARGETS.append(_add_reproduce_theorem1)


def _add_reproduce_phase_table(targets) -> None:
    p = targets.add_parser("phase-table", help="TU phase table of B and D over small triangle spaces")
    p.add_argument("--out", required=True, help="output folder (phase-table.md, phase-table.json, certificates/)")
    p.add_argument("--shapes", nargs="+", metavar="NXxNYxNZ", help="default: 1x1x0 1x1x1 2x2x1 2x2x2")
    p.add_argument("--max-edge-sq", type=int, nargs="+", metavar="K", help="default: 1 2 3 4 5")
    p.add_argument("--time-limit", type=float, default=120.0, help="seconds per walk search (default 120)")
    p.add_argument("--cmr", choices=["auto", "always", "never"], default="auto", help="CMR cross-checks")
    p.add_argument("--cmr-time-limit", type=float, default=30.0, help="seconds per CMR run (default 30)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=_run_reproduce_phase_table)


def _run_reproduce_phase_table(args) -> int:
    from pathlib import Path

    from tumcheck.phase import reproduce_phase_table

    cells = reproduce_phase_table(
        args.out,
        shapes=args.shapes,
        max_edge_sqs=args.max_edge_sq,
        time_limit=args.time_limit,
        cmr={"auto": "auto", "always": True, "never": False}[args.cmr],
        cmr_time_limit=args.cmr_time_limit,
        progress=not args.no_progress,
    )
    counts = {v: sum(c["verdict"] == v for c in cells) for v in ("TU", "NOT TU", "UNDECIDED")}
    checked = [c for c in cells if c["cmr"] and c["cmr"]["verdict"] in ("TU", "NOT TU")]
    disagree = [c for c in checked if c["cmr"]["verdict"] != c["verdict"]]
    print(f"{len(cells)} cells: {counts['TU']} TU, {counts['NOT TU']} NOT TU, {counts['UNDECIDED']} UNDECIDED")
    if disagree:
        print(f"CMR disagrees on {len(disagree)} cells")
    print(f"wrote {Path(args.out) / 'phase-table.md'}")
    return 1 if disagree else 0


_REPRODUCE_TARGETS.append(_add_reproduce_phase_table)


def _add_reproduce_fig5(targets) -> None:
    p = targets.add_parser("fig5", help="Fig. 5: LP relaxations at increasing richness; hunt for fractional optima")
    p.add_argument("--out", required=True, help="output folder (fig5.md, fig5.json, pictures, meshes)")
    p.add_argument("--cases", help="comma-separated case names (default: all of tumcheck.fig5.FIG5_CASES)")
    p.add_argument("--hunt", choices=["small", "default", "large"], help="also run this level of the hunt grid")
    p.add_argument("--seeds", type=int, default=4, help="perturbation seeds per hunt cell")
    p.add_argument("--certify", type=int, default=0, metavar="N", help="certify the N smallest fractional optima found")
    p.add_argument("--time-limit", type=float, help="seconds per LP of the series")
    p.add_argument("--no-progress", action="store_true", help="no progress output")
    p.add_argument("--no-faces", action="store_true", help="do not explore the optimal faces of the series")
    p.add_argument(
        "--face-max-columns", type=int, default=200_000, metavar="N", help="explore faces of cases up to N columns"
    )
    p.set_defaults(run=_run_reproduce_fig5)


def _run_reproduce_fig5(args) -> int:
    from tumcheck.fig5 import reproduce_fig5

    summary = reproduce_fig5(
        args.out,
        cases=args.cases.split(",") if args.cases else None,
        hunt=args.hunt,
        seeds=args.seeds,
        certify=args.certify,
        time_limit=args.time_limit,
        progress=not args.no_progress,
        faces=not args.no_faces,
        face_max_columns=args.face_max_columns,
    )
    for r in summary["series"]:
        if r["status"] != "optimal":
            verdict = r["status"]
        elif r["integral"]:
            verdict = "integral"
        else:
            verdict = f"FRACTIONAL ({r['n_fractional']} entries: {', '.join(r['fractional_values'][:6])})"
        objective = "-" if r["objective"] is None else f"{r['objective']:.6g}"
        print(
            f"{r['name']}: {tuple(r['shape'])} k={r['max_edge_sq']} {r['boundary']} ({r['conormal']}): "
            f"{r['n_rows']} x {r['n_cols']}, build {r['build_seconds']:.2f} s, solve {r['solve_seconds']:.2f} s, "
            f"objective {objective}, {verdict}"
        )
    for r in summary.get("faces", []):
        if not r["explored"]:
            print(f"{r['name']}: optimal face not explored ({r['n_cols']} columns > --face-max-columns)")
        else:
            f = r["face"]
            print(
                f"{r['name']}: optimal face {'enumerated' if f['complete'] else 'sampled'}: {f['vertices']} vertices, "
                f"{f['fractional_vertices']} fractional, {f['n_free']} free columns, dim <= {f['dimension_bound']}"
            )
    if "hunt" in summary:
        print(f"hunt ({summary['hunt']['level']}): {summary['hunt']['text']}")
        for path in summary.get("certificates", []):
            print(f"certificate: {path}")
    print(f"wrote {summary['markdown']}")
    return 0


_REPRODUCE_TARGETS.append(_add_reproduce_fig5)


def _add_reproduce_highdef(targets) -> None:
    p = targets.add_parser(
        "highdef", help="the hemisphere problem: proven, certified ILP optima beside the smooth hemisphere (2π)"
    )
    p.add_argument(
        "--out", required=True, help="output folder (highdef.md, highdef.json, hemisphere.png, certificates/)"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=_run_reproduce_highdef)


def _run_reproduce_highdef(args) -> int:
    from tumcheck.highdef import reproduce_highdef

    summary = reproduce_highdef(args.out, progress=not args.no_progress)
    for r in summary["rows"]:
        value = "-" if r["ilp"] is None else f"{r['ilp']:.10g}"
        ratio = "" if r["ratio"] is None else f" = {r['ratio']:.3f} x 2π"
        print(
            f"{r['boundary']} in {tuple(r['shape'])}, max_edge_sq {r['max_edge_sq']}: ILP {value}{ratio}, "
            f"{'proven' if r['proven'] else 'NOT proven'} ({r['source']})"
        )
    print(f"wrote {summary['markdown']}")
    return 0 if all(r["proven"] for r in summary["rows"]) else 1


_REPRODUCE_TARGETS.append(_add_reproduce_highdef)


def _add_reproduce_all(targets) -> None:
    p = targets.add_parser("all", help="Theorem 1, the phase table, Fig. 5 and the hemisphere into one HTML report")
    p.add_argument("--out", required=True, help="report folder (index.html, one sub-folder per part)")
    p.add_argument("--full", action="store_true", help="also the exhaustive minimality proofs and the larger hunt")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=_run_reproduce_all)


def _run_reproduce_all(args) -> int:
    from tumcheck.report import reproduce_all

    summary = reproduce_all(args.out, full=args.full, progress=not args.no_progress)
    for part, seconds in summary["seconds"].items():
        print(f"{part}: {seconds:.1f} s")
    print(f"certificates: {'all re-checked OK' if summary['certificates_ok'] else 'SOME REJECTED'}")
    print(f"report: {Path(summary['index']).resolve()}")
    return 0 if summary["certificates_ok"] else 1


_REPRODUCE_TARGETS.append(_add_reproduce_all)
