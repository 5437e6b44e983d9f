"""``tumcheck sweep``: a phase table, fractional-vertex hunt or randomized TU search as a resumable Dask sweep.

:func:`_sweep_of` turns the parsed options into a :mod:`tumcheck.sweep` sweep; :func:`_run_sweep` runs it and
prints its summary.
"""

from __future__ import annotations

import sys


def _add_sweep_options(p) -> None:
    p.add_argument("--out", required=True, help="output folder; rerunning into it resumes the sweep")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, help="worker processes of a local Dask cluster (default: the cores)")
    where.add_argument("--scheduler", metavar="ADDR", help="use the Dask cluster at tcp://HOST:PORT instead")
    p.add_argument("--time-limit", type=float, help="stop waiting after this many seconds (rerun to resume)")
    p.add_argument("--chunksize", type=int, default=1, help="tasks per Dask task (for tasks of milliseconds)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=_run_sweep)


def _add_sweep(sub) -> None:
    p = sub.add_parser("sweep", help="run a phase table, fractional-vertex hunt or randomized TU search on Dask")
    kinds = p.add_subparsers(dest="sweep", required=True)
    phase = kinds.add_parser("phase-table", help="the TU phase table: one cell (matrix of a space) per task")
    phase.add_argument("--shapes", nargs="+", metavar="NXxNYxNZ", help="default: 1x1x0 1x1x1 2x2x1 2x2x2")
    phase.add_argument("--max-edge-sq", type=int, nargs="+", metavar="K", help="default: 1 2 3 4 5")
    phase.add_argument("--cell-time-limit", type=float, default=120.0, help="seconds per walk search (default 120)")
    phase.add_argument("--cmr", choices=["auto", "always", "never"], default="auto", help="CMR cross-checks")
    phase.add_argument("--cmr-time-limit", type=float, default=30.0, help="seconds per CMR run (default 30)")
    _add_sweep_options(phase)
    hunt = kinds.add_parser("hunt", help="the fractional-vertex hunt: one LP per task")
    hunt.add_argument(
        "--level",
        choices=["small", "default", "large", "huge"],
        default="small",
        help="triangle spaces (huge: the face hunt only, --faces)",
    )
    hunt.add_argument("--seeds", type=int, default=4, help="perturbation seeds per grid point")
    hunt.add_argument("--base-seed", type=int, default=0, help="the seeds are BASE .. BASE + SEEDS - 1")
    hunt.add_argument(
        "--faces",
        action="store_true",
        help="the hunt on optimal faces: unperturbed energies, each LP's optimal face explored (--seeds unused)",
    )
    _add_sweep_options(hunt)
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
    if args.sweep == "hunt" and args.faces:
        return sweep.face_hunt_sweep(args.level)
    if args.sweep == "hunt":
        return sweep.hunt_sweep(args.level, seeds=args.seeds, base_seed=args.base_seed)
    if args.sweep == "phase-table":
        return sweep.phase_table_sweep(
            args.shapes,
            args.max_edge_sq,
            time_limit=args.cell_time_limit,
            cmr={"auto": "auto", "always": True, "never": False}[args.cmr],
            cmr_time_limit=args.cmr_time_limit,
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
            chunksize=args.chunksize,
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
    if sweep.name == "phase-table":
        from tumcheck.sweep import write_phase_table

        table, certificates = write_phase_table(args.out)
        print(f"wrote {table} and {len(certificates)} certificates, each re-checked by the verifier")
    return 0 if summary.success else 1
