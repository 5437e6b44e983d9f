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


# ------------------------------------------------------------------ sweep
def _add_sweep_options(p) -> None:
    p.add_argument("--out", required=True, help="output folder; rerunning into it resumes the sweep")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, help="worker processes of a local Dask cluster (default: the cores)")
    where.add_argument("--scheduler", metavar="ADDR", help="use the Dask cluster at tcp://HOST:PORT instead")
    p.add_argument("--time-limit", type=float, help="stop waiting after this many seconds (rerun to resume)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=_run_sweep)


def _add_sweep(sub) -> None:
    p = sub.add_parser("sweep", help="run a phase table, fractional-vertex hunt or randomized TU search on Dask")
    kinds = p.add_subparsers(dest="sweep", required=True)
    search = kinds.add_parser("search", help="randomized TU violator searches, one seed per task")
    search.add_argument("--shape", type=int, nargs=3, metavar=("NX", "NY", "NZ"), default=[1, 1, 1])
    search.add_argument("--max-edge-sq", type=int, default=2, help="largest squared edge length")
    search.add_argument("--drop-flat-folds", action="store_true", help="leave out quadrangles folded flat")
    search.add_argument("--matrix", choices=["D", "B"], default="D")
    search.add_argument("--method", choices=["camion", "det"], default="camion")
    search.add_argument("--max-size", type=int, default=20, help="largest submatrix order searched")
    search.add_argument("--tries", type=int, default=500, help="randomized growths per task")
    search.add_argument("--seeds", type=int, default=8, help="number of tasks, one seed each")
    search.add_argument("--base-seed", type=int, default=0, help="the task seeds derive from it")
    _add_sweep_options(search)


def _sweep_of(args):
    from tumcheck import sweep

    if args.sweep == "search":
        return sweep.search_sweep(
            tuple(args.shape),
            args.max_edge_sq,
            matrix=args.matrix,
            drop_flat_folds=args.drop_flat_folds,
            method=args.method,
            max_size=args.max_size,
            tries=args.tries,
            seeds=args.seeds,
            base_seed=args.base_seed,
        )
    raise ValueError(f"unknown sweep {args.sweep!r}")


def _run_sweep(args) -> int:
    from tumcheck.sweep import describe_results

    sweep = _sweep_of(args)
    try:
        summary = sweep.run(
            args.out,
            workers=args.workers,
            scheduler=args.scheduler,
            progress=not args.no_progress,
            time_limit=args.time_limit,
        )
    except KeyboardInterrupt as stop:
        print(stop.args[0] if stop.args else "sweep interrupted; rerun to resume", file=sys.stderr)
        return 130
    print(summary.message)
    for failure in summary.failures[:5]:
        print(f"  failed {failure['key']}: {failure['type']}: {failure['message']}")
    if len(summary.failures) > 5:
        print(f"  ... and {len(summary.failures) - 5} more failures (see {summary.store})")
    for line in describe_results(sweep.name, summary.results()):
        print(line)
    return 0 if summary.success else 1


# ------------------------------------------------------------------- main
_COMMANDS = [_add_build, _add_reproduce, _add_sweep]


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
