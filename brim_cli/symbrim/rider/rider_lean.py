"""SymBRiM's ``symbrim.rider.rider_lean`` on brim_cli."""

from __future__ import annotations

from brim_cli.rider.rider_lean import RiderLean, RiderLeanConnection

__all__ = ["RiderLean", "RiderLeanConnection"]
