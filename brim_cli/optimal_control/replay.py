"""Replaying an optimal control: the optimized inputs fed to a forward simulation.

The optimizer's trajectory satisfies the collocated equations, not the
equations themselves; and an open-loop unstable model (a bicycle) amplifies
any difference. `replay` integrates the model from the optimal state with
the optimal inputs and reports how far the simulation departs from the
optimal trajectory, state by state: what a user needs before trusting an
optimal input as a feedforward.

How the inputs are held: as the collocation assumed them. Backward Euler
collocates the equations at node ``k`` with the input ``r_k``, over the interval
``(t_{k-1}, t_k]``: so the replay holds ``r_k`` there (a zero-order hold ending at
node ``k``; ``r_0`` acts on nothing). The trapezoidal and Hermite-Simpson
collocations take the inputs linear between nodes (Hermite-Simpson's midpoint
input is the mean of its ends), so the replay interpolates them linearly.

Where the replay starts. At node 0, unless the solution's constraint residual
there is above ``consistency`` (``consistent_start=False``, as the SymBRiM paper:
node 0 is free and node 1 reaches it by one backward-Euler step, so neither need
satisfy the constraints); then at the first node that satisfies them, so that
the simulator (which makes its initial state consistent) starts where the
optimizer was.

The inputs are given to the simulator as CasADi expressions (``pw_const`` of
time), so CVODES runs on the compiled path: measured on the 180-node Whipple
lane change, 0.43 s against 0.83 s with the inputs called back in Python, and
the two agree with an interval-by-interval DOP853 reference to 2e-6. Native
code is off during the replay: the inputs are part of the compiled ODE, so its
library would serve this one solution only.
"""

from __future__ import annotations

import contextlib
import math
import os
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sm

from brim_cli.naming import symbol_name

__all__ = ["Replay", "replay"]


@dataclass
class Replay:
    """A forward simulation with an optimal control's inputs (see `replay`)."""

    t: np.ndarray
    """The solution's node times that the simulation reached, (M,)."""
    x: np.ndarray
    """The simulated states at those times, (n_states, M)."""
    nodes: np.ndarray
    """The indices of those nodes in the solution, (M,)."""
    state_names: list[str]
    start_node: int
    deviation: dict[str, float]
    """Largest ``|replay - optimal|`` per state over the nodes reached."""
    max_deviation: float
    """The largest deviation of a coordinate (each in its own unit, m or rad)."""
    max_deviation_state: str | None
    final_deviation: float
    """The largest coordinate deviation at the last node reached."""
    final_deviation_state: str | None
    coordinate_deviation: np.ndarray
    """Per node reached: the largest coordinate deviation, (M,)."""
    status: str
    """``"complete"``, ``"fell"`` (the fall event), or ``"failed"``."""
    message: str
    end_time: float
    """Where the simulation stopped (an event may stop it between nodes)."""
    wall_time: float = 0.0
    path: str = ""
    """How the integrator evaluated the inputs (``"compiled"``, ``"python inputs"``)."""
    notes: list[str] = field(default_factory=list)

    @property
    def complete(self) -> bool:
        """Whether the whole duration was simulated."""
        return self.status == "complete"

    def trajectory(self, name: str) -> np.ndarray:
        """A simulated state by name."""
        return self.x[self.state_names.index(name)]

    def summary(self) -> dict[str, Any]:
        """The numbers as plain JSON-ready values (for metadata files)."""
        def number(v: float) -> float | None:
            return float(v) if math.isfinite(v) else None

        return {"status": self.status, "message": self.message,
                "start_node": self.start_node, "start_time": number(self.t[0])
                if len(self.t) else None, "end_time": number(self.end_time),
                "max_deviation": number(self.max_deviation),
                "max_deviation_state": self.max_deviation_state,
                "final_deviation": number(self.final_deviation),
                "final_deviation_state": self.final_deviation_state,
                "deviation": {k: number(v) for k, v in self.deviation.items()},
                "wall_time_s": round(self.wall_time, 3), "path": self.path,
                "notes": list(self.notes)}


@contextlib.contextmanager
def _without_native_code() -> Iterator[None]:
    """``BRIM_NATIVE=0`` for the duration: no library for a one-off ODE."""
    before = os.environ.get("BRIM_NATIVE")
    os.environ["BRIM_NATIVE"] = "0"
    try:
        yield
    finally:
        if before is None:
            os.environ.pop("BRIM_NATIVE", None)
        else:
            os.environ["BRIM_NATIVE"] = before


