"""SymBRiM's ``symbrim.core.attachment`` on brim_cli."""

from __future__ import annotations

from brim_cli.core.attachment import Attachment, Hub, MasslessBody

__all__ = ['Attachment', 'Hub', 'MasslessBody']
