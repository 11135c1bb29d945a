"""``python -m brim_cli`` runs the ``brim`` command."""

import sys

from brim_cli.cli.main import main

if __name__ == "__main__":
    sys.exit(main())
