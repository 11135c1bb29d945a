"""Units of a model's signals: declared by the model, else from the equations.

A unit the model declares for a symbol (``numeric.units``: a component's input
such as a steer torque, an input of a model file's ``force`` or ``torque`` load,
a contact force; see `brim_cli.core.units`) wins. The others come from what each
signal does in the numeric equations, with no table of names:

* A **speed** is an angular rate (rad/s) when some body's angular velocity
  depends on it (its partial angular velocity is not zero), else a rate of
  translation (m/s) when some body's velocity does.
* A **coordinate** whose rate is one speed (``q' = u``, up to sign) has that
  speed's unit times seconds: rad or m.
* An **input** that adds a constant amount to torques only is a torque (N m),
  to forces only a force (N): checked at two random states, so a gain or a
  stiffness given as an input (whose effect depends on the state) is not
  mistaken for one.
* A computed **reaction** (a contact normal force) is a force (N); energies are J.

Anything else is ``None``: the label then says that its unit is not known
instead of guessing. A pure number is ``"1"``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from brim_cli.naming import symbol_name

__all__ = ["UNKNOWN", "axis_label", "signal_units"]

UNKNOWN = "unit not known"


def _random_state(numeric: Any, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.concatenate([rng.uniform(-0.5, 0.5, numeric.n_q),
                           rng.uniform(-1.0, 1.0, len(numeric.u))])


def signal_units(numeric: Any, p: Any) -> dict[str, str | None]:
    """Units by signal name (coordinates, speeds, inputs, reactions, energies).

    ``p`` is the parameter vector (``brim_cli.dynamics.parameter_vector``).
    Evaluating the equations at random states that do not satisfy the
    constraints is enough: only which terms are zero is used. A unit the model
    declares (``numeric.units``) wins over the one the equations suggest.
    """
    engine = numeric.engine
    units: dict[str, str | None] = {"t": "s", "kinetic_energy": "J", "potential_energy": "J"}
    nq, nu = numeric.n_q, len(numeric.u)
    no_inputs = np.zeros(len(numeric.inputs))
    try:
        x = _random_state(numeric, 1955)
        parts = engine.evaluate(0.0, x, no_inputs, p)
        jw = np.abs(parts["jw"][:, :, :nu]).max(axis=(0, 1)) if parts["jw"].size else \
            np.zeros(nu)
        jv = np.abs(parts["jv"][:, :, :nu]).max(axis=(0, 1)) if parts["jv"].size else \
            np.zeros(nu)
        speed_units = []
        for j, speed in enumerate(numeric.u):
            unit = "rad/s" if jw[j] > 1e-12 else ("m/s" if jv[j] > 1e-12 else None)
            speed_units.append(unit)
            units[symbol_name(speed)] = unit
        # Coordinates: q' = M(q) u, linear in u; a row with one entry of +-1 is q' = +-u.
        rates = np.empty((nq, nu))
        for j in range(nu):
            state = x.copy()
            state[nq:] = 0.0
            state[nq + j] = 1.0
            rates[:, j] = engine.evaluate(0.0, state, no_inputs, p)["qdot"]
        for i, coordinate in enumerate(numeric.q):
            nonzero = np.flatnonzero(np.abs(rates[i]) > 1e-12)
            unit = None
            if len(nonzero) == 1 and abs(abs(rates[i, nonzero[0]]) - 1.0) < 1e-12:
                unit = {"rad/s": "rad", "m/s": "m"}.get(speed_units[nonzero[0]])
            units[symbol_name(coordinate)] = unit
        units.update(_input_units(numeric, p, no_inputs))
    except Exception:  # noqa: BLE001 - units are a label; without them the plots still draw
        for symbol in [*numeric.q, *numeric.u, *numeric.inputs]:
            units.setdefault(symbol_name(symbol), None)
    for reaction in numeric.reactions:
        units[symbol_name(reaction)] = "N"
    declared = getattr(numeric, "units", None) or {}
    for symbol in [*numeric.q, *numeric.u, *numeric.inputs, *numeric.reactions]:
        name = symbol_name(symbol)
        if declared.get(name):
            units[name] = declared[name]
    return units


def _input_units(numeric: Any, p: Any, no_inputs: np.ndarray) -> dict[str, str | None]:
    engine = numeric.engine
    torque_rows = set(map(int, engine.torque_rows))
    force_rows = set(map(int, engine.force_rows))
    units: dict[str, str | None] = {}
    states = [_random_state(numeric, seed) for seed in (7, 11)]
    for k, symbol in enumerate(numeric.inputs):
        changes = []
        for x in states:
            one = no_inputs.copy()
            one[k] = 1.0
            loads = [engine.evaluate(0.0, x, r, p)["load_f"] for r in (no_inputs, one)]
            changes.append(loads[1] - loads[0])
        rows = set(map(int, np.flatnonzero(np.abs(changes[0]).max(axis=1) > 1e-12)))
        unit = None
        # Loads are in body-fixed components, so a torque about a body axis changes by
        # the same amount at every state; a gain times a state does not.
        if rows and np.allclose(changes[0], changes[1], rtol=1e-9, atol=1e-12):
            unit = "N m" if rows <= torque_rows else ("N" if rows <= force_rows else None)
        units[symbol_name(symbol)] = unit
    return units


def axis_label(name: str, unit: str | None) -> str:
    """``name [unit]``, or ``name [unit not known]``."""
    return f"{name} [{unit or UNKNOWN}]"
