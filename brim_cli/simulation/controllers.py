"""Named controllers and input signals, from a registry so model files can name them.

A controller is data (its parameters, validated by pydantic) until it is bound
to a simulation; `bind` turns it into a function of ``(t, x)``. Signals are read
by name: any coordinate or speed (``bicycle_u4``), any other input (evaluated
first; a loop is an error), and in expressions also the parameters.

===================  ===========================================================
``constant``         ``value``
``expression``       ``expression`` of ``t``, states, inputs and parameters
``sine``             ``amplitude * sin(2 pi frequency t + phase) + offset``
``chirp``            sine whose frequency goes linearly from ``f0`` to ``f1``
``step``             ``initial`` before ``time``, ``value`` after
``proportional``     ``gain * (signal - reference)``, clipped to ``saturation``
``pid``              proportional, integral and derivative of ``signal``
``lqr``              state feedback from the linearization at ``speed``
``time_series``      a column of a CSV file, interpolated linearly in time
===================  ===========================================================

Every bound controller also carries its *symbolic form*: ``function.symbolic``
takes a `SymbolicSignals` and returns the input as a CasADi expression of time
and the state, so a simulation can run inside CasADi's integrators with no
Python in the loop (`brim_cli.simulation.integrators`). A Python function
without one (a lambda given to `Simulator.inputs`) still works there, called
back from the integrator, and on the scipy solvers.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np
import sympy as sm
from pydantic import BaseModel, ConfigDict, Field, create_model

from brim_cli.model_files.expressions import ExpressionError, parse_expression
from brim_cli.naming import symbol_name

__all__ = ["CONTROLLERS", "Controller", "ControllerError", "NotSymbolic", "SignalContext",
           "SymbolicSignals", "bind_inputs", "controller_from_dict", "typed_parameters"]


class ControllerError(ValueError):
    """A controller cannot be set up (unknown signal, bad file, loop of inputs).

    ``input_name`` is the input whose controller failed, when known; ``key`` the
    setting of that controller the problem is in (e.g. ``"q"``), when known.
    """

    input_name: str | None = None

    def __init__(self, message: str, key: str | None = None) -> None:
        super().__init__(message)
        self.key = key


class SignalContext:
    """What controllers can read: states and inputs by name, the model's numbers.

    Parameters
    ----------
    numeric : NumericEquationsOfMotion
        The numeric equations (states, inputs, parameters).
    constants : mapping
        Parameter values.
    base_dir : Path
        Folder for relative file names (time series).
    steady_state : callable, optional
        ``speed -> consistent state`` for controllers that linearize (LQR).
    """

    def __init__(self, numeric: Any, constants: Mapping[sm.Basic, float],
                 base_dir: Path | None = None,
                 steady_state: Callable[[float], np.ndarray] | None = None) -> None:
        self.numeric = numeric
        self.constants = dict(constants)
        self.base_dir = base_dir or Path.cwd()
        self.steady_state = steady_state
        self.state_index = {symbol_name(s): i for i, s in enumerate(numeric.state)}
        self.input_names = [symbol_name(r) for r in numeric.inputs]
        self.functions: dict[str, Callable[[float, np.ndarray], float]] = {}
        self._evaluating: list[str] = []
        self.binding: str | None = None  # the input whose controller is being bound

    def names(self) -> list[str]:
        """Every readable signal name."""
        return sorted([*self.state_index, *self.input_names])

    def reader(self, name: str) -> Callable[[float, np.ndarray], float]:
        """A function ``(t, x)`` giving the signal ``name``."""
        if name in self.state_index:
            index = self.state_index[name]
            return lambda t, x: float(x[index])
        if name in self.input_names:
            if name == self.binding:
                raise ControllerError(
                    f"the controller of {name!r} reads {name!r} itself: an input cannot be "
                    "computed from its own value (read a coordinate, a speed or another "
                    "input instead)")

            def read(t: float, x: np.ndarray) -> float:
                if name in self._evaluating:
                    raise ControllerError(f"the inputs depend on each other in a loop: "
                                          f"{' -> '.join([*self._evaluating, name])}")
                self._evaluating.append(name)
                try:
                    return self.functions[name](t, x)
                finally:
                    self._evaluating.pop()
            return read
        import difflib

        close = difflib.get_close_matches(name, self.names(), n=2)
        hint = f"; did you mean {' or '.join(map(repr, close))}?" if close else ""
        raise ControllerError(f"unknown signal {name!r}{hint} (signals are coordinates, "
                              "speeds and inputs by name)")


class NotSymbolic(ValueError):
    """An input has no symbolic form (a plain Python function)."""


class SymbolicSignals:
    """The signals of a simulation as CasADi expressions of ``t`` and the state ``x``.

    Controllers with internal states (PID) add them with `new_state`; the
    integrator integrates ``states`` with ``rates`` beside the model.

    Parameters
    ----------
    state_names : list of str
        Names of the states, in the order of ``x``.
    functions : mapping
        The bound inputs by name (functions of ``(t, x)``, each with a
        ``symbolic`` attribute when it has a symbolic form).
    t, x : casadi.MX
        The symbols of time and state.
    """

    def __init__(self, state_names: list[str], functions: Mapping[str, Callable],
                 t: Any, x: Any) -> None:
        self.state_index = {name: i for i, name in enumerate(state_names)}
        self.functions = dict(functions)
        self.t, self.x = t, x
        self.states: list[Any] = []
        self.rates: list[Any] = []
        self._values: dict[str, Any] = {}

    def read(self, name: str) -> Any:
        """The signal ``name`` (a state or an input) as an expression."""
        if name in self.state_index:
            return self.x[self.state_index[name]]
        return self.input(name)

    def input(self, name: str) -> Any:
        """The input ``name`` as an expression (NotSymbolic if it has no symbolic form)."""
        if name not in self._values:
            make = getattr(self.functions.get(name), "symbolic", None)
            if make is None:
                raise NotSymbolic(f"the input {name} is a Python function without a symbolic "
                                  "form")
            self._values[name] = make(self)
        return self._values[name]

    def new_state(self, name: str) -> Any:
        """A new controller state (its rate is appended to ``rates`` by the caller)."""
        import casadi

        state = casadi.MX.sym(name)
        self.states.append(state)
        return state


def _with_symbolic(function: Callable, symbolic: Callable[[SymbolicSignals], Any]) -> Callable:
    function.symbolic = symbolic  # type: ignore[attr-defined]
    return function


def _symbolic_clip(value: Any, limit: float | None) -> Any:
    import casadi

    return value if limit is None else casadi.fmin(casadi.fmax(value, -limit), limit)


class _Params(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)  # numbers are finite


CONTROLLERS: dict[str, type[Controller]] = {}


class Controller:
    """Base of controllers: parameters in ``Parameters``, behaviour in `bind`.

    A controller names its type in its class statement, ``class Sine(Controller,
    kind="sine")``, and declares its settings in a nested ``class Parameters:``
    as a pydantic model's fields are written (annotations, with defaults or
    ``Field``). The type registers it in `CONTROLLERS` under that name, and
    `typed_parameters` makes its ``Parameters`` the pydantic model of those
    settings after the field model files choose it with, ``type: Literal["sine"]``.
    """

    kind: ClassVar[str] = ""
    Parameters: ClassVar[type[BaseModel]]

    def __init_subclass__(cls, kind: str = "", **options: Any) -> None:
        super().__init_subclass__(**options)
        if kind:
            cls.kind = kind
            cls.Parameters = typed_parameters(cls.__dict__["Parameters"], kind)
            CONTROLLERS[kind] = cls

    def __init__(self, **parameters: Any) -> None:
        self.parameters = self.Parameters(**parameters)

    def bind(self, context: SignalContext) -> Callable[[float, np.ndarray], float]:
        """The input as a function of ``(t, x)``."""
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.parameters!r})"


def typed_parameters(declared: type, kind: str) -> type[BaseModel]:
    """The pydantic model of a controller's declared settings, after the field
    ``type: Literal[kind] = kind`` that selects the controller in a model file (the
    schema's discriminator); finite numbers only, no other keys.

    ``declared`` is a plain class of annotations and defaults, so that each
    controller's model is built once, at import, as before.

    Examples
    --------
    >>> class Parameters:
    ...     gain: float
    ...     reference: float = 0.0
    >>> model = typed_parameters(Parameters, "proportional")
    >>> list(model.model_fields)
    ['type', 'gain', 'reference']
    >>> model(type="proportional", gain=2.0)
    Parameters(type='proportional', gain=2.0, reference=0.0)
    """
    namespace = vars(declared)
    fields: dict[str, Any] = {name: (annotation, namespace.get(name, ...))
                              for name, annotation in namespace.get("__annotations__", {}).items()}
    return create_model(declared.__name__, __base__=_Params, __module__=declared.__module__,
                        __qualname__=declared.__qualname__, __doc__=declared.__doc__,
                        type=(Literal[kind], kind), **fields)


def _clip(value: float, limit: float | None) -> float:
    return value if limit is None else max(-limit, min(limit, value))


class Constant(Controller, kind="constant"):
    """A constant input."""

    class Parameters:
        value: float

    def bind(self, context: SignalContext) -> Callable[[float, np.ndarray], float]:
        value = self.parameters.value
        return _with_symbolic(lambda t, x: value, lambda s: value)


class Expression(Controller, kind="expression"):
    """An expression of ``t``, the states, other inputs and the parameters."""

    class Parameters:
        expression: str | float

    def bind(self, context: SignalContext) -> Callable[[float, np.ndarray], float]:
        from brim_cli.dynamics.codegen import NumericFunction

        constants = {symbol_name(k): v for k, v in context.constants.items()}
        used: dict[str, sm.Symbol] = {}

        def resolve(name: str) -> sm.Basic:
            if name == "t":
                return used.setdefault("t", sm.Symbol("t"))
            if name in constants:
                return sm.Float(constants[name])
            context.reader(name)  # raises for unknown names
            return used.setdefault(name, sm.Symbol(f"signal_{name}"))

        try:
            expr = parse_expression(self.parameters.expression, resolve)
        except ExpressionError as exc:
            raise ControllerError(str(exc)) from None
        names = [n for n in used if n != "t"]
        function = NumericFunction("signal", [("t", [used.get("t", sm.Symbol("t"))]),
                                              ("s", [used[n] for n in names])], [expr])
        readers = [context.reader(n) for n in names]

        def symbolic(s: SymbolicSignals) -> Any:
            from brim_cli.dynamics.compiled import run_program

            return run_program(function.source, "signal", [s.t], [s.read(n) for n in names])[0]

        return _with_symbolic(lambda t, x: float(function([t], [r(t, x) for r in readers])[0]),
                              symbolic)


class Sine(Controller, kind="sine"):
    """``amplitude * sin(2 pi frequency t + phase) + offset``."""

    class Parameters:
        amplitude: float
        frequency: float = Field(description="Hz")
        phase: float = 0.0
        offset: float = 0.0

    def bind(self, context: SignalContext) -> Callable[[float, np.ndarray], float]:
        import casadi

        p = self.parameters
        return _with_symbolic(
            lambda t, x: p.amplitude * math.sin(2 * math.pi * p.frequency * t + p.phase)
            + p.offset,
            lambda s: p.amplitude * casadi.sin(2 * math.pi * p.frequency * s.t + p.phase)
            + p.offset)


class Chirp(Controller, kind="chirp"):
    """A sine sweeping linearly from ``f0`` to ``f1`` Hz over ``duration`` seconds."""

    class Parameters:
        amplitude: float
        f0: float
        f1: float
        duration: float = Field(gt=0)
        offset: float = 0.0

    def bind(self, context: SignalContext) -> Callable[[float, np.ndarray], float]:
        p = self.parameters
        rate = (p.f1 - p.f0) / p.duration

        def symbolic(s: SymbolicSignals) -> Any:
            import casadi

            return p.amplitude * casadi.sin(2 * math.pi * (p.f0 * s.t + rate * s.t * s.t / 2)) \
                + p.offset

        return _with_symbolic(lambda t, x: p.amplitude * math.sin(
            2 * math.pi * (p.f0 * t + rate * t * t / 2)) + p.offset, symbolic)


class Step(Controller, kind="step"):
    """``initial`` before ``time``, ``value`` from then on."""

    class Parameters:
        time: float
        value: float
        initial: float = 0.0

    def bind(self, context: SignalContext) -> Callable[[float, np.ndarray], float]:
        import casadi

        p = self.parameters
        return _with_symbolic(lambda t, x: p.value if t >= p.time else p.initial,
                              lambda s: casadi.if_else(s.t >= p.time, p.value, p.initial))


class Proportional(Controller, kind="proportional"):
    """Saturated proportional feedback: ``clip(gain * (signal - reference))``.

    The tutorial's steer torque ``-10 * clip(roll_rate / 0.2, -1, 1)`` is
    ``gain: -50, saturation: 10`` on the roll rate.
    """

    class Parameters:
        signal: str
        gain: float
        reference: float = 0.0
        saturation: float | None = Field(default=None, gt=0)

    def bind(self, context: SignalContext) -> Callable[[float, np.ndarray], float]:
        p = self.parameters
        read = context.reader(p.signal)
        return _with_symbolic(
            lambda t, x: _clip(p.gain * (read(t, x) - p.reference), p.saturation),
            lambda s: _symbolic_clip(p.gain * (s.read(p.signal) - p.reference), p.saturation))


class StatefulInput:
    """An input with internal states integrated with the model (e.g. a PID integral)."""

    def __init__(self, n_states: int, output: Callable, derivative: Callable) -> None:
        self.n_states = n_states
        self._output = output
        self._derivative = derivative
        self.z = np.zeros(n_states)

    def __call__(self, t: float, x: np.ndarray) -> float:
        return self._output(t, x, self.z)

    def derivative(self, t: float, x: np.ndarray) -> np.ndarray:
        """Rate of the internal states."""
        return self._derivative(t, x, self.z)


class PID(Controller, kind="pid"):
    """``kp e + ki integral(e) + kd de/dt`` of ``e = reference - signal``, saturated.

    The derivative uses ``rate`` (a signal, e.g. the speed of the coordinate);
    without it the derivative term must be 0.
    """

    class Parameters:
        signal: str
        kp: float = 0.0
        ki: float = 0.0
        kd: float = 0.0
        reference: float = 0.0
        rate: str | None = Field(default=None, description="Signal that is the rate of "
                                 "'signal' (for the derivative term).")
        saturation: float | None = Field(default=None, gt=0)

    def bind(self, context: SignalContext) -> Callable[[float, np.ndarray], float]:
        p = self.parameters
        read = context.reader(p.signal)
        if p.kd and p.rate is None:
            raise ControllerError("a PID with kd needs 'rate': the signal that is the rate "
                                  f"of {p.signal!r} (e.g. the matching speed)")
        read_rate = context.reader(p.rate) if p.rate else (lambda t, x: 0.0)

        def output(t: float, x: np.ndarray, z: np.ndarray) -> float:
            error = p.reference - read(t, x)
            return _clip(p.kp * error + p.ki * z[0] - p.kd * read_rate(t, x), p.saturation)

        def symbolic(s: SymbolicSignals) -> Any:
            integral = s.new_state(f"{getattr(self, 'input_name', 'pid')}_integral")
            error = p.reference - s.read(p.signal)
            s.rates.append(error)
            rate = s.read(p.rate) if p.rate else 0.0
            return _symbolic_clip(p.kp * error + p.ki * integral - p.kd * rate, p.saturation)

        return _with_symbolic(StatefulInput(1, output, lambda t, x, z: np.array(
            [p.reference - read(t, x)])), symbolic)


class LQR(Controller, kind="lqr"):
    """Linear-quadratic state feedback about upright motion at ``speed``.

    The gains come from the linearization of the model (independent states
    without the ignorable ones) with ``Q = q * I`` and ``R = r`` for this one
    input; the feedback acts on the deviation from the steady motion.
    """

    class Parameters:
        speed: float = Field(description="Forward speed of the linearization, m/s.")
        q: float | list[float] = Field(default=1.0, description="State weights: one number "
                                       "or one per reduced state.")
        r: float = Field(default=1.0, gt=0, description="Input weight.")
        saturation: float | None = Field(default=None, gt=0)

    def bind(self, context: SignalContext) -> Callable[[float, np.ndarray], float]:
        from scipy.linalg import solve_continuous_are

        from brim_cli.dynamics import linearize

        if context.steady_state is None:
            raise ControllerError("an LQR controller needs the model's steady motion")
        p = self.parameters
        numeric = context.numeric
        state = context.steady_state(p.speed)
        lin = linearize(numeric, state, context.constants)
        a, kept = lin.reduced()
        keep = [lin.states.index(s) for s in kept]
        own = getattr(self, "input_name", None)
        if own is None or own not in context.input_names:
            raise ControllerError("an LQR controller must drive an input of the model")
        column = context.input_names.index(own)
        b = lin.B[keep, column:column + 1]
        weights = np.atleast_1d(np.asarray(p.q, dtype=float))
        if weights.size not in (1, len(keep)):
            raise ControllerError(f"q needs 1 or {len(keep)} weights (states: "
                                  f"{', '.join(map(str, kept))})", key="q")
        q = np.diag(np.broadcast_to(weights, (len(keep),)))
        try:
            riccati = solve_continuous_are(a, b, q, np.array([[p.r]]))
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise ControllerError(f"no LQR gains at {p.speed} m/s: {exc}", key="speed") \
                from None
        gains = (b.T @ riccati / p.r).ravel()
        index = [numeric.state.index(s) for s in kept]
        reference = state[index]
        self.gains = dict(zip(map(str, kept), gains.tolist()))

        def symbolic(s: SymbolicSignals) -> Any:
            import casadi

            deviation = casadi.vertcat(*[s.x[i] for i in index]) - casadi.DM(reference)
            return _symbolic_clip(-casadi.dot(casadi.DM(gains), deviation), p.saturation)

        return _with_symbolic(lambda t, x: _clip(float(-gains @ (np.asarray(x)[index]
                                                                  - reference)), p.saturation),
                              symbolic)


class TimeSeries(Controller, kind="time_series"):
    """A column of a CSV file (with a header), interpolated linearly in time."""

    class Parameters:
        file: str
        column: str
        time_column: str = "t"

    def bind(self, context: SignalContext) -> Callable[[float, np.ndarray], float]:
        try:
            times, values = self._read(context.base_dir / self.parameters.file)
        except ControllerError as exc:
            exc.key = exc.key or "file"
            raise
        def symbolic(s: SymbolicSignals) -> Any:
            import casadi

            if len(times) < 2:
                return float(values[0])
            # np.interp holds the end values outside the times; so does the clamped lookup
            lookup = casadi.interpolant(f"{self.parameters.column}_series", "linear",
                                        [times.tolist()], values.tolist())
            return lookup(casadi.fmin(casadi.fmax(s.t, times[0]), times[-1]))

        return _with_symbolic(lambda t, x: float(np.interp(t, times, values)), symbolic)

    def _read(self, path: Path) -> tuple[np.ndarray, np.ndarray]:
        """Times and values of the CSV file, every number checked where it is."""
        import os
        import stat

        p = self.parameters

        try:
            mode = os.stat(path).st_mode
        except OSError as exc:
            raise ControllerError(f"cannot read {path}: {exc.strerror or exc}") from None
        if not stat.S_ISREG(mode):
            raise ControllerError(f"{path} is not a regular file (a folder, a pipe or a "
                                  "device); give a CSV file")
        if os.path.getsize(path) > 500_000_000:
            raise ControllerError(f"{path} is larger than 500 MB")
        try:
            with open(path, newline="", encoding="utf-8-sig") as stream:
                reader = csv.reader(stream)
                header = next(reader, None)
                rows = list(reader)
        except (OSError, UnicodeDecodeError, csv.Error) as exc:
            raise ControllerError(f"cannot read {path}: {getattr(exc, 'strerror', None) or exc}"
                                  ) from None
        header = [h.strip() for h in header or []]
        if not rows or p.time_column not in header or p.column not in header:
            columns = ", ".join(header) if header else "none"
            raise ControllerError(f"{path} needs the columns {p.time_column!r} and "
                                  f"{p.column!r} and at least one row (it has: {columns})")
        columns = {name: header.index(name) for name in (p.time_column, p.column)}
        read: dict[str, list[float]] = {name: [] for name in columns}
        for line, row in enumerate(rows, 2):
            for name, index in columns.items():
                where = f"{path}:{line}:{index + 1} (column {name!r})"
                if index >= len(row):
                    raise ControllerError(f"{where}: the row has no value there")
                try:
                    value = float(row[index])
                except ValueError:
                    raise ControllerError(f"{where}: {row[index]!r} is not a number") from None
                if not math.isfinite(value):
                    raise ControllerError(f"{where}: {row[index].strip()!r} is not a finite "
                                          "number")
                read[name].append(value)
        times = np.array(read[p.time_column])
        values = np.array(read[p.column])
        backwards = np.flatnonzero(np.diff(times) <= 0)
        if len(backwards):
            line = int(backwards[0]) + 3
            raise ControllerError(f"{path}:{line}:{columns[p.time_column] + 1}: the times must "
                                  f"increase ({times[backwards[0] + 1]:g} after "
                                  f"{times[backwards[0]]:g})")
        return times, values


def controller_from_dict(data: Mapping[str, Any]) -> Controller:
    """A controller from its model-file mapping (``type`` and parameters)."""
    kind = data.get("type")
    if kind not in CONTROLLERS:
        raise ControllerError(f"unknown controller type {kind!r} (types: "
                              f"{', '.join(sorted(CONTROLLERS))})")
    return CONTROLLERS[kind](**dict(data))


def bind_inputs(controllers: Mapping[str, Controller], context: SignalContext
                ) -> dict[str, Callable[[float, np.ndarray], float]]:
    """Bind controllers by input name; they may read each other."""
    unknown = [name for name in controllers if name not in context.input_names]
    if unknown:
        raise ControllerError(f"not an input of the model: {', '.join(unknown)} (inputs: "
                              f"{', '.join(context.input_names) or 'none'})")
    for name, controller in controllers.items():
        controller.input_name = name  # type: ignore[attr-defined]
        context.binding = name
        try:
            context.functions[name] = controller.bind(context)
        except ControllerError as exc:
            exc.input_name = name
            raise
        finally:
            context.binding = None
    return dict(context.functions)
