"""SymBRiM's ``symbrim.core.registry`` on brim_cli."""

from __future__ import annotations

from brim_cli.core.registry import Registry

__all__ = ['Registry']
