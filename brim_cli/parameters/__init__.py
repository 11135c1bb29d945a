"""Parameter data: bundled measured bicycles and riders, and their mapping to symbols."""

from brim_cli.parameters.data import (
    available_bicycles, available_riders, data_path, load_bicycle)
from brim_cli.parameters.values import BicycleParameterError

__all__ = ["BicycleParameterError", "available_bicycles", "available_riders", "data_path",
           "load_bicycle"]
