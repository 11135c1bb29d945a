"""Stability of upright, straight-ahead motion against forward speed.

For any model with a forward speed (a component with a ``forward_speed``
property: the Whipple bicycle, the rolling disc, and every model holding one)
`eigenvalue_sweep` linearizes about the steady motion at each speed, drops the
zero eigenvalues of ignorable states, names the modes where it can and finds
the weave and capsize speeds by root finding. `canonical_matrices` recovers
Meijaard's ``M q'' + v C1 q' + (g K0 + v^2 K2) q = f`` of a Whipple bicycle.

Examples
--------
See ``tests/test_stability.py``: the benchmark bicycle's model file reproduces
the eigenvalue table, critical speeds and canonical matrices of Meijaard et
al. (2007).
"""

from __future__ import annotations

import csv
import io
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sm

from brim_cli.dynamics.eoms import NumericEquationsOfMotion
from brim_cli.dynamics.linearize import (
    LinearizedModel, critical_speed, linearize, parameter_vector, steady_state)
from brim_cli.naming import symbol_name

__all__ = ["EigenvalueSweep", "NoForwardSpeedError", "UprightMotion", "canonical_matrices",
           "eigenvalue_sweep", "forward_speed_symbol", "upright_linearization"]

_OSCILLATORY = 1e-9  # |imaginary part| above which an eigenvalue is oscillatory
_ZERO_GROWTH = 1e-9  # |real part| below which a mode neither grows nor decays


class NoForwardSpeedError(ValueError):
    """The model has no forward speed to vary (e.g. a stationary bicycle)."""


def forward_speed_symbol(model: Any) -> sm.Basic:
    """The generalized speed that is the forward speed of upright motion.

    Raises
    ------
    NoForwardSpeedError
        When no component of the model moves forward.
    """
    for comp in model.walk():
        symbol = getattr(comp, "forward_speed", None)
        if symbol is not None:
            return symbol
    raise NoForwardSpeedError(
        f"{type(model).__name__} {model.name!r} has no forward speed: none of its "
        "components rolls on the ground (a Whipple bicycle or a rolling disc does)")


class UprightMotion:
    """The guess of upright, straight-ahead motion at a speed, as generated code.

    Made from a model's ``steady_state_guess`` in symbols (`of`), it needs no
    model tree afterwards and pickles as source text, so sweep workers can
    find steady motions from the numeric equations alone. ``forward``,
    ``roll`` and ``velocity`` are the indices in ``numeric.state`` of the
    forward speed, the roll angle and the contact point's ground velocity
    (x, y), each None when the model has none.
    """

    def __init__(self, source: str, n_states: int, description: str,
                 forward: int | None, roll: int | None,
                 velocity: tuple[int, int] | None = None) -> None:
        self.source, self.n_states, self.description = source, n_states, description
        self.forward, self.roll, self.velocity = forward, roll, velocity
        self._function: Any = None

    @classmethod
    def of(cls, model: Any, numeric: NumericEquationsOfMotion) -> UprightMotion:
        """From a defined model and its numeric equations."""
        from brim_cli.dynamics.codegen import NumericFunction

        speed = sm.Symbol("_speed")
        expressions = model.steady_state_guess(speed, None)
        vector = [sm.sympify(expressions.get(s, 0)) for s in numeric.state]
        function = NumericFunction("upright_guess", [("v", [speed]),
                                                     ("p", list(numeric.parameters))], vector)
        try:
            forward: int | None = numeric.state.index(forward_speed_symbol(model))
        except NoForwardSpeedError:
            forward = None
        roll_symbol = next((c.roll_coordinate for c in model.walk()
                            if hasattr(c, "roll_coordinate")), None)
        roll = numeric.state.index(roll_symbol) if roll_symbol in numeric.state else None
        pair = next((c.ground_velocity for c in model.walk()
                     if hasattr(c, "ground_velocity")), None)
        velocity = (numeric.state.index(pair[0]), numeric.state.index(pair[1])) \
            if pair is not None else None
        return cls(function.source, len(vector), f"{type(model).__name__} {model.name!r}",
                   forward, roll, velocity)

    def __getstate__(self) -> dict[str, Any]:
        return {**self.__dict__, "_function": None}

    def guess(self, numeric: NumericEquationsOfMotion, speed: float,
              values: Mapping[sm.Basic, float]) -> dict[sm.Basic, float]:
        """The guessed state at ``speed`` (m/s) for these parameter values."""
        from brim_cli.dynamics.runtime import CompiledFunction

        if self._function is None:
            self._function = CompiledFunction(self.source, "upright_guess", self.n_states)
        vector = self._function([speed], parameter_vector(numeric, values))
        return dict(zip(numeric.state, vector.tolist()))

    def require_forward_speed(self) -> None:
        """Raise `NoForwardSpeedError` for a model that cannot move forward."""
        if self.forward is None:
            raise NoForwardSpeedError(
                f"{self.description} has no forward speed: none of its components rolls "
                "on the ground (a Whipple bicycle or a rolling disc does)")


