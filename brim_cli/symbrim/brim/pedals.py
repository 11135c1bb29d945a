"""SymBRiM's ``symbrim.brim.pedals`` on brim_cli."""

from __future__ import annotations

from brim_cli.brim.connections import HolonomicPedals, SpringDamperPedals

__all__ = ['HolonomicPedals', 'SpringDamperPedals']
