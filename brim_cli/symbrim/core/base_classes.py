"""SymBRiM's ``symbrim.core.base_classes`` on brim_cli."""

from __future__ import annotations

from brim_cli.core.base import ConnectionBase, LoadGroupBase, ModelBase
from brim_cli.core.conventions import set_default_convention

__all__ = ['ConnectionBase', 'LoadGroupBase', 'ModelBase', 'set_default_convention']
