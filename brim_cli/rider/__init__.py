"""Rider components: segments, joints, the Rider model and its load groups."""

from brim_cli.rider.joints import (
    FixedSacrum, FlexAddLeftShoulder, FlexAddRightShoulder, FlexRotLeftShoulder,
    FlexRotRightShoulder, HipBase, LeftHipBase, LeftShoulderBase, PinLeftHip, PinRightHip,
    RightHipBase, RightShoulderBase, SacrumBase, ShoulderBase, SphericalLeftHip,
    SphericalLeftShoulder, SphericalRightHip, SphericalRightShoulder)
from brim_cli.rider.load_groups import (
    PinElbowSpringDamper, PinElbowTorque, SphericalHipSpringDamper, SphericalHipTorque,
    SphericalShoulderSpringDamper, SphericalShoulderTorque, TwoPinLegSpringDamper,
    TwoPinLegTorque)
from brim_cli.rider.rider import Rider
from brim_cli.rider.rider_lean import RiderLean, RiderLeanConnection
from brim_cli.rider.segments import (
    ArmBase, LeftArmBase, LeftLegBase, LegBase, PelvisBase, PinElbowStickLeftArm,
    PinElbowStickRightArm, PlanarPelvis, PlanarTorso, RightArmBase, RightLegBase, TorsoBase,
    TwoPinStickLeftLeg, TwoPinStickRightLeg)

__all__ = [
    "ArmBase", "FixedSacrum", "FlexAddLeftShoulder", "FlexAddRightShoulder",
    "FlexRotLeftShoulder", "FlexRotRightShoulder", "HipBase", "LeftArmBase", "LeftHipBase",
    "LeftLegBase", "LeftShoulderBase", "LegBase", "PelvisBase", "PinElbowSpringDamper",
    "PinElbowStickLeftArm", "PinElbowStickRightArm", "PinElbowTorque", "PinLeftHip",
    "PinRightHip", "PlanarPelvis", "PlanarTorso", "Rider", "RiderLean", "RiderLeanConnection",
    "RightArmBase", "RightHipBase",
    "RightLegBase", "RightShoulderBase", "SacrumBase", "ShoulderBase",
    "SphericalHipSpringDamper", "SphericalHipTorque", "SphericalLeftHip",
    "SphericalLeftShoulder", "SphericalRightHip", "SphericalRightShoulder",
    "SphericalShoulderSpringDamper", "SphericalShoulderTorque", "TorsoBase",
    "TwoPinLegSpringDamper", "TwoPinLegTorque", "TwoPinStickLeftLeg", "TwoPinStickRightLeg",
]
