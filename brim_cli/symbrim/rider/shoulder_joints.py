"""SymBRiM's ``symbrim.rider.shoulder_joints`` on brim_cli."""

from __future__ import annotations

from brim_cli.rider.joints import FlexAddLeftShoulder, FlexAddRightShoulder, FlexRotLeftShoulder, FlexRotRightShoulder, SphericalLeftShoulder, SphericalRightShoulder
from brim_cli.rider.load_groups import SphericalShoulderSpringDamper, SphericalShoulderTorque

__all__ = ['SphericalLeftShoulder', 'SphericalRightShoulder', 'FlexAddLeftShoulder', 'FlexAddRightShoulder', 'FlexRotLeftShoulder', 'FlexRotRightShoulder', 'SphericalShoulderTorque', 'SphericalShoulderSpringDamper']
