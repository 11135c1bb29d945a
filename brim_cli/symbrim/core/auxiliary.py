"""SymBRiM's ``symbrim.core.auxiliary`` on brim_cli."""

from __future__ import annotations

from brim_cli.core.auxiliary import AuxiliaryData, AuxiliaryDataHandler

__all__ = ['AuxiliaryData', 'AuxiliaryDataHandler']
