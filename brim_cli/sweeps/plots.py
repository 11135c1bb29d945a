"""The usual pictures of a sweep, drawn from its output folder.

* eigenvalues over one swept name: the stability map, stable speed ranges
  (shaded) against the swept value, with the weave and capsize speeds;
* eigenvalues over two or more: the weave and capsize speeds over the first two;
* simulations over one swept name: the metrics against it, falls marked;
* simulations over two or more: the largest roll angle over the first two.

Every axis carries its unit: metrics have theirs, swept names the one ``sweep.json``
records (`brim_cli.sweeps.runner.manifest_for`: a parameter's declared unit, a
coordinate's or speed's from the equations, durations, a name of the ``set``
expressions the unit of what it shifts); an axis whose unit nobody knows says so.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from brim_cli.simulation.units import axis_label
from brim_cli.sweeps.runner import read_results

__all__ = ["METRIC_UNITS", "sweep_figures"]

METRIC_UNITS = {"weave_speed": "m/s", "capsize_speed": "m/s", "stable_from": "m/s",
                "stable_to": "m/s", "t_end": "s", "max_roll": "rad", "final_speed": "m/s"}


def _png(figure: Any) -> bytes:
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    figure.tight_layout()
    figure.savefig(buffer, format="png", dpi=110)
    plt.close(figure)
    return buffer.getvalue()


def sweep_figures(folder: str | Path) -> dict[str, bytes]:
    """PNG pictures (by file name) of the sweep in ``folder``."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    folder = Path(folder)
    manifest = json.loads((folder / "sweep.json").read_text(encoding="utf-8"))
    records = sorted(read_results(folder).values(), key=lambda r: r["index"])
    done = [r for r in records if r["status"] == "done"]
    names = manifest["variables"]
    if not done or not names:
        return {}
    units = manifest.get("units") or {}

    def label(name: str) -> str:
        return axis_label(name, units.get(name))

    def metric_label(metric: str) -> str:
        return axis_label(metric.replace("_", " "), METRIC_UNITS.get(metric))

    first = np.array([r["variables"][names[0]] for r in done])
    title = f"{manifest['model_file']}: {len(done)} point(s)"
    if manifest["compute"] == "eigenvalues":
        if len(names) == 1:
            figure, ax = plt.subplots(figsize=(8, 5.5))
            step = np.min(np.diff(np.unique(first))) if len(np.unique(first)) > 1 else 1.0
            for value, record in zip(first, done):
                for low, high in record["details"]["stable_ranges"]:
                    ax.fill_between([low, high], value - 0.4 * step, value + 0.4 * step,
                                    color="tab:green", alpha=0.5, lw=0)
            for metric, color in (("weave_speed", "tab:blue"), ("capsize_speed", "tab:red")):
                points = [(r["metrics"][metric], v) for v, r in zip(first, done)
                          if r["metrics"][metric] is not None]
                if points:
                    ax.plot(*np.array(points).T, "o-", ms=3, color=color,
                            label=metric.replace("_", " "))
            speeds = manifest["speeds"]
            ax.set_xlim(min(speeds), max(speeds))
            ax.set_xlabel("forward speed [m/s]")
            ax.set_ylabel(label(names[0]))
            ax.set_title(f"Stable speeds (shaded): {title}")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
            return {"stability_map.png": _png(figure)}
        second = np.array([r["variables"][names[1]] for r in done])
        figure, axes = plt.subplots(1, 2, figsize=(11, 4.8))
        for ax, metric in zip(axes, ("weave_speed", "capsize_speed")):
            values = np.array([np.nan if r["metrics"][metric] is None else r["metrics"][metric]
                               for r in done])
            shown = ax.scatter(first, second, c=values, cmap="viridis", s=30)
            figure.colorbar(shown, ax=ax, label=metric_label(metric))
            ax.set_xlabel(label(names[0]))
            ax.set_ylabel(label(names[1]))
            ax.set_title(metric.replace("_", " "))
        figure.suptitle(title)
        return {"critical_speeds.png": _png(figure)}
    fell = np.array([bool(r["metrics"].get("fell")) for r in done])
    if len(names) == 1:
        metrics = [m for m in ("max_roll", "final_speed", "t_end")
                   if any(r["metrics"].get(m) is not None for r in done)]
        figure, axes = plt.subplots(len(metrics), 1, figsize=(8, 2.6 * len(metrics)),
                                    sharex=True, squeeze=False)
        order = np.argsort(first)
        for ax, metric in zip(axes[:, 0], metrics):
            values = np.array([np.nan if r["metrics"].get(metric) is None
                               else r["metrics"][metric] for r in done])
            ax.plot(first[order], values[order], "o-", ms=3)
            if np.any(fell):
                ax.plot(first[fell], values[fell], "x", color="tab:red", ms=7, label="fell")
                ax.legend(fontsize=8)
            ax.set_ylabel(metric_label(metric))
            ax.grid(alpha=0.3)
        axes[-1, 0].set_xlabel(label(names[0]))
        axes[0, 0].set_title(title)
        return {"metrics.png": _png(figure)}
    second = np.array([r["variables"][names[1]] for r in done])
    figure, ax = plt.subplots(figsize=(7, 5.5))
    roll = np.array([np.nan if r["metrics"].get("max_roll") is None else r["metrics"]["max_roll"]
                     for r in done])
    shown = ax.scatter(first[~fell], second[~fell], c=roll[~fell], cmap="viridis", s=35)
    figure.colorbar(shown, ax=ax, label="largest roll angle [rad]")
    if np.any(fell):
        ax.plot(first[fell], second[fell], "x", color="tab:red", ms=8, label="fell")
        ax.legend(fontsize=8)
    ax.set_xlabel(label(names[0]))
    ax.set_ylabel(label(names[1]))
    ax.set_title(title)
    return {"map.png": _png(figure)}
