"""SymBRiM's ``symbrim.brim.bicycle_rider`` on brim_cli."""

from __future__ import annotations

from brim_cli.brim.bicycle_rider import BicycleRider

__all__ = ['BicycleRider']
