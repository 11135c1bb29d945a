"""The component framework: slots, registry, phases, attachments, velocities."""

from brim_cli.core.attachment import Attachment, Hub, MasslessBody
from brim_cli.core.auxiliary import AuxiliaryData, AuxiliaryDataHandler
from brim_cli.core.base import (
    PHASES, BrimBase, ConnectionBase, DefinitionError, LoadGroupBase, ModelBase, SymbolInfo)
from brim_cli.core.checks import check_zero
from brim_cli.core.conventions import set_default_convention
from brim_cli.core.mixins import NewtonianBodyMixin
from brim_cli.core.registry import REGISTRY, Registry, UnknownComponentError
from brim_cli.core.slots import ConnectionSlot, ModelSlot, Slot

__all__ = [
    "PHASES", "REGISTRY", "Attachment", "AuxiliaryData", "AuxiliaryDataHandler", "BrimBase",
    "ConnectionBase", "ConnectionSlot", "DefinitionError", "Hub", "LoadGroupBase",
    "MasslessBody", "ModelBase", "ModelSlot", "NewtonianBodyMixin", "Registry", "Slot",
    "SymbolInfo", "UnknownComponentError", "check_zero", "set_default_convention",
]
