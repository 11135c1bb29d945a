"""``brim sweep`` and ``brim plot-sweep``: many points of one derived model."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Annotated

import typer

from brim_cli import limits
from brim_cli.cli.common import (
    Findings, UsageError, app, check_input_file, check_output_folder, handle_errors,
    NoCache, open_model, progress, progress_bars, write_outputs)

__all__ = ["plot_sweep", "sweep"]


def _plots(folder: str) -> list[str]:
    from brim_cli.sweeps.plots import sweep_figures

    try:
        figures = sweep_figures(folder)
    except (OSError, ValueError, KeyError, TypeError, IndexError, AttributeError) as exc:
        raise UsageError(f"cannot draw the sweep in {folder}: its sweep.json or points/ are "
                         f"not those of 'brim sweep' ({type(exc).__name__}: {exc}); run the "
                         "sweep again into a new folder") from None
    return write_outputs(folder, figures, inside=True) if figures else []


def _check_scheduler_address(address: str) -> None:
    """Refuse a --scheduler that is no address before any work (it would only time out)."""
    from urllib.parse import urlsplit

    if address.startswith("inproc://"):
        return
    text = address if "://" in address else f"tcp://{address}"
    try:
        parts = urlsplit(text)
        port = parts.port
    except ValueError as exc:
        raise UsageError(f"--scheduler {address!r} is not an address: {exc} (e.g. "
                         "tcp://10.0.0.5:8786)") from None
    if parts.scheme not in ("tcp", "tls", "ws", "wss", "inproc", "ucx") or not parts.hostname \
            or port is None:
        raise UsageError(f"--scheduler {address!r} is not an address such as "
                         "tcp://10.0.0.5:8786 (a protocol, a host and a port)")


def _check_simulation_starts(payload, point, model) -> None:
    """Set up the first point's simulation: a problem of the file (a controller that
    cannot be bound, a bad time series) is refused before any point runs or is written.
    A point whose initial conditions cannot be met is a result (a failed point)."""
    from brim_cli.simulation.run import simulator_for

    try:
        simulator_for(payload.numeric, payload.motion, payload.values_for(point.parameters),
                      point.simulation, Path(payload.base_dir), model.file.diagnostic)
    except (ValueError, ArithmeticError):
        pass  # the point fails when it runs, recorded with its error


@app.command("sweep")
@handle_errors
def sweep(
    file: Annotated[str, typer.Argument(help="Model file with a 'sweep' section.")],
    output: Annotated[str, typer.Option("--output", "-o", help="Folder for the results.")],
    workers: Annotated[int | None, typer.Option(
        help="Local worker processes (default: one per CPU; 0: in this process).")] = None,
    scheduler: Annotated[str | None, typer.Option(
        help="Address of a Dask scheduler (e.g. tcp://10.0.0.5:8786) to run the points on "
        "its workers instead.")] = None,
    scheduler_timeout: Annotated[float, typer.Option(
        "--scheduler-timeout", help="Seconds to wait for the Dask scheduler.")] = 10.0,
    max_points: Annotated[int | None, typer.Option(
        "--max-points", help="Refuse sweeps with more points than this (default "
        "$BRIM_MAX_SWEEP_POINTS, else 100000).")] = None,
    retry_failed: Annotated[bool, typer.Option(
        "--retry-failed", help="Compute the points that failed before again.")] = False,
    no_plots: Annotated[bool, typer.Option("--no-plots", help="Skip the pictures.")] = False,
    no_cache: NoCache = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print the counts as JSON.")]
    = False,
) -> None:
    """Run a model file's sweep: eigenvalues or simulations at many points.

    The equations are derived once (or taken from the cache); workers get them
    once and compute only numbers. Each finished point is written at once to
    DIR/points/, so an interrupted sweep resumes where it stopped; a point that
    fails is recorded with its error and the sweep goes on. DIR/summary.csv has
    one row per point; the pictures show the stability map or the metrics.
    Exit codes: 0 all points done, 1 some failed (see summary.csv) or an invalid
    file, 2 usage errors, 130 interrupted.
    """
    from brim_cli.dynamics.stability import NoForwardSpeedError
    from brim_cli.model_files import FileError
    from brim_cli.pipeline import remember
    from brim_cli.sweeps import (
        SweepError, manifest_for, payload_for, plan_sweep, run_sweep)

    import math
    import os

    cpus = os.cpu_count() or 1
    if workers is not None and workers < 0:
        raise UsageError(f"--workers must be 0 or more, not {workers}")
    if workers is not None and workers > 4 * cpus:
        raise UsageError(f"--workers {workers} is more than 4 per CPU (this machine has "
                         f"{cpus}); at most {4 * cpus}, or run on a Dask cluster "
                         "(--scheduler)")
    if workers is not None and scheduler is not None:
        raise UsageError("give --workers or --scheduler, not both")
    if not (math.isfinite(scheduler_timeout) and 0 < scheduler_timeout <= 3600):
        raise UsageError(f"--scheduler-timeout must be a number of seconds between 0 and "
                         f"3600, not {scheduler_timeout}")
    if max_points is not None and max_points < 1:
        raise UsageError(f"--max-points must be 1 or more, not {max_points}")
    limits.set_limits(sweep_points=max_points)
    if scheduler is not None:
        _check_scheduler_address(scheduler)
    check_input_file(file)
    check_output_folder(output, inputs=(file,))
    start = time.perf_counter()
    # the values of every symbol by name: a record with a simulation part, which any
    # brim simulate or brim sweep run of the file writes (see brim_cli.pipeline)
    model = open_model(file, "simulation", use_cache=not no_cache)
    try:
        plan = plan_sweep(model)
        payload = payload_for(model, plan)
        if plan.compute == "simulation" and plan.points:
            _check_simulation_starts(payload, plan.points[0], model)
        remember(model)  # the file and its model are fine: the next run needs no model
    except FileError as exc:
        for diagnostic in exc.diagnostics:
            print(diagnostic)
        raise Findings(f"{file}: {len(exc.diagnostics)} problem(s)") from None
    except NoForwardSpeedError as exc:
        raise UsageError(f"{exc}; an eigenvalue sweep varies the forward speed") from None
    where = f"the Dask cluster at {scheduler}" if scheduler else (
        "this process" if workers == 0 else f"{workers or 'one per CPU'} local worker(s)")
    progress(f"{len(plan.points)} point(s) of {plan.compute} over "
              f"{', '.join(plan.variables)} on {where} "
              f"({time.perf_counter() - start:.1f} s to set up)")
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, \
        TimeElapsedColumn

    with Progress(TextColumn("points"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), console=Console(stderr=True), transient=True,
                  disable=not progress_bars()) as bar:
        task = bar.add_task("points", total=len(plan.points))

        def advance(record: dict, done: int, total: int) -> None:
            bar.update(task, completed=done)
            if record["status"] == "failed":
                bar.console.print(f"point {record['index']} ({record['id']}) failed: "
                                  f"{record.get('error', '')}")

        try:
            outcome = run_sweep(plan, payload, output, manifest_for(model, plan),
                                workers=workers, scheduler=scheduler,
                                retry_failed=retry_failed, on_point=advance,
                                scheduler_timeout=scheduler_timeout)
        except SweepError as exc:
            raise UsageError(str(exc)) from None
    written = [] if no_plots or outcome.interrupted else _plots(output)
    for path in written:
        progress(f"wrote {path}")
    counts = {"points": outcome.total, "done_before": outcome.skipped,
              "computed": outcome.computed, "failed": outcome.failed,
              "interrupted": outcome.interrupted,
              "summary": str(Path(output) / "summary.csv"),
              "wall_time_s": round(time.perf_counter() - start, 3)}
    if as_json:
        print(json.dumps(counts))
    else:
        print(f"{outcome.total} point(s): {outcome.skipped} done before, {outcome.computed} "
              f"computed now ({outcome.failed} failed) in {counts['wall_time_s']:.1f} s; "
              f"results in {counts['summary']}")
    if outcome.interrupted:
        print("brim sweep: interrupted; run the same command again to finish",
              file=sys.stderr)
        raise typer.Exit(130)
    if outcome.failed:
        raise typer.Exit(1)


@app.command("plot-sweep")
@handle_errors
def plot_sweep(
    folder: Annotated[str, typer.Argument(help="Output folder of 'brim sweep'.")],
) -> None:
    """Draw the pictures of a sweep again from its output folder."""
    if not Path(folder).is_dir():
        raise UsageError(f"{folder} is not a folder; give the output folder of 'brim sweep'")
    if not (Path(folder) / "sweep.json").is_file():
        raise UsageError(f"{folder} is not the output folder of 'brim sweep' (no sweep.json)")
    written = _plots(folder)
    if not written:
        raise UsageError(f"{folder}: no finished points to draw")
    for path in written:
        print(f"wrote {path}")
