"""Running the ``simulation:`` section of a model file and writing its results.

`prepare` sets up a `Simulator` from a model file's model (a
`brim_cli.model_files.artifact.ModelArtifact`, built or read from its prepared
record: initial conditions by name, controllers, the fall event);
`write_results` makes
``trajectory.csv``, ``trajectory.nc``, ``trajectory.mat``, ``metadata.json``, PNG
plots and the animation in a scratch
folder, which ``brim simulate`` moves into place only when all are made.
"""

from __future__ import annotations

import json
import math
import platform
import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import sympy as sm

from brim_cli import forked
from brim_cli.model_files.artifact import ModelArtifact
from brim_cli.model_files.loader import suggest
from brim_cli.model_files.sources import Diagnostic, FileError
from brim_cli.naming import symbol_name
from brim_cli.simulation.controllers import (
    ControllerError, SignalContext, bind_inputs, controller_from_dict)
from brim_cli.simulation.labelled import LabelledTable, labelled_table
from brim_cli.simulation.simulator import InitializationError, SimulationResult, Simulator
from brim_cli.simulation.tables import csv_text

__all__ = ["PreparedRun", "prepare", "write_animation", "write_exports", "write_results"]


@dataclass
class PreparedRun:
    """A simulator ready to run a model file's simulation section."""

    model: ModelArtifact
    settings: dict[str, Any]
    simulator: Simulator
    guess: dict[sm.Basic, float]
    roll: sm.Basic | None

    @property
    def solver(self) -> dict[str, Any]:
        """The solver settings of the file, defaults filled in."""
        from brim_cli.simulation.section_schema import SolverSettings

        settings = SolverSettings(**(self.settings.get("solver") or {})).model_dump()
        # CasADi's multistep methods control the local error less tightly than DOP853:
        # at 1e-10 they are as accurate as DOP853 at 1e-8 with projection (measured in
        # benchmarks/bench_integrators.py on both tutorial files)
        default = 1e-10 if settings["method"] in ("cvodes", "idas") else 1e-8
        for key in ("rtol", "atol"):
            if settings[key] is None:
                settings[key] = default
        return settings

    def times(self, duration: float | None = None, max_rows: int | None = None
              ) -> np.ndarray:
        """Output times: every ``output_step`` up to the duration (the file's by default).

        Raises
        ------
        ValueError
            For a duration or output step that is not a positive finite number,
            or more than ``max_rows`` output times (default
            `brim_cli.limits.max_output_rows`).
        """
        end = float(duration if duration is not None else self.settings["duration"])
        step = float(self.settings.get("output_step", 0.01))
        if not (math.isfinite(end) and end > 0):
            raise ValueError(f"the duration must be a positive finite number of seconds, "
                             f"not {end}")
        if not (math.isfinite(step) and step > 0):
            raise ValueError(f"simulation.output_step must be a positive finite number of "
                             f"seconds, not {step}")
        from brim_cli import limits

        limit = limits.max_output_rows() if max_rows is None else max_rows
        if end / step > limit:
            raise ValueError(f"{end:g} s every {step:g} s is {end / step:.3g} output rows; at "
                             f"most {limit} (a larger output_step, a shorter duration, or "
                             "--max-rows)")
        count = max(1, int(round(end / step)))
        return np.linspace(0.0, end, count + 1)

    def solve(self, duration: float | None = None,
              progress: Callable[[float], None] | None = None,
              max_rows: int | None = None) -> SimulationResult:
        """Run the simulation with the file's solver settings."""
        solver = self.solver
        times = self.times(duration, max_rows)
        if solver["method"] in ("cvodes", "idas"):
            kind = solver["method"]
        else:
            kind = "projection" if solver["projection"] else "solve_ivp"
        result = self.simulator.solve(
            times[[0, -1]], t_eval=times,  # two output times are not a (start, stop) span
            solver=kind,
            method=solver["method"], rtol=solver["rtol"], atol=solver["atol"],
            max_step=solver["max_step"] or np.inf, progress=progress)
        if self.model is not None and result.labels is not None:  # a sweep point has none
            result.labels.describe = self.model.describe
            result.labels.attrs.update(model=self.model.model_name,
                                       model_file=str(self.model.file.path))
        return result


