"""``brim eig`` and ``brim linearize``: stability of upright motion against speed.

Both take a model file (any model with a forward speed) or, for ``eig``
without a file, the Whipple bicycle with a bundled parameter set. The work is
done by `brim_cli.dynamics.stability`, which notebooks use directly.
"""

from __future__ import annotations

import csv
import io
import json
import math
import sys
import time
from pathlib import Path
from typing import Annotated, Any

import typer

from brim_cli import limits
from brim_cli.cli.common import (
    Findings, NoCache, UsageError, app, check_input_file, check_output_folder, finite, handle_errors,
    open_model, parse_speeds, progress, write_outputs)

__all__ = ["eig", "linearize"]


def _bundled_whipple(bicycle: str, rider: str | None, data: str | None) -> tuple:
    """The Whipple bicycle with a bundled (or given) parameter set."""
    import sympy as sm

    import brim_cli as bc
    from brim_cli.dynamics import form_eoms

    from brim_cli.parameters.values import gravity_given

    start = time.perf_counter()
    bike = bc.default_whipple_bicycle("bicycle")
    bike.define_all()
    try:
        parameters = bc.load_bicycle(bicycle, rider=rider, path=data)
        values = bike.get_param_values(parameters, include_rider=True)
    except bc.BicycleParameterError as exc:
        raise UsageError(str(exc)) from None
    system = bike.to_system()
    g = sm.Symbol("g")
    system.apply_uniform_gravity(-g * bike.ground.get_normal())
    progress(f"defined the Whipple bicycle ({time.perf_counter() - start:.1f} s)")
    start = time.perf_counter()
    numeric = form_eoms(system).compile()
    progress(f"formed and compiled its equations of motion "
              f"({time.perf_counter() - start:.1f} s)")
    given = gravity_given(parameters)
    values[g] = 9.81 if given is None else given
    progress(f"gravity g = {values[g]:g} m/s^2 ("
             + ("default" if given is None else f"from the {bicycle} data set") + ")")
    return bike, numeric, values, g


def _linear_model(file: str | None, bicycle: str = "Benchmark", rider: str | None = None,
                  data: str | None = None, need: str = "symbolic", *,
                  use_cache: bool = True) -> tuple:
    """``(model, numeric, values, gravity symbol, description, artifact)``; the model
    must move.

    A model file's model comes from `brim_cli.pipeline.open_model` with ``need``
    (``brim eig`` asks for ``"motion"``: a file that went through before is read from
    its prepared record), and ``artifact`` is that `ModelArtifact`, to be recorded
    once the command has gone through; ``model`` is then the model's root when it was
    built, else its `UprightMotion`. Without a file: the bundled Whipple bicycle, and
    ``artifact`` is None.
    """
    from brim_cli.dynamics.stability import NoForwardSpeedError, forward_speed_symbol

    artifact = None
    if file is not None:
        artifact = open_model(file, need, use_cache=use_cache)
        numeric, values, gravity = artifact.numeric, artifact.values, artifact.gravity
        missing = sorted(str(s) for s in numeric.parameters if s not in values)
        if missing:
            print(artifact.file.diagnostic(("parameters",), f"no value for "
                                           f"{', '.join(missing)}; give them in "
                                           "parameters.values"))
            raise Findings(f"{file}: 1 problem(s)")
        where = f"{artifact.model_type} {artifact.model_name!r} from {file}"
        if artifact.built is None:  # read from its record, which has a forward speed
            return artifact.motion, numeric, values, gravity, where, artifact
        model = artifact.built.root
    else:
        model, numeric, values, gravity = _bundled_whipple(bicycle, rider, data)
        where = "Whipple bicycle (Moore), parameters: " + bicycle + (
            f" with rider {rider} (lumped into the rear frame)" if rider else "")
    try:
        forward_speed_symbol(model)
    except NoForwardSpeedError as exc:
        raise UsageError(f"{exc}; 'brim eig' and 'brim linearize' vary the forward "
                         "speed") from None
    return model, numeric, values, gravity, where, artifact


