"""SymBRiM's ``symbrim.bicycle.whipple_bicycle`` on brim_cli."""

from __future__ import annotations

from brim_cli.bicycle.bicycles import WhippleBicycle, WhippleBicycleMoore

__all__ = ['WhippleBicycle', 'WhippleBicycleMoore']
