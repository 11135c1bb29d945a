"""SymBRiM's ``symbrim.utilities.plotting`` on brim_cli (see `brim_cli.simulation.plot_objects`).

SymBRiM's classes draw with symmeplot; these draw with brim_cli's own `Plotter`,
so symmeplot's artist classes (``PlotBody``, ``Circle3D``, ...) are not among a
plot object's children.
"""

from __future__ import annotations

from brim_cli.simulation.plot_objects import ComponentPlotter as Plotter
from brim_cli.simulation.plot_objects import PlotConnection, PlotLoadGroup, PlotModel

__all__ = ["PlotConnection", "PlotLoadGroup", "PlotModel", "Plotter"]
