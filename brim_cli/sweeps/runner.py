"""Running a sweep: local worker processes or a Dask cluster, resumable.

Results live in the output folder:

* ``sweep.json``: what the sweep is (model file and hash, the sweep and simulation
  sections, the swept names, the number of points); a rerun refuses a folder
  that holds another sweep;
* ``points/<id>.json``: one file per finished point (its values, status, metrics,
  details or error), written atomically as soon as the point is done, so an
  interrupted sweep loses nothing finished and a rerun skips those points;
* ``trajectories/<id>.csv`` when asked;
* ``summary.csv``: one row per point in point order, remade at the end of each run;
* ``sweep.nc``: the same and the eigenvalues or kept trajectories as one NetCDF
  dataset along ``point`` (`brim_cli.sweeps.dataset`), remade with it.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from brim_cli.naming import symbol_name
from brim_cli.store import default_file_mode, write_bytes, write_text
from brim_cli.sweeps.dataset import column_units, sweep_dataset_bytes
from brim_cli.sweeps.points import SweepPlan
from brim_cli.sweeps.work import SweepPayload, init_local_worker, run_local_point, run_point

__all__ = ["SweepError", "SweepOutcome", "manifest_for", "read_results", "run_sweep",
           "set_units", "summary_csv"]

METRICS = {
    "eigenvalues": ["weave_speed", "capsize_speed", "stable_from", "stable_to"],
    "simulation": ["outcome", "fell", "t_end", "max_roll", "final_speed",
                   "max_constraint_residual", "rhs_evaluations"],
}


def manifest_for(derived: Any, plan: SweepPlan) -> dict[str, Any]:
    """What identifies a sweep's results: a folder holds the results of one manifest."""
    data = derived.file.data
    return {"format": 1, "model_file": derived.file.path.name,
            "units": _units(derived, plan.variables),
            "column_units": column_units(derived),
            "model_hash": derived.key,
            "parameter_values": {str(k): float(v) for k, v in sorted(
                derived.values.items(), key=lambda item: str(item[0]))},
            "sweep": data.get("sweep"), "simulation": data.get("simulation"),
            "compute": plan.compute, "speeds": plan.speeds, "variables": plan.variables,
            "points": len(plan.points)}


def _units(derived: Any, names: list[str]) -> dict[str, str | None]:
    """Units of the swept names, for the axes of the pictures (None: not known).

    A parameter has the unit its model declares; a coordinate or speed of the
    initial conditions the one of the equations (`brim_cli.simulation.units`); a
    name that only the ``set`` expressions use, the unit of the parameters it
    shifts (`set_units`).
    """
    units: dict[str, str | None] = {name: None for name in names}
    try:
        from brim_cli.dynamics import parameter_vector
        from brim_cli.simulation.units import signal_units

        numeric = derived.numeric
        values = {s: derived.values.get(s, 0.1) for s in numeric.parameters}
        known = signal_units(numeric, parameter_vector(numeric, values))
    except Exception:  # noqa: BLE001 - labels only
        known = {}
    parameters = {symbol_name(s): s for s in derived.numeric.parameters}
    declared = {name: derived.unit(symbol) for name, symbol in parameters.items()}
    sweep = derived.file.data.get("sweep") or {}
    shifted = set_units(sweep.get("set") or {}, declared,
                        [n for n in names if n not in parameters])
    for name in names:
        if name == "duration":
            units[name] = "s"
        elif name == "initial_conditions.forward_speed":
            units[name] = "m/s"
        elif name.startswith("initial_conditions."):
            units[name] = known.get(name.partition(".")[2])
        elif name in parameters:
            units[name] = declared[name]
        else:
            units[name] = shifted.get(name)
    return units


def set_units(expressions: dict[str, Any], units: dict[str, str | None],
              names: list[str]) -> dict[str, str]:
    """Units of swept ``names`` that are no parameters, from the ``set`` expressions.

    A name that each expression it appears in shifts by a pure number times itself
    (``d1 = cos(pi/10) * (1.02 + trail)``: the derivative is a number) has the
    unit of the parameters it sets (``units``), when they agree; a name that
    appears otherwise (``cos(lam)``, ``trail * lam``) or sets parameters of
    different units gets none.

    Examples
    --------
    >>> set_units({"d1": "cos(pi/10) * (1 + trail)", "d3": "-trail"},
    ...           {"d1": "m", "d3": "m"}, ["trail"])
    {'trail': 'm'}
    """
    import sympy as sm

    from brim_cli.model_files.expressions import ExpressionError, parse_expression

    found: dict[str, set[str | None]] = {name: set() for name in names}
    for target, text in expressions.items():
        try:
            expr = parse_expression(text)
        except (ExpressionError, TypeError, ValueError):
            continue
        for name in names:
            variable = sm.Symbol(name)
            if variable not in expr.free_symbols:
                continue
            slope = sm.diff(expr, variable)
            found[name].add(units.get(str(target)) if slope.is_number and slope != 0
                            else None)
    return {name: next(iter(seen)) for name, seen in found.items()
            if len(seen) == 1 and None not in seen}


