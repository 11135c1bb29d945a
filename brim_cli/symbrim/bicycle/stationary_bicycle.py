"""SymBRiM's ``symbrim.bicycle.stationary_bicycle`` on brim_cli."""

from __future__ import annotations

from brim_cli.bicycle.bicycles import StationaryBicycle

__all__ = ['StationaryBicycle']
