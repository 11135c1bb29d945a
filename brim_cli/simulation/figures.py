"""Layout shared by the figures of the commands (plots of simulations and optimizations)."""

from __future__ import annotations

from typing import Any

__all__ = ["margins_in_inches"]


def margins_in_inches(figure: Any, rows: int, columns: int, *, left: float, right: float,
                      bottom: float, top: float, between_columns: float,
                      between_rows: float) -> None:
    """``subplots_adjust`` of a grid of ``rows`` by ``columns`` axes, with every margin
    and gap given in inches.

    The plots of ``brim simulate`` and ``brim optimize`` use it instead of
    ``tight_layout``, which measures every tick label (half the plotting time)
    to arrive at nearly the same margins every time.
    """
    width, height = figure.get_size_inches()
    axes_width = (width - left - right - (columns - 1) * between_columns) / columns
    axes_height = (height - bottom - top - (rows - 1) * between_rows) / rows
    figure.subplots_adjust(left=left / width, right=1 - right / width, bottom=bottom / height,
                           top=1 - top / height, wspace=between_columns / axes_width,
                           hspace=between_rows / axes_height)