def _same_sweep(existing: Any, manifest: dict[str, Any]) -> bool:
    # The units are labels of the pictures, not part of what the results are.
    if not isinstance(existing, dict):
        return False
    strip = lambda m: {k: v for k, v in m.items()  # noqa: E731
                       if k not in ("units", "column_units")}
    return strip(existing) == strip(manifest)


class SweepError(RuntimeError):
    """The sweep cannot run (e.g. the output folder holds another sweep)."""


@dataclass
class SweepOutcome:
    """Counts of a run: points in all, skipped (done before), computed now, failed."""

    total: int
    skipped: int
    computed: int
    failed: int
    interrupted: bool = False


_FILE_MODE = default_file_mode()  # as open() would create them (mkstemp makes 0600)


def _write_json(path: Path, data: Any) -> None:
    write_text(path, json.dumps(data, indent=1, default=str), mode=_FILE_MODE, parents=False)


def _write_text(path: Path, text: str) -> None:
    write_text(path, text, mode=_FILE_MODE, parents=False)


def _check_folder(folder: Path, manifest: dict[str, Any]) -> bool:
    """Whether ``folder`` holds this sweep already (read only; refuses another sweep)."""
    path = folder / "sweep.json"
    if not path.exists():
        if folder.is_dir() and any(not p.name.startswith(".") for p in folder.iterdir()):
            raise SweepError(f"{folder} is not empty and holds no sweep (no sweep.json); give "
                             "a new or empty output folder")
        return False
    try:
        existing = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        existing = None
    if not _same_sweep(existing, manifest):
        raise SweepError(f"{folder} holds the results of another sweep (or of another "
                         "version of this model file); give another output folder, or "
                         "remove that one to start again")
    return True


def _prepare_folder(folder: Path, manifest: dict[str, Any]) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    if not (folder / "sweep.json").exists():
        _write_json(folder / "sweep.json", manifest)
    (folder / "points").mkdir(exist_ok=True)


def read_results(folder: Path) -> dict[str, dict[str, Any]]:
    """The finished points in a sweep folder, by point id (unreadable files are skipped)."""
    results = {}
    for path in sorted((folder / "points").glob("*.json")):
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
            results[record["id"]] = record
        except (OSError, ValueError, KeyError, TypeError):  # edited or foreign files
            continue
    return results


def _local(payload: SweepPayload, points: list[dict[str, Any]], workers: int
           ) -> Iterator[dict[str, Any]]:
    if workers == 0:  # in this process (debugging, tests)
        for point in points:
            yield run_point(payload, point)
        return
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    # Forked workers start with the parent's imports (sympy, CasADi, brim_cli: seconds
    # each in a spawned interpreter) and its compiled payload; spawn where fork is missing.
    method = "fork" if "fork" in mp.get_all_start_methods() else "spawn"
    with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context(method),
                             initializer=init_local_worker, initargs=(payload,)) as pool:
        futures = [pool.submit(run_local_point, point) for point in points]
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:
            for future in futures:
                future.cancel()


def _connect(client_class: Any, address: str, timeout: float) -> Any:
    """A Dask client, or TimeoutError after ``timeout`` (+ 2) s whatever the other end does.

    distributed's own timeout covers the connection, not a peer that accepts it and
    never answers; the client is therefore made in a daemon thread that is given
    up (and dies with the process) when it does not return in time.
    """
    import threading

    outcome: dict[str, Any] = {}

    def connect() -> None:
        try:
            outcome["client"] = client_class(address, timeout=f"{timeout}s")
        except BaseException as exc:  # noqa: BLE001 - handed to the caller
            outcome["error"] = exc

    thread = threading.Thread(target=connect, name="brim-dask-connect", daemon=True)
    thread.start()
    thread.join(timeout + 2.0)
    if thread.is_alive():
        raise TimeoutError(f"no answer after {timeout:g} s")
    if "error" in outcome:
        raise outcome["error"]
    return outcome["client"]


