"""Where brim_cli keeps its caches.

The cache folder is ``$BRIM_CACHE_DIR``, else ``$XDG_CACHE_HOME/brim_cli``, else
``~/.cache/brim_cli``. It is read at every call, so a test or a command that
sets ``$BRIM_CACHE_DIR`` is honoured at once.

Examples
--------
>>> import os
>>> os.environ["BRIM_CACHE_DIR"], previous = "/tmp/brim-example", os.environ.get("BRIM_CACHE_DIR")
>>> cache_root().as_posix()
'/tmp/brim-example'
>>> if previous is None: del os.environ["BRIM_CACHE_DIR"]
... else: os.environ["BRIM_CACHE_DIR"] = previous
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["cache_root"]


def cache_root() -> Path:
    """The folder that holds every store of brim_cli (it need not exist yet).

    Returns
    -------
    Path
        ``$BRIM_CACHE_DIR``, else ``$XDG_CACHE_HOME/brim_cli``, else
        ``~/.cache/brim_cli``.
    """
    if os.environ.get("BRIM_CACHE_DIR"):
        return Path(os.environ["BRIM_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "brim_cli"
