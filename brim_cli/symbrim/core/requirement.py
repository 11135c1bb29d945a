"""SymBRiM's ``symbrim.core.requirement``: requirements are brim_cli slots."""

from __future__ import annotations

from brim_cli.core.slots import ConnectionRequirement, ModelRequirement

__all__ = ["ConnectionRequirement", "ModelRequirement"]
