"""``sweep.nc``: the whole sweep as one NetCDF dataset, remade beside summary.csv.

Dimension ``point`` (one per point, in point order), with the swept names, the
point ids and the status as variables along it, and every metric of
`brim_cli.sweeps.runner.METRICS`. An eigenvalue sweep adds the dimensions
``speed`` and ``mode``: ``eigenvalue_real`` and ``eigenvalue_imag`` (NaN where a
point has fewer eigenvalues, or is not done) and ``max_real``. A simulation
sweep that kept its trajectories adds ``time`` and one variable per column of
trajectory.csv, ``(point, time)``, NaN after a point's run ended (a fall; the
last row of a run stopped between output times, at its ``t_end``, is in its CSV
only); when
the points have different output times (a swept ``output_step``) the
trajectories stay in ``trajectories/`` only and the dataset's ``comment`` says so.

Written by scipy.io (`brim_cli.simulation.labelled.netcdf_bytes`), read by
``xarray.open_dataset``; a point not done has status "pending" and NaN metrics.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["METRIC_UNITS", "column_units", "sweep_dataset_bytes"]

METRIC_UNITS = {"weave_speed": "m/s", "capsize_speed": "m/s", "stable_from": "m/s",
                "stable_to": "m/s", "t_end": "s", "max_roll": "rad", "final_speed": "m/s",
                "max_constraint_residual": None, "rhs_evaluations": "1", "fell": "1",
                "outcome": None}

METRIC_NAMES = {
    "weave_speed": "speed where the weave turns stable",
    "capsize_speed": "speed where the capsize turns unstable",
    "stable_from": "lowest speed of the first stable range",
    "stable_to": "highest speed of the first stable range",
    "outcome": "how the simulation ended", "fell": "whether the bicycle fell (1) or not (0)",
    "t_end": "time the simulation ended", "max_roll": "largest roll angle magnitude",
    "final_speed": "forward speed at the end",
    "max_constraint_residual": "largest constraint residual",
    "rhs_evaluations": "evaluations of the equations of motion",
}


def column_units(derived: Any) -> dict[str, str | None]:
    """Units of the trajectory columns of a model (None: not known), for sweep.nc."""
    try:
        from brim_cli.dynamics import parameter_vector
        from brim_cli.simulation.units import signal_units

        numeric = derived.numeric
        values = {s: derived.values.get(s, 0.1) for s in numeric.parameters}
        return dict(signal_units(numeric, parameter_vector(numeric, values)))
    except Exception:  # noqa: BLE001 - labels only
        return {}


def _number(value: Any) -> float:
    if value is None or isinstance(value, str):
        return float("nan")
    return float(value)


def sweep_dataset_bytes(plan: Any, folder: Path, results: dict[str, dict[str, Any]],
                        metrics: list[str]) -> bytes:
    """The NetCDF file of a sweep folder's results (``results`` by point id)."""
    from brim_cli.simulation.labelled import CONVENTIONS, netcdf_bytes

    try:
        manifest = json.loads((folder / "sweep.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        manifest = {}
    units = {**(manifest.get("units") or {})}
    signals = manifest.get("column_units") or {}
    points = plan.points
    records = [results.get(p.id) for p in points]
    dims: dict[str, int] = {"point": len(points)}
    variables: dict[str, tuple] = {
        "point": (("point",), np.array([p.index for p in points], dtype=int),
                  {"long_name": "index of the point"}),
        "id": (("point",), np.array([p.id for p in points], dtype=object),
               {"long_name": "point id (file name in points/)"}),
        "status": (("point",), np.array([r["status"] if r else "pending" for r in records],
                                        dtype=object), {"long_name": "done, failed or pending"}),
        "wall_time_s": (("point",), np.array([_number(r.get("wall_time_s")) if r else np.nan
                                              for r in records]),
                        {"units": "s", "long_name": "wall time of the point"}),
    }
    for name in plan.variables:
        attrs = {"long_name": f"swept {name}"}
        if units.get(name):
            attrs["units"] = units[name]
        variables[name] = (("point",), np.array([p.variables[name] for p in points]), attrs)
    for metric in metrics:
        values = [((r or {}).get("metrics") or {}).get(metric) for r in records]
        attrs = {"long_name": METRIC_NAMES.get(metric, metric)}
        if METRIC_UNITS.get(metric):
            attrs["units"] = METRIC_UNITS[metric]
        if metric == "outcome":
            data = np.array(["" if v is None else str(v) for v in values], dtype=object)
        else:
            data = np.array([_number(v) for v in values])
        variables[metric] = (("point",), data, attrs)
    along = " ".join(["id", *plan.variables])  # CF: the swept values label each point
    for name, (dims_, data, attrs) in list(variables.items()):
        if name not in ("point", "id", *plan.variables):
            attrs["coordinates"] = along
    comment = ""
    if plan.compute == "eigenvalues":
        speeds = np.asarray(plan.speeds, dtype=float)
        rows = [((r or {}).get("details") or {}).get("eigenvalues") for r in records]
        width = max((len(row) for by_speed in rows if by_speed for row in by_speed), default=0)
        real = np.full((len(points), len(speeds), width), np.nan)
        imag = np.full_like(real, np.nan)
        for i, by_speed in enumerate(rows):
            for j, row in enumerate((by_speed or [])[:len(speeds)]):
                for k, (re, im) in enumerate(row):
                    real[i, j, k], imag[i, j, k] = re, im
        dims.update(speed=len(speeds), mode=width)
        variables["speed"] = (("speed",), speeds, {"units": "m/s", "long_name": "forward speed"})
        variables["mode"] = (("mode",), np.arange(1, width + 1, dtype=int),
                             {"long_name": "eigenvalue number at a speed (by real part)"})
        dims_3 = ("point", "speed", "mode")
        variables["eigenvalue_real"] = (dims_3, real, {
            "units": "s-1", "long_name": "eigenvalue, real part", "coordinates": along})
        variables["eigenvalue_imag"] = (dims_3, imag, {
            "units": "s-1", "long_name": "eigenvalue, imaginary part", "coordinates": along})
        with np.errstate(all="ignore"):
            largest = np.where(np.all(np.isnan(real), axis=2), np.nan,
                               np.nanmax(np.where(np.isnan(real), -np.inf, real), axis=2))
        variables["max_real"] = (("point", "speed"), largest, {
            "units": "s-1", "long_name": "largest real part", "coordinates": along})
    elif plan.save_trajectories:
        comment = _trajectories(points, records, folder, signals, dims, variables, along)
    attrs = {"Conventions": CONVENTIONS, "title": f"Sweep of {manifest.get('model_file', '')}",
             "model_file": manifest.get("model_file"), "model_hash": manifest.get("model_hash"),
             "compute": plan.compute, "swept": " ".join(plan.variables), "comment": comment}
    return netcdf_bytes(dims, variables, attrs)


def _trajectories(points: list, records: list, folder: Path, units: dict[str, Any],
                  dims: dict[str, int], variables: dict[str, tuple], along: str) -> str:
    """Add ``time`` and the trajectory columns; returns a comment when they are left out."""
    tables: list[tuple[list[str], np.ndarray] | None] = []
    for point, record in zip(points, records):
        path = folder / "trajectories" / f"{point.id}.csv"
        if record is None or not path.is_file():
            tables.append(None)
            continue
        with path.open(encoding="utf-8") as stream:
            header = stream.readline().strip().split(",")
            table = np.loadtxt(stream, delimiter=",", ndmin=2).T
        tables.append((header, table))
    found = [t for t in tables if t is not None]
    if not found:
        return ""
    columns = found[0][0]
    longest = max((t[1][0] for t in found), key=len)
    kept = []  # per table, how many of its rows fall on the common output times
    for header, table in found:
        times = table[0]
        on_grid = len(times) if np.allclose(times, longest[:len(times)], rtol=0,
                                            atol=1e-9) else len(times) - 1
        # a run stopped by an event ends between two output times: that last row is in
        # its CSV (and its time is t_end), not on the common time axis
        if header != columns or not np.allclose(times[:on_grid], longest[:on_grid], rtol=0,
                                                atol=1e-9):
            return ("the points have different output times or columns: their "
                    "trajectories are in trajectories/ only")
        kept.append(on_grid)
    dims["time"] = len(longest)
    variables["time"] = (("time",), longest, {"units": "s", "long_name": "time", "axis": "T"})
    rows = iter(kept)
    counts = [None if entry is None else next(rows) for entry in tables]
    for c, name in enumerate(columns[1:], start=1):
        data = np.full((len(points), len(longest)), np.nan)
        for i, entry in enumerate(tables):
            if entry is not None:
                data[i, :counts[i]] = entry[1][c, :counts[i]]
        attrs = {"long_name": name}
        if units.get(name):
            attrs["units"] = units[name]
        attrs["coordinates"] = along
        variables[name] = (("point", "time"), data, attrs)
    return ""
