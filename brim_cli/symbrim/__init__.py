"""SymBRiM's ``symbrim`` on brim_cli."""

from __future__ import annotations

from brim_cli.bicycle.bicycles import StationaryBicycle, WhippleBicycle
from brim_cli.bicycle.cranks import MasslessCranks
from brim_cli.bicycle.front_frames import RigidFrontFrame, SuspensionRigidFrontFrame
from brim_cli.bicycle.grounds import FlatGround
from brim_cli.bicycle.rear_frames import RigidRearFrame
from brim_cli.bicycle.tires import InContactTire, NonHolonomicTire
from brim_cli.bicycle.wheels import KnifeEdgeWheel, ToroidalWheel
from brim_cli.brim.bicycle_rider import BicycleRider
from brim_cli.brim.connections import FixedSeat, HolonomicHandGrips, HolonomicPedals, SideLeanSeat
from brim_cli.rider.joints import FixedSacrum, FlexAddLeftShoulder, FlexAddRightShoulder, FlexRotLeftShoulder, FlexRotRightShoulder, PinLeftHip, PinRightHip, SphericalLeftHip, SphericalLeftShoulder, SphericalRightHip, SphericalRightShoulder
from brim_cli.rider.rider import Rider
from brim_cli.rider.segments import PinElbowStickLeftArm, PinElbowStickRightArm, PlanarPelvis, PlanarTorso, TwoPinStickLeftLeg, TwoPinStickRightLeg

__all__ = ['WhippleBicycle', 'StationaryBicycle', 'FlatGround', 'RigidRearFrame', 'RigidFrontFrame', 'SuspensionRigidFrontFrame', 'KnifeEdgeWheel', 'ToroidalWheel', 'InContactTire', 'NonHolonomicTire', 'MasslessCranks', 'Rider', 'PlanarPelvis', 'PlanarTorso', 'PinElbowStickLeftArm', 'PinElbowStickRightArm', 'TwoPinStickLeftLeg', 'TwoPinStickRightLeg', 'PinLeftHip', 'PinRightHip', 'SphericalLeftHip', 'SphericalRightHip', 'FlexAddLeftShoulder', 'FlexAddRightShoulder', 'FlexRotLeftShoulder', 'FlexRotRightShoulder', 'SphericalLeftShoulder', 'SphericalRightShoulder', 'FixedSacrum', 'BicycleRider', 'FixedSeat', 'SideLeanSeat', 'HolonomicHandGrips', 'HolonomicPedals']
