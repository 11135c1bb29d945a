"""SymBRiM's ``symbrim.bicycle.wheels`` on brim_cli."""

from __future__ import annotations

from brim_cli.bicycle.wheels import KnifeEdgeWheel, ToroidalWheel, WheelBase

__all__ = ['WheelBase', 'KnifeEdgeWheel', 'ToroidalWheel']
