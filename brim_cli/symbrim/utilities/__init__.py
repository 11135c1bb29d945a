"""SymBRiM's ``symbrim.utilities`` on brim_cli."""

from __future__ import annotations


__all__ = []
