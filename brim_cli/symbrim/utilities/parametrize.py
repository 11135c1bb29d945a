"""SymBRiM's ``symbrim.utilities.parametrize`` on brim_cli."""

from __future__ import annotations

from brim_cli.parameters.rider_values import body_inertia_values as get_inertia_vals
from brim_cli.parameters.rider_values import (
    body_inertia_values_from_yeadon as get_inertia_vals_from_yeadon)

__all__ = ["get_inertia_vals", "get_inertia_vals_from_yeadon"]
