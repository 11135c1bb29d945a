"""Limits that keep a hostile or broken model file from hanging or exhausting memory.

Each limit is far above what a real model file needs. The ones a user may have a reason
to raise can be set with an environment variable (a positive whole number; anything else
keeps the default), or for one command with its option (``brim simulate --max-rows``,
``brim sweep --max-points``, ``brim eig --max-speeds``), which wins over the variable.
This module is the one place every check reads them from:

=========================  ==========================  ==========================
environment variable       default                     what it limits
=========================  ==========================  ==========================
``BRIM_MAX_FILE_SIZE``     1 048 576 (1 MiB)           bytes of a model, include or
                                                       parameter-set file
``BRIM_MAX_OUTPUT_ROWS``   1 000 000                   rows of a simulation's output
                                                       (duration / output_step)
``BRIM_MAX_SWEEP_POINTS``  100 000                     points of a sweep (grid
                                                       combinations x random samples)
``BRIM_MAX_SPEEDS``        100 000                     speeds of one eigenvalue sweep
=========================  ==========================  ==========================

The structural limits (nesting depth, YAML aliases and the values they expand to,
include depth, entries of a list or mapping, expression size and the magnitude of
constant powers) are fixed: no real
model comes near them.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator

__all__ = ["MAX_ALIASES", "MAX_DEPTH", "MAX_INCLUDE_DEPTH", "MAX_ITEMS", "MAX_VALUES",
           "max_file_size", "max_output_rows", "max_speeds", "max_sweep_points", "raised",
           "set_limits"]

MAX_DEPTH = 64
"""Deepest nesting of mappings and lists in a file."""
MAX_ALIASES = 1_000
"""YAML aliases (``*name``) in one file."""
MAX_VALUES = 200_000
"""Values (mappings, lists and scalars) in one file, aliases expanded."""
MAX_INCLUDE_DEPTH = 16
"""Includes within includes."""
MAX_ITEMS = 500
"""Entries of one list or mapping of the schema (loads, parameter entries, inputs, grid
names ...): building the model is quadratic in some of them."""


_OVERRIDES: dict[str, int] = {}
_NAMES = {"output_rows": "BRIM_MAX_OUTPUT_ROWS", "sweep_points": "BRIM_MAX_SWEEP_POINTS",
          "speeds": "BRIM_MAX_SPEEDS", "file_size": "BRIM_MAX_FILE_SIZE"}


def set_limits(**limits: int | None) -> None:
    """Set adjustable limits (``output_rows``, ``sweep_points``, ``speeds``,
    ``file_size``) until the enclosing `raised` block ends; None keeps one as it is.
    The ``brim`` commands run inside such a block, so an option lasts one command."""
    for key, value in limits.items():
        if value is not None:
            _OVERRIDES[_NAMES[key]] = int(value)


@contextlib.contextmanager
def raised(**limits: int | None) -> Iterator[None]:
    """Use other values of the adjustable limits inside a ``with`` block.

    ``raised(output_rows=N, sweep_points=N, speeds=N)``; None keeps a limit as it is.

    Examples
    --------
    >>> with raised(output_rows=5):
    ...     max_output_rows()
    5
    """
    before = dict(_OVERRIDES)
    set_limits(**limits)
    try:
        yield
    finally:
        _OVERRIDES.clear()
        _OVERRIDES.update(before)


def _setting(name: str, default: int) -> int:
    if name in _OVERRIDES:
        return _OVERRIDES[name]
    text = os.environ.get(name, "").strip().replace("_", "")
    if text.isdigit() and int(text) > 0:
        return int(text)
    return default


def max_file_size() -> int:
    """Largest model file in bytes (``$BRIM_MAX_FILE_SIZE``, default 1 MiB)."""
    return _setting("BRIM_MAX_FILE_SIZE", 1 << 20)


def max_output_rows() -> int:
    """Most output rows of a simulation (``$BRIM_MAX_OUTPUT_ROWS``, default 10^6)."""
    return _setting("BRIM_MAX_OUTPUT_ROWS", 1_000_000)


def max_sweep_points() -> int:
    """Most points of a sweep (``$BRIM_MAX_SWEEP_POINTS``, default 10^5)."""
    return _setting("BRIM_MAX_SWEEP_POINTS", 100_000)


def max_speeds() -> int:
    """Most speeds of one eigenvalue sweep (``$BRIM_MAX_SPEEDS``, default 10^5)."""
    return _setting("BRIM_MAX_SPEEDS", 100_000)
