"""SymBRiM's ``symbrim.brim`` on brim_cli."""

from __future__ import annotations

from brim_cli.brim.bicycle_rider import BicycleRider
from brim_cli.brim.connections import FixedSeat, HandGripsBase, HolonomicHandGrips, HolonomicPedals, PedalsBase, SeatBase, SideLeanSeat, SpringDamperHandGrips, SpringDamperPedals
from brim_cli.brim.load_groups import SideLeanSeatSpringDamper, SideLeanSeatTorque

__all__ = ['PedalsBase', 'SeatBase', 'HandGripsBase', 'BicycleRider', 'HolonomicPedals', 'SpringDamperPedals', 'FixedSeat', 'SideLeanSeat', 'SideLeanSeatTorque', 'SideLeanSeatSpringDamper', 'HolonomicHandGrips', 'SpringDamperHandGrips']
