"""SymBRiM's ``symbrim.bicycle.cranks`` on brim_cli."""

from __future__ import annotations

from brim_cli.bicycle.cranks import CranksBase, MasslessCranks

__all__ = ['CranksBase', 'MasslessCranks']
