"""SymBRiM's ``symbrim.bicycle.front_frames`` on brim_cli."""

from __future__ import annotations

from brim_cli.bicycle.front_frames import FrontFrameBase, RigidFrontFrame, RigidFrontFrameMoore, SuspensionRigidFrontFrame, SuspensionRigidFrontFrameMoore

__all__ = ['FrontFrameBase', 'RigidFrontFrame', 'RigidFrontFrameMoore', 'SuspensionRigidFrontFrame', 'SuspensionRigidFrontFrameMoore']
