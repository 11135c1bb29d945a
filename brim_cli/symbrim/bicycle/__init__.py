"""SymBRiM's ``symbrim.bicycle`` on brim_cli."""

from __future__ import annotations

from brim_cli.bicycle.bicycles import BicycleBase, StationaryBicycle, WhippleBicycle, WhippleBicycleMoore
from brim_cli.bicycle.cranks import CranksBase, MasslessCranks
from brim_cli.bicycle.front_frames import FrontFrameBase, RigidFrontFrame, RigidFrontFrameMoore, SuspensionRigidFrontFrame, SuspensionRigidFrontFrameMoore
from brim_cli.bicycle.grounds import FlatGround, GroundBase
from brim_cli.bicycle.rear_frames import RearFrameBase, RigidRearFrame, RigidRearFrameMoore
from brim_cli.bicycle.tires import InContactTire, NonHolonomicTire, TireBase
from brim_cli.bicycle.wheels import KnifeEdgeWheel, ToroidalWheel, WheelBase

__all__ = ['BicycleBase', 'StationaryBicycle', 'WhippleBicycle', 'WhippleBicycleMoore', 'GroundBase', 'FlatGround', 'RearFrameBase', 'RigidRearFrame', 'RigidRearFrameMoore', 'SuspensionRigidFrontFrame', 'SuspensionRigidFrontFrameMoore', 'FrontFrameBase', 'RigidFrontFrame', 'RigidFrontFrameMoore', 'WheelBase', 'KnifeEdgeWheel', 'ToroidalWheel', 'TireBase', 'InContactTire', 'NonHolonomicTire', 'CranksBase', 'MasslessCranks']
