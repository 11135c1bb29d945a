"""Bicycle-rider models: seats, hand grips, pedals and the BicycleRider."""

from brim_cli.brim.bicycle_rider import BicycleRider
from brim_cli.brim.connections import (
    FixedSeat, HandGripsBase, HolonomicHandGrips, HolonomicPedals, PedalsBase,
    RedundantConstraintError, SeatBase, SideLeanSeat, SpringDamperHandGrips,
    SpringDamperPedals)
from brim_cli.brim.load_groups import SideLeanSeatSpringDamper, SideLeanSeatTorque

__all__ = [
    "BicycleRider", "FixedSeat", "HandGripsBase", "HolonomicHandGrips", "HolonomicPedals",
    "PedalsBase", "RedundantConstraintError", "SeatBase", "SideLeanSeat",
    "SideLeanSeatSpringDamper", "SideLeanSeatTorque", "SpringDamperHandGrips",
    "SpringDamperPedals",
]
