"""The ``tumcheck`` command line.

Each subcommand is a pair ``_add_<name>(subparsers)`` / ``_run_<name>(args)``;
``main`` catches bad input and prints it as one line (exit status 2).
"""

from __future__ import annotations

import argparse
import errno
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from tumcheck import __version__

EXIT_BAD_INPUT = 2


def _add_space_options(parser: argparse.ArgumentParser, required: bool = True) -> None:
    parser.add_argument(
        "--shape",
        type=int,
        nargs=3,
        metavar=("NX", "NY", "NZ"),
        required=required,
        help="the lattice box {0..NX} x {0..NY} x {0..NZ} of the triangle space",
    )
    parser.add_argument(
        "--max-edge-sq",
        type=int,
        required=required,
        metavar="K",
        help="largest squared edge length of a dictionary triangle, in lattice units (2 admits the unit diagonals)",
    )
    parser.add_argument("--drop-flat-folds", action="store_true", help="leave out quadrangles folded flat")


# ------------------------------------------------------------------ build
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


def _add_memory_option(p) -> None:
    from tumcheck.solve import available_memory_gb

    available = available_memory_gb()
    here = f"{available:.1f} GB on this machine now" if available is not None else "unknown here: no limit"
    p.add_argument(
        "--max-memory",
        type=float,
        metavar="GB",
        help=f"refuse before building if the memory estimate exceeds GB (default: the memory available, {here}; "
        "'inf' for no limit)",
    )


def _memory_limit(args) -> float | None:
    """--max-memory, or the memory available now when it is not given."""
    from tumcheck.errors import InputError
    from tumcheck.solve import available_memory_gb

    if args.max_memory is None:
        return available_memory_gb()
    if not args.max_memory > 0:  # also NaN, which no estimate would ever exceed
        raise InputError(f"--max-memory {args.max_memory:g}: must be a positive number of GB ('inf' for no limit)")
    return args.max_memory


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


# ------------------------------------------------------------ tu, verify
_TU_METHODS = ("auto", "holes", "camion", "det", "exhaustive", "cmr")
_TU_HELP = """\
The matrix is either a Matrix Market file (--matrix FILE.mtx; labels are read
from FILE.mtx.labels.json when it exists, as written by `tumcheck build --out`)
or, when --shape and --max-edge-sq are given, the generator's matrix of that
triangle space (--matrix D or --matrix B).

methods:
  auto        (default) decide both ways: entries, 1-sum blocks, forests, network matrices
              (native), unbalanced holes, CMR's network realization (re-checked), CMR's decomposition
              (re-checked where possible), exhaustive search on small blocks; each step timed;
              TU and NOT TU both come with a certificate for `tumcheck verify`
  holes       shortest unbalanced hole found (fast; NOT TU or UNDECIDED, TU for forests)
  camion      Eulerian submatrices violating Camion's criterion, up to --max-size
  det         square submatrices with determinant outside {-1, 0, 1}, up to --max-size
  exhaustive  every square submatrix (TU when all are checked; small matrices)
  cmr         CMR's polynomial-time decomposition test (TU with its decomposition)

The verdict line starts with NOT TU, TU or UNDECIDED. Exit status 0 for any
verdict, 2 for bad input."""


