"""Equations of motion, their numeric evaluation, linearization and stability."""

from brim_cli.dynamics.eoms import EquationsOfMotion, NumericEquationsOfMotion, form_eoms
from brim_cli.dynamics.linearize import (
    LinearizedModel, SteadyStateError, critical_speed, linearize, parameter_vector,
    steady_state)
from brim_cli.dynamics.stability import (
    EigenvalueSweep, NoForwardSpeedError, canonical_matrices, eigenvalue_sweep,
    upright_linearization)

__all__ = ["EigenvalueSweep", "EquationsOfMotion", "LinearizedModel", "NoForwardSpeedError",
           "NumericEquationsOfMotion", "SteadyStateError", "canonical_matrices",
           "critical_speed", "eigenvalue_sweep", "form_eoms", "linearize",
           "parameter_vector", "steady_state", "upright_linearization"]
