"""SymBRiM's ``symbrim.brim.seats`` on brim_cli."""

from __future__ import annotations

from brim_cli.brim.connections import FixedSeat, SideLeanSeat
from brim_cli.brim.load_groups import SideLeanSeatSpringDamper, SideLeanSeatTorque

__all__ = ['SideLeanSeat', 'SideLeanSeatTorque', 'SideLeanSeatSpringDamper', 'FixedSeat']
