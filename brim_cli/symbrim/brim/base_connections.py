"""SymBRiM's ``symbrim.brim.base_connections`` on brim_cli."""

from __future__ import annotations

from brim_cli.brim.connections import HandGripsBase, PedalsBase, SeatBase

__all__ = ['HandGripsBase', 'PedalsBase', 'SeatBase']
