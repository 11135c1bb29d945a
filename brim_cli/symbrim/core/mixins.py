"""SymBRiM's ``symbrim.core.mixins`` on brim_cli."""

from __future__ import annotations

from brim_cli.core.mixins import NewtonianBodyMixin

__all__ = ['NewtonianBodyMixin']
