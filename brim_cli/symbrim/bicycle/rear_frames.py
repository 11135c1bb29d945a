"""SymBRiM's ``symbrim.bicycle.rear_frames`` on brim_cli."""

from __future__ import annotations

from brim_cli.bicycle.rear_frames import RearFrameBase, RigidRearFrame, RigidRearFrameMoore

__all__ = ['RearFrameBase', 'RigidRearFrame', 'RigidRearFrameMoore']
