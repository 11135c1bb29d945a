"""SymBRiM's ``symbrim.rider`` on brim_cli."""

from __future__ import annotations

from brim_cli.rider.joints import FixedSacrum, FlexAddLeftShoulder, FlexAddRightShoulder, FlexRotLeftShoulder, FlexRotRightShoulder, HipBase, LeftHipBase, LeftShoulderBase, PinLeftHip, PinRightHip, RightHipBase, RightShoulderBase, SacrumBase, ShoulderBase, SphericalLeftHip, SphericalLeftShoulder, SphericalRightHip, SphericalRightShoulder
from brim_cli.rider.load_groups import PinElbowSpringDamper, PinElbowTorque, SphericalHipSpringDamper, SphericalHipTorque, SphericalShoulderSpringDamper, SphericalShoulderTorque, TwoPinLegSpringDamper, TwoPinLegTorque
from brim_cli.rider.rider import Rider
from brim_cli.rider.rider_lean import RiderLean, RiderLeanConnection
from brim_cli.rider.segments import ArmBase, LeftArmBase, LeftLegBase, LegBase, PelvisBase, PinElbowStickLeftArm, PinElbowStickRightArm, PlanarPelvis, PlanarTorso, RightArmBase, RightLegBase, TorsoBase, TwoPinStickLeftLeg, TwoPinStickRightLeg

__all__ = ['RiderLean', 'RiderLeanConnection', 'Rider', 'HipBase', 'LeftHipBase', 'RightHipBase', 'SacrumBase', 'LeftShoulderBase', 'RightShoulderBase', 'ShoulderBase', 'PelvisBase', 'PlanarPelvis', 'TorsoBase', 'PlanarTorso', 'ArmBase', 'LeftArmBase', 'RightArmBase', 'PinElbowStickLeftArm', 'PinElbowStickRightArm', 'PinElbowTorque', 'PinElbowSpringDamper', 'LegBase', 'LeftLegBase', 'RightLegBase', 'TwoPinStickLeftLeg', 'TwoPinStickRightLeg', 'TwoPinLegTorque', 'TwoPinLegSpringDamper', 'FixedSacrum', 'SphericalLeftHip', 'SphericalRightHip', 'PinLeftHip', 'PinRightHip', 'SphericalHipTorque', 'SphericalHipSpringDamper', 'FlexAddLeftShoulder', 'FlexAddRightShoulder', 'FlexRotLeftShoulder', 'FlexRotRightShoulder', 'SphericalLeftShoulder', 'SphericalRightShoulder', 'SphericalShoulderTorque', 'SphericalShoulderSpringDamper']
