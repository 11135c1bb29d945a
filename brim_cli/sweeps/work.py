"""What a sweep worker holds and does: the payload, shipped once, and one point.

The payload is numbers and generated code only (the numeric equations as their
record, the upright-motion guess as source, parameter values by name, the
simulation section), so it pickles small and a worker needs neither the model
file nor sympy work. It compiles the equations on first use and keeps them:
a local worker process gets it once at start-up, a Dask worker once through a
broadcast, and every task on that worker reuses it.
"""

from __future__ import annotations

import hashlib
import json
import threading
import time
import traceback
from pathlib import Path
from typing import Any

import numpy as np

from brim_cli.dynamics.stability import UprightMotion, eigenvalue_sweep
from brim_cli.naming import symbol_name

__all__ = ["SweepPayload", "payload_for", "run_point"]

COMPILATIONS = 0  # payloads compiled in this process (a worker should compile one)
_COMPILED: dict[str, Any] = {}
"""The numeric equations compiled in this process, by the payload's key: a payload that
reaches a worker twice (Dask moves or replicates data under load) is not compiled again."""


class SweepPayload:
    """Everything a worker needs for the points of one sweep."""

    def __init__(self, numeric_record: dict[str, Any], motion: UprightMotion,
                 values: dict[str, float], compute: str, speeds: list[float],
                 simulation: dict[str, Any] | None, base_dir: str, file_name: str,
                 save_trajectories: bool) -> None:
        self.numeric_record, self.motion, self.values = numeric_record, motion, values
        self.compute, self.speeds, self.simulation = compute, speeds, simulation
        self.base_dir, self.file_name = base_dir, file_name
        self.save_trajectories = save_trajectories
        self.key = hashlib.sha256(json.dumps(numeric_record, sort_keys=True,
                                             default=str).encode()).hexdigest()
        self._numeric: Any = None
        # the integrator set-ups of this process's points (see CompiledIntegration), one
        # dict per thread: a Dask worker runs tasks in threads, and an integrator's
        # statistics are those of its last call
        self._integrations: dict[int, dict] = {}
        self._names: tuple | None = None  # (numeric, [(parameter, its name)])

    def __getstate__(self) -> dict[str, Any]:
        return {**self.__dict__, "_numeric": None, "_integrations": {}, "_names": None}

    @property
    def integrations(self) -> dict:
        """This thread's integrator set-ups: a point that changes only parameter values
        or the start reuses those of the points before it."""
        return self._integrations.setdefault(threading.get_ident(), {})

    @property
    def numeric(self) -> Any:
        """The numeric equations, compiled once per process."""
        global COMPILATIONS
        if self._numeric is None:
            self._numeric = _COMPILED.get(self.key)
        if self._numeric is None:
            from brim_cli.dynamics import NumericEquationsOfMotion

            self._numeric = NumericEquationsOfMotion.from_dict(self.numeric_record)
            _COMPILED.clear()  # one model per process is the usual case: keep memory flat
            _COMPILED[self.key] = self._numeric
            COMPILATIONS += 1
        return self._numeric

    def values_for(self, overrides: dict[str, float]) -> dict[Any, float]:
        """Parameter values by symbol, with a point's overrides."""
        by_name = {**self.values, **overrides}
        numeric = self.numeric
        if self._names is None or self._names[0] is not numeric:  # sympy prints each name
            self._names = (numeric, [(s, symbol_name(s)) for s in numeric.parameters])
        return {s: by_name[name] for s, name in self._names[1] if name in by_name}


def run_point(payload: SweepPayload, point: dict[str, Any]) -> dict[str, Any]:
    """Compute one point; never raises: a failure is returned with its error."""
    start = time.perf_counter()
    outcome: dict[str, Any] = {"id": point["id"], "index": point["index"]}
    try:
        if payload.compute == "eigenvalues":
            outcome.update(_eigenvalues(payload, point))
        else:
            outcome.update(_simulation(payload, point))
    except Exception as exc:  # noqa: BLE001 - the sweep records it and goes on
        outcome.update(status="failed", error=f"{type(exc).__name__}: {exc}",
                       traceback=traceback.format_exc(limit=6))
    outcome["wall_time_s"] = time.perf_counter() - start
    return outcome


