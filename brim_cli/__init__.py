"""brim_cli: symbolic bicycle-rider models, from Python or from model files.

The names of the reference library (SymBRiM) are importable from here and
from the subpackage that holds them (``brim_cli.bicycle``, ``brim_cli.rider``,
``brim_cli.brim``, ``brim_cli.core``, ``brim_cli.other``,
``brim_cli.parameters``, ``brim_cli.dynamics``); `Simulator` and `Plotter`
come from ``brim_cli.simulation``.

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

from brim_cli import bicycle as _bicycle
from brim_cli import brim as _brim
from brim_cli import core as _core
from brim_cli import other as _other
from brim_cli import parameters as _parameters
from brim_cli import rider as _rider
from brim_cli.bicycle import *  # noqa: F403
from brim_cli.brim import *  # noqa: F403
from brim_cli.core import (
    REGISTRY, Attachment, BrimBase, ConnectionBase, DefinitionError, Hub, LoadGroupBase,
    ModelBase, check_zero, set_default_convention)
from brim_cli.other import *  # noqa: F403
from brim_cli.parameters import (
    BicycleParameterError, available_bicycles, available_riders, load_bicycle)
from brim_cli.rider import *  # noqa: F403

__version__ = "0.1.0"

__all__ = sorted({
    *_bicycle.__all__, *_brim.__all__, *_other.__all__, *_rider.__all__,
    "REGISTRY", "Attachment", "BrimBase", "ConnectionBase", "DefinitionError", "Hub",
    "LoadGroupBase", "ModelBase", "check_zero", "set_default_convention",
    "BicycleParameterError", "available_bicycles", "available_riders", "load_bicycle",
    "Plotter", "Simulator", "__version__",
})
del _bicycle, _brim, _core, _other, _parameters, _rider

# The simulation (scipy's integrators, matplotlib through the plotter) loads on first use:
# ``brim eig`` and ``brim validate`` never pay for it.
_LAZY = {"Plotter": "brim_cli.simulation", "Simulator": "brim_cli.simulation"}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'brim_cli' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})
