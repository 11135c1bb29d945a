"""Figures and the animation of an optimal control, in the style of ``brim simulate``.

`write_figures` makes, in a folder:

``states.png``
    Every state over time: the coordinates, then (from a new row) the speeds,
    one small panel each with its own scale (``brim simulate``'s layout).
``inputs.png``
    The inputs as the collocation applies them: under backward Euler the input
    at node ``k`` acts on the interval ending at node ``k``, so it is drawn as a
    step held over ``(t_{k-1}, t_k]`` (``r_0`` acts on nothing and is not drawn);
    the other collocations interpolate the inputs linearly between nodes.
``path.png``
    For each tracking term, the signal and its target over time and, when the
    target is a function of a state (``against``, e.g. the lane change's lateral
    position as a function of the forward one), the signal against that state
    with the target curve.
``convergence.png``
    IPOPT's objective and its primal and dual infeasibility at each iteration
    (log scales), from ``solver.stats()["iterations"]``.
``animation.gif``
    The 3D animation of ``brim simulate`` (`brim_cli.simulation.run.write_animation`).

With a `brim_cli.optimal_control.replay.Replay`, the states and paths also show
the open-loop simulation (dashed). Panels are titled by the signals'
descriptions and ordered as ``brim simulate``'s (`brim_cli.simulation.figures`);
a `brim_cli.simulation.figures.PlotOptions` chooses the format (``.png``,
``.svg``, ``.pdf``), the resolution and the angle unit.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["write_figures"]

_SOLUTION = {"lw": 1.2, "color": "C0"}
_TARGET = {"lw": 1.0, "color": "C3", "ls": ":"}
_REPLAY = {"lw": 1.0, "color": "0.35", "ls": "--"}


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _panels(rows: int, columns: int, *, width: float = 3.2, height: float = 1.9,
            sharex: bool = True) -> tuple[Any, np.ndarray]:
    plt = _pyplot()
    return plt.subplots(rows, columns, figsize=(width * columns, height * rows + 0.6),
                        sharex=sharex, squeeze=False)


def _style(ax: Any, title: str, ylabel: str, xlabel: str | None = None) -> None:
    ax.set_title(title, fontsize=8, y=1.0, pad=4)  # y: placed, not searched
    ax.set_ylabel(ylabel, fontsize=7)
    if xlabel:
        ax.set_xlabel(xlabel, fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)


def _save(figure: Any, path: Path, rows: int, columns: int, options: Any,
          lines: int = 1) -> None:
    from brim_cli.simulation.figures import margins_in_inches

    # brim simulate's margins (in inches, not tight_layout: see margins_in_inches)
    margins_in_inches(figure, rows, columns, left=0.72, right=0.12, bottom=0.42,
                      top=0.46 + 0.12 * lines, between_columns=0.8,
                      between_rows=0.33 + 0.12 * lines)
    options.save(figure, path)


def _unit_label(unit: str | None) -> str:
    from brim_cli.simulation.units import UNKNOWN

    return f"[{unit or UNKNOWN}]"


def _states(path: Path, solution: Any, numeric: Any, units: dict[str, str | None],
            title: str, replay: Any, options: Any, titles: dict[str, str]) -> None:
    from brim_cli.simulation.figures import reader_order

    plt = _pyplot()
    n_q = numeric.n_q
    names = list(solution.state_names)
    groups = [reader_order(names[:n_q]), reader_order(names[n_q:])]
    columns = min(4, max(len(g) for g in groups))
    rows_of = [-(-len(g) // columns) for g in groups]
    rows = sum(rows_of)
    lines = max(titles.get(n, n).count("\n") + 1 for n in names)
    figure, axes = _panels(rows, columns, height=1.9 + 0.12 * lines)
    try:
        for ax in axes.flat:
            ax.set_axis_off()
        row = 0
        legend = True
        for group, group_rows in zip(groups, rows_of):
            for i, name in enumerate(group):
                ax = axes[row + i // columns, i % columns]
                ax.set_axis_on()
                values, unit = options.convert(solution.trajectory(name), units.get(name))
                ax.plot(solution.t, values, label="optimal", **_SOLUTION)
                if replay is not None and len(replay.t):
                    ax.plot(replay.t, options.convert(replay.trajectory(name), units.get(name))[0],
                            label="open-loop replay", **_REPLAY)
                    if legend:
                        ax.legend(fontsize=6, loc="best")
                        legend = False
                _style(ax, titles.get(name, name), _unit_label(unit))
            row += group_rows
        for column in range(columns):  # the lowest panel drawn in each column
            drawn = [r for r in range(rows) if axes[r, column].axison]
            if drawn:
                axes[drawn[-1], column].set_xlabel("time [s]", fontsize=8)
                axes[drawn[-1], column].xaxis.set_tick_params(labelbottom=True)
        figure.suptitle(f"States of {title}: coordinates, then speeds", fontsize=10)
        _save(figure, path, rows, columns, options, lines)
    finally:
        plt.close(figure)


def _held(solution: Any) -> tuple[np.ndarray, np.ndarray, str | None]:
    """Times, inputs and matplotlib's drawstyle for the inputs as they act."""
    t, r = np.asarray(solution.t), np.asarray(solution.r)
    if solution.collocation == "backward_euler" and len(t) > 1:
        # steps-pre joins (t_{k-1}, r_k) to (t_k, r_k); the first point carries r_1
        return t, np.concatenate([r[:, 1:2], r[:, 1:]], axis=1), "steps-pre"
    return t, r, None


