"""SymBRiM's ``symbrim.core`` on brim_cli."""

from __future__ import annotations

from brim_cli.core.attachment import Attachment, Hub
from brim_cli.core.auxiliary import AuxiliaryData, AuxiliaryDataHandler
from brim_cli.core.base import ConnectionBase, LoadGroupBase, ModelBase
from brim_cli.core.conventions import set_default_convention
from brim_cli.core.mixins import NewtonianBodyMixin
from brim_cli.symbrim.core.registry import Registry
from brim_cli.symbrim.core.singleton import Singleton
from brim_cli.core.slots import ConnectionRequirement, ModelRequirement

__all__ = ['Singleton', 'ConnectionRequirement', 'ModelRequirement', 'Attachment', 'Hub', 'Registry', 'ConnectionBase', 'LoadGroupBase', 'ModelBase', 'set_default_convention', 'NewtonianBodyMixin', 'AuxiliaryDataHandler', 'AuxiliaryData']
