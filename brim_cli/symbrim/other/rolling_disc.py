"""SymBRiM's ``symbrim.other.rolling_disc`` on brim_cli."""

from __future__ import annotations

from brim_cli.other.rolling_disc import RollingDisc, rolling_disc_manual

__all__ = ['RollingDisc', 'rolling_disc_manual']