def _motion(model: Any, numeric: NumericEquationsOfMotion) -> UprightMotion:
    return model if isinstance(model, UprightMotion) else UprightMotion.of(model, numeric)


def upright_linearization(numeric: NumericEquationsOfMotion, model: Any,
                          values: Mapping[sm.Basic, float],
                          inputs: Mapping[sm.Basic, float] | None = None
                          ) -> Callable[[float], LinearizedModel]:
    """``speed -> LinearizedModel`` about upright, straight-ahead motion at that speed.

    ``model`` is the defined model or its `UprightMotion`; ``inputs`` are held
    at these values (0 when not given).
    """
    motion = _motion(model, numeric)
    motion.require_forward_speed()

    def at(speed: float) -> LinearizedModel:
        state = steady_state(numeric, motion.guess(numeric, speed, values), values)
        return linearize(numeric, state, values, inputs)

    return at


def _name_modes(eigenvalues: np.ndarray, n_states: int) -> list[str]:
    """Weave, capsize and castor of a four-state (roll, steer) model, where they show."""
    names = [""] * len(eigenvalues)
    if n_states != 4 or len(eigenvalues) != 4:
        return names
    oscillatory = [i for i, e in enumerate(eigenvalues) if abs(e.imag) > _OSCILLATORY]
    real = [i for i, e in enumerate(eigenvalues) if abs(e.imag) <= _OSCILLATORY]
    if len(oscillatory) == 2 and len(real) == 2:
        for i in oscillatory:
            names[i] = "weave"
        low, high = sorted(real, key=lambda i: eigenvalues[i].real)
        names[high], names[low] = "capsize", "castor"
    return names


def _growth(eigenvalues: np.ndarray, mode: str) -> float:
    oscillatory = np.abs(eigenvalues.imag) > _OSCILLATORY
    chosen = eigenvalues[oscillatory] if mode == "weave" else eigenvalues[~oscillatory]
    return float(np.max(chosen.real)) if chosen.size else float("nan")


