"""Lists of forward speeds, as ``brim eig --speeds`` and a sweep's ``speeds:`` write them.

A range ``start:stop:step`` includes its stop; a list is comma-separated. Both
the command-line option (`brim_cli.cli.common.parse_speeds`, which turns the
error into a usage error) and the check of a model file's ``sweep:`` section
read a text with `parse_speeds`, so both accept and refuse the same texts with
the same words.
"""

from __future__ import annotations

import math

from brim_cli import limits

__all__ = ["parse_speeds"]


def parse_speeds(text: str, limit: int | None = None) -> list[float]:
    """Speeds from ``start:stop:step`` (stop included) or a comma-separated list.

    Every speed is finite; a range has ``start <= stop`` and ``step > 0`` and
    at most ``limit`` speeds (a list too; default
    `brim_cli.limits.max_speeds`).

    Raises
    ------
    ValueError
        Saying what is wrong with ``text``.

    Examples
    --------
    >>> parse_speeds("0:1:0.5")
    [0.0, 0.5, 1.0]
    >>> parse_speeds("1, 2.5")
    [1.0, 2.5]
    """
    if limit is None:
        limit = limits.max_speeds()
    text = str(text)
    usage = "expected start:stop:step (e.g. 0:10:0.5) or a list such as 1,2.5,4"
    if ":" in text:
        pieces = text.split(":")
        if len(pieces) != 3:
            raise ValueError(f"{text!r}: {usage}")
        try:
            start, stop, step = (float(p) for p in pieces)
        except ValueError:
            raise ValueError(f"{text!r}: {usage}") from None
        if not all(math.isfinite(v) for v in (start, stop, step)):
            raise ValueError(f"{text!r}: start, stop and step must be finite numbers")
        if stop < start:
            raise ValueError(f"{text!r}: need start <= stop (the range is reversed)")
        if not step > 0:
            raise ValueError(f"{text!r}: need step > 0")
        span = (stop - start) / step
        if span + 1 > limit:
            raise ValueError(f"{text!r} gives {int(span) + 1:.3g} speeds; at most {limit} "
                             "(use a larger step)")
        count = int(math.floor(span + 1e-9)) + 1
        return [start + i * step for i in range(count)]
    pieces = text.split(",")
    if not text.strip():
        raise ValueError(f"{text!r}: no speeds; {usage}")
    if len(pieces) > limit:
        raise ValueError(f"{text!r} gives {len(pieces)} speeds; at most {limit}")
    values = []
    for position, piece in enumerate(pieces, 1):
        if not piece.strip():
            raise ValueError(f"{text!r}: speed {position} is empty (two commas in a row?)")
        try:
            value = float(piece)
        except ValueError:
            raise ValueError(f"{text!r}: speed {position}, {piece.strip()!r}, is not a "
                             f"number; {usage}") from None
        if not math.isfinite(value):
            raise ValueError(f"{text!r}: speed {position}, {piece.strip()!r}, is not finite")
        values.append(value)
    return values
