"""SymBRiM's ``symbrim.utilities.parametrize`` on brim_cli."""

from __future__ import annotations


__all__ = []