def _dask(payload: SweepPayload, points: list[dict[str, Any]], address: str,
          timeout: float = 10.0) -> Iterator[dict[str, Any]]:
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise SweepError("--scheduler needs Dask's distributed: pip install "
                         "'brim_cli[dask]'") from None
    try:
        client = _connect(Client, address, timeout)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise SweepError(f"cannot reach the Dask scheduler at {address} within {timeout:g} s "
                         f"({type(exc).__name__}: {exc}); check --scheduler, or raise "
                         "--scheduler-timeout") from None
    except Exception as exc:  # noqa: BLE001 - distributed raises its own kinds here
        reason = str(exc)
        reason = reason if len(reason) < 200 else reason[:200] + "..."
        raise SweepError(f"what answers at {address} is not a Dask scheduler, or it refused "
                         f"the connection ({type(exc).__name__}: {reason}); check "
                         "--scheduler") from None
    try:
        # The model goes to every worker once; the tasks refer to that copy.
        shared = client.scatter(payload, broadcast=True, hash=False)
        futures = client.map(run_point, [shared] * len(points), points, pure=False)
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:
            client.cancel(futures)
    finally:
        client.close()


def run_sweep(plan: SweepPlan, payload: SweepPayload, folder: str | Path,
              manifest: dict[str, Any], *, workers: int | None = None,
              scheduler: str | None = None, retry_failed: bool = False,
              on_point: Callable[[dict[str, Any], int, int], None] | None = None,
              scheduler_timeout: float = 10.0) -> SweepOutcome:
    """Compute the points not yet done in ``folder``; write each as it finishes.

    ``workers``: local worker processes (default: the number of CPUs; 0 runs in
    this process); ``scheduler``: the address of a Dask scheduler instead.
    ``on_point(outcome, done, total)`` is called after each point. Nothing is
    written before the first point is done: a sweep that cannot start (another
    sweep in the folder, an unreachable scheduler) leaves the folder as it was.

    Raises
    ------
    SweepError
        When the folder holds another sweep or the scheduler cannot be reached.
    """
    folder = Path(folder)
    resumed = _check_folder(folder, manifest)
    done = read_results(folder) if resumed else {}
    todo = [p for p in plan.points
            if p.id not in done or (retry_failed and done[p.id]["status"] == "failed")]
    skipped = len(plan.points) - len(todo)
    records = {p.id: {"index": p.index, "id": p.id, "variables": p.variables,
                      "parameters": p.parameters, "simulation": p.simulation}
               for p in todo}
    outcome = SweepOutcome(len(plan.points), skipped, 0, 0)
    if not todo:
        summary_csv(plan, folder)
        return outcome
    count = (os.cpu_count() or 1) if workers is None else workers
    count = min(count, len(todo))
    stream = (_dask(payload, list(records.values()), scheduler, scheduler_timeout)
              if scheduler else _local(payload, list(records.values()), count))
    prepared = False
    try:
        for result in stream:
            if not prepared:  # the sweep has started: now the folder is made
                _prepare_folder(folder, manifest)
                if plan.save_trajectories:
                    (folder / "trajectories").mkdir(exist_ok=True)
                prepared = True
            record = records[result["id"]]
            trajectory = result.pop("trajectory_csv", None)
            if trajectory is not None:
                _write_text(folder / "trajectories" / f"{result['id']}.csv", trajectory)
            saved = {**{k: v for k, v in record.items() if k != "simulation"}, **result}
            _write_json(folder / "points" / f"{result['id']}.json", saved)
            outcome.computed += 1
            outcome.failed += result["status"] == "failed"
            if on_point is not None:
                on_point(saved, skipped + outcome.computed, outcome.total)
    except KeyboardInterrupt:
        outcome.interrupted = True
    finally:
        if prepared:  # something was computed now; a run that never started changes nothing
            summary_csv(plan, folder)
    return outcome


def summary_csv(plan: SweepPlan, folder: Path) -> Path:
    """Remake ``summary.csv`` (one row per point, in order) and ``sweep.nc`` from the
    point files."""
    results = read_results(folder)
    metrics = METRICS[plan.compute]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["index", "id", "status", *plan.variables, *metrics, "error",
                     "wall_time_s"])
    for point in plan.points:
        record = results.get(point.id)
        if record is None:
            writer.writerow([point.index, point.id, "pending",
                             *[point.variables[n] for n in plan.variables],
                             *[""] * len(metrics), "", ""])
            continue
        values = record.get("metrics") or {}
        writer.writerow([point.index, point.id, record["status"],
                         *[repr(point.variables[n]) for n in plan.variables],
                         *["" if values.get(m) is None else
                           (repr(values[m]) if isinstance(values[m], float) else values[m])
                           for m in metrics],
                         record.get("error", ""), f"{record.get('wall_time_s', 0):.4f}"])
    path = folder / "summary.csv"
    _write_text(path, buffer.getvalue())
    # the same results as one dataset (sweep.nc), for xarray
    write_bytes(folder / "sweep.nc", sweep_dataset_bytes(plan, folder, results, metrics),
                mode=_FILE_MODE, parents=False)
    return path