@dataclass
class EigenvalueSweep:
    """Eigenvalues of the upright motion at each speed (ignorable zeros dropped)."""

    speeds: np.ndarray
    eigenvalues: list[np.ndarray]  # per speed, sorted by real then imaginary part
    modes: list[list[str]]  # per eigenvalue: "weave", "capsize", "castor" or ""
    states: list[sm.Basic]  # the states kept (independent, not ignorable), at the first speed
    critical: dict[str, float | None] = field(default_factory=dict)

    @property
    def weave_speed(self) -> float | None:
        """Speed where the weave becomes stable (its real part crosses 0 downwards)."""
        return self.critical.get("weave")

    @property
    def capsize_speed(self) -> float | None:
        """Speed where the capsize becomes unstable (a real eigenvalue crosses 0 upwards)."""
        return self.critical.get("capsize")

    def stable(self) -> np.ndarray:
        """Whether every eigenvalue has a negative real part, per speed."""
        return np.array([bool(np.all(e.real < 0)) for e in self.eigenvalues])

    def stable_ranges(self) -> list[tuple[float, float]]:
        """Speed ranges where the motion is stable: between swept speeds, ends moved to
        a critical speed where one lies between the last unstable and first stable one."""
        speeds, ok = self.speeds, self.stable()
        found = [c for c in self.critical.values() if c is not None]

        def edge(low: float, high: float, default: float) -> float:
            inside = [c for c in found if low <= c <= high]
            return float(inside[0]) if inside else float(default)

        ranges, start = [], None
        for i, stable in enumerate(ok):
            if stable and start is None:
                start = speeds[i] if i == 0 else edge(speeds[i - 1], speeds[i], speeds[i])
            if start is not None and (i == len(ok) - 1 or not ok[i + 1]):
                end = speeds[i] if i == len(ok) - 1 else edge(speeds[i], speeds[i + 1],
                                                              speeds[i])
                ranges.append((float(start), end))
                start = None
        return ranges

    def csv_text(self) -> str:
        """One row per speed: ``speed, stable, re_1, im_1, mode_1, ...``."""
        width = max((len(e) for e in self.eigenvalues), default=0)
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(["speed", "stable", *[f"{part}_{i + 1}" for i in range(width)
                                              for part in ("re", "im", "mode")]])
        for speed, values, names, ok in zip(self.speeds, self.eigenvalues, self.modes,
                                            self.stable()):
            row: list[Any] = [repr(float(speed)), int(ok)]
            for i in range(width):
                row += ([repr(float(values[i].real)), repr(float(values[i].imag)), names[i]]
                        if i < len(values) else ["", "", ""])
            writer.writerow(row)
        return buffer.getvalue()

    def tidy_csv_text(self) -> str:
        """One row per eigenvalue: ``speed, mode, real, imaginary, kind``.

        ``mode`` counts the eigenvalues at a speed from 1 (the columns ``re_<mode>``
        of `csv_text`), ``kind`` is the mode's name ("weave", "capsize",
        "castor") where it is named, else empty. The long form that pandas,
        xarray or R read without reshaping.
        """
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(["speed", "mode", "real", "imaginary", "kind"])
        for speed, values, names in zip(self.speeds, self.eigenvalues, self.modes):
            for i, (value, name) in enumerate(zip(values, names)):
                writer.writerow([repr(float(speed)), i + 1, repr(float(value.real)),
                                 repr(float(value.imag)), name])
        return buffer.getvalue()

    def to_json(self) -> dict[str, Any]:
        """Plain data: speeds, eigenvalues as [re, im] pairs, modes, critical speeds."""
        return {
            "speeds": [float(v) for v in self.speeds],
            "states": [symbol_name(s) for s in self.states],
            "eigenvalues": [[[float(e.real), float(e.imag)] for e in values]
                            for values in self.eigenvalues],
            "modes": self.modes,
            "weave_speed": self.weave_speed, "capsize_speed": self.capsize_speed,
            "stable_ranges": self.stable_ranges(),
        }

    def plot(self, ax: Any = None, title: str = "") -> Any:
        """Real parts by mode and imaginary parts against speed, stable ranges shaded."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(8, 5))
        colors = {"weave": "tab:blue", "capsize": "tab:red", "castor": "tab:green",
                  "": "0.3"}
        imaginary = [(v, e.imag) for v, values in zip(self.speeds, self.eigenvalues)
                     for e in values if e.imag > _OSCILLATORY]
        if imaginary:
            speeds_, parts = np.array(imaginary).T
            ax.plot(speeds_, parts, ".", ms=2, color="tab:orange",
                    label="imaginary parts (frequencies)")
        for name, color in colors.items():
            points = [(v, e.real) for v, values, names in zip(self.speeds, self.eigenvalues,
                                                              self.modes)
                      for e, n in zip(values, names) if n == name]
            if points:
                speeds_, parts = np.array(points).T
                ax.plot(speeds_, parts, ".", ms=3, color=color,
                        label=f"{name or 'unnamed'} (real part)")
        for low, high in self.stable_ranges():
            ax.axvspan(low, high, color="tab:green", alpha=0.12, lw=0)
        for mode, value in self.critical.items():
            if value is not None:
                ax.axvline(value, color="k", lw=0.8, ls="--")
                ax.annotate(f"{mode} {value:.3f} m/s", (value, 0), xytext=(4, 6),
                            textcoords="offset points", fontsize=8, rotation=90)
        # A stiff mode (a suspension at -500 1/s) would flatten every other curve: the
        # scale follows the bulk of the values, and says what falls outside.
        everything = np.array([part for values in self.eigenvalues for e in values
                               for part in (e.real, e.imag) if part == e.real or part > 0])
        if everything.size:
            middle = float(np.median(everything))
            spread = float(np.median(np.abs(everything - middle))) + 0.5
            low, high = middle - 12 * spread, middle + 12 * spread
            out = (everything < low) | (everything > high)
            outside, inside = everything[out], everything[~out]
            if outside.size and inside.size:
                margin = 0.06 * (inside.max() - inside.min()) + 0.1
                ax.set_ylim(inside.min() - margin, inside.max() + margin)
                ax.text(0.99, 0.01, f"{outside.size} value(s) off the scale, from "
                        f"{outside.min():.4g} to {outside.max():.4g}",
                        transform=ax.transAxes, ha="right", va="bottom", fontsize=7)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xlabel("forward speed [m/s]")
        ax.set_ylabel("eigenvalue [1/s]")
        ax.set_title(title or "Eigenvalues of upright, straight-ahead motion "
                     "(stable ranges shaded)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
        return ax


def eigenvalue_sweep(numeric: NumericEquationsOfMotion, model: Any,
                     values: Mapping[sm.Basic, float], speeds: Sequence[float], *,
                     critical: bool = True, inputs: Mapping[sm.Basic, float] | None = None
                     ) -> EigenvalueSweep:
    """Eigenvalues of upright motion at each speed, and the weave and capsize speeds.

    The critical speeds are found by root finding (to 1e-14 m/s) between the
    swept speeds where the weave's real part turns negative and where a real
    eigenvalue turns positive; None when that does not happen in the range.
    ``inputs`` are held at these values (0 when not given).
    """
    at = upright_linearization(numeric, model, values, inputs)
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or not speeds.size:
        raise ValueError("Give at least one speed.")
    table, states = [], None
    for speed in speeds:
        lin = at(float(speed))
        reduced, kept = lin.reduced()
        states = states if states is not None else kept
        eigenvalues = np.linalg.eigvals(reduced)
        table.append(eigenvalues[np.lexsort((eigenvalues.imag, eigenvalues.real))])
    modes = [_name_modes(e, len(states or [])) for e in table]
    found: dict[str, float | None] = {}
    if critical:
        for mode, sign in (("weave", -1), ("capsize", 1)):
            growth = [_growth(e, mode) for e in table]
            # Real parts at rounding level (a conservative model at rest has a purely
            # oscillatory pair) are no side of a crossing.
            clear = [i for i, g in enumerate(growth) if abs(g) > _ZERO_GROWTH]
            brackets = [(speeds[i], speeds[j]) for i, j in zip(clear, clear[1:])
                        if sign * growth[i] < 0 < sign * growth[j]]
            found[mode] = (critical_speed(lambda v: np.linalg.eigvals(at(v).reduced()[0]),
                                          float(brackets[0][0]), float(brackets[0][1]), mode)
                           if brackets else None)
    return EigenvalueSweep(speeds, table, modes, list(states or []), found)


def canonical_matrices(numeric: NumericEquationsOfMotion, bicycle: Any,
                       values: Mapping[sm.Basic, float], g: float
                       ) -> dict[str, np.ndarray]:
    """Meijaard's ``M``, ``C1``, ``K0``, ``K2`` of a Whipple bicycle (Moore's coordinates).

    ``M`` is the mass matrix of the independent speeds (the full mass matrix
    projected on the velocity constraints) restricted to the roll and steer
    rates; ``K0``, ``K2`` and ``C1`` follow from the linearized equations at
    0 and 1 m/s, which are exactly polynomial in the speed.

    Raises
    ------
    ValueError
        When the linearized model has other states than roll, steer and their
        rates (e.g. fork suspension or a rider), which the canonical form lacks.
    """
    roll, steer = bicycle.q[3], bicycle.q[6]
    roll_rate, steer_rate = bicycle.u[3], bicycle.u[6]
    at = upright_linearization(numeric, bicycle, values)
    lin0, lin1 = at(0.0), at(1.0)
    _, kept = lin1.reduced()
    if set(kept) != {roll, steer, roll_rate, steer_rate}:
        raise ValueError("the canonical form needs a model whose linearization has only "
                         f"roll, steer and their rates; this one has {', '.join(map(str, kept))}")
    angles = [lin1.states.index(s) for s in (roll, steer)]
    rates = [lin1.states.index(s) for s in (roll_rate, steer_rate)]
    # Mass matrix of the independent speeds, C^T M C with u = C u_ind.
    state = np.array([lin0.operating_point[s] for s in numeric.state])
    p = parameter_vector(numeric, values)
    mass, _, a, _ = numeric.mass_matrix_and_forcing(0.0, state, np.zeros(len(numeric.inputs)),
                                                    p)
    dep = [numeric.u.index(s) for s in numeric.u_dep]
    ind = [i for i in range(numeric.n_u) if i not in dep]
    c = np.zeros((numeric.n_u, len(ind)))
    c[ind, range(len(ind))] = 1.0
    if dep:
        c[dep, :] = -np.linalg.solve(a[:, dep], a[:, ind])
    reduced_mass = c.T @ mass @ c
    keep = [ind.index(numeric.u.index(s)) for s in (roll_rate, steer_rate)]
    m = reduced_mass[np.ix_(keep, keep)]
    k0 = -m @ lin0.A[np.ix_(rates, angles)] / g
    k2 = -m @ lin1.A[np.ix_(rates, angles)] - g * k0
    c1 = -m @ lin1.A[np.ix_(rates, rates)]
    return {"M": m, "C1": c1, "K0": k0, "K2": k2}
