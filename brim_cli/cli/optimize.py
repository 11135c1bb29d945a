"""``brim optimize``: trajectory optimization of a model file's ``optimization:`` section."""

from __future__ import annotations

import json
import math
import time
from typing import Annotated, Any

import numpy as np
import typer

from brim_cli.cli.common import (
    Findings, MetadataJson, NoAnimation, NoCache, NoPlots, SimulationStopped, StagedOutputs, app,
    check_input_file, check_output_folder, handle_errors, open_model, progress)
from brim_cli.cli.plot_options import Angles, Dpi, PlotFormat, plot_options

__all__ = ["optimize"]


def _csv(columns: list[str], rows: np.ndarray) -> str:
    lines = [",".join(columns)]
    lines += [",".join(repr(float(v)) for v in row) for row in rows]
    return "\n".join(lines) + "\n"


def _finite(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def solution_tables(solution: Any) -> dict[str, str]:
    """``solution.csv`` (t, states, inputs, the constraint residual) and ``inputs.csv``
    (t and the optimized inputs, readable by a time_series controller)."""
    t = solution.t[:, None]
    columns = ["t", *solution.state_names, *solution.input_names, "constraint_residual"]
    table = np.hstack([t, solution.x.T, solution.r.T, solution.residuals[:, None]])
    free = [solution.input_names.index(n) for n in solution.free_inputs]
    inputs = np.hstack([t, solution.r[free].T])
    return {"solution.csv": _csv(columns, table),
            "inputs.csv": _csv(["t", *solution.free_inputs], inputs)}


def solution_metadata(file: str, fp: Any, solution: Any, timings: dict[str, float],
                      guess: Any, replay: dict[str, Any] | None) -> dict[str, Any]:
    problem = fp.problem
    duration = float(solution.t[-1])
    # backward Euler without a consistent start (as opty) imposes nothing at node 0, and
    # node 1's dependent rates are differences from node 0: both are reported apart
    first = 2 if problem.collocation == "backward_euler" and not problem.consistent_start \
        else 0
    tracking = {}
    for entry in fp.tracking:
        integral = solution.integrals[entry["name"]]
        tracking[entry["name"]] = {
            "signal": entry["signal"], "integral": integral,
            "rms_error": math.sqrt(max(integral, 0.0) / duration)}
    return {
        "file": file,
        "status": solution.status,
        "objective": solution.objective,
        "objective_terms": solution.objective_terms,
        "integrals": solution.integrals,
        "tracking": tracking,
        "iterations": solution.iterations,
        "max_constraint_violation": solution.max_violation,
        "max_constraint_residual": float(np.max(solution.residuals[first:], initial=0.0)),
        "max_imposed_constraint_residual": float(np.max(solution.imposed_residuals[first:],
                                                        initial=0.0)),
        "start_constraint_residual": float(np.max(solution.residuals[:max(first, 1)])),
        "ipopt_message": solution.message,
        "duration": duration,
        "nodes": problem.nodes,
        "collocation": problem.collocation,
        "consistent_start": problem.consistent_start,
        "hessian": problem.hessian,
        "free_inputs": solution.free_inputs,
        "initial_guess": guess.source,
        "native_code": getattr(problem, "native_functions", []),
        "wall_times": {k: round(v, 4) for k, v in timings.items()},
        "replay": replay,
        "units": "SI (m, rad, s, N, N m)",
    }


@app.command()
@handle_errors
def optimize(
    file: Annotated[str, typer.Argument(help="Model file with an 'optimization' section.")],
    output: Annotated[str, typer.Option("--output", "-o", help="Folder for the results.")],
    replay: Annotated[bool, typer.Option("--replay", help="Simulate the optimal inputs "
                                         "forward and report the departure.")] = False,
    no_cache: NoCache = False,
    no_animation: NoAnimation = False,
    no_plots: NoPlots = False,
    plot_format: PlotFormat = "png",
    dpi: Dpi = 150,
    angles: Angles = "rad",
    as_json: MetadataJson = False,
) -> None:
    """Solve a model file's optimal control problem with IPOPT (direct collocation).

    Writes solution.csv, inputs.csv, metadata.json, plots and an animation. Exit
    codes: 0 solved; 1 an invalid file, or IPOPT did not converge or found the
    problem infeasible (what it reached is written, marked in metadata.json);
    2 the problem cannot start (nothing is written); 130 interrupted.
    """
    from brim_cli.model_files import FileError
    from brim_cli.optimal_control.model_file import problem_from_file
    from brim_cli.optimal_control.problem import ProblemError

    figures = plot_options(plot_format, dpi, angles)
    check_input_file(file)
    check_output_folder(output, inputs=(file,))
    timings: dict[str, float] = {}
    start = time.perf_counter()
    # the symbolic model: the animation draws its component tree
    derived = open_model(file, use_cache=not no_cache)
    timings["model"] = time.perf_counter() - start
    unchanged = f"nothing was written to {output}"
    try:
        start = time.perf_counter()
        fp = problem_from_file(derived)
        guess = fp.make_guess()
        timings["initial_guess"] = time.perf_counter() - start
    except FileError as exc:
        for diagnostic in exc.diagnostics:
            print(diagnostic)
        raise Findings(f"{file}: {len(exc.diagnostics)} problem(s); {unchanged}") from None
    problem = fp.problem
    progress(f"{problem.nodes} nodes, {problem.collocation}, inputs "
             f"{', '.join(problem.free_inputs) or 'none'}; guess from {guess.source}")

    def report(iteration: int, objective: float, infeasibility: float) -> None:
        progress(f"iteration {iteration:4d}  objective {objective:.6e}  "
                 f"infeasibility {infeasibility:.2e}")

    try:
        solution = problem.solve(guess, progress=report)
    except ProblemError as exc:
        print(derived.file.diagnostic(("optimization", *exc.key), str(exc)))
        raise SimulationStopped(f"{file}: the problem cannot start; {unchanged}", 2) from None
    for key in ("compile", "transcription", "nlp_setup", "ipopt", "results"):
        if key in problem.timings:
            timings[key] = problem.timings[key]
    progress(f"{solution.status} ({solution.message}) after {solution.iterations} "
             f"iterations: objective {solution.objective:.6e}, largest violation "
             f"{solution.max_violation:.1e}, {timings['ipopt']:.1f} s in IPOPT")
    replayed, replay_result = None, None
    if replay:
        from brim_cli.optimal_control.replay import replay as run_replay

        start = time.perf_counter()
        replay_result = run_replay(derived.numeric, derived.values, solution)
        timings["replay"] = time.perf_counter() - start
        replayed = replay_result.summary()
        progress(f"replay from node {replay_result.start_node}: {replay_result.status}; "
                 f"largest departure {replay_result.max_deviation:.3g} "
                 f"({replay_result.max_deviation_state}), at the end "
                 f"{replay_result.final_deviation:.3g} ({replay_result.final_deviation_state})")
    with StagedOutputs(output) as outputs:
        for name, text in solution_tables(solution).items():
            outputs.add(name, text)
        notes: list[str] = []
        if not (no_plots and no_animation):
            from brim_cli.optimal_control.outputs import write_figures

            tracking = [{"name": e["name"], "signal": e["signal"],
                         "target": _target_values(problem, solution, e["target"]),
                         "against": e["against"]} for e in fp.tracking]
            start = time.perf_counter()
            try:
                made, notes = write_figures(outputs.scratch, solution, derived,
                                            derived.numeric, tracking, replay=replay_result,
                                            plots=not no_plots, animation=not no_animation,
                                            options=figures)
                for name in made:
                    outputs.path(name)
            except Exception as exc:  # noqa: BLE001 - the solution is written regardless
                notes.append(f"the figures could not be made: {type(exc).__name__}: {exc}")
            timings["figures"] = time.perf_counter() - start
        metadata = solution_metadata(file, fp, solution, timings, guess, replayed)
        metadata["notes"] = notes
        text = json.dumps(metadata, indent=2, default=_finite) + "\n"
        outputs.add("metadata.json", text)
        written = outputs.commit()
    for path in written:
        progress(f"wrote {path}")
    if as_json:
        print(text, end="")
    if solution.status != "solved":
        raise SimulationStopped(f"IPOPT did not solve the problem ({solution.message}); what "
                                "it reached is written, marked in metadata.json", 1)


def _target_values(problem: Any, solution: Any, target: Any) -> np.ndarray:
    """A tracking target at the nodes of a solution."""
    import casadi as ca

    from brim_cli.optimal_control.problem import Signals

    t = ca.SX.sym("t")
    x = ca.SX.sym("x", len(problem.state_names))
    r = ca.SX.sym("r", len(problem.input_names))
    signals = Signals({"t": t, **{n: x[i] for i, n in enumerate(problem.state_names)},
                       **{n: r[i] for i, n in enumerate(problem.input_names)}})
    function = ca.Function("target", [t, x, r], [ca.SX(target(signals))])
    values = function.map(len(solution.t))(solution.t[None, :], solution.x, solution.r)
    return np.asarray(values, dtype=float).reshape(-1)



