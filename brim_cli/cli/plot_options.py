"""The plot options ``brim simulate`` and ``brim optimize`` share: ``--plot-format``,
``--dpi`` and ``--angles``, declared once and checked by `plot_options`."""

from __future__ import annotations

from typing import Annotated, Any

import typer

from brim_cli.cli.common import UsageError

__all__ = ["Angles", "Dpi", "PlotFormat", "plot_options"]

PlotFormat = Annotated[str, typer.Option(
    "--plot-format", metavar="png|svg|pdf",
    help="File format of the plots (the animation stays a GIF).")]
Dpi = Annotated[int, typer.Option(
    "--dpi", metavar="N", help="Resolution of raster plots, dots per inch (10 to 1200; 150 "
    "prints sharp at a page's width).")]
Angles = Annotated[str, typer.Option(
    "--angles", metavar="rad|deg",
    help="Draw angles and angular rates in radians or degrees.")]


def plot_options(plot_format: str, dpi: int, angles: str) -> Any:
    """The `brim_cli.simulation.figures.PlotOptions` of the options given.

    Raises
    ------
    UsageError
        For a value outside the choices (exit code 2), naming the option.
    """
    from brim_cli.simulation.figures import PlotOptions

    try:
        return PlotOptions(format=plot_format.strip().lower(), dpi=dpi,
                           angles=angles.strip().lower())
    except ValueError as exc:
        raise UsageError(str(exc)) from None
