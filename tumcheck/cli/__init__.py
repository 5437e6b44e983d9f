"""The ``tumcheck`` command line.

Each subcommand is a pair ``_add_<name>(subparsers)`` / ``_run_<name>(args)``;
``main`` catches bad input and prints it as one line (exit status 2).

The subpackage, one module per part:

* :mod:`~tumcheck.cli.common` -- what the subcommands share: the space and memory options, exit statuses, error words;
* :mod:`~tumcheck.cli.build` -- ``tumcheck build``;
* :mod:`~tumcheck.cli.tu` -- ``tumcheck tu``;
* :mod:`~tumcheck.cli.verify` -- ``tumcheck verify``;
* :mod:`~tumcheck.cli.solve` -- ``tumcheck solve``;
* :mod:`~tumcheck.cli.sweep` -- ``tumcheck sweep``;
* :mod:`~tumcheck.cli.reproduce` -- ``tumcheck reproduce`` and its targets;
* :mod:`~tumcheck.cli.command` -- the parser of them all (:func:`build_parser`) and :func:`main`.

``python -m tumcheck.cli`` runs :func:`main` (:mod:`tumcheck.cli.__main__`), as the ``tumcheck`` script does.
"""

from tumcheck.cli.command import build_parser, main
from tumcheck.cli.common import EXIT_BAD_INPUT, EXIT_INTERRUPTED

__all__ = ["main", "build_parser", "EXIT_BAD_INPUT", "EXIT_INTERRUPTED"]
