"""SymBRiM's ``symbrim.rider.pelvis`` on brim_cli."""

from __future__ import annotations

from brim_cli.rider.segments import PelvisBase, PlanarPelvis

__all__ = ['PelvisBase', 'PlanarPelvis']
