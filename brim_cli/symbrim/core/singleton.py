"""SymBRiM's ``symbrim.core.singleton`` on brim_cli."""

from __future__ import annotations


__all__ = []
