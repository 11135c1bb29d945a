"""SymBRiM's ``symbrim.bicycle.grounds`` on brim_cli."""

from __future__ import annotations

from brim_cli.bicycle.grounds import FlatGround, GroundBase

__all__ = ['GroundBase', 'FlatGround']