def _inputs(numeric: Any, given: list[str] | None) -> dict:
    """``--input NAME=VALUE`` options as input values; the others are 0 (and said so)."""
    from brim_cli.naming import symbol_name
    from brim_cli.model_files.loader import suggest

    by_name = {symbol_name(r): r for r in numeric.inputs}
    values = {}
    for text in given or []:
        name, equals, number = text.partition("=")
        name = name.strip()
        if not equals:
            raise UsageError(f"--input {text!r}: give NAME=VALUE, e.g. --input lean_k=50")
        if name not in by_name:
            raise UsageError(f"--input {text!r}: {name!r} is not an input of the model"
                             f"{suggest(name, by_name)} (inputs: {', '.join(by_name) or 'none'})")
        if by_name[name] in values:
            raise UsageError(f"--input {text!r}: {name!r} is given twice")
        try:
            value = float(number)
        except ValueError:
            raise UsageError(f"--input {text!r}: {number.strip()!r} is not a number") from None
        if not math.isfinite(value):
            raise UsageError(f"--input {text!r}: the value of {name!r} must be a finite "
                             f"number, not {number.strip()}")
        values[by_name[name]] = value
    zero = [n for n, r in by_name.items() if r not in values]
    if zero:
        progress(f"inputs held at 0: {', '.join(zero)} (set them with --input NAME=VALUE)")
    return values


def _format_eigenvalues(values: Any, names: list[str]) -> str:
    parts = []
    for e, name in zip(values, names):
        label = f" ({name})" if name else ""
        if abs(e.imag) < 1e-9:
            parts.append(f"{e.real:10.5f}{label}")
        elif e.imag > 0:
            parts.append(f"{e.real:10.5f} +- {e.imag:.5f}i{label}")
    return "  ".join(parts)


def _figure_png(draw: Any) -> bytes:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    figure, ax = plt.subplots(figsize=(9, 5.5))
    draw(ax)
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=110)
    plt.close(figure)
    return buffer.getvalue()


def _mat_bytes(data: dict[str, Any]) -> bytes:
    """A MATLAB .mat file (version 5) holding ``data``."""
    from scipy.io import savemat

    buffer = io.BytesIO()
    savemat(buffer, data, long_field_names=True, do_compression=True, oned_as="column")
    return buffer.getvalue()


def _eigenvalues_mat(sweep: Any, where: str) -> bytes:
    """The sweep for MATLAB: ``speeds`` (n x 1), ``eigenvalues`` (n x m, complex, NaN
    where a speed has fewer), ``modes`` (n x m cell of names), ``states``,
    ``stable``, ``weave_speed`` and ``capsize_speed`` (NaN: none found)."""
    import numpy as np

    from brim_cli.naming import symbol_name

    width = max((len(e) for e in sweep.eigenvalues), default=0)
    values = np.full((len(sweep.speeds), width), np.nan, dtype=complex)
    modes = np.empty((len(sweep.speeds), width), dtype=object)
    modes[:] = ""
    for i, (row, names) in enumerate(zip(sweep.eigenvalues, sweep.modes)):
        values[i, :len(row)] = row
        modes[i, :len(names)] = names
    nan = float("nan")
    return _mat_bytes({
        "model": where, "speeds": np.asarray(sweep.speeds, dtype=float),
        "eigenvalues": values, "modes": modes,
        "states": np.array([symbol_name(s) for s in sweep.states], dtype=object),
        "stable": sweep.stable(),
        "weave_speed": nan if sweep.weave_speed is None else float(sweep.weave_speed),
        "capsize_speed": nan if sweep.capsize_speed is None else float(sweep.capsize_speed)})


