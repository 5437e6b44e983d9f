"""``tumcheck build``: build B or D of a triangle space, print a summary, optionally write Matrix Market."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tumcheck.cli.common import _add_memory_option, _add_space_options, _memory_limit


def _add_build(sub) -> None:
    p = sub.add_parser("build", help="build B or D of a triangle space and print a summary")
    _add_space_options(p)
    p.add_argument("--matrix", choices=["D", "B"], default="D")
    p.add_argument("--doubled", action="store_true", help="B with one row per oriented edge (the paper's form)")
    p.add_argument("--out", metavar="FILE.mtx", help="write Matrix Market here (its header records the provenance)")
    p.add_argument(
        "--labels",
        action="store_true",
        help="also write FILE.mtx.labels.json with every row and column label (large; tumcheck recomputes the "
        "labels from the provenance without it)",
    )
    _add_memory_option(p)
    p.set_defaults(run=_run_build)


def _run_build(args) -> int:
    from tumcheck.lattice import TriangleSpace
    from tumcheck.matrices import build_matrix
    from tumcheck.solve import check_memory, estimate_memory

    if args.labels and not args.out:
        raise ValueError("--labels needs --out")
    if args.out and not Path(args.out).resolve().parent.is_dir():
        raise ValueError(f"--out {args.out}: the folder {str(Path(args.out).resolve().parent)!r} does not exist")
    space = TriangleSpace(tuple(args.shape), args.max_edge_sq)
    check_memory(estimate_memory(space, args.matrix), _memory_limit(args))
    labelled = build_matrix(
        tuple(args.shape), args.max_edge_sq, args.matrix, drop_flat_folds=args.drop_flat_folds, doubled=args.doubled
    )
    space = labelled.space
    rows, cols = labelled.shape
    print(f"{space}: {space.n_points} points, {space.n_oriented} oriented triangles, {space.n_edges} edges")
    if labelled.kind == "D":
        quads = labelled.quadrangles.size
        k = space.edge_triangle_counts()
        print(f"quadrangles: {quads} (sum of k_e^2 = {int((k.astype(np.int64) ** 2).sum())})")
        print(
            f"D: {rows} x {cols} ({space.n_oriented} triangle + {quads} quadrangle columns), nnz {labelled.matrix.nnz}"
        )
    else:
        print(f"{labelled.kind}: {rows} x {cols}, nnz {labelled.matrix.nnz}")
    if args.out:
        matrix_path, labels_path = labelled.write(args.out, labels=args.labels)
        print(f"wrote {matrix_path}" + (f" and {labels_path}" if labels_path else ""))
    return 0
