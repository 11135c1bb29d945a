"""SymBRiM's ``symbrim.rider.rider`` on brim_cli."""

from __future__ import annotations

from brim_cli.rider.rider import Rider

__all__ = ['Rider']
