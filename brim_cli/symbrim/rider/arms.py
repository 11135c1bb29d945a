"""SymBRiM's ``symbrim.rider.arms`` on brim_cli."""

from __future__ import annotations

from brim_cli.rider.load_groups import PinElbowSpringDamper, PinElbowTorque
from brim_cli.rider.segments import ArmBase, LeftArmBase, PinElbowStickLeftArm, PinElbowStickRightArm, RightArmBase

__all__ = ['ArmBase', 'LeftArmBase', 'RightArmBase', 'PinElbowStickLeftArm', 'PinElbowStickRightArm', 'PinElbowTorque', 'PinElbowSpringDamper']
