"""What the subcommands share: the triangle space options, the memory limit, exit statuses and error words.

:func:`_add_space_options` and :func:`_add_memory_option` add the options several subcommands take;
:func:`_memory_limit` reads ``--max-memory`` (the memory available now when it is not given).
:data:`EXIT_BAD_INPUT` (2) is the status of bad input, :data:`EXIT_INTERRUPTED` (130) that of Ctrl-C;
:func:`_os_error_text` puts an ``OSError`` in words that name the path, and :func:`_silence_stdout` quiets a
closed pipe.
"""

from __future__ import annotations

import argparse
import errno
import sys

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130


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


def _silence_stdout() -> None:
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass
