"""``tumcheck tu``: decide or refute total unimodularity of a matrix file or a generator matrix.

The options are checked against the method before any work (:func:`_check_tu_options`); the certificate is
written before the verdict is printed (:func:`_run_tu`).
"""

from __future__ import annotations

import argparse
import sys

from tumcheck.cli.common import _add_space_options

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
