"""Bicycle components: grounds, wheels, tyres, frames, cranks and assembled bicycles."""

from brim_cli.bicycle.bicycles import (
    BicycleBase, StationaryBicycle, WhippleBicycle, WhippleBicycleMoore, default_whipple_bicycle)
from brim_cli.bicycle.cranks import CranksBase, MasslessCranks
from brim_cli.bicycle.front_frames import (
    FrontFrameBase, RigidFrontFrame, RigidFrontFrameMoore, SuspensionRigidFrontFrame,
    SuspensionRigidFrontFrameMoore)
from brim_cli.bicycle.grounds import FlatGround, GroundBase
from brim_cli.bicycle.load_groups import LateralSaddleForce, RearWheelDriveTorque, SteerTorque
from brim_cli.bicycle.rear_frames import RearFrameBase, RigidRearFrame, RigidRearFrameMoore
from brim_cli.bicycle.tires import InContactTire, NonHolonomicTire, TireBase
from brim_cli.bicycle.wheels import KnifeEdgeWheel, ToroidalWheel, WheelBase

__all__ = [
    "BicycleBase", "CranksBase", "FlatGround", "FrontFrameBase", "GroundBase",
    "InContactTire", "KnifeEdgeWheel", "LateralSaddleForce", "MasslessCranks", "NonHolonomicTire", "RearFrameBase",
    "RearWheelDriveTorque", "RigidFrontFrame", "RigidFrontFrameMoore", "RigidRearFrame", "RigidRearFrameMoore",
    "StationaryBicycle", "SteerTorque", "SuspensionRigidFrontFrame", "SuspensionRigidFrontFrameMoore",
    "TireBase", "ToroidalWheel", "WheelBase", "WhippleBicycle", "WhippleBicycleMoore",
    "default_whipple_bicycle",
]