def held_input(t: np.ndarray, values: np.ndarray) -> Callable[[float, np.ndarray], float]:
    """``values[k]`` over ``(t[k-1], t[k]]`` (``values[1]`` before, the last after), as a
    function of ``(t, x)`` with a symbolic form for CasADi's integrators.

    Examples
    --------
    >>> import numpy as np
    >>> f = held_input(np.array([0.0, 1.0, 2.0]), np.array([9.0, 1.0, 2.0]))
    >>> f(0.5, None), f(1.0, None), f(1.5, None)
    (1.0, 1.0, 2.0)
    """
    t = np.asarray(t, dtype=float)
    values = np.asarray(values, dtype=float)
    last = len(t) - 1

    def function(time_: float, x: Any) -> float:
        k = int(np.searchsorted(t, time_, side="left"))
        return float(values[min(max(k, 1), last)])

    def symbolic(signals: Any) -> Any:
        import casadi

        s = casadi.SX.sym("t")
        # pw_const: val[j] on [tval[j-1], tval[j]); the breakpoints are the inner nodes
        hold = casadi.Function("held_input", [s], [casadi.pw_const(
            s, casadi.DM(t[1:-1]), casadi.DM(values[1:]))])
        return hold(signals.t)

    function.symbolic = symbolic  # type: ignore[attr-defined]
    return function


def linear_input(t: np.ndarray, values: np.ndarray) -> Callable[[float, np.ndarray], float]:
    """``values`` interpolated linearly between the times ``t`` (held beyond them), as a
    function of ``(t, x)`` with a symbolic form for CasADi's integrators: the inputs of
    the trapezoidal and Hermite-Simpson collocations.

    Examples
    --------
    >>> import numpy as np
    >>> f = linear_input(np.array([0.0, 1.0, 2.0]), np.array([9.0, 1.0, 2.0]))
    >>> f(0.5, None), f(1.0, None), f(1.5, None)
    (5.0, 1.0, 1.5)
    """
    t = np.asarray(t, dtype=float)
    values = np.asarray(values, dtype=float)

    def function(time_: float, x: Any) -> float:
        return float(np.interp(time_, t, values))

    def symbolic(signals: Any) -> Any:
        import casadi

        s = casadi.SX.sym("t")
        inside = casadi.fmin(casadi.fmax(s, t[0]), t[-1])  # held beyond, as np.interp
        ramp = casadi.Function("linear_input", [s], [casadi.pw_lin(
            inside, casadi.DM(t), casadi.DM(values))])
        return ramp(signals.t)

    function.symbolic = symbolic  # type: ignore[attr-defined]
    return function


def input_hold(collocation: str) -> Callable[[np.ndarray, np.ndarray],
                                            Callable[[float, np.ndarray], float]]:
    """How a collocation holds its inputs between the nodes: `held_input` for
    backward Euler, `linear_input` for the others."""
    return held_input if collocation == "backward_euler" else linear_input


def _start_node(solution: Any, consistency: float) -> tuple[int, str]:
    residuals = np.asarray(solution.residuals, dtype=float)
    consistent = np.flatnonzero(residuals <= consistency)
    if not len(consistent):
        return 0, (f"no node satisfies the constraints to {consistency:g} (smallest residual "
                   f"{residuals.min(initial=math.inf):.3g}): replayed from node 0, made "
                   "consistent")
    k = int(consistent[0])
    if k == 0:
        return 0, ""
    return k, (f"replayed from node {k} (t = {solution.t[k]:.4g} s), the first that satisfies "
               f"the constraints (the residual at node 0 is {residuals[0]:.3g})")