def prepare(model: ModelArtifact) -> PreparedRun:
    """Set up the simulation of a model file's model.

    Raises
    ------
    FileError
        For a missing section, unknown names, controllers that cannot be set up
        and parameters without values, located in the file.
    InitializationError
        When the initial conditions cannot satisfy the constraints.
    """
    loaded = model.file
    settings = loaded.data.get("simulation")
    if not settings:
        raise FileError([loaded.diagnostic((), "the model file has no 'simulation' section "
                                               "(see docs/model_files.md)")])
    motion = model.motion
    simulator = simulator_for(model.numeric, motion, model.values, settings,
                              loaded.path.parent, loaded.diagnostic)
    return PreparedRun(model, settings, simulator, dict(simulator.initial_conditions),
                       None if motion.roll is None else model.numeric.state[motion.roll])


def starts_fallen(roll: str, value: float, limit: float) -> str | None:
    """Why a run whose roll starts at ``value`` cannot start, or None."""
    if abs(value) < limit:
        return None
    return (f"the initial roll {roll} = {value:g} rad is past the fall limit of {limit:g} "
            "rad: the bicycle would start fallen (give a smaller roll, or a larger "
            "simulation.fall.roll_limit, or fall: null for no fall event)")


def simulator_for(numeric: Any, motion: Any, values: dict[sm.Basic, float],
                  settings: dict[str, Any], base_dir: Path,
                  locate: Callable[[tuple, str], Diagnostic],
                  integrations: dict | None = None) -> Simulator:
    """An initialized Simulator for a simulation section: the model-free part of
    `prepare`, also used by sweep workers (``motion`` is an `UprightMotion`;
    ``integrations`` is `Simulator.integrations`, a worker's set-ups of its points).

    Raises
    ------
    FileError
        With diagnostics made by ``locate(key path, message)``.
    InitializationError
        When the initial conditions cannot satisfy the constraints.
    """
    problems: list[Diagnostic] = []
    missing = [s for s in numeric.parameters if s not in values]
    if missing:
        raise FileError([locate(("parameters",), "no value for "
                                f"{', '.join(sorted(map(str, missing)))}; give them in "
                                "parameters.values")])
    states = {symbol_name(s): s for s in numeric.state}
    initial = dict(settings.get("initial_conditions") or {})
    speed = float(initial.pop("forward_speed", 0.0))
    guess = motion.guess(numeric, speed, values)
    for name, value in initial.items():  # the names were checked by build_model
        guess[states[name]] = float(value)
    simulator = Simulator(numeric)
    simulator.constants = values
    simulator.integrations = integrations

    def steady(speed_: float) -> np.ndarray:
        from brim_cli.dynamics import steady_state

        return steady_state(numeric, motion.guess(numeric, speed_, values), values)

    context = SignalContext(numeric, values, base_dir, steady)
    controllers = {}
    for name, entry in (settings.get("inputs") or {}).items():
        try:
            controllers[name] = controller_from_dict(entry)
        except (ControllerError, ValueError) as exc:
            problems.append(locate(("simulation", "inputs", name), str(exc)))
    without = [n for n in context.input_names if n not in controllers]
    if without:
        problems.append(locate(
            ("simulation", "inputs"), f"no controller for the input(s) {', '.join(without)}; "
            "give each one, e.g. {type: constant, value: 0}"))
    for name in list(controllers):
        if name not in context.input_names:
            problems.append(locate(
                ("simulation", "inputs", name),
                f"{name!r} is not an input of the model{suggest(name, context.input_names)} "
                f"(inputs: {', '.join(context.input_names) or 'none'})"))
            controllers.pop(name)
    if problems:
        raise FileError(problems)
    try:
        functions = bind_inputs(controllers, context)
    except ControllerError as exc:
        where = ("simulation", "inputs", exc.input_name) if exc.input_name else \
            ("simulation", "inputs")
        if exc.input_name and exc.key:
            where = (*where, exc.key)
        raise FileError([locate(where, str(exc))]) from None
    simulator.inputs = {r: functions[symbol_name(r)] for r in numeric.inputs}
    simulator.initial_conditions = guess
    fall = settings.get("fall", {})
    if fall is not None and motion.roll is not None:
        limit = float((fall or {}).get("roll_limit", 1.0))
        index = motion.roll
        roll = symbol_name(numeric.state[index])
        fallen = starts_fallen(roll, float(guess.get(numeric.state[index], 0.0)), limit)
        if fallen:
            raise FileError([locate(
                ("simulation", "initial_conditions", roll) if roll in initial else
                ("simulation", "fall", "roll_limit"), fallen)])
        simulator.events = [("fell", lambda t, x: limit - abs(x[index]))]
    simulator.initialize()
    # Evaluate every input once at the start: inputs that read each other in a loop
    # are a problem of the file, found before any integration.
    for name, function in functions.items():
        try:
            function(0.0, simulator.x0)
        except ControllerError as exc:
            raise FileError([locate(("simulation", "inputs", name), str(exc))]) from None
        except (ArithmeticError, ValueError):
            pass  # reported by the solver, with the time
    return simulator


