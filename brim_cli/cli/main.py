"""The ``brim`` command line.

Results go to stdout, progress and errors to stderr. Exit codes: 0 success,
1 findings, 2 usage, configuration or I/O error. A traceback only with
``--debug``.
"""

from __future__ import annotations

import json
import math
import sys
import time
from typing import Annotated, Any

import typer

__all__ = ["app", "main"]

app = typer.Typer(
    name="brim", help="Symbolic bicycle-rider models: equations of motion, stability.",
    no_args_is_help=True, add_completion=False, pretty_exceptions_show_locals=False)

_STATE = {"debug": False}


class UsageError(Exception):
    """Bad arguments or input data (exit code 2)."""


def _handle_errors(command: Any) -> Any:
    """Turn errors into a message and an exit code (a traceback only with --debug)."""
    import functools

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except UsageError as exc:
            if _STATE["debug"]:
                raise
            print(f"brim {command.__name__.replace('_', '-')}: error: {exc}", file=sys.stderr)
            raise typer.Exit(2) from None
        except (typer.Exit, typer.Abort):
            raise
        except KeyboardInterrupt:
            print("brim: interrupted", file=sys.stderr)
            raise typer.Exit(130) from None
        except Exception as exc:
            if _STATE["debug"]:
                raise
            print(f"brim {command.__name__.replace('_', '-')}: internal error: "
                  f"{type(exc).__name__}: {exc} (run with --debug for the traceback)",
                  file=sys.stderr)
            raise typer.Exit(1) from None

    return wrapper