def replay(numeric: Any, values: Mapping[sm.Basic, float], solution: Any, *,
           rtol: float = 1e-10, atol: float = 1e-10, start: int | None = None,
           consistency: float = 1e-3, fall: tuple[str, float] | None = None,
           inputs: Mapping[str, Callable[[float, np.ndarray], float]] | None = None
           ) -> Replay:
    """Simulate the model with the solution's inputs and compare with its states.

    Parameters
    ----------
    numeric : NumericEquationsOfMotion
        The model's numeric equations (those the problem was made of).
    values : mapping
        Parameter values by symbol.
    solution : OptimalControlSolution
    rtol, atol : float
        CVODES' tolerances.
    start : int, optional
        The node to start from; by default node 0, or the first node whose
        constraint residual is at most ``consistency`` (see the module docstring).
    fall : (str, float), optional
        A roll coordinate's name and limit in rad: the simulation stops when
        ``|roll|`` reaches it (status ``"fell"``).
    inputs : mapping, optional
        Inputs by name taken from these functions of ``(t, x)`` instead of the
        solution (a fixed input's controller, to replay it in closed loop).

    Returns
    -------
    Replay
        Never raises for a simulation that fails or falls: ``status`` says so
        and the nodes reached are compared.

    Examples
    --------
    See ``tests/test_optimize_outputs.py``.
    """
    from brim_cli.simulation.simulator import Simulator

    start_time = time.perf_counter()
    state_names = [symbol_name(s) for s in numeric.state]
    input_names = [symbol_name(r) for r in numeric.inputs]
    if list(solution.state_names) != state_names or \
            list(solution.input_names) != input_names:
        raise ValueError("the solution's states and inputs are not those of the model")
    nodes = len(solution.t)
    notes: list[str] = []
    if start is None:
        start, note = _start_node(solution, consistency)
        if note:
            notes.append(note)
    elif not 0 <= start < nodes - 1:
        raise ValueError(f"start must be a node from 0 to {nodes - 2}, not {start}")
    times = np.asarray(solution.t, dtype=float)
    given = dict(inputs or {})
    unknown = sorted(set(given) - set(input_names))
    if unknown:
        raise ValueError(f"{', '.join(unknown)}: not inputs of the model")
    simulator = Simulator(numeric)
    simulator.constants = values
    hold = input_hold(solution.collocation)
    simulator.inputs = {r: given.get(name) or hold(times, solution.r[j])
                        for j, (r, name) in enumerate(zip(numeric.inputs, input_names))}
    simulator.initial_conditions = dict(zip(numeric.state, solution.x[:, start].tolist()))
    if fall is not None:
        roll, limit = fall
        index = state_names.index(roll)
        simulator.events = [("fell", lambda t, x: limit - abs(x[index]))]
    status, message, path = "complete", "", ""
    t_out, x_out, end = times[:0], np.zeros((len(state_names), 0)), times[start]
    try:
        simulator.initialize()
        with _without_native_code():
            result = simulator.solve(times[[start, -1]], t_eval=times[start:], solver="cvodes",
                                     rtol=rtol, atol=atol)
        status, message, path = result.status, result.message, result.path
        end = float(result.t[-1])
        reached = min(result.t.size, nodes - start)
        # an event adds its own time after the last node reached
        if reached and not math.isclose(result.t[reached - 1], times[start + reached - 1],
                                        rel_tol=0, abs_tol=1e-12):
            reached -= 1
        t_out, x_out = times[start:start + reached], result.x[:, :reached]
    except (ArithmeticError, ValueError, RuntimeError, np.linalg.LinAlgError) as exc:
        status = "failed"
        message = f"the replay could not be simulated: {type(exc).__name__}: {exc}"
    index = np.arange(start, start + len(t_out))
    difference = np.abs(x_out - solution.x[:, index])
    n_q = numeric.n_q
    coordinates = difference[:n_q]
    if coordinates.size:  # at least one node reached
        deviation = dict(zip(state_names, difference.max(axis=1).tolist()))
        per_node = coordinates.max(axis=0)
        worst = int(np.argmax(coordinates.max(axis=1)))
        last = int(np.argmax(coordinates[:, -1]))
        largest = (float(per_node.max()), state_names[worst],
                   float(per_node[-1]), state_names[last])
    else:
        deviation = {name: math.nan for name in state_names}
        per_node = np.full(len(index), math.nan)
        largest = (math.nan, None, math.nan, None)
    outcome = Replay(
        t=t_out, x=x_out, nodes=index, state_names=state_names, start_node=start,
        deviation=deviation, max_deviation=largest[0], max_deviation_state=largest[1],
        final_deviation=largest[2], final_deviation_state=largest[3],
        coordinate_deviation=per_node, status=status, message=message, end_time=float(end),
        wall_time=time.perf_counter() - start_time, path=path, notes=notes)
    if len(t_out) > 1:
        outcome.message = "; ".join(filter(None, [message, _describe(outcome)]))
    return outcome


def _describe(r: Replay) -> str:
    where = f"from node {r.start_node}" if r.start_node else "from the start"
    if r.max_deviation_state is None:
        return f"replayed {where} to t = {r.end_time:.4g} s"
    return (f"replayed {where} to t = {r.end_time:.4g} s: the coordinates depart from the "
            f"optimal trajectory by up to {r.max_deviation:.3g} ({r.max_deviation_state}), "
            f"{r.final_deviation:.3g} at the end ({r.final_deviation_state})")