def _inputs(path: Path, solution: Any, units: dict[str, str | None], title: str,
            options: Any) -> bool:
    names = list(solution.input_names)
    if not names:
        return False
    plt = _pyplot()
    t, r, drawstyle = _held(solution)
    columns = min(4, len(names))
    rows = -(-len(names) // columns)
    figure, axes = _panels(rows, columns)
    try:
        for ax, (j, name) in zip(axes.flat, enumerate(names)):
            kind = "" if name in solution.free_inputs else " (fixed)"
            values, unit = options.convert(r[j], units.get(name))
            ax.plot(t, values, drawstyle=drawstyle or "default", **_SOLUTION)
            _style(ax, name + kind, _unit_label(unit))
        for ax in axes.flat[len(names):]:
            ax.set_axis_off()
        for ax in axes[-1]:
            ax.set_xlabel("time [s]", fontsize=8)
        how = "held over each interval (backward Euler)" if drawstyle else \
            "linear between nodes"
        figure.suptitle(f"Inputs of {title}, {how}", fontsize=10)
        _save(figure, path, rows, columns, options)
    finally:
        plt.close(figure)
    return True


def _path(path: Path, solution: Any, tracking: Sequence[dict[str, Any]],
          units: dict[str, str | None], title: str, replay: Any, notes: list[str],
          options: Any) -> bool:
    plt = _pyplot()
    terms = []
    for term in tracking:
        name, signal = term.get("name", "?"), term.get("signal")
        target = np.asarray(term.get("target"), dtype=float)
        against = term.get("against")
        known = [*solution.state_names, *solution.input_names]
        if signal not in known or (against is not None and against not in known):
            notes.append(f"path.png: the tracking term {name!r} reads "
                         f"{signal if signal not in known else against!r}, which is not a "
                         "state or input; not drawn")
            continue
        if target.shape != np.shape(solution.t):
            notes.append(f"path.png: the target of {name!r} has shape {target.shape}, not "
                         f"one value per node {np.shape(solution.t)}; not drawn")
            continue
        terms.append((name, signal, target, against))
    if not terms:
        return False
    columns = 2 if any(against for *_, against in terms) else 1
    figure, axes = _panels(len(terms), columns, width=4.6, height=2.4, sharex=False)

    def shown(values: Any, of: str) -> Any:
        return options.convert(values, units.get(of))[0]

    try:
        for row, (name, signal, target, against) in enumerate(terms):
            ax = axes[row, 0]
            unit = options.convert([], units.get(signal))[1]
            ax.plot(solution.t, shown(solution.trajectory(signal), signal), label=signal,
                    **_SOLUTION)
            ax.plot(solution.t, shown(target, signal), label="target", **_TARGET)
            replayed = replay is not None and len(replay.t) and \
                signal in replay.state_names
            if replayed:
                ax.plot(replay.t, shown(replay.trajectory(signal), signal),
                        label="open-loop replay", **_REPLAY)
            ax.legend(fontsize=6, loc="best")
            _style(ax, f"{name}: {signal}", _unit_label(unit), "time [s]")
            if columns == 1:
                continue
            ax = axes[row, 1]
            if against is None:
                ax.set_axis_off()
                continue
            along = shown(solution.trajectory(against), against)
            ax.plot(along, shown(solution.trajectory(signal), signal), label=signal,
                    **_SOLUTION)
            ax.plot(along, shown(target, signal), label="target", **_TARGET)
            if replayed and against in replay.state_names:
                ax.plot(shown(replay.trajectory(against), against),
                        shown(replay.trajectory(signal), signal),
                        label="open-loop replay", **_REPLAY)
            _style(ax, f"{name}: {signal} against {against}",
                   f"{signal} {_unit_label(unit)}",
                   f"{against} {_unit_label(options.convert([], units.get(against))[1])}")
        figure.suptitle(f"Tracking of {title}", fontsize=10)
        # the second column has its own x label: more room below each row
        from brim_cli.simulation.figures import margins_in_inches

        margins_in_inches(figure, len(terms), columns, left=0.62, right=0.15, bottom=0.45,
                          top=0.5, between_columns=0.75, between_rows=0.7)
        options.save(figure, path)
    finally:
        plt.close(figure)
    return True


def _convergence(path: Path, solution: Any, title: str, options: Any) -> bool:
    """IPOPT's objective and infeasibilities per iteration; False without a log."""
    log = getattr(solution, "convergence", None) or {}
    objective = np.asarray(log.get("obj", []), dtype=float)
    if not objective.size:
        return False
    plt = _pyplot()
    iterations = np.arange(objective.size)
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 5.0), sharex=True)
    try:
        positive = bool(np.all(objective > 0))
        top.plot(iterations, objective, marker=".", ms=3, **_SOLUTION)
        if positive:
            top.set_yscale("log")
        else:  # an objective that crosses zero: log scale beyond a linear band
            top.set_yscale("symlog", linthresh=max(1e-12, float(np.min(np.abs(
                objective[objective != 0]), initial=1.0))))
        _style(top, "objective", "objective")
        top.tick_params(which="minor", labelsize=6)  # a log scale labels some minor ticks
        floor = 1e-20  # an exact zero at the bottom of the log scale
        for key, label, color in (("inf_pr", "primal infeasibility (constraints)", "C3"),
                                  ("inf_du", "dual infeasibility (optimality)", "C2")):
            values = np.asarray(log.get(key, []), dtype=float)
            if values.size:
                bottom.semilogy(np.arange(values.size), np.maximum(values, floor),
                                marker=".", ms=3, lw=1.2, color=color, label=label)
        bottom.legend(fontsize=6, loc="best")
        _style(bottom, "infeasibility", "[scaled, as IPOPT reports]", "IPOPT iteration")
        status = "converged" if solution.success else "did not converge"
        figure.suptitle(f"IPOPT convergence of {title}: {status} after "
                        f"{solution.iterations} iterations", fontsize=10)
        from brim_cli.simulation.figures import margins_in_inches

        margins_in_inches(figure, 2, 1, left=0.9, right=0.15, bottom=0.45, top=0.5,
                          between_columns=0.0, between_rows=0.45)
        options.save(figure, path)
    finally:
        plt.close(figure)
    return True