def _progress(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


@app.callback()
def _options(debug: Annotated[bool, typer.Option(
        "--debug", help="Show tracebacks of errors.")] = False) -> None:
    _STATE["debug"] = debug


def parse_speeds(text: str) -> list[float]:
    """Speeds from ``start:stop:step`` (stop included) or a comma-separated list."""
    try:
        if ":" in text:
            parts = [float(p) for p in text.split(":")]
            if len(parts) != 3:
                raise ValueError
            start, stop, step = parts
            if not all(math.isfinite(v) for v in parts) or step <= 0 or stop < start:
                raise UsageError(f"--speeds {text!r}: need start <= stop and step > 0")
            count = int(math.floor((stop - start) / step + 1e-9)) + 1
            if count > 100_000:
                raise UsageError(f"--speeds {text!r} gives {count} speeds; at most 100000")
            return [start + i * step for i in range(count)]
        values = [float(p) for p in text.split(",") if p.strip()]
    except ValueError:
        raise UsageError(f"--speeds {text!r}: expected start:stop:step (e.g. 0:10:0.5) or "
                         "a list such as 1,2.5,4") from None
    if not values or not all(math.isfinite(v) for v in values):
        raise UsageError(f"--speeds {text!r}: no finite speeds")
    return values


def _whipple_eigenvalues(bicycle: str, rider: str | None, data: str | None):
    import sympy as sm

    import brim_cli as bc
    from brim_cli.dynamics import form_eoms, linearize, steady_state

    start = time.perf_counter()
    try:
        parameters = bc.load_bicycle(bicycle, rider=rider, path=data)
    except bc.BicycleParameterError as exc:
        raise UsageError(str(exc)) from None
    bike = bc.default_whipple_bicycle("bicycle")
    bike.define_all()
    system = bike.to_system()
    g = sm.Symbol("g")
    system.apply_uniform_gravity(-g * bike.ground.get_normal())
    _progress(f"defined the Whipple bicycle ({time.perf_counter() - start:.1f} s)")
    start = time.perf_counter()
    numeric = form_eoms(system).compile()
    _progress(f"formed and compiled its equations of motion "
              f"({time.perf_counter() - start:.1f} s)")
    values = bike.get_param_values(parameters, include_rider=True)
    values[g] = 9.81

    def eigenvalues_at(speed: float):
        state = steady_state(numeric, bike.steady_state_guess(speed, values), values)
        return linearize(numeric, state, values).eigenvalues()

    return eigenvalues_at


def _crossings(speeds: list[float], growth: list[float], sign: int
               ) -> list[tuple[float, float]]:
    """Brackets where ``growth`` changes sign from ``-sign`` to ``sign``."""
    return [(speeds[i], speeds[i + 1]) for i in range(len(speeds) - 1)
            if sign * growth[i] < 0 < sign * growth[i + 1]]


@app.command("eig")
@_handle_errors
def eig(
    bicycle: Annotated[str, typer.Option(help="Bundled bicycle, e.g. Benchmark, Browser.")]
    = "Benchmark",
    rider: Annotated[str | None, typer.Option(
        help="Rider lumped into the rear frame, e.g. Jason.")] = None,
    speeds: Annotated[str, typer.Option(help="start:stop:step (m/s) or a list.")] = "0:10:1",
    data: Annotated[str | None, typer.Option(
        help="A BicycleParameters data folder instead of the bundled data.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
) -> None:
    """Eigenvalues of the upright Whipple bicycle against forward speed.

    Linearizes the nonlinear Carvallo-Whipple model (Moore's convention) at
    each speed and prints the eigenvalues without the zero eigenvalues of
    ignorable coordinates, plus the weave and capsize speeds in the range.
    """
    from brim_cli.dynamics import critical_speed

    speed_list = parse_speeds(speeds)
    eigenvalues_at = _whipple_eigenvalues(bicycle, rider, data)
    table = [eigenvalues_at(v) for v in speed_list]
    critical: dict[str, float | None] = {}
    for mode in ("weave", "capsize"):
        growth = []
        for values in table:
            oscillatory = abs(values.imag) > 1e-9
            chosen = values[oscillatory] if mode == "weave" else values[~oscillatory]
            growth.append(float(max(chosen.real)) if chosen.size else float("nan"))
        # Weave stabilizes (+ to -) with speed, capsize destabilizes (- to +).
        brackets = _crossings(speed_list, growth, -1 if mode == "weave" else 1)
        critical[mode] = (critical_speed(eigenvalues_at, *brackets[0], mode)
                          if brackets else None)
    if as_json:
        print(json.dumps({
            "bicycle": bicycle, "rider": rider, "speeds": speed_list,
            "eigenvalues": [[[float(e.real), float(e.imag)] for e in sorted(
                values, key=lambda z: (z.real, z.imag))] for values in table],
            "weave_speed": critical["weave"], "capsize_speed": critical["capsize"]}))
        return
    who = bicycle + (f" with rider {rider} (lumped into the rear frame)" if rider else "")
    print(f"Whipple bicycle (Moore), parameters: {who}")
    print(f"{'speed [m/s]':>11s}  eigenvalues [1/s] (real +- imaginary)")
    for speed, values in zip(speed_list, table):
        parts = []
        for e in sorted(values, key=lambda z: (z.real, z.imag)):
            if abs(e.imag) < 1e-9:
                parts.append(f"{e.real:10.5f}")
            elif e.imag > 0:
                parts.append(f"{e.real:10.5f} +- {e.imag:.5f}i")
        print(f"{speed:11.3f}  " + "  ".join(parts))
    for mode in ("weave", "capsize"):
        value = critical[mode]
        print(f"{mode} speed: " + (f"{value:.10f} m/s" if value is not None
                                   else "not in the speed range"))
    if critical["weave"] is not None and critical["capsize"] is not None and \
            critical["weave"] < critical["capsize"]:
        print(f"self-stable from {critical['weave']:.3f} to {critical['capsize']:.3f} m/s")


@app.command("list-components")
@_handle_errors
def list_components(
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
) -> None:
    """The components a model can be built from, with their slots."""
    import brim_cli  # noqa: F401  (registers the components)
    from brim_cli.core import REGISTRY

    entries: list[dict[str, Any]] = []
    for cls in REGISTRY:
        doc = (cls.__doc__ or "").strip().splitlines()
        entry: dict[str, Any] = {"type": cls.__name__, "kind": cls.kind,
                                 "description": doc[0] if doc else ""}
        if cls.kind in ("model", "connection"):
            entry["slots"] = [{"name": k, "kind": s.kind, "types": [t.__name__ for t in s.types],
                               "required": s.required, "description": s.description}
                              for k, s in cls.slots().items()]
        else:
            types = cls.required_parent_type
            types = types if isinstance(types, tuple) else (types,)
            entry["parents"] = [t.__name__ for t in types]
        entries.append(entry)
    if as_json:
        print(json.dumps(entries, indent=2))
        return
    for kind in ("model", "connection", "load_group"):
        print(f"{kind.replace('_', ' ')}s:")
        for entry in (e for e in entries if e["kind"] == kind):
            print(f"  {entry['type']}: {entry['description']}")
            for slot in entry.get("slots", []):
                flag = "" if slot["required"] else ", optional"
                print(f"      {slot['name']} ({' | '.join(slot['types'])}{flag}): "
                      f"{slot['description']}")
            if "parents" in entry:
                print(f"      attaches to: {' | '.join(entry['parents'])}")


def main(argv: list[str] | None = None) -> int:
    """Run the ``brim`` command; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        app(args=argv, prog_name="brim", standalone_mode=True)
    except SystemExit as exc:
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else 1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
