"""Other models built from the bicycle components."""

from brim_cli.other.rolling_disc import RollingDisc

__all__ = ["RollingDisc"]
