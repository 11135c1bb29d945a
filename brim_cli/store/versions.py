"""What a cache key holds besides its inputs: the versions of the code that made an entry.

Every key of the derivation and parameter stores includes `versions`, so an
entry made by other code (another brim_cli, a changed source file, another
sympy or Python, another entry format) is never read. `installed` fingerprints
a package without importing it, for keys that depend on packages brim_cli
imports only when it must (bicycleparameters, yeadon).

Examples
--------
>>> sorted(versions())
['cache_format', 'python', 'source', 'sympy']
>>> len(source_hash())
16
>>> installed("no_such_package_here")
'no_such_package_here none\\x00'
"""

from __future__ import annotations

import hashlib
import os
import platform
from pathlib import Path

__all__ = ["CACHE_FORMAT", "installed", "source_hash", "versions"]

CACHE_FORMAT = 2
"""The format of a derivation entry; raise it when the entries' content changes."""

_SOURCE_HASH: str | None = None


def source_hash() -> str:
    """Hash of brim_cli's Python source (every ``.py`` file of the package, by path).

    Computed once per process: the code that makes the entries does not change
    while it runs.

    Returns
    -------
    str
        16 hexadecimal digits.
    """
    global _SOURCE_HASH
    if _SOURCE_HASH is None:
        root = Path(__file__).resolve().parent.parent  # brim_cli/
        digest = hashlib.sha256()
        for path in sorted(root.rglob("*.py")):
            digest.update(path.relative_to(root).as_posix().encode())
            digest.update(path.read_bytes())
        _SOURCE_HASH = digest.hexdigest()[:16]
    return _SOURCE_HASH


def versions() -> dict[str, str]:
    """The versions a derived entry depends on: brim_cli's source, sympy's, Python's and
    `CACHE_FORMAT`.

    brim_cli's own version number is in its source (``brim_cli/__init__.py``), so
    `source_hash` covers it; reading it from the package would import the whole
    package from this foundation module.

    Returns
    -------
    dict
        ``{"source", "sympy", "python", "cache_format"}``, all strings.
    """
    import sympy  # the engine of every derivation (loaded already by whoever asks)

    return {"source": source_hash(), "sympy": sympy.__version__,
            "python": platform.python_version(), "cache_format": str(CACHE_FORMAT)}


def installed(package: str) -> str:
    """Where a package is installed and when, without importing it.

    ``importlib.metadata`` costs 30 ms and importing bicycleparameters a second;
    a new version of a package changes its files, hence their size or time.

    Parameters
    ----------
    package : str
        The importable name (``"yeadon"``).

    Returns
    -------
    str
        ``"<package> <origin> <size> <mtime_ns>\\0"``, or ``"<package> none\\0"`` when
        it is not installed.
    """
    from importlib.util import find_spec

    try:
        spec = find_spec(package)
        info = os.stat(spec.origin)
        return f"{package} {spec.origin} {info.st_size} {info.st_mtime_ns}\0"
    except (ImportError, AttributeError, TypeError, ValueError, OSError):
        return f"{package} none\0"
