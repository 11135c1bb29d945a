"""SymBRiM's ``symbrim.utilities.plotting`` on brim_cli."""

from __future__ import annotations

from brim_cli.simulation.plotter import Plotter

__all__ = ['Plotter']
