"""SymBRiM's ``symbrim.rider.sacrums`` on brim_cli."""

from __future__ import annotations

from brim_cli.rider.joints import FixedSacrum

__all__ = ['FixedSacrum']