def write_figures(folder: str | Path, solution: Any, model: Any, numeric: Any,
                  tracking: Sequence[dict[str, Any]], *, replay: Any = None,
                  plots: bool = True, animation: bool = True, fps: float = 25.0,
                  options: Any = None) -> tuple[list[str], list[str]]:
    """Make the figures (and the animation) of a solution in ``folder``.

    Parameters
    ----------
    folder : path
        Made if missing.
    solution : OptimalControlSolution
    model : ModelArtifact
        The model file's model (`brim_cli.model_files.artifact`; the animation draws it).
    numeric : NumericEquationsOfMotion
    tracking : list of dict
        One per tracking term: ``name``, ``signal`` (a state or input name),
        ``target`` (its target at the nodes, shape (N,)) and ``against`` (the
        name of the state the target is a function of, or None).
    replay : Replay, optional
        Drawn beside the optimal states and paths.
    plots : bool
        Make the figures (states, inputs, path, convergence).
    animation : bool
        Make ``animation.gif``.
    fps : float
        Frames per second of the animation.
    options : PlotOptions, optional
        Format, resolution and angle unit of the figures
        (`brim_cli.simulation.figures.PlotOptions`; its defaults without).

    Returns
    -------
    (files, notes)
        The file names written, and notes: what was left out and why; a figure
        that could not be made is one note ``the <file> could not be made: ...``
        (the others are still made).

    Examples
    --------
    See ``tests/test_optimize_outputs.py``.
    """
    from brim_cli.dynamics import parameter_vector
    from brim_cli.naming import symbol_name
    from brim_cli.simulation.figures import PlotOptions, panel_title
    from brim_cli.simulation.units import signal_units

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    notes: list[str] = []
    written: list[str] = []
    units = signal_units(numeric, parameter_vector(numeric, model.values))
    title = model.model_name
    options = options or PlotOptions()
    described = {symbol_name(s): model.describe(s) for s in numeric.state}
    titles = {n: panel_title(n, d, title, descriptions=described)
              for n, d in described.items()}

    def make(filename: str, draw: Callable[[], bool | None]) -> None:
        # a figure is worth less than the solution: a failure to draw keeps the others
        try:
            if draw() is not False:
                written.append(filename)
        except Exception as exc:  # noqa: BLE001 - reported in the notes
            notes.append(f"the {filename} could not be made: {type(exc).__name__}: {exc}")

    if plots:
        states, inputs, path, convergence = (options.filename(stem) for stem in (
            "states", "inputs", "path", "convergence"))
        make(states, lambda: _states(folder / states, solution, numeric, units, title,
                                     replay, options, titles))
        make(inputs, lambda: _inputs(folder / inputs, solution, units, title, options))
        make(path, lambda: _path(folder / path, solution, tracking, units, title, replay,
                                 notes, options))
        make(convergence, lambda: _convergence(folder / convergence, solution, title,
                                               options))
    if animation:
        def animate() -> bool:
            from brim_cli.simulation.run import write_animation

            t, r, _ = _held(solution)
            written.extend(write_animation(folder, model, numeric, t, solution.x, r, fps,
                                           notes))
            return False  # write_animation names its files

        make("animation", animate)
    return written, notes
