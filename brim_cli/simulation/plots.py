"""The figures of ``brim simulate``, drawn from trajectory.csv's table.

`simulation_figures` makes, in a folder (``.png`` or the ``--plot-format``):

``coordinates``, ``speeds``, ``inputs``
    One panel per signal, titled by its description (`panel_title`), in a
    reader's order (`reader_order`: ``q1 ... q8`` by number, not the solver's
    order).
``contact_forces``
    The computed contact forces, when the model has them (``numeric.reactions``).
``energy``
    Kinetic, potential and total energy, and the change of the total since the
    start (zero for a model without inputs, damping or friction).
``residual``
    The largest holonomic and velocity-constraint residual at each output time,
    when the model has constraints.
``ground_track``
    The path of each wheel's contact point on the ground (x-y, equal axes),
    from the drawing's wheels (`wheel_contacts`).

Each figure is worth less than the others together: one that fails does not
stop the others, and the error raised afterwards names each that failed.
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from pathlib import Path
from typing import Any

import numpy as np

from brim_cli.naming import symbol_name
from brim_cli.simulation.figures import (
    PanelGrids,
    PlotOptions,
    Signal,
    margins_in_inches,
    panel_title,
    reader_order,
    signal_panels,
)

__all__ = ["FIGURES", "constraint_residuals", "simulation_figures", "wheel_contacts"]


FIGURES = ("coordinates", "speeds", "inputs", "contact_forces", "energy", "residual",
           "ground_track")


def simulation_figures(folder: str | Path, columns: list[str], table: np.ndarray, run: Any,
                       options: PlotOptions | None = None,
                       titles: dict[str, list[str]] | None = None,
                       figures: Collection[str] = FIGURES) -> list[str]:
    """Draw the figures of a simulation in ``folder``; returns the file names.

    Parameters
    ----------
    folder : path
        Made if missing.
    columns, table
        trajectory.csv's columns and values (`brim_cli.simulation.tables`).
    run : PreparedRun
        The simulation that made them (its model, equations and parameters).
    options : PlotOptions, optional
        Format, resolution and angles (the defaults without).
    titles : dict, optional
        Filled with the panel titles of each file, by file name (for tests and
        notebooks: what a reader sees, without reading pixels).
    figures : collection of str
        The figures to draw, by the stems of `FIGURES` (all by default; a model
        without reactions, energies or wheels has no such figure).

    Raises
    ------
    RuntimeError
        When a figure could not be drawn (after the others are drawn); its
        message names each.
    """
    from brim_cli.simulation.units import signal_units

    options = options or PlotOptions()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    simulator = run.simulator
    numeric = simulator.numeric
    model = run.model
    units = signal_units(numeric, simulator._p)
    symbols = {symbol_name(s): s for s in [*numeric.state, *numeric.inputs,
                                            *numeric.reactions]}
    t = table[0]
    column = {name: table[i] for i, name in enumerate(columns)}
    titles = {} if titles is None else titles
    written: list[str] = []
    failures: list[str] = []

    described = {n: model.describe(s) for n, s in symbols.items()}

    def signals(names: list[str]) -> list[Signal]:
        return [Signal(panel_title(n, described.get(n, ""), model.model_name,
                                   descriptions=described), column[n], units.get(n))
                for n in names]

    def make(stem: str, draw: Callable[[Path], list[str] | None]) -> None:
        if stem not in figures:
            return
        filename = options.filename(stem)
        try:
            drawn = draw(folder / filename)
        except Exception as exc:  # noqa: BLE001 - named in the error after the others
            failures.append(f"{filename}: {type(exc).__name__}: {exc}")
            return
        if drawn is not None:
            titles[filename] = drawn
            written.append(filename)

    name = model.model_name
    groups = [("coordinates", reader_order([symbol_name(s) for s in numeric.q]),
               f"Generalized coordinates of {name}"),
              ("speeds", reader_order([symbol_name(s) for s in numeric.u]),
               f"Generalized speeds of {name}"),
              ("inputs", [symbol_name(r) for r in numeric.inputs], f"Inputs of {name}"),
              ("contact_forces", [symbol_name(r) for r in numeric.reactions],
               f"Contact forces of {name}")]
    with PanelGrids() as grids:
        for stem, names, title in groups:
            if names and stem in figures:
                make(stem, lambda path, names=names, title=title: signal_panels(
                    path, t, signals(names), title, options, grids=grids))
    if "kinetic_energy" in column:
        make("energy", lambda path: _energy(path, t, column, name, options))
    make("residual", lambda path: _residual(path, t, table[1:1 + len(numeric.state)],
                                            simulator, name, options))
    make("ground_track", lambda path: _ground_track(path, run, table, options))
    if failures:
        raise RuntimeError("; ".join(failures))
    return written


def _quick_axes(figure: Any, *axes: Any, ticks: int = 5, log: bool = False) -> None:
    """Fewer ticks and axis labels at fixed distances (0.55 in left, 0.32 in below):
    each tick is several artists, and placing labels clear of the tick labels
    measures every one of them at each draw."""
    from matplotlib.ticker import MaxNLocator

    width, height = figure.get_size_inches()
    for ax in axes:
        box = ax.get_position()
        ax.xaxis.set_major_locator(MaxNLocator(ticks))
        if not log:
            ax.yaxis.set_major_locator(MaxNLocator(ticks))
        ax.yaxis.set_label_coords(-0.55 / (box.width * width), 0.5)
        ax.xaxis.set_label_coords(0.5, -0.32 / (box.height * height))


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _finish(figure: Any, axes: list[Any], path: Path, options: PlotOptions, *,
            titles: list[str], ylabels: list[str], xlabel: str, suptitle: str,
            bottom: float = 0.45, top: float = 0.5, log: bool = False) -> None:
    """The style of the one-column figures (energy, residual, ground track), one axes
    above the other: titles placed (not searched), small labels, a light grid, margins
    in inches, and the figure saved."""
    for ax, title, ylabel in zip(axes, titles, ylabels):
        ax.set_title(title, fontsize=8, y=1.0, pad=4)  # y: placed, not searched
        ax.set_ylabel(ylabel, fontsize=7)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(xlabel, fontsize=8)
    figure.suptitle(suptitle, fontsize=10)
    margins_in_inches(figure, len(axes), 1, left=0.75, right=0.15, bottom=bottom, top=top,
                      between_columns=0.0, between_rows=0.45)
    _quick_axes(figure, *axes, log=log)
    options.save(figure, path)


def _energy(path: Path, t: np.ndarray, column: dict[str, np.ndarray], name: str,
            options: PlotOptions) -> list[str]:

    plt = _pyplot()
    kinetic, potential = column["kinetic_energy"], column["potential_energy"]
    total = kinetic + potential
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 5.0), sharex=True)
    try:
        top.plot(t, kinetic, lw=1.2, label="kinetic")
        top.plot(t, potential, lw=1.2, label="potential")
        top.plot(t, total, lw=1.4, color="k", label="total")
        top.legend(fontsize=7, loc="best")
        bottom.plot(t, total - total[0], lw=1.2, color="C3")
        titles = ["kinetic, potential and total energy",
                  ("change of the total energy since t = 0 (the work of inputs, damping "
                   "and friction)")]
        _finish(figure, [top, bottom], path, options, titles=titles,
                ylabels=["[J]", "[J]"], xlabel="time [s]", suptitle=f"Energy of {name}")
    finally:
        plt.close(figure)
    return titles


def constraint_residuals(simulator: Any, t: np.ndarray, x: np.ndarray
                         ) -> dict[str, np.ndarray]:
    """The largest holonomic and velocity-constraint residual at each time, by kind
    (only the kinds the model has); what ``max_constraint_residual`` in
    metadata.json is the largest of."""
    numeric = simulator.numeric
    nq, p = numeric.n_q, simulator._p
    out = {}
    if numeric.n_holonomic:
        out["holonomic"] = np.array([np.max(np.abs(numeric.holonomic(ti, xi[:nq], p)[0]))
                                     for ti, xi in zip(t, x.T)])
    if numeric.n_constraints:
        out["velocity"] = np.array([
            np.max(np.abs(numeric.velocity_constraints(ti, xi[:nq], xi[nq:], p)[0]))
            for ti, xi in zip(t, x.T)])
    return out


def _residual(path: Path, t: np.ndarray, x: np.ndarray, simulator: Any, name: str,
              options: PlotOptions) -> list[str] | None:
    residuals = constraint_residuals(simulator, t, x)
    if not residuals:
        return None  # nothing to keep: no constraints
    plt = _pyplot()

    figure, ax = plt.subplots(figsize=(6.4, 3.2))
    floor = 1e-18  # an exact zero is drawn at the bottom of the log scale
    units = {"holonomic": "holonomic (position) constraints [m]",
             "velocity": "velocity constraints [m/s]"}
    try:
        for kind, values in residuals.items():
            ax.semilogy(t, np.maximum(values, floor), lw=1.2, label=units[kind])
        from matplotlib.ticker import NullLocator

        ax.yaxis.set_minor_locator(NullLocator())  # a log scale's minor ticks: many artists
        ax.axhline(np.finfo(float).eps, color="0.5", lw=0.8, ls=":",
                   label="machine epsilon")
        ax.legend(fontsize=7, loc="best")
        title = "largest constraint residual at each output time"
        _finish(figure, [ax], path, options, titles=[title],
                ylabels=["largest |residual| (exact zeros at the bottom)"],
                xlabel="time [s]", suptitle=f"Constraint residual of {name}", log=True)
    finally:
        plt.close(figure)
    return [title]


def wheel_contacts(model: Any, numeric: Any, x: np.ndarray, inputs: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray] | None:
    """Each wheel's contact point on the flat ground z = 0 over time, and its centre.

    The wheels are the drawing's circles (`Plotter.circles`, from the model's
    drawing record or its component tree). A thin wheel of centre ``c``, axis
    ``a`` and radius ``R`` touches the ground at ``c + R d``, ``d`` the unit
    vector in the wheel's plane towards the ground (``+-z`` without its part
    along ``a``): exact for a knife-edge wheel, the crown's centre line for a
    toroidal one. Returns ``(contacts, centres)``, each ``(n_wheels, 3, n_t)``,
    or None for a model that draws no wheel.
    """
    from brim_cli.simulation.plotter import model_plotter

    if model.drawing is None and model.built is None:
        return None  # a record without a drawing: the CLI asks for one (need="drawing")
    p = [model.values[s] for s in sorted(model.values, key=str)]  # as the drawing takes them
    plotter = model_plotter(model, numeric, None)
    circles = plotter.circles(x, inputs, p)
    if not len(circles):
        return None
    centre, axis, radius = circles[:, :3], circles[:, 3:6], circles[:, 6:7]
    axis = axis / np.linalg.norm(axis, axis=1, keepdims=True)
    down = np.zeros_like(centre)
    down[:, 2] = np.where(centre[:, 2] < 0, 1.0, -1.0)  # towards z = 0
    towards = down - np.sum(down * axis, axis=1, keepdims=True) * axis
    towards /= np.linalg.norm(towards, axis=1, keepdims=True)
    return centre + radius * towards, centre


def _wheel_labels(contacts: np.ndarray) -> list[str]:
    """Rear and front for two wheels (the one ahead of the other along the path
    is the front), else wheel 1, 2, ..."""
    if len(contacts) == 1:
        return ["wheel"]
    if len(contacts) == 2:
        heading = np.diff(contacts[0, :2], axis=1)
        ahead = float(np.sum((contacts[1, :2] - contacts[0, :2])[:, 1:] * heading))
        return ["front wheel", "rear wheel"] if ahead < 0 else ["rear wheel", "front wheel"]
    return [f"wheel {k + 1}" for k in range(len(contacts))]


def _ground_track(path: Path, run: Any, table: np.ndarray, options: PlotOptions
                  ) -> list[str] | None:
    simulator = run.simulator
    numeric = simulator.numeric
    n = len(numeric.state)
    x = table[1:1 + n]
    inputs = table[1 + n:1 + n + len(numeric.inputs)]
    found = wheel_contacts(run.model, numeric, x, inputs)
    if found is None:
        return None
    contacts, centres = found
    plt = _pyplot()

    figure, ax = plt.subplots(figsize=(6.4, 5.0))
    try:
        labels = _wheel_labels(contacts)
        for k, (contact, label) in enumerate(zip(contacts, labels)):
            ax.plot(contact[0], contact[1], lw=1.3, color=f"C{k}", label=f"{label} contact")
            ax.plot(contact[0, :1], contact[1, :1], "o", color=f"C{k}", ms=4)
            ax.plot(contact[0, -1:], contact[1, -1:], "s", color=f"C{k}", ms=4)
        ax.set_aspect("equal", adjustable="datalim")
        down = bool(np.mean(centres[:, 2]) < 0)  # z down (the bicycle's convention)
        if down:
            ax.invert_yaxis()  # seen from above: x forward to the right, y to its right
        ax.legend(fontsize=7, loc="best", title="o start, \u25a1 end", title_fontsize=7)
        title = "contact points on the ground" + (", seen from above (z down)" if down
                                                  else "")
        _finish(figure, [ax], path, options, titles=[title], ylabels=["y [m]"],
                xlabel="x [m]", suptitle=f"Ground track of {run.model.model_name}",
                bottom=0.5, top=0.55)
    finally:
        plt.close(figure)
    return [title]