@app.command("eig")
@handle_errors
def eig(
    file: Annotated[str | None, typer.Argument(
        help="Model file; without it, the Whipple bicycle with --bicycle/--rider.")] = None,
    speeds: Annotated[str, typer.Option(help="start:stop:step (m/s) or a list.")] = "0:10:1",
    bicycle: Annotated[str, typer.Option(help="Bundled bicycle, e.g. Benchmark, Browser "
                                         "(without a model file).")] = "Benchmark",
    rider: Annotated[str | None, typer.Option(
        help="Rider lumped into the rear frame, e.g. Jason (without a model file).")] = None,
    data: Annotated[str | None, typer.Option(
        help="A BicycleParameters data folder instead of the bundled data.")] = None,
    output: Annotated[str | None, typer.Option(
        "--output", "-o", help="Folder for <name>_eigenvalues.csv (one row per speed), "
        "<name>_eigenvalues_tidy.csv (one row per eigenvalue), <name>_eigenvalues.mat "
        "and the plot <name>_eigenvalues.png.")] = None,
    max_speeds: Annotated[int | None, typer.Option(
        "--max-speeds", help="Refuse --speeds that give more speeds than this (default "
        "$BRIM_MAX_SPEEDS, else 100000).")] = None,
    given_inputs: Annotated[list[str] | None, typer.Option(
        "--input", help="NAME=VALUE: hold an input at a value (default 0); repeatable.")]
    = None,
    no_cache: NoCache = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
    as_csv: Annotated[bool, typer.Option("--csv", help="Print CSV only.")] = False,
) -> None:
    """Eigenvalues of upright, straight-ahead motion against forward speed.

    Linearizes the nonlinear model at each speed, drops the zero eigenvalues of
    ignorable coordinates, names the weave, capsize and castor modes of a
    Whipple bicycle and finds the weave and capsize speeds by root finding.
    Any model file with a forward speed works: riders, suspension, tyres.
    """
    import numpy as np

    from brim_cli.dynamics.stability import eigenvalue_sweep
    from brim_cli.naming import symbol_name
    from brim_cli.pipeline import remember

    if as_json and as_csv:
        raise UsageError("choose one of --json and --csv")
    if file is not None and (rider is not None or data is not None):
        raise UsageError("--rider and --data are for the bundled Whipple bicycle; a model "
                         "file names its parameters itself")
    if max_speeds is not None and max_speeds < 1:
        raise UsageError(f"--max-speeds must be 1 or more, not {max_speeds}")
    limits.set_limits(speeds=max_speeds)
    speed_list = parse_speeds(speeds)
    if file is not None:
        check_input_file(file)
    if output is not None:
        check_output_folder(output, inputs=tuple(p for p in (file, data) if p))
    model, numeric, values, _, where, artifact = _linear_model(file, bicycle, rider, data,
                                                               need="motion",
                                                               use_cache=not no_cache)
    inputs = _inputs(numeric, given_inputs)
    start = time.perf_counter()
    try:
        with np.errstate(all="ignore"):
            if artifact is not None:
                model = artifact.motion  # what eigenvalue_sweep makes of the model
            sweep = eigenvalue_sweep(numeric, model, values, speed_list, inputs=inputs)
    except (ValueError, RuntimeError, ArithmeticError) as exc:
        raise UsageError(f"cannot linearize {where}: {exc}") from None
    if artifact is not None:
        remember(artifact)  # the file and its model are fine: the next run needs no model
    progress(f"linearized at {len(speed_list)} speed(s) "
              f"({time.perf_counter() - start:.1f} s)")
    if output is not None:
        stem = Path(file).stem if file else bicycle + (f"_{rider}" if rider else "")
        written = write_outputs(output, {
            f"{stem}_eigenvalues.csv": sweep.csv_text(),
            f"{stem}_eigenvalues_tidy.csv": sweep.tidy_csv_text(),
            f"{stem}_eigenvalues.mat": _eigenvalues_mat(sweep, where),
            f"{stem}_eigenvalues.png": _figure_png(lambda ax: sweep.plot(ax, where))})
        for path in written:
            progress(f"wrote {path}")
    if as_json:
        print(json.dumps({"model": where, "file": file, "bicycle": None if file else bicycle,
                          "rider": None if file else rider, **sweep.to_json()}))
        return
    if as_csv:
        sys.stdout.write(sweep.csv_text())
        return
    print(where)
    print(f"states: {', '.join(map(symbol_name, sweep.states))}")
    print(f"{'speed [m/s]':>11s}  eigenvalues [1/s] (real +- imaginary)")
    for speed, row, names in zip(sweep.speeds, sweep.eigenvalues, sweep.modes):
        print(f"{speed:11.3f}  " + _format_eigenvalues(row, names))
    named = any(name for row in sweep.modes for name in row)
    meaning = {"weave": "an oscillatory mode turns stable", "capsize": "a real mode turns "
               "unstable"}
    for mode in ("weave", "capsize"):
        value = sweep.critical[mode]
        label = f"{mode} speed" if named else f"{mode} speed ({meaning[mode]})"
        print(f"{label}: " + (f"{value:.10f} m/s" if value is not None else
                              f"none between {speed_list[0]:g} and {speed_list[-1]:g} m/s"))
    ranges = sweep.stable_ranges()
    print("stable: " + (", ".join(f"{a:.4f} to {b:.4f} m/s" for a, b in ranges)
                        if ranges else "at none of these speeds"))


