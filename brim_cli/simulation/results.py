"""What a simulation produced: `SimulationResult`, whichever solver made it."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["SimulationResult"]


@dataclass
class SimulationResult:
    """What `Simulator.solve` produced; ``status`` is "complete", an event name, or "failed"."""

    t: np.ndarray
    x: np.ndarray  # (n_states, n_times)
    status: str = "complete"
    message: str = ""
    wall_time: float = 0.0
    evaluations: int = 0
    max_residual: float = 0.0
    events: list[dict[str, Any]] = field(default_factory=list)
    solver: str = ""  # "cvodes", "idas", or scipy's method with "projection"/"solve_ivp"
    path: str = ""  # "compiled", "python inputs" (called back) or "python" (scipy)
    raw_residual: float | None = None  # before the outputs were made consistent
    inputs: np.ndarray | None = None  # (n_inputs, n_times) when the integrator gave them
    steps: int = 0
    note: str = ""
    native: bool = False  # the integrator evaluated native (C) code
    # IDAS: which states were algebraic from when (see brim_cli.simulation.integrators)
    algebraic_states: list[dict[str, Any]] = field(default_factory=list)

    @property
    def complete(self) -> bool:
        """Whether the whole time span was integrated."""
        return self.status == "complete"
