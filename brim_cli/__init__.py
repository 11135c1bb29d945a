"""brim_cli: symbolic bicycle-rider models, from Python or from model files.

The names of the reference library (SymBRiM) are importable from here and
from the subpackage that holds them (``brim_cli.bicycle``, ``brim_cli.core``,
``brim_cli.other``, ``brim_cli.parameters``, ``brim_cli.dynamics``).

Examples
--------
>>> import brim_cli as bc
>>> bike = bc.WhippleBicycle("bike")
>>> bike.ground = bc.FlatGround("ground")
>>> bike.rear_frame = bc.RigidRearFrame("rear_frame")
>>> bike.front_frame = bc.RigidFrontFrame("front_frame")
>>> bike.rear_wheel = bc.KnifeEdgeWheel("rear_wheel")
>>> bike.front_wheel = bc.KnifeEdgeWheel("front_wheel")
>>> bike.rear_tire = bc.NonHolonomicTire("rear_tire")
>>> bike.front_tire = bc.NonHolonomicTire("front_tire")
>>> bike.define_all()
>>> system = bike.to_system()
>>> len(system.q_ind), len(system.u_ind)
(7, 3)
"""

from brim_cli.bicycle import (
    BicycleBase, CranksBase, FlatGround, FrontFrameBase, GroundBase, InContactTire,
    KnifeEdgeWheel, MasslessCranks, NonHolonomicTire, RearFrameBase, RigidFrontFrame,
    RigidFrontFrameMoore, RigidRearFrame, RigidRearFrameMoore, StationaryBicycle,
    SuspensionRigidFrontFrame, SuspensionRigidFrontFrameMoore, TireBase, ToroidalWheel,
    WheelBase, WhippleBicycle, WhippleBicycleMoore, default_whipple_bicycle)
from brim_cli.core import (
    REGISTRY, Attachment, BrimBase, ConnectionBase, DefinitionError, Hub, LoadGroupBase,
    ModelBase, check_zero, set_default_convention)
from brim_cli.other import RollingDisc
from brim_cli.parameters import (
    BicycleParameterError, available_bicycles, available_riders, load_bicycle)

__version__ = "0.1.0"

__all__ = [
    "REGISTRY", "Attachment", "BicycleBase", "BicycleParameterError", "BrimBase",
    "ConnectionBase", "CranksBase", "DefinitionError", "FlatGround", "FrontFrameBase",
    "GroundBase", "Hub", "InContactTire", "KnifeEdgeWheel", "LoadGroupBase",
    "MasslessCranks", "ModelBase", "NonHolonomicTire", "RearFrameBase", "RigidFrontFrame",
    "RigidFrontFrameMoore", "RigidRearFrame", "RigidRearFrameMoore", "RollingDisc",
    "StationaryBicycle", "SuspensionRigidFrontFrame", "SuspensionRigidFrontFrameMoore",
    "TireBase", "ToroidalWheel", "WheelBase", "WhippleBicycle", "WhippleBicycleMoore",
    "__version__", "available_bicycles", "available_riders", "check_zero",
    "default_whipple_bicycle", "load_bicycle", "set_default_convention",
]