@app.command("linearize")
@handle_errors
def linearize(
    file: Annotated[str, typer.Argument(help="Model file with a forward speed.")],
    speed: Annotated[float, typer.Option("--speed", help="Forward speed, m/s.")],
    given_inputs: Annotated[list[str] | None, typer.Option(
        "--input", help="NAME=VALUE: hold an input at a value (default 0); repeatable.")]
    = None,
    output: Annotated[str | None, typer.Option(
        "--output", "-o", help="Folder for <name>_linearized.mat (A, B, the state and "
        "input names, the canonical M, C1, K0, K2 where there are).")] = None,
    no_cache: NoCache = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
    as_csv: Annotated[bool, typer.Option("--csv", help="Print [A | B] as CSV only.")] = False,
) -> None:
    """State-space A and B about upright, straight-ahead motion at --speed.

    The matrices are in the independent coordinates and speeds (the dependent
    ones eliminated consistently); states nothing depends on (contact position,
    yaw, wheel angles) are marked ignorable. For a Whipple bicycle also
    Meijaard's canonical M, C1, K0 and K2.
    """
    import numpy as np

    import brim_cli as bc
    from brim_cli.dynamics.stability import canonical_matrices, upright_linearization
    from brim_cli.naming import symbol_name

    if as_json and as_csv:
        raise UsageError("choose one of --json and --csv")
    finite(speed, "--speed", unit="m/s")
    if output is not None:
        check_input_file(file)
        check_output_folder(output, inputs=(file,))
    model, numeric, values, gravity, where, _ = _linear_model(file, use_cache=not no_cache)
    inputs = _inputs(numeric, given_inputs)
    try:
        with np.errstate(all="ignore"):
            lin = upright_linearization(numeric, model, values, inputs)(speed)
            if not (np.all(np.isfinite(lin.A)) and np.all(np.isfinite(lin.B))):
                raise ValueError("the matrices are not finite (is the speed far too large?)")
            eigenvalues = lin.eigenvalues()
    except (ValueError, RuntimeError, ArithmeticError) as exc:
        raise UsageError(f"cannot linearize {where} at {speed:g} m/s: {exc}") from None
    canonical, why_not = None, "the canonical form is for a Whipple bicycle with gravity"
    if isinstance(model, bc.WhippleBicycle) and gravity is not None:
        try:
            canonical = canonical_matrices(numeric, model, values, values[gravity])
        except ValueError as exc:
            why_not = str(exc)
    states = [symbol_name(s) for s in lin.states]
    inputs = [symbol_name(r) for r in lin.inputs]
    if output is not None:
        data = {"model": where, "speed": float(speed), "A": lin.A, "B": lin.B,
                "states": np.array(states, dtype=object),
                "inputs": np.array(inputs, dtype=object),
                "ignorable": np.array([symbol_name(s) for s in lin.ignorable], dtype=object),
                "eigenvalues": np.asarray(eigenvalues, dtype=complex),
                "operating_point": {symbol_name(k): float(v)
                                    for k, v in lin.operating_point.items()},
                **(canonical or {})}
        for path in write_outputs(output, {f"{Path(file).stem}_linearized.mat":
                                           _mat_bytes(data)}):
            progress(f"wrote {path}")
    if as_csv:
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(["state", *[f"A:{s}" for s in states], *[f"B:{r}" for r in inputs]])
        for i, name in enumerate(states):
            writer.writerow([name, *[repr(float(v)) for v in lin.A[i]],
                             *[repr(float(v)) for v in lin.B[i]]])
        sys.stdout.write(buffer.getvalue())
        return
    report = {
        "model": where, "speed": speed, "states": states, "inputs": inputs,
        "ignorable": [symbol_name(s) for s in lin.ignorable],
        "A": lin.A.tolist(), "B": lin.B.tolist(),
        "eigenvalues": [[float(e.real), float(e.imag)] for e in sorted(
            eigenvalues, key=lambda z: (z.real, z.imag))],
        "operating_point": {symbol_name(k): v for k, v in lin.operating_point.items()},
        "canonical": {k: v.tolist() for k, v in canonical.items()} if canonical else None,
    }
    if as_json:
        print(json.dumps(report, indent=1))
        return

    def table(matrix: Any, rows: list[str], columns: list[str]) -> None:
        # Entries at rounding level (below 1e-12 of the largest) print as 0; --json and
        # --csv give the numbers as computed. Wide matrices print their nonzero entries
        # row by row instead of a table that no terminal shows.
        matrix = np.atleast_2d(matrix)
        noise = 1e-12 * max(1.0, float(np.max(np.abs(matrix)))) if matrix.size else 0.0
        label = max(map(len, rows), default=5)
        if len(columns) > 10:
            for name, row in zip(rows, matrix):
                entries = [f"{c} {v:.6g}" for c, v in zip(columns, row) if abs(v) >= noise]
                print(f"{name:{label}s}  " + (", ".join(entries) or "0"))
            return
        width = max(12, *map(len, columns))
        print(" " * label + "  " + "  ".join(f"{c:>{width}s}" for c in columns))
        for name, row in zip(rows, matrix):
            print(f"{name:{label}s}  " + "  ".join(
                f"{0.0 if abs(v) < noise else v:{width}.6g}" for v in row))

    print(f"{where}, linearized at {speed:g} m/s (upright, straight ahead)")
    print(f"ignorable (each adds a zero eigenvalue): {', '.join(report['ignorable']) or '-'}")
    if len(states) > 10:
        print("(rows of A and B: the nonzero entries, by column)")
    print("\nA =")
    table(lin.A, states, states)
    if inputs:
        print("\nB =")
        table(lin.B, states, inputs)
    shown = [f"{re:.6g}{im:+.6g}i" if abs(im) > 1e-9 else f"{re:.6g}"
             for re, im in report["eigenvalues"]]
    print("\neigenvalues without the ignorable states:")
    for i in range(0, len(shown), 6):
        print("  " + "  ".join(shown[i:i + 6]))
    if canonical:
        print("\ncanonical form M q'' + v C1 q' + (g K0 + v^2 K2) q = f, q = [roll, steer]:")
        for name, matrix in canonical.items():
            print(f"{name:>2s} = [[{matrix[0, 0]:.14g}, {matrix[0, 1]:.14g}], "
                  f"[{matrix[1, 0]:.14g}, {matrix[1, 1]:.14g}]]")
    elif isinstance(model, bc.WhippleBicycle):
        print(f"\nno canonical form: {why_not}")