def _eigenvalues(payload: SweepPayload, point: dict[str, Any]) -> dict[str, Any]:
    values = payload.values_for(point["parameters"])
    sweep = eigenvalue_sweep(payload.numeric, payload.motion, values, payload.speeds)
    ranges = sweep.stable_ranges()
    metrics = {
        "weave_speed": sweep.weave_speed, "capsize_speed": sweep.capsize_speed,
        "stable_from": ranges[0][0] if ranges else None,
        "stable_to": ranges[0][1] if ranges else None,
    }
    details = {"stable_ranges": ranges, "speeds": payload.speeds,
               "max_real": [float(np.max(e.real)) if len(e) else None
                            for e in sweep.eigenvalues],
               "eigenvalues": [[[float(v.real), float(v.imag)] for v in row]
                               for row in sweep.eigenvalues]}
    return {"status": "done", "metrics": metrics, "details": details}


def _simulation(payload: SweepPayload, point: dict[str, Any]) -> dict[str, Any]:
    from brim_cli.model_files.sources import Diagnostic, FileError, Location, format_path
    from brim_cli.simulation.run import PreparedRun, simulator_for
    from brim_cli.simulation.tables import csv_text, trajectory_table

    numeric = payload.numeric
    values = payload.values_for(point["parameters"])
    settings = point["simulation"]

    def locate(path: tuple, message: str) -> Diagnostic:
        return Diagnostic(Location(payload.file_name), format_path(path), message)

    try:
        simulator = simulator_for(numeric, payload.motion, values, settings,
                                  Path(payload.base_dir), locate, payload.integrations)
    except FileError as exc:
        raise ValueError("; ".join(f"{d.key}: {d.message}" for d in exc.diagnostics)) \
            from None
    run = PreparedRun(None, settings, simulator, {}, None)
    result = run.solve()
    motion = payload.motion
    metrics: dict[str, Any] = {
        "outcome": result.status, "fell": result.status == "fell",
        "t_end": float(result.t[-1]),
        "max_roll": float(np.max(np.abs(result.x[motion.roll])))
        if motion.roll is not None else None,
        "final_speed": float(np.hypot(*result.x[list(motion.velocity), -1]))
        if motion.velocity is not None else None,
        "max_constraint_residual": result.max_residual,
        "rhs_evaluations": result.evaluations,
    }
    outcome: dict[str, Any] = {"status": "failed" if result.status == "failed" else "done",
                               "metrics": metrics}
    if result.status == "failed":
        outcome["error"] = result.message
    if payload.save_trajectories:
        columns, table = trajectory_table(simulator, result)
        outcome["trajectory_csv"] = csv_text(columns, table)
    return outcome


_LOCAL: SweepPayload | None = None


def init_local_worker(payload: SweepPayload) -> None:
    """Initializer of local worker processes: keep the payload for every task."""
    global _LOCAL
    _LOCAL = payload


def run_local_point(point: dict[str, Any]) -> dict[str, Any]:
    """A task of a local worker process (the payload came with the initializer)."""
    assert _LOCAL is not None, "init_local_worker was not called"
    return run_point(_LOCAL, point)


def payload_for(derived: Any, plan: Any) -> SweepPayload:
    """The payload of the sweep of a model file's model (a `ModelArtifact`).

    Raises
    ------
    NoForwardSpeedError
        For an eigenvalue sweep of a model that does not move forward.
    """
    motion = derived.motion
    if plan.compute == "eigenvalues":
        motion.require_forward_speed()
    values = {symbol_name(s): float(v) for s, v in derived.values.items()}
    loaded = derived.file
    return SweepPayload(derived.numeric.to_dict(), motion, values, plan.compute, plan.speeds,
                        loaded.data.get("simulation"), str(loaded.path.parent),
                        str(loaded.path), plan.save_trajectories)
