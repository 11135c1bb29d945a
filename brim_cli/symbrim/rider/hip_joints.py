"""SymBRiM's ``symbrim.rider.hip_joints`` on brim_cli."""

from __future__ import annotations

from brim_cli.rider.joints import PinLeftHip, PinRightHip, SphericalLeftHip, SphericalRightHip
from brim_cli.rider.load_groups import SphericalHipSpringDamper, SphericalHipTorque

__all__ = ['SphericalLeftHip', 'SphericalRightHip', 'PinRightHip', 'PinLeftHip', 'SphericalHipTorque', 'SphericalHipSpringDamper']
