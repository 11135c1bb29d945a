"""SymBRiM's ``symbrim.utilities.utilities`` on brim_cli."""

from __future__ import annotations

from brim_cli.core.checks import check_zero, random_eval

__all__ = ["check_zero", "random_eval"]
