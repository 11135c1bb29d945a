"""Limits that keep a hostile or broken model file from hanging or exhausting memory.

Each limit is far above what a real model file needs. The ones a user may have a reason
to raise can be set with an environment variable (a positive whole number; anything else
keeps the default):

=========================  ==========================  ==========================
environment variable       default                     what it limits
=========================  ==========================  ==========================
``BRIM_MAX_FILE_SIZE``     1 048 576 (1 MiB)           bytes of a model, include or
                                                       parameter-set file
``BRIM_MAX_OUTPUT_ROWS``   1 000 000                   rows of a simulation's output
                                                       (duration / output_step)
``BRIM_MAX_SWEEP_POINTS``  100 000                     points of a sweep (grid
                                                       combinations x random samples)
=========================  ==========================  ==========================

The structural limits (nesting depth, YAML aliases and the values they expand to,
include depth, entries of a list or mapping, expression size and the magnitude of
constant powers) are fixed: no real
model comes near them.
"""

from __future__ import annotations

import os

__all__ = ["MAX_ALIASES", "MAX_DEPTH", "MAX_INCLUDE_DEPTH", "MAX_ITEMS", "MAX_VALUES", "max_file_size",
           "max_output_rows", "max_sweep_points"]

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


def _setting(name: str, default: int) -> int:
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
