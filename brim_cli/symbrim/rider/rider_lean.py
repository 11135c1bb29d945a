"""SymBRiM's ``symbrim.rider.rider_lean`` on brim_cli."""

from __future__ import annotations


__all__ = []
