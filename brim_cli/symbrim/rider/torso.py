"""SymBRiM's ``symbrim.rider.torso`` on brim_cli."""

from __future__ import annotations

from brim_cli.rider.segments import PlanarTorso, TorsoBase

__all__ = ['TorsoBase', 'PlanarTorso']
