"""The ``tumcheck`` command line.

Each subcommand is a pair ``_add_<name>(subparsers)`` / ``_run_<name>(args)``;
``main`` catches bad input and prints it as one line (exit status 2).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

from tumcheck import __version__

EXIT_BAD_INPUT = 2


def _add_space_options(parser: argparse.ArgumentParser, required: bool = True) -> None:
    parser.add_argument("--shape", type=int, nargs=3, metavar=("NX", "NY", "NZ"), required=required)
    parser.add_argument("--max-edge-sq", type=int, required=required, help="largest squared edge length")
    parser.add_argument("--drop-flat-folds", action="store_true", help="leave out quadrangles folded flat")


# ------------------------------------------------------------------ build
def _add_build(sub) -> None:
    p = sub.add_parser("build", help="build B or D of a triangle space and print a summary")
    _add_space_options(p)
    p.add_argument("--matrix", choices=["D", "B"], default="D")
    p.add_argument("--doubled", action="store_true", help="B with one row per oriented edge (the paper's form)")
    p.add_argument("--out", help="write Matrix Market here, plus OUT.labels.json")
    p.set_defaults(run=_run_build)


def _run_build(args) -> int:
    from tumcheck.matrices import build_matrix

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
        matrix_path, labels_path = labelled.write(args.out)
        print(f"wrote {matrix_path} and {labels_path}")
    return 0


# -------------------------------------------------------------- reproduce
# Each reproduction target registers ``_add_reproduce_<name>(targets)`` in this list.
_REPRODUCE_TARGETS: list = []


def _add_reproduce(sub) -> None:
    p = sub.add_parser("reproduce", help="reproduce a result of the paper into an output folder")
    targets = p.add_subparsers(dest="target", required=True)
    for add in _REPRODUCE_TARGETS:
        add(targets)


# ------------------------------------------------------------------- main
_COMMANDS = [_add_build, _add_reproduce]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="tumcheck", description="Total unimodularity analysis of lattice-surface ILPs"
    )
    parser.add_argument("--version", action="version", version=f"tumcheck {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for add in _COMMANDS:
        add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except (ValueError, KeyError, FileNotFoundError, OSError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"tumcheck {args.command}: error: {message}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
