"""SymBRiM's ``symbrim.utilities.testing`` on brim_cli."""

from __future__ import annotations


__all__ = []
