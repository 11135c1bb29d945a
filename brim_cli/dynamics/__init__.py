"""Equations of motion, their numeric evaluation and linearization."""

from brim_cli.dynamics.eoms import EquationsOfMotion, NumericEquationsOfMotion, form_eoms
from brim_cli.dynamics.linearize import (
    LinearizedModel, SteadyStateError, critical_speed, linearize, parameter_vector,
    steady_state)

__all__ = ["EquationsOfMotion", "LinearizedModel", "NumericEquationsOfMotion",
           "SteadyStateError", "critical_speed", "form_eoms", "linearize",
           "parameter_vector", "steady_state"]
