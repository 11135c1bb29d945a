"""SymBRiM's ``symbrim.brim.hand_grips`` on brim_cli."""

from __future__ import annotations

from brim_cli.brim.connections import HolonomicHandGrips, SpringDamperHandGrips

__all__ = ['HolonomicHandGrips', 'SpringDamperHandGrips']
