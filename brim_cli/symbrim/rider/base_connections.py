"""SymBRiM's ``symbrim.rider.base_connections`` on brim_cli."""

from __future__ import annotations

from brim_cli.rider.joints import HipBase, LeftHipBase, LeftShoulderBase, RightHipBase, RightShoulderBase, SacrumBase, ShoulderBase

__all__ = ['SacrumBase', 'ShoulderBase', 'LeftShoulderBase', 'RightShoulderBase', 'HipBase', 'LeftHipBase', 'RightHipBase']
