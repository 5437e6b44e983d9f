"""The ``tumcheck`` command itself: the parser of every subcommand (:func:`build_parser`) and :func:`main`.

:func:`main` runs the chosen subcommand and ends it in one line and an exit status: an interruption is status
130, a closed pipe is normal, bad input (``ValueError``, ``KeyError``, ``OSError``) is status 2.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from tumcheck import __version__
from tumcheck.cli.build import _add_build
from tumcheck.cli.common import EXIT_BAD_INPUT, EXIT_INTERRUPTED, _os_error_text, _silence_stdout
from tumcheck.cli.reproduce import _add_reproduce
from tumcheck.cli.solve import _add_solve
from tumcheck.cli.sweep import _add_sweep
from tumcheck.cli.tu import _add_tu
from tumcheck.cli.verify import _add_verify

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


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if not sys.stderr.isatty():
        # In a log file every redraw of a progress bar stays as text: redraw there at most every 30 s (tqdm reads
        # TQDM_* defaults when it is first imported, which the subcommands do lazily).
        os.environ.setdefault("TQDM_MININTERVAL", "30")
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
