"""SymBRiM's ``symbrim.bicycle.tires`` on brim_cli."""

from __future__ import annotations

from brim_cli.bicycle.tires import InContactTire, NonHolonomicTire, TireBase

__all__ = ['TireBase', 'InContactTire', 'NonHolonomicTire']