def _add_tu(sub) -> None:
    p = sub.add_parser(
        "tu",
        help="decide or refute total unimodularity of a matrix",
        description=_TU_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--matrix", required=True, metavar="FILE.mtx | D | B", help="a file, or D / B with --shape")
    _add_space_options(p, required=False)
    p.add_argument("--method", choices=_TU_METHODS, default="auto", help="default: auto")
    p.add_argument("--max-size", type=int, help="largest submatrix order (needed by camion and det)")
    p.add_argument(
        "--search", choices=["exhaustive", "random"], default="exhaustive", help="camion and det: how to search"
    )
    p.add_argument("--tries", type=int, help="randomized growths (--search random)")
    p.add_argument("--seed", type=int, help="seed of the randomized searches and of the hole search's root order")
    p.add_argument("--time-limit", type=float, help="seconds; the search stops and reports what it has")
    p.add_argument(
        "--cert", metavar="OUT.json", help="write the certificate here (NOT TU: any method; TU: --method auto)"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=_run_tu)


def _tu_matrix(args):
    """(matrix for the checker, certificate source, labels, description) from the --matrix options."""
    from pathlib import Path

    from tumcheck.certificate import labels_file
    from tumcheck.errors import InputError
    from tumcheck.matrices import build_matrix
    from tumcheck.verdict import as_integer_matrix

    if args.shape is not None or args.max_edge_sq is not None:
        if args.shape is None or args.max_edge_sq is None:
            raise InputError("--shape and --max-edge-sq must be given together")
        if args.matrix not in ("D", "B"):
            raise InputError(f"with --shape, --matrix must be D or B, got {args.matrix!r}")
        if args.drop_flat_folds and args.matrix != "D":
            raise InputError("--drop-flat-folds applies to --matrix D only")
        labelled = build_matrix(tuple(args.shape), args.max_edge_sq, args.matrix, drop_flat_folds=args.drop_flat_folds)
        flat = ", flat folds dropped" if args.drop_flat_folds else ""
        rows, cols = labelled.shape
        description = f"{args.matrix} of {labelled.space}{flat}: {rows} x {cols}, {labelled.matrix.nnz} nonzeros"
        return labelled, labelled, labelled, description
    path = Path(args.matrix)
    if args.matrix in ("D", "B") and not path.exists():
        raise InputError(f"--matrix {args.matrix} is a generator matrix: give --shape and --max-edge-sq as well")
    if args.drop_flat_folds:
        raise InputError("--drop-flat-folds needs --shape, --max-edge-sq and --matrix D")
    matrix = as_integer_matrix(path)
    labels = labels_file(path)
    rows, cols = matrix.shape
    if labels is not None and (len(labels[0]), len(labels[1])) != (rows, cols):
        raise InputError(
            f"the labels file of {path} has {len(labels[0])} x {len(labels[1])} labels, not {rows} x {cols}"
        )
    return matrix, path, labels, f"{path}: {rows} x {cols}, {matrix.nnz} nonzeros"


def _check_tu_options(args) -> None:
    """Reject option combinations that do not fit the method, before any work is done."""
    from tumcheck.errors import InputError

    method = args.method
    if args.max_size is not None and args.max_size < 1:
        raise InputError(f"--max-size must be positive, got {args.max_size}")
    if method in ("camion", "det") and args.max_size is None:
        raise InputError(f"--method {method} needs --max-size")
    if method in ("cmr", "auto") and args.max_size is not None:
        raise InputError(f"--max-size does not apply to --method {method}")
    if method not in ("camion", "det") and (args.search != "exhaustive" or args.tries is not None):
        raise InputError(f"--search and --tries apply to --method camion and det, not {method}")
    if args.tries is not None and args.search != "random":
        raise InputError("--tries needs --search random")
    if args.seed is not None and method in ("exhaustive", "cmr"):  # auto: seeds its hole search
        raise InputError(f"--seed does not apply to --method {method}")
    if args.time_limit is not None and not args.time_limit > 0:
        raise InputError(f"--time-limit must be positive, got {args.time_limit}")


def _exhaustive_cost_check(args, matrix) -> None:
    """Refuse an unbounded exhaustive search of a large matrix in one line; warn when a bounded one is large."""
    from tumcheck.determinants import exhaustive_refusal
    from tumcheck.errors import InputError

    refusal = exhaustive_refusal(matrix)
    if refusal is None:
        return
    if args.time_limit is None and args.max_size is None:
        raise InputError(f"{refusal}; give --time-limit SECONDS or --max-size K to search anyway, or use --method auto")
    bounds = []
    if args.time_limit is not None:
        bounds.append(f"it stops after --time-limit {args.time_limit:g} s")
    if args.max_size is not None:
        bounds.append(f"it covers orders up to --max-size {args.max_size}")
    print(f"tumcheck tu: warning: {refusal}; {' and '.join(bounds)}", file=sys.stderr)


def _tu_verdict(args, matrix, labels):
    method, progress = args.method, not args.no_progress
    if method == "auto":
        from tumcheck.decide import decide_tu

        return decide_tu(matrix, time_limit=args.time_limit, progress=progress, seed=args.seed)
    if method == "holes":
        from tumcheck.holes import find_unbalanced_hole

        return find_unbalanced_hole(
            matrix, max_size=args.max_size, time_limit=args.time_limit, labels=labels, seed=args.seed, progress=progress
        )
    if method == "camion":
        from tumcheck.camion import eulerian_search

        search = eulerian_search
    elif method == "det":
        from tumcheck.determinants import minor_search

        search = minor_search
    elif method == "exhaustive":
        from tumcheck.determinants import exhaustive_tu

        return exhaustive_tu(matrix, max_size=args.max_size, time_limit=args.time_limit, progress=progress)
    else:
        from tumcheck.cmr_certificate import cmr_tu_rechecked

        return cmr_tu_rechecked(matrix, time_limit=args.time_limit)
    return search(
        matrix,
        args.max_size,
        method=args.search,
        seed=args.seed,
        tries=args.tries,
        time_limit=args.time_limit,
        progress=progress,
    )


def _verdict_detail(verdict) -> str:
    """The checker's message without a leading repetition of the verdict."""
    head, sep, rest = verdict.message.partition(": ")
    return rest if sep and head.startswith(verdict.verdict) else verdict.message


def _print_submatrix(certificate, labels) -> None:
    rows, cols = list(certificate.rows), list(certificate.cols)
    if certificate.size > 40:
        print(f"rows {rows}\ncolumns {cols}")
        return
    if hasattr(labels, "format_submatrix"):
        print(labels.format_submatrix(rows, cols))
        return
    row_labels = [labels[0][r] for r in rows] if labels else [f"row {r}" for r in rows]
    col_labels = [labels[1][c] for c in cols] if labels else [f"{c}" for c in cols]
    print("columns: " + ", ".join(f"[{j}] {label}" for j, label in enumerate(col_labels)))
    for entries, label in zip(certificate.entries, row_labels, strict=True):
        print(" ".join(f"{v:+d}" if v else " 0" for v in entries) + f"   {label}")


def _run_tu(args) -> int:
    _check_tu_options(args)
    matrix, source, labels, description = _tu_matrix(args)
    if args.method == "exhaustive":
        _exhaustive_cost_check(args, matrix)
    try:
        _print(f"matrix: {description}")
        verdict = _tu_verdict(args, matrix, labels)
    except KeyboardInterrupt:
        print("tumcheck tu: interrupted", file=sys.stderr)
        return 130
    # The certificate is written before the verdict is printed: a reader that closes stdout early
    # (``| head -1``) must not cost the certificate (main treats the closed pipe as normal).
    cert_line = None
    if args.cert:
        if verdict.verdict == "NOT TU":
            from tumcheck.certificate import write_certificate

            path = write_certificate(verdict, source, args.cert)
            cert_line = f"certificate: {path} (check it with: tumcheck verify {path})"
        elif verdict.verdict == "TU" and "blocks" in verdict.stats:
            from tumcheck.tu_certificate import write_tu_certificate

            path = write_tu_certificate(verdict, source, args.cert)
            cert_line = f"certificate: {path} (check it with: tumcheck verify {path})"
        elif verdict.verdict == "TU":
            cert_line = f"no certificate written: --method {verdict.method} writes none for TU (--method auto does)"
        else:
            cert_line = f"no certificate written: the verdict is {verdict.verdict}"
    _print_tu_verdict(args, verdict, labels)
    if cert_line is not None:
        _print(cert_line)
    return 0


def _print(line: str) -> None:
    print(line, flush=True)


def _print_tu_verdict(args, verdict, labels) -> None:
    method = verdict.method
    if verdict.verdict == "NOT TU":
        cert = verdict.certificate
        print(f"NOT TU: {cert.size} x {cert.size} submatrix with det = {cert.determinant} (method {method})")
        print(f"  {_verdict_detail(verdict)}")
        _print_submatrix(cert, labels)
    elif verdict.verdict == "TU" and method in ("auto", "cmr"):
        print(f"{verdict.message} (method {method})")
        if method == "cmr":
            print(f"  {verdict.proof}")
    elif verdict.verdict == "TU":
        print(f"TU (method {method}): {verdict.proof}")
    else:
        size = verdict.max_size if verdict.max_size is not None else args.max_size
        bound = f"up to size {size}" if size is not None else "(no size bound)"
        print(f"UNDECIDED {bound} (method {method}): {_verdict_detail(verdict)}")
    for step in verdict.stats.get("steps", []):
        print(f"  step {step['step']}: {step['seconds']:.3g} s: {step['outcome']}")
    if "seconds" in verdict.stats:
        print(f"search: {verdict.stats['seconds']:.3g} s")


def _add_verify(sub) -> None:
    p = sub.add_parser(
        "verify",
        help="re-check a certificate of any kind independently (exit status 1 if rejected)",
        description="Re-check a certificate that tumcheck wrote, without trusting the program that wrote it. "
        "NOT TU: the matrix is rebuilt from its provenance (generator parameters, file digest or inline entries), "
        "the submatrix re-extracted, its determinant recomputed exactly (sympy) and every recorded fact compared. "
        "Fractional LP optimum: D, r' and the fixed columns are rebuilt from the instance, the rational vertex is "
        "checked for feasibility, the vertex property by exact rank, and optimality by the exact dual and its "
        "Lagrangian bound. Optimal solution (tumcheck solve --out): the model is rebuilt, the point checked in "
        "integers and the dual's Lagrangian bound computed exactly. Exit status 0 if confirmed, 1 if rejected (the "
        "first failed check is printed), 2 if the file cannot be read or its instance is too large to rebuild here.",
    )
    p.add_argument("certificate", metavar="CERT.json")
    p.set_defaults(run=_run_verify)


def _run_verify(args) -> int:
    from tumcheck.verify import verify

    check = verify(args.certificate)
    if check.ok:
        print(check.message)
        for item in check.checked:
            print(f"  checked: {item}")
        return 0
    print(f"REJECTED: {check.reasons[0]}")
    for reason in check.reasons[1:]:
        print(f"  also: {reason}")
    return 1


# ------------------------------------------------------- reproduce theorem1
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


# ---------------------------------------------------- reproduce phase-table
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


# ------------------------------------------------------------------ solve
_AUTO_PROGRESS_COLUMNS = 200_000


_BOUNDARY_EXAMPLE = (
    'a JSON file holds {"name": "unit square", "curves": [[[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,0]]], '
    '"conormal": "inward"} (closed curves of lattice points, last point = first; instead of "conormal" a file may '
    'list "conormal_triangles"; the format is documented in tumcheck.boundary)'
)


def _add_solve(sub) -> None:
    from tumcheck.boundary import CONORMAL_HELP, SPEC_HELP

    p = sub.add_parser(
        "solve",
        help="solve the LP relaxation (9) (and the ILP (8)) for a boundary; check integrality",
        description="Build the model of a triangle space and a boundary, solve its LP relaxation (9) with HiGHS "
        "(or by column generation) and check the answer exactly: integral, or a vertex with fractional entries.",
        epilog="examples:\n"
        "  tumcheck solve --shape 2 2 1 --max-edge-sq 2 --boundary rect:2x2 --conormal up\n"
        "  tumcheck solve --shape 4 4 2 --max-edge-sq 9 --boundary circle:2 --conormal up --ilp --out result/\n"
        "  tumcheck solve --shape 8 8 2 --max-edge-sq 9 --boundary rect:4x4+2+2 --conormal up --method colgen",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _add_space_options(p)
    p.add_argument("--boundary", required=True, metavar="SPEC", help=f"{SPEC_HELP}; {_BOUNDARY_EXAMPLE}")
    p.add_argument(
        "--conormal", default=None, metavar="KEYWORD", help=f"{CONORMAL_HELP} (default: inward; saddle: centroid)"
    )
    p.add_argument(
        "--energy",
        choices=["willmore", "area", "willmore+area"],
        default="willmore",
        help="column costs: the discrete Willmore energy of eq. (5) on the quadrangles (default), the triangle "
        "areas, or their sum",
    )
    p.add_argument("--formulation", choices=["D", "B"], default="D", help="D: eqs. (8)-(10); B: Section 2.2 (area)")
    p.add_argument(
        "--ilp", action="store_true", help="also solve the ILP (8): an integral LP optimum solves it, else HiGHS MIP"
    )
    p.add_argument(
        "--method",
        choices=["highs", "colgen", "symmetric"],
        default="highs",
        help="the full model in HiGHS; column generation; or the full model solved on the orbits of its lattice "
        "symmetries, then on its optimal face (same certificate)",
    )
    p.add_argument(
        "--lp-method", choices=["simplex", "ipm"], default="simplex", help="dual simplex, or IPM + crossover"
    )
    p.add_argument(
        "--flat-depth",
        type=int,
        metavar="N",
        help="colgen: when the restricted LP needs a triangle outside the region built so far (a 'leak': the "
        "boundary's flow of flags escapes through an edge whose other triangles are not in it), also add N steps "
        "of nearly flat continuation beyond it (default 6; 0 in boxes much wider than the boundary)",
    )
    p.add_argument(
        "--partners-per-leak",
        type=int,
        metavar="N",
        help="colgen: at each leak (see --flat-depth), add the N cheapest outside triangles on the leaking edge, "
        "1-8 (default 2; 4 with --flat-depth 0)",
    )
    p.add_argument("--time-limit", type=float, metavar="S", help="seconds for the whole run (build + solves)")
    _add_memory_option(p)
    p.add_argument("--no-gap", action="store_true", help="do not solve the ILP when the LP optimum is fractional")
    p.add_argument(
        "--out",
        metavar="DIR",
        help="write surface.obj, surface.ply, surface.png, result.json and certificate.json (tumcheck verify "
        "re-checks it) here",
    )
    p.add_argument(
        "--explore-face",
        type=int,
        nargs="?",
        const=50,
        metavar="N",
        help="explore the LP's optimal face with exact duals and N random directions (default 50) besides +-e_j; "
        "with --out, a certificate for each fractional optimal vertex",
    )
    shown = p.add_mutually_exclusive_group()
    shown.add_argument("--progress", action="store_true", help="always show the build stages")
    shown.add_argument(
        "--quiet", action="store_true", help=f"no progress (default: shown above {_AUTO_PROGRESS_COLUMNS} columns)"
    )
    p.set_defaults(run=_run_solve)


def _run_solve(args) -> int:
    import json
    from pathlib import Path

    from tumcheck.colgen import MAX_PARTNERS_PER_LEAK
    from tumcheck.errors import InputError
    from tumcheck.fig5 import hunt_boundary
    from tumcheck.files import write_text
    from tumcheck.lattice import TriangleSpace
    from tumcheck.methods import solve_by_method
    from tumcheck.solve import check_memory, estimate_memory

    space = TriangleSpace(tuple(args.shape), args.max_edge_sq)
    if args.method == "symmetric":
        from tumcheck.symmetry import estimate_symmetric_memory

        # The build and the orbit LP; checked again once the group is known.
        estimate = estimate_symmetric_memory(space)
    else:
        estimate = estimate_memory(space, args.formulation, ilp=args.ilp)
    max_memory = _memory_limit(args)
    if args.method != "colgen":
        check_memory(estimate, max_memory)
    # Read the boundary and check every option before printing anything, so that bad input is one line.
    boundary = hunt_boundary(space, args.boundary, args.conormal)
    progress = args.progress or (not args.quiet and estimate.n_cols > _AUTO_PROGRESS_COLUMNS)
    energy = "area" if args.formulation == "B" else args.energy
    growth = {
        name: value
        for name, value in (("flat_depth", args.flat_depth), ("partners_per_leak", args.partners_per_leak))
        if value is not None
    }
    if growth and args.method != "colgen":
        option = "--" + next(iter(growth)).replace("_", "-")
        raise InputError(f"{option} steers column generation: use it with --method colgen")
    if args.flat_depth is not None and args.flat_depth < 0:
        raise InputError(f"--flat-depth {args.flat_depth}: must be 0 or more")
    if args.partners_per_leak is not None and not 1 <= args.partners_per_leak <= MAX_PARTNERS_PER_LEAK:
        raise InputError(f"--partners-per-leak {args.partners_per_leak}: must be from 1 to {MAX_PARTNERS_PER_LEAK}")
    if args.explore_face is not None and (args.ilp or args.formulation != "D" or args.explore_face < 0):
        raise InputError("--explore-face N (N >= 0) explores the LP relaxation's face: without --ilp, formulation D")
    if args.explore_face is not None and args.method != "colgen":
        growth["keep_basis"] = True  # the full model's basis, for the face (column generation keeps its own)
    # Every option is checked: now the plan is printed.
    if args.method == "colgen":
        print(f"{space}: the full model would need {estimate}; column generation builds only its region")
    elif args.method == "symmetric":
        print(f"{space}: expected {estimate} with the largest group the box allows")
    else:
        print(f"{space}: expected {estimate}")
    print(boundary)
    result = solve_by_method(
        space,
        boundary,
        energy,
        ilp=args.ilp,
        method=args.method,
        formulation=args.formulation,
        drop_flat_folds=args.drop_flat_folds,
        lp_method=args.lp_method,
        time_limit=args.time_limit,
        gap=not args.no_gap,
        max_memory=max_memory,
        progress=progress,
        **growth,
    )
    print(result.summary())
    certificate = _certify_solution(args, space, result)
    if args.explore_face is not None and result.status == "optimal":
        _explore_face(args, space, result, progress)
    if args.out and result.x is not None:
        from tumcheck.surface import SurfaceMesh, mesh_statistics, render_png, write_mesh

        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        mesh = SurfaceMesh.from_result(result)
        stats = mesh_statistics(mesh)
        print(f"mesh: {stats}")
        written = [write_mesh(mesh, out / "surface.obj"), write_mesh(mesh, out / "surface.ply")]
        written.append(render_png(mesh, out / "surface.png", title=f"{boundary.name}, {space}"))
        report = result.integrality
        data = {
            "status": result.status,
            "message": result.message,
            "method": result.method,
            "objective": result.objective,
            "model": str(result.model),
            "timings": result.timings,
            "mip": result.mip,
            "integral": bool(report and report.integral),
            "vertex_proved": bool(report and report.vertex_proved),
            "check": report.message if report else None,
            "fractional": [
                {"column": c, "value": v, "exact": str(report.exact_values.get(c)), "label": label}
                for c, v, label in (report.fractional if report else [])
            ],
            "triangles": result.triangles.tolist(),
            "quadrangles": result.quadrangles.tolist(),
            "gap": result.gap.as_dict() if result.gap else None,
            "mesh": stats.as_dict(),
        }
        written.append(out / "result.json")
        write_text(out / "result.json", json.dumps(data, indent=1))
        if certificate is not None:
            from tumcheck.optimality import write_optimality_certificate

            written.append(write_optimality_certificate(certificate, out / "certificate.json"))
        print("wrote " + ", ".join(str(p) for p in written))
    elif args.out and certificate is not None:
        from tumcheck.optimality import write_optimality_certificate

        print(f"wrote {write_optimality_certificate(certificate, Path(args.out) / 'certificate.json')}")
    return 0 if result.status == "optimal" else 1


def _solve_spec(args, space) -> dict:
    """The parameters that rebuild ``tumcheck solve``'s model (certificates carry them)."""
    boundary = args.boundary
    if boundary.endswith(".json"):
        boundary = str(Path(boundary).resolve())
    return {
        "shape": list(space.shape),
        "max_edge_sq": space.max_edge_sq,
        "boundary": boundary,
        "conormal": args.conormal,
        "energy": args.energy,
        "drop_flat_folds": bool(args.drop_flat_folds),
        "formulation": args.formulation,
    }


def _certify_solution(args, space, result):
    """The optimality certificate of an optimal answer (its claim printed), or ``None`` without one."""
    from tumcheck.optimality import STOPPED, describe, optimality_certificate

    optimal = result.status == "optimal" and result.integrality is not None
    if result.dual is None or not (optimal or result.status in STOPPED):
        return None  # (a run stopped before its first solve carries no dual)
    spec = _solve_spec(args, space)
    if args.method == "colgen":
        spec.update(method="colgen", quadrangle_ids=np.asarray(result.details["quadrangle_ids"]).tolist())
    try:
        certificate = optimality_certificate(result, spec)
    except ValueError as exc:  # e.g. a fractional point whose vertex was not proved: nothing more is claimed
        print(f"not certified: {exc}")
        return None
    label = "certified" if certificate["point"] is not None else "proven bound"
    print(f"{label}: " + describe(certificate) + ("" if args.out else " (--out writes the certificate)"))
    return certificate


def _explore_face(args, space, result, progress: bool) -> None:
    """``solve --explore-face``: the optimal face's vertices, exactly; with ``--out`` a certificate per tie."""
    from pathlib import Path

    from tumcheck.faces import explore_face
    from tumcheck.ties import face_certificates, strict_gap_certificate, write_certificate

    spec = _solve_spec(args, space)
    lp = result
    if args.method == "colgen":
        from tumcheck.colgen.face import explore_colgen_face

        # The restricted model's optimal face is a face of the full one once an exact dual prices every
        # quadrangle outside it (tumcheck.colgen.face): certify, then explore.
        found = explore_colgen_face(
            space,
            result.model.boundary,
            args.energy,
            drop_flat_folds=bool(args.drop_flat_folds),
            directions=args.explore_face,
            time_limit=args.time_limit,
            face_time_limit=args.time_limit,
            progress=progress,
            colgen_result=result,
        )
        print(found.message)
        if found.face is None or not found.certified:
            print("optimal face not determined for the whole dictionary: nothing is claimed about it")
            return
        lp, face = found.lp, found.face
        spec.update(method="colgen", quadrangle_ids=found.quadrangle_ids.tolist())
        print("face of the restricted model (all triangles, certified quadrangles): a face of the full optimal face")
    else:
        face = explore_face(lp, directions=args.explore_face, progress=True, time_limit=args.time_limit)
    print(face.summary())
    if not args.out:
        return
    out = Path(args.out)
    certificates = face_certificates(face, spec)
    for k, certificate in enumerate(certificates):
        path = write_certificate(certificate, out / f"tie-{k}.json")
        print(f"wrote {path} (tie: fractional optimal vertex {k} and an integral optimum of the same value)")
    if face.fractional_vertices and not certificates:
        try:
            path = write_certificate(strict_gap_certificate(spec, model=lp.model, cost=face.cost), out / "gap.json")
            print(f"wrote {path} (strict integrality gap)")
        except ValueError as exc:
            print(f"no certificate: no integral point found on the face, and no strict gap proved ({exc})")


# ---------------------------------------------------------- reproduce fig5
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


# ------------------------------------------------------- reproduce highdef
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


# ---------------------------------------------------------- reproduce all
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


# ------------------------------------------------------------------- main
_COMMANDS = [_add_build, _add_reproduce, _add_sweep, _add_tu, _add_verify, _add_solve]


_EXAMPLES = """examples:
  tumcheck reproduce all --out report/          Theorem 1, the TU phase table and Fig. 5 as report/index.html
  tumcheck tu --shape 1 1 1 --max-edge-sq 2 --matrix D --cert c.json
                                                decide whether D is TU; write the certificate
  tumcheck verify c.json                        re-check any certificate tumcheck wrote
  tumcheck solve --shape 2 2 1 --max-edge-sq 2 --boundary rect:2x2 --conormal up
                                                solve the LP relaxation (9); check integrality exactly
  tumcheck build --shape 4 4 2 --max-edge-sq 9 --out D.mtx
                                                write D as Matrix Market
  tumcheck sweep hunt --out hunt/               hunt for fractional LP optima on a Dask cluster (resumable)

'tumcheck COMMAND --help' describes each command."""

EXIT_INTERRUPTED = 130


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="tumcheck",
        description="Total unimodularity analysis of lattice-surface ILPs, with certificates that 'tumcheck verify' "
        "re-checks.",
        epilog=_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"tumcheck {__version__}")
    parser.add_argument(
        "--verbose", action="store_true", help="show the solvers' own logs (HiGHS) too, for every command"
    )
    sub = parser.add_subparsers(dest="command", required=True)
    for add in _COMMANDS:
        add(sub)
    _add_verbose_everywhere(parser)
    return parser


def _add_verbose_everywhere(parser: argparse.ArgumentParser) -> None:
    """``--verbose`` after any subcommand too (``tumcheck solve ... --verbose``), same meaning as before it."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for child in action.choices.values():
                if not any("--verbose" in a.option_strings for a in child._actions):
                    # SUPPRESS: a subcommand that is not given --verbose leaves the global value alone.
                    child.add_argument(
                        "--verbose", action="store_true", default=argparse.SUPPRESS, help="show the solvers' own logs"
                    )
                _add_verbose_everywhere(child)


_OS_REASONS = {
    errno.EEXIST: "exists and is a file, not a folder",
    errno.ENOENT: "does not exist (nor does a folder on its way)",
    errno.ENOTDIR: "has a file, not a folder, on its way",
    errno.EISDIR: "is a folder, not a file",
    errno.EACCES: "is not accessible (permission denied)",
    errno.EPERM: "is not accessible (operation not permitted)",
    errno.ENOSPC: "cannot be written: the disk is full",
    errno.EROFS: "is on a read-only file system",
}


def _os_error_text(exc: OSError) -> str:
    """An OSError in words that name the path: "'out/x' exists and is a file, not a folder"."""
    reason = _OS_REASONS.get(exc.errno, exc.strerror or str(exc))
    if exc.filename is None:
        return str(reason)
    return f"{str(exc.filename)!r} {reason}"


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if getattr(args, "verbose", False):
        from tumcheck.solve import show_solver_log

        show_solver_log(True)
    try:
        return int(args.run(args) or 0)
    except KeyboardInterrupt:
        # Files are written whole or not at all (tumcheck.files), so an interruption leaves none half-written.
        print(f"\ntumcheck {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # The reader went away (e.g. '| head'): that is normal; stop writing to it without a second error.
        _silence_stdout()
        return 0
    except OSError as exc:
        print(f"tumcheck {args.command}: error: {_os_error_text(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (ValueError, KeyError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"tumcheck {args.command}: error: {message}", file=sys.stderr)
        return EXIT_BAD_INPUT


def _silence_stdout() -> None:
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


if __name__ == "__main__":
    sys.exit(main())
