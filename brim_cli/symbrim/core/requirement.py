"""SymBRiM's ``symbrim.core.requirement`` on brim_cli."""

from __future__ import annotations


__all__ = []
