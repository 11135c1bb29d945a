"""SymBRiM's ``symbrim.rider.legs`` on brim_cli."""

from __future__ import annotations

from brim_cli.rider.load_groups import TwoPinLegSpringDamper, TwoPinLegTorque
from brim_cli.rider.segments import LeftLegBase, LegBase, RightLegBase, TwoPinStickLeftLeg, TwoPinStickRightLeg

__all__ = ['LegBase', 'LeftLegBase', 'RightLegBase', 'TwoPinStickLeftLeg', 'TwoPinStickRightLeg', 'TwoPinLegTorque', 'TwoPinLegSpringDamper']
