"""SymBRiM's ``symbrim.utilities.benchmarking`` on brim_cli."""

from __future__ import annotations


__all__ = []
