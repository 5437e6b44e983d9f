"""``python -m tumcheck.cli``: the ``tumcheck`` command."""

import sys

from tumcheck.cli.command import main

if __name__ == "__main__":
    sys.exit(main())
