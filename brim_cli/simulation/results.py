"""What a simulation produced: `SimulationResult`, whichever solver made it."""

from __future__ import annotations

import html
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["ResultLabels", "SimulationResult"]


@dataclass
class ResultLabels:
    """What names the numbers of a result (set by `Simulator.solve`).

    ``simulator`` is a copy of the simulator as it was when it solved (its
    equations, parameter values and inputs: changing the simulator afterwards does
    not change what the result's labelled forms hold); ``describe`` gives the
    description of a symbol (a model file's run sets it); ``attrs`` are global
    attributes of the labelled forms (the model's name and file).
    """

    simulator: Any
    describe: Callable[[Any], str] | Mapping[Any, str] | None = None
    attrs: dict[str, Any] = field(default_factory=dict)


@dataclass
class SimulationResult:
    """What `Simulator.solve` produced; ``status`` is "complete", an event name, or "failed".

    ``x`` is ``(n_states, n_times)`` in the order of the equations' states; the
    labelled forms `to_xarray` and `to_dataframe` name every column and give its
    unit.
    """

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
    labels: ResultLabels | None = field(default=None, repr=False, compare=False)

    def __getstate__(self) -> dict[str, Any]:
        # A pickled result keeps its numbers; its labels hold the simulator's input
        # functions (lambdas, as a rule), which do not pickle.
        return {**self.__dict__, "labels": None}

    @property
    def complete(self) -> bool:
        """Whether the whole time span was integrated."""
        return self.status == "complete"

    # Labelled forms --------------------------------------------------------------------
    def labelled(self, descriptions: Callable[[Any], str] | Mapping[Any, str] | None = None
                 ) -> Any:
        """The columns of trajectory.csv with units, descriptions and kinds: a
        `brim_cli.simulation.labelled.LabelledTable`.

        ``descriptions`` (a function of a symbol, or a mapping by symbol or name,
        e.g. a component's ``descriptions``) overrides the ones the result knows.

        Raises
        ------
        ValueError
            For a result that no `Simulator` made (nothing names its rows).
        """
        if self.labels is None:
            raise ValueError("this result has no labels: only a result of Simulator.solve "
                             "knows what its rows are")
        from brim_cli.simulation.labelled import labelled_table

        labels = self.labels
        return labelled_table(labels.simulator, self,
                              descriptions if descriptions is not None else labels.describe,
                              labels.attrs)

    def to_xarray(self, descriptions: Callable[[Any], str] | Mapping[Any, str] | None = None
                  ) -> Any:
        """The result as an ``xarray.Dataset`` (xarray, a dependency, imported by this call).

        Dimension ``time`` (s); one variable per coordinate, speed, input, reaction
        and energy, each with CF attributes ``long_name`` and (where the model
        says it) ``units``, and ``kind``; global attributes name the model, the
        solver and the status. ``descriptions`` as in `labelled`.

        Examples
        --------
        >>> result = sim.solve(np.arange(0, 2.5, 0.01))  # doctest: +SKIP
        >>> ds = result.to_xarray(descriptions=bicycle.descriptions)  # doctest: +SKIP
        >>> ds["bicycle_q4"].attrs["units"]  # doctest: +SKIP
        'rad'
        """
        return self.labelled(descriptions).to_xarray()

    def to_dataframe(self, descriptions: Callable[[Any], str] | Mapping[Any, str] | None
                     = None) -> Any:
        """The result as a ``pandas.DataFrame`` indexed by ``time``; units and long
        names by column in ``frame.attrs`` (needs pandas). ``descriptions`` as in
        `labelled`."""
        return self.labelled(descriptions).to_dataframe()

    def _repr_html_(self) -> str:
        """A notebook's summary: status, time span, solver, states, residual."""
        states = int(np.shape(self.x)[0]) if np.ndim(self.x) == 2 else 0
        span = (f"{float(self.t[0]):g} to {float(self.t[-1]):g} s ({len(self.t)} outputs)"
                if len(self.t) else "no outputs")
        rows = [("status", self.status + (f": {self.message}" if self.message else "")),
                ("time", span),
                ("solver", f"{self.solver or '?'}" + (f" ({self.path})" if self.path else "")),
                ("states", str(states)),
                ("inputs", str(0 if self.inputs is None else int(np.shape(self.inputs)[0]))),
                ("max constraint residual", f"{self.max_residual:.3g}"),
                ("wall time", f"{self.wall_time:.3g} s, {self.evaluations} evaluations")]
        body = "".join(f"<tr><th style='text-align:left'>{html.escape(k)}</th>"
                       f"<td style='text-align:left'>{html.escape(v)}</td></tr>"
                       for k, v in rows)
        return f"<table><caption>SimulationResult</caption>{body}</table>"