def _plots(folder: Path, columns: list[str], table: np.ndarray, run: PreparedRun,
           options: Any = None, figures: tuple[str, ...] | None = None) -> list[str]:
    """The figures of a run (`brim_cli.simulation.plots.simulation_figures`; ``figures``
    by name, all by default), with the ``options`` (a `PlotOptions`) of
    ``--plot-format``, ``--dpi`` and ``--angles``."""
    from brim_cli.simulation.plots import FIGURES, simulation_figures

    return simulation_figures(folder, columns, table, run, options,
                              figures=FIGURES if figures is None else figures)


def _animation(folder: Path, run: PreparedRun, result: SimulationResult,
               fps: float, notes: list[str]) -> list[str]:
    history = run.simulator.input_history(result.t, result.x)
    return write_animation(folder, run.model, run.simulator.numeric, result.t, result.x,
                           history, fps, notes, keep_drawing=True)


def write_animation(folder: Path, model: ModelArtifact, numeric: Any, t: np.ndarray,
                    x: np.ndarray, inputs: np.ndarray, fps: float, notes: list[str],
                    keep_drawing: bool = False) -> list[str]:
    """The 3D animation of a trajectory: ``animation.gif`` (and ``animation.mp4``
    with ffmpeg) in ``folder``; returns the file names.

    ``model`` gives the drawing and the parameter values, ``t`` the times (n_t,),
    ``x`` the states (n_states, n_t) and ``inputs`` the inputs (n_inputs, n_t), both
    interpolated linearly between the times. Notes on what could not be drawn are
    appended to ``notes``. A model with a ``drawing`` (read from its prepared record,
    or made by an earlier run) is drawn from it; otherwise from its component tree,
    and with ``keep_drawing`` the drawing made is kept as ``model.drawing``
    (`Plotter.drawing_record`) for the model's record.
    """
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from brim_cli.simulation.plotter import model_plotter, write_gif

    values = model.values
    parameters = sorted(values, key=str)
    p = [values[s] for s in parameters]
    figure, ax = plt.subplots(subplot_kw={"projection": "3d"}, figsize=(7, 6))
    plotter = model_plotter(model, numeric, ax, keep_drawing=keep_drawing)
    if plotter.skipped:
        notes.append("animation: parts that need values for "
                     f"{', '.join(plotter.skipped)} are not drawn")
    history = np.asarray(inputs, dtype=float).reshape(len(numeric.inputs), len(t))
    if len(t) > 1:
        def linear(rows: np.ndarray) -> Callable[[Any], np.ndarray]:
            # np.interp row by row: scipy.interpolate costs 0.3 s or more to import
            return lambda at: np.array([np.interp(at, t, row) for row in rows]).reshape(
                len(rows), np.size(at))

        state_at = linear(x)
        input_at = linear(history) if len(history) else (lambda t: [])
    else:  # pragma: no cover - a run stopped at once
        def state_at(t: Any) -> np.ndarray:
            return np.repeat(x[:, :1], np.size(t), axis=1)

        def input_at(t: Any) -> np.ndarray:
            return np.repeat(history[:, :1], np.size(t), axis=1)
    frames = np.arange(t[0], t[-1] + 1e-9, 1.0 / fps)
    extent = plotter.extent(x[:, ::max(1, len(t) // 50)], history[:, 0]
                            if len(history) else [], p)
    # The view follows the model; the ground grid covers the whole path.
    size = float(np.max(np.abs(extent[2])))
    half = max(1.0, 0.75 * size + 0.3)
    plotter.ground_grid((extent[0, 0] - half, extent[0, 1] + half),
                        (extent[1, 0] - half, extent[1, 1] + half), step=0.5)
    ax.set_zlim(0.05, -2 * half + 0.05)  # z points down: the ground at the bottom
    ax.set_box_aspect((1, 1, 1), zoom=1.3)
    figure.subplots_adjust(left=0, right=1, bottom=0, top=1)
    ax.view_init(19, 14)
    ax.set_axis_off()
    # Every frame drawn once, straight from the canvas (matplotlib's FuncAnimation draws
    # each frame twice when saving and its PillowWriter makes a palette per frame).
    states = state_at(frames)
    drawn = input_at(frames) if len(history) else np.zeros((0, len(frames)))
    gif = list(plotter.render_frames(frames, states, drawn, p, follow=half, dpi=70))
    write_gif(folder / "animation.gif", gif, fps)
    written = ["animation.gif"]
    if shutil.which("ffmpeg"):
        try:
            _write_mp4(folder / "animation.mp4", plotter, frames, states, drawn, p, half, fps)
            written.append("animation.mp4")
        except Exception:  # noqa: BLE001 - a broken ffmpeg is not fatal; the GIF is there
            pass
    plt.close(figure)
    return written


def _write_mp4(path: Path, plotter: Any, frames: np.ndarray, states: np.ndarray,
               inputs: np.ndarray, p: list[float], half: float, fps: float) -> None:
    """The animation as MP4 through ffmpeg, at a higher resolution than the GIF."""
    import subprocess

    figure = plotter.ax.figure
    figure.set_dpi(100)
    width, height = figure.canvas.get_width_height()
    command = ["ffmpeg", "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
               "-s", f"{width}x{height}", "-r", f"{fps:g}", "-i", "-", "-vcodec", "h264",
               "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", str(path)]
    with subprocess.Popen(command, stdin=subprocess.PIPE) as encoder:
        assert encoder.stdin is not None
        for rgb in plotter.render_frames(frames, states, inputs, p, follow=half):
            encoder.stdin.write(rgb.tobytes())
        encoder.stdin.close()
    if encoder.returncode:
        raise RuntimeError(f"ffmpeg exited with {encoder.returncode}")


# Drawn beside the animation by this process, not by the plots' child: the ground track
# draws the model as the animation does (its drawing made or compiled once more), and
# the child's other figures take about as long as the animation alone.
BESIDE_THE_ANIMATION = ("ground_track",)


def _plots_in_background(folder: Path, columns: list[str], table: np.ndarray,
                         run: PreparedRun, options: Any = None) -> forked.Job | None:
    """The plots but `BESIDE_THE_ANIMATION` drawn by a forked child (None where there is
    no fork, or one core)."""
    from brim_cli.simulation.plots import FIGURES

    figures = tuple(f for f in FIGURES if f not in BESIDE_THE_ANIMATION)
    return forked.start(lambda: _plots(folder, columns, table, run, options, figures))


def write_exports(folder: Path, labelled: LabelledTable) -> list[str]:
    """``trajectory.nc`` (NetCDF-3 with CF attributes, read by ``xarray.open_dataset``)
    and ``trajectory.mat`` (MATLAB) of a labelled table in ``folder``; returns the
    file names."""
    files = {"trajectory.nc": labelled.netcdf_bytes(), "trajectory.mat": labelled.mat_bytes()}
    for name, data in files.items():
        (folder / name).write_bytes(data)
    return list(files)


class OutputError(RuntimeError):
    """Some outputs (plots, animation) could not be made; ``written`` are the others."""

    def __init__(self, message: str, written: list[str]) -> None:
        super().__init__(message)
        self.written = written


def write_results(folder: str | Path, run: PreparedRun, result: SimulationResult, *,
                  animation: bool = True, plots: bool = True,
                  progress: Callable[[str], None] | None = None,
                  plot_options: Any = None) -> list[str]:
    """Make the results in ``folder`` (an empty scratch folder); returns the file names.

    ``brim simulate`` gives a scratch folder beside its output folder and moves
    the files into place only when this returns (`brim_cli.cli.common.StagedOutputs`),
    so a run that fails leaves earlier results untouched. Notes on what could
    not be drawn go to ``progress`` and into metadata.json. ``plot_options`` (a
    `brim_cli.simulation.figures.PlotOptions`) chooses the plots' format,
    resolution and angle unit.

    Raises
    ------
    OutputError
        When the plots or the animation could not be made; the trajectory, the
        metadata (with the reason) and the other outputs are made, and
        ``written`` names them.
    """
    import brim_cli

    scratch = Path(folder)
    scratch.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    notes: list[str] = []
    model = run.model
    labelled = labelled_table(run.simulator, result, model.describe, {
        "title": f"Simulation of {model.model_name}", "model": model.model_name,
        "model_file": str(model.file.path), "model_hash": model.key})
    columns, table = labelled.columns, labelled.table
    files = {"trajectory.csv": csv_text(columns, table)}
    for name, text in files.items():
        (scratch / name).write_text(text, encoding="utf-8")
    made = list(files)
    failures: list[str] = []
    # trajectory.nc and trajectory.mat need scipy.io (0.3 s to import): beside the
    # drawings in a forked copy, where there is one.
    exports = forked.start(lambda: write_exports(scratch, labelled))

    def optional(what: str, make: Callable[[], list[str]]) -> list[str]:
        # Pictures are worth less than the simulation: a failure to draw keeps the rest.
        try:
            return make()
        except Exception as exc:  # noqa: BLE001 - reported, and the exit code says so
            failures.append(f"the {what} could not be made: {type(exc).__name__}: {exc}")
            return []

    settings = run.settings
    animate = animation and settings.get("animation", {}).get("enabled", True)
    # The plots and the animation are independent drawings of about the same cost: with
    # both, the plots are drawn by a forked copy of this process, beside the animation.
    background = _plots_in_background(scratch, columns, table, run, plot_options) \
        if plots and animate else None
    if plots and not animate and model.drawing is None and model.built is not None:
        # The ground track draws the model: its drawing is made here, as the animation
        # would make it, so that the model's record keeps it for the next run.
        from brim_cli.simulation.plotter import model_plotter

        def keep_the_drawing() -> list[str]:
            model_plotter(model, run.simulator.numeric, None, keep_drawing=True)
            return []  # no file: the drawing goes into the model's record

        optional("plots", keep_the_drawing)
    try:
        if plots and background is None:
            made += optional("plots", lambda: _plots(scratch, columns, table, run,
                                                     plot_options))
        if animate:
            fps = float(settings.get("animation", {}).get("fps", 25.0))
            drawn = optional("animation", lambda: _animation(scratch, run, result, fps, notes))
        if background is not None:
            made += optional("plots", lambda: _plots(scratch, columns, table, run,
                                                     plot_options, BESIDE_THE_ANIMATION))
            made += optional("plots", background.join)
        if animate:
            made += drawn
        made += optional("labelled exports", lambda: write_exports(scratch, labelled)
                         if exports is None else exports.join())
    finally:
        for job in (background, exports):
            if job is not None:
                job.stop()
    notes += failures
    metadata = {
        "model_file": str(model.file.path), "model": model.model_name,
        "model_hash": model.key,
        "versions": {"brim_cli": brim_cli.__version__, "sympy": sm.__version__,
                     "numpy": np.__version__, "python": platform.python_version()},
        "status": result.status, "complete": result.complete, "message": result.message,
        "events": result.events,
        "t_start": float(result.t[0]), "t_end": float(result.t[-1]),
        "duration_requested": float(settings["duration"]),
        "solver": run.solver,
        "output_step": float(settings.get("output_step", 0.01)),
        "initial_state": {symbol_name(s): v for s, v in
                          zip(run.simulator.numeric.state, run.simulator.x0.tolist())},
        "parameters": {str(k): v for k, v in sorted(model.values.items(), key=str)},
        "inputs": settings.get("inputs", {}),
        "integration": {"solver": result.solver, "path": result.path,
                        "steps": result.steps, "note": result.note, "native": result.native,
                        "constraint_residual_before_consistent_outputs": result.raw_residual,
                        "algebraic_states": result.algebraic_states},
        "rhs_evaluations": result.evaluations, "max_constraint_residual": result.max_residual,
        "wall_time_s": {"simulation": round(result.wall_time, 3),
                        "outputs": round(time.perf_counter() - start, 3),
                        **{k: round(v, 3) for k, v in model.timings.items()}},
        "derived_from_cache": model.from_cache,
        "files": [*made, "metadata.json"],
        "notes": notes,
        "columns": labelled.column_records(),
    }
    (scratch / "metadata.json").write_text(json.dumps(metadata, indent=2) + "\n",
                                           encoding="utf-8")
    made.append("metadata.json")
    for note in notes:
        if progress is not None:
            progress(note)
    if failures:
        raise OutputError("; ".join(failures), made)
    return made
