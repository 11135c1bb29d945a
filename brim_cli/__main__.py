"""``python -m brim_cli`` runs the ``brim`` command."""

import sys

from brim_cli.cli.main import run

if __name__ == "__main__":
    sys.exit(run())
