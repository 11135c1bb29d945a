"""SymBRiM's ``symbrim.bicycle.bicycle_base`` on brim_cli."""

from __future__ import annotations

from brim_cli.bicycle.bicycles import BicycleBase

__all__ = ['BicycleBase']
