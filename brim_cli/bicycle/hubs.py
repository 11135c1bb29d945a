"""The two hubs every bicycle frame has: its wheel's and the steer's.

A rear frame and a front frame both carry a wheel and meet at the steer, so
both offer a ``wheel_hub`` and a ``steer_hub``; a concrete frame creates the
two `Hub` attachments in its ``_define_objects`` as ``_wheel_hub`` and
``_steer_hub``.
"""

from __future__ import annotations

from brim_cli.core import Hub

__all__ = ["WheelAndSteerHubs"]


class WheelAndSteerHubs:
    """The ``wheel_hub`` and ``steer_hub`` of a bicycle frame (a mixin of its base class)."""

    _wheel_hub: Hub
    _steer_hub: Hub

    @property
    def wheel_hub(self) -> Hub:
        """Attachment of the frame's wheel: the rear wheel of a rear frame, the front
        wheel of a front frame."""
        return self._wheel_hub

    @property
    def steer_hub(self) -> Hub:
        """Attachment where the rear and the front frame meet; its axis is the steer axis."""
        return self._steer_hub
