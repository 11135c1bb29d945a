"""The ``brim`` command line: the app, its model-file commands, and `main`.

Results go to stdout, progress and errors to stderr. Exit codes: 0 success,
1 findings, 2 usage, configuration or I/O error, or a run that cannot start;
130 interrupted. A traceback only with ``--debug``. The shared helpers are in
`brim_cli.cli.common`; the other commands in `check`, `linear` and `sweep`.
"""

from __future__ import annotations

import json
import sys
import time
from typing import Annotated, Any

import typer

from brim_cli import limits
from brim_cli.cli.common import (  # noqa: F401  (parse_speeds re-exported)
    Findings, MetadataJson, NoAnimation, NoCache, NoPlots, SimulationStopped, StagedOutputs,
    UsageError, app, check_input_file, check_output_folder, finite, handle_errors,
    load_and_build, open_model, parse_speeds, progress, progress_bars, read_file,
    write_outputs)
from brim_cli.cli.plot_options import Angles, Dpi, PlotFormat, plot_options

__all__ = ["app", "main", "run"]

@app.command("validate")
@handle_errors
def validate(
    files: Annotated[list[str], typer.Argument(help="Model files (.yaml, .yml, .toml).")],
    no_cache: NoCache = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
) -> None:
    """Check model files: schema, names, paths, symbols, parameter sets.

    Prints every problem as file:line:column: error: key: message, of every
    phase that can still run: a problem of the schema in one section does not
    hide a misspelt name in another. Exit code 0 when all files are valid, 1
    when some are not, 2 for unreadable files.
    """
    from brim_cli.pipeline import diagnose

    report, invalid, unreadable = [], 0, 0
    for path in files:
        try:
            check_input_file(path)
        except UsageError as exc:
            unreadable += 1
            report.append({"file": path, "valid": False, "error": str(exc), "diagnostics": []})
            if not as_json:
                print(f"brim validate: error: {exc}", file=sys.stderr)
            continue
        try:
            problems = diagnose(path)
        except OSError as exc:
            unreadable += 1
            message = f"{path}: cannot read: {exc.strerror or exc}"
            report.append({"file": path, "valid": False, "error": message, "diagnostics": []})
            if not as_json:
                print(f"brim validate: error: {message}", file=sys.stderr)
            continue
        report.append({"file": path, "valid": not problems,
                       "diagnostics": [d.to_json() for d in problems]})
        if problems:
            invalid += 1
            if not as_json:
                for diagnostic in problems:
                    print(diagnostic)
    if as_json:
        print(json.dumps(report, indent=2))
    else:
        valid = len(files) - invalid - unreadable
        progress(f"{valid} of {len(files)} model file(s) valid")
    if unreadable:
        raise typer.Exit(2)
    if invalid:
        raise typer.Exit(1)


def _summary(derived) -> dict[str, Any]:
    built, numeric = derived.require_built(), derived.numeric
    system = built.system
    names = lambda items: [str(s) for s in items]  # noqa: E731
    missing, used = built.missing_values(), set(numeric.parameters)
    return {
        "file": str(built.file.path), "model": built.root.name,
        "type": type(built.root).__name__,
        "coordinates": {"independent": names(system.q_ind), "dependent": names(system.q_dep)},
        "speeds": {"independent": names(system.u_ind), "dependent": names(system.u_dep)},
        "auxiliary_speeds": names(system.u_aux),
        "constraints": {"holonomic": len(system.holonomic_constraints),
                        "nonholonomic": len(system.nonholonomic_constraints),
                        "velocity": len(system.velocity_constraints)},
        "bodies": [b.name for b in system.bodies if b.mass != 0],
        "loads": len(system.loads), "actuators": len(system.actuators),
        "inputs": names(numeric.inputs), "reactions": names(numeric.reactions),
        "parameters": len(numeric.parameters),
        "missing_values": {
            "in_equations": names(s for s in missing if s in used),
            "elsewhere": names(s for s in missing if s not in used),
            "why": {str(s): built.values.why_missing(s) for s in missing
                    if built.values.why_missing(s)}},
        "gravity": None if built.gravity is None else {
            "symbol": str(built.gravity), "value": built.values.get(built.gravity),
            "source": built.sources.get(built.gravity)},
        "operations": numeric.operations, "cache_key": derived.key,
        "from_cache": derived.from_cache,
        "timings_s": {k: round(v, 3) for k, v in derived.timings.items()},
    }


@app.command("derive")
@handle_errors
def derive(
    file: Annotated[str, typer.Argument(help="Model file.")],
    output: Annotated[str | None, typer.Option(
        "--output", "-o", help="Folder for <file>_eoms.py (a numpy-only module), "
        "<file>_symbolic.json, <file>_equations.tex and <file>_summary.json.")] = None,
    no_cache: Annotated[bool, typer.Option("--no-cache", help="Derive again; do not read or "
                                           "write the cache.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
) -> None:
    """Form the equations of motion of a model file and summarize them."""
    from brim_cli.model_files.export import python_module
    from brim_cli.pipeline import derive as derive_model

    from pathlib import Path

    check_input_file(file)
    if output is not None:
        check_output_folder(output, inputs=(file,))
    start = time.perf_counter()
    progress(f"building {file}")
    built = load_and_build(file)
    progress(f"defined {type(built.root).__name__} {built.root.name!r} "
              f"({time.perf_counter() - start:.1f} s)")
    derived = derive_model(built, use_cache=not no_cache, progress=progress)
    summary = _summary(derived)
    if output is not None:
        stem = Path(file).stem
        files = {f"{stem}_eoms.py": python_module(derived),
                 **{f"{stem}_{name}": text for name, text in derived.exports.items()},
                 f"{stem}_summary.json": json.dumps(summary, indent=2) + "\n"}
        summary["written"] = write_outputs(output, files)
        for path in summary["written"]:
            progress(f"wrote {path}")
    if as_json:
        print(json.dumps(summary, indent=2))
        return
    print(f"{summary['type']} {summary['model']!r} from {summary['file']}")
    for what in ("coordinates", "speeds"):
        part = summary[what]
        print(f"  {what}: {len(part['independent'])} independent "
              f"({', '.join(part['independent'])}); {len(part['dependent'])} dependent "
              f"({', '.join(part['dependent']) or '-'})")
    if summary["auxiliary_speeds"]:
        print(f"  auxiliary speeds: {', '.join(summary['auxiliary_speeds'])}")
    c = summary["constraints"]
    print(f"  constraints: {c['holonomic']} holonomic, {c['nonholonomic']} nonholonomic "
          f"({c['velocity']} velocity constraints)")
    print(f"  bodies: {len(summary['bodies'])} ({', '.join(summary['bodies'])})")
    print(f"  loads: {summary['loads']}, actuators: {summary['actuators']}, inputs: "
          f"{', '.join(summary['inputs']) or '-'}")
    if summary["reactions"]:
        print(f"  computed contact forces: {', '.join(summary['reactions'])}")
    missing = summary["missing_values"]

    def listed(names: list[str]) -> str:
        return ", ".join(f"{n} ({missing['why'][n]})" if n in missing["why"] else n
                         for n in names)

    print(f"  parameters: {summary['parameters']}"
          + (f"; needed by the equations but without a value: "
             f"{listed(missing['in_equations'])}" if missing["in_equations"] else ""))
    if missing["elsewhere"]:
        print(f"  without a value but not in the equations: {listed(missing['elsewhere'])}")
    gravity = summary["gravity"]
    if gravity is not None and gravity["value"] is not None:
        print(f"  gravity: {gravity['symbol']} = {gravity['value']:g} m/s^2 "
              f"({gravity['source']})")
    source = "the cache" if derived.from_cache else "derived now"
    print(f"  generated code: {summary['operations']} operations ({source})")


def _animation_enabled(data: Any) -> bool:
    """Whether a model file's data (not yet validated) asks for the animation."""
    simulation = data.get("simulation") if isinstance(data, dict) else None
    animation = simulation.get("animation") if isinstance(simulation, dict) else None
    return not isinstance(animation, dict) or animation.get("enabled", True) is not False


@app.command("simulate")
@handle_errors
def simulate(
    file: Annotated[str, typer.Argument(help="Model file with a 'simulation' section.")],
    output: Annotated[str, typer.Option("--output", "-o", help="Folder for the results.")],
    duration: Annotated[float | None, typer.Option(help="Override the simulated time, s.")]
    = None,
    max_rows: Annotated[int | None, typer.Option(
        "--max-rows", help="Refuse runs with more output times than this (default "
        "$BRIM_MAX_OUTPUT_ROWS, else 1000000).")] = None,
    no_cache: NoCache = False,
    no_animation: NoAnimation = False,
    no_plots: NoPlots = False,
    plot_format: PlotFormat = "png",
    dpi: Dpi = 150,
    angles: Angles = "rad",
    as_json: MetadataJson = False,
) -> None:
    """Simulate a model file: trajectory.csv, metadata.json, plots and an animation.

    The outputs are made beside the output folder and moved into it only when
    the run has produced them, so a run that fails leaves earlier results
    there untouched. Exit codes: 0 complete; 1 stopped by an event (the
    bicycle fell: the trajectory up to then is written, marked incomplete) or
    an invalid file; 2 the run cannot start (nothing is written) or the solver
    failed (the trajectory it reached is written, marked "status": "failed" in
    metadata.json; nothing when it failed at the start); 3 complete, but the
    plots or the animation could not be made (the rest is written); 130
    interrupted (nothing is written).
    """
    from brim_cli.model_files import FileError
    from brim_cli.pipeline import remember
    from brim_cli.simulation import InitializationError
    from brim_cli.simulation.run import OutputError, prepare, write_results

    finite(duration, "--duration", positive=True, unit="seconds")
    figures = plot_options(plot_format, dpi, angles)
    if max_rows is not None and max_rows < 1:
        raise UsageError(f"--max-rows must be 1 or more, not {max_rows}")
    limits.set_limits(output_rows=max_rows)
    check_input_file(file)
    check_output_folder(output, inputs=(file,))
    start = time.perf_counter()
    unchanged = f"nothing was written to {output}"
    # a file that went through before: no symbolic model (see brim_cli.pipeline)
    loaded = read_file(file)
    # the animation and the ground track among the plots draw the model
    drawing = not no_plots or (not no_animation and _animation_enabled(loaded.data))
    model = open_model(loaded, "drawing" if drawing else "simulation", use_cache=not no_cache)
    try:
        run = prepare(model)
        times = run.times(duration)
    except FileError as exc:
        for diagnostic in exc.diagnostics:
            print(diagnostic)
        raise Findings(f"{file}: {len(exc.diagnostics)} problem(s)") from None
    except InitializationError as exc:
        raise SimulationStopped(f"the initial conditions cannot satisfy the constraints: "
                                f"{exc} Nothing was written.", 2) from None
    except ValueError as exc:
        given = " (--duration)" if duration is not None else ""
        raise UsageError(f"{file}: the simulation cannot start{given}: {exc}; {unchanged}") \
            from None
    settings = run.settings
    end = float(times[-1])
    progress(f"simulating {end:g} s ({time.perf_counter() - start:.1f} s to set up)")
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(TextColumn("simulated"), BarColumn(), TextColumn("{task.fields[t]:7.3f} s"),
                  TimeElapsedColumn(), console=Console(stderr=True), transient=True,
                  disable=not progress_bars()) as bar:
        task = bar.add_task("t", total=end, t=0.0)
        result = run.solve(duration, progress=lambda t: bar.update(task, completed=t, t=t))
    settings["duration"] = end
    progress(f"{result.status}: t = {result.t[-1]:.3f} s of {end:g} s, "
             f"{result.evaluations} evaluations in {result.wall_time:.1f} s, largest "
             f"constraint residual {result.max_residual:.1e}")
    if result.status == "failed" and len(result.t) < 2:
        raise SimulationStopped(f"the solver failed: {result.message}; {unchanged} (earlier "
                                "results there are unchanged)", 2)
    with StagedOutputs(output) as outputs:
        try:
            made, failure = write_results(outputs.scratch, run, result,
                                          animation=not no_animation, plots=not no_plots,
                                          progress=progress, plot_options=figures), None
        except OutputError as exc:
            made, failure = exc.written, exc
        except OSError as exc:
            raise UsageError(f"cannot make the outputs beside {output}: "
                             f"{exc.strerror or exc}; {unchanged}") from None
        metadata = (outputs.scratch / "metadata.json").read_text(encoding="utf-8")
        written = outputs.commit(made)
    for path in written:
        progress(f"wrote {path}")
    remember(model)  # the file and its model are fine: the next run needs no model
    if as_json:
        print(metadata, end="")
    if result.status == "failed":
        raise SimulationStopped(f"the solver failed: {result.message}; the trajectory up to "
                                f"t = {result.t[-1]:.4f} s is written, marked failed in "
                                "metadata.json", 2)
    if not result.complete:
        raise SimulationStopped(f"stopped early: {result.message} (the bicycle fell); the "
                                "trajectory up to then is written, marked in metadata.json", 1)
    if failure is not None:
        raise SimulationStopped(f"the simulation is complete and written, but {failure}", 3)


def _owners(built) -> dict[Any, tuple[str, str]]:
    """Symbol -> (kind, owning component)."""
    owners: dict[Any, tuple[str, str]] = {}
    for comp in built.root.walk():
        for symbol, info in comp.symbol_info.items():
            kind = {"parameter": "constant", "input": "input", "reaction": "reaction"}[info.kind]
            owners.setdefault(symbol, (kind, comp.name))
        for body in comp.bodies:
            for symbol in body.mass.free_symbols:
                owners.setdefault(symbol, ("constant", comp.name))
            from brim_cli.core.base import inertia_entries

            if hasattr(body, "central_inertia"):
                for value in inertia_entries(body).values():
                    for symbol in getattr(value, "free_symbols", ()):
                        owners.setdefault(symbol, ("constant", comp.name))
        for kind, items in (("coordinate", comp.q), ("speed", comp.u),
                            ("auxiliary speed", comp.u_aux)):
            for symbol in items:
                owners.setdefault(symbol, (kind, comp.name))
    return owners


def _state_units(built) -> dict[str, str | None]:
    """Units of the coordinates and speeds, from the equations when they are in the
    cache (`brim_cli.simulation.units`); none otherwise (the model declares none)."""
    from brim_cli.dynamics import NumericEquationsOfMotion, parameter_vector
    from brim_cli.model_files.derive import cache_key, read_numeric
    from brim_cli.simulation.units import signal_units
    from brim_cli.store import DERIVATIONS

    record = read_numeric(DERIVATIONS.path(key=cache_key(built)))
    if record is None:
        return {}
    try:
        numeric = NumericEquationsOfMotion.from_dict(record)
        values = {s: built.values.get(s, 0.1) for s in numeric.parameters}
        return signal_units(numeric, parameter_vector(numeric, values))
    except Exception:  # noqa: BLE001 - a label: without it the table still prints
        return {}


def _symbol_rows(built) -> list[dict[str, Any]]:
    from brim_cli.naming import symbol_name

    owners = _owners(built)
    states = _state_units(built)
    rows = []
    symbols = set(built.symbols) | set(built.system.q) | set(built.system.u) | \
        set(built.system.u_aux)
    for comp in built.root.walk():
        symbols |= {s for s, info in comp.symbol_info.items() if info.kind == "reaction"}
    for symbol in sorted(symbols, key=lambda s: (str(s).lower())):
        kind, owner = owners.get(symbol, ("input" if symbol in built.extra_inputs else
                                          "constant", "(model file)"))
        value = built.values.get(symbol)
        missing = kind == "constant" and value is None
        unit = built.unit(symbol) or states.get(symbol_name(symbol))
        rows.append({"symbol": str(symbol), "kind": kind, "component": owner,
                     "description": built.describe(symbol),
                     "value": value, "source": built.sources.get(symbol) if not missing
                     else None, "missing": missing,
                     "why_missing": built.values.why_missing(symbol) if missing else None,
                     "unit": unit})
    return rows


@app.command("describe-symbols")
@handle_errors
def describe_symbols(
    file: Annotated[str, typer.Argument(help="Model file.")],
    no_cache: NoCache = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
    as_csv: Annotated[bool, typer.Option("--csv", help="Print CSV only.")] = False,
) -> None:
    """Every symbol of a model: kind, component, unit, description and value.

    A unit is SI ("1" for a pure number); "?" when it is not known: coordinates and
    speeds have theirs once the equations were derived (brim derive, simulate).
    """
    if as_json and as_csv:
        raise UsageError("choose one of --json and --csv")
    built = load_and_build(file)
    rows = _symbol_rows(built)
    missing = [r["symbol"] + (f" ({r['why_missing']})" if r["why_missing"] else "")
               for r in rows if r["missing"]]
    if missing:
        print(f"{len(missing)} constant(s) without a value: {', '.join(missing)}",
              file=sys.stderr)
    if as_json:
        print(json.dumps(rows, indent=2))
        return
    if as_csv:
        import csv

        writer = csv.DictWriter(sys.stdout, fieldnames=list(rows[0]) if rows else ["symbol"])
        writer.writeheader()
        writer.writerows(rows)
        return
    width = max((len(r["symbol"]) for r in rows), default=6)
    from_width = max((len(r["source"] or "") for r in rows), default=0) or 1
    unit_width = max((len(r["unit"] or "?") for r in rows), default=4)
    print(f"{'symbol':{width}s}  {'kind':15s}  {'component':18s}  {'value':>14s}  "
          f"{'unit':{unit_width}s}  {'from':{from_width}s}  description")
    for r in rows:
        value = "MISSING" if r["missing"] else ("" if r["value"] is None
                                                else f"{r['value']:.8g}")
        why = f" [no value: {r['why_missing']}]" if r["why_missing"] else ""
        print(f"{r['symbol']:{width}s}  {r['kind']:15s}  {r['component']:18s}  {value:>14s}  "
              f"{r['unit'] or '?':{unit_width}s}  {r['source'] or '':{from_width}s}  "
              f"{r['description']}{why}")


@app.command("schema")
@handle_errors
def schema(
    output: Annotated[str | None, typer.Option("--output", "-o", help="Write to this file.")]
    = None,
    check: Annotated[str | None, typer.Option(
        "--check", help="Exit 1 if this file differs from the generated schema.")] = None,
) -> None:
    """The JSON Schema of model files."""
    from pathlib import Path

    from brim_cli.pipeline import json_schema_text

    text = json_schema_text()
    if check is not None:
        check_input_file(check, "schema file")
        try:
            current = Path(check).read_text(encoding="utf-8")
        except UnicodeDecodeError:
            current = None
        except OSError as exc:
            raise UsageError(f"cannot read {check}: {exc.strerror or exc}") from None
        if current != text:
            advice = (f"; regenerate it with: brim schema --output {check}"
                      if check.endswith(".json") else "")
            print(f"{check} differs from the generated schema{advice}", file=sys.stderr)
            raise typer.Exit(1)
        return
    if output is not None:
        target = Path(output)
        if not target.name or target.is_dir():
            raise UsageError(f"--output {output} is a folder; give the schema's file name")
        check_output_folder(str(target.parent), option="--output")
        write_outputs(str(target.parent), {target.name: text}, inside=True)
        return
    sys.stdout.write(text)


cache_app = typer.Typer(help="The caches: derivations, prepared records, parameter values, "
                        "CasADi functions, native code.", no_args_is_help=True)
app.add_typer(cache_app, name="cache")


def _count(entries: int) -> str:
    return f"{entries} {'entry' if entries == 1 else 'entries'}"


def _size(size: int) -> str:
    for unit, scale in (("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if size >= scale:
            return f"{size / scale:.1f} {unit}"
    return f"{size} B"


@cache_app.command("clear")
@handle_errors
def cache_clear(
    name: Annotated[str | None, typer.Option(
        "--store", help="Clear only this store: derivations, prepared, parameters, casadi "
        "or native.")] = None,
) -> None:
    """Remove every cached entry, or those of one store (--store)."""
    from brim_cli.store import STORES, UnknownStore, store

    try:
        chosen = list(STORES.values()) if name is None else [store(name)]
    except UnknownStore as exc:
        raise UsageError(f"--store: {exc}") from None
    for one in chosen:
        print(f"removed {_count(one.clear())} of {one.name} from {one.folder()}")


@cache_app.command("info")
@handle_errors
def cache_info(
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
) -> None:
    """Where the cache is and what each store holds (entries, size of its whole tree)."""
    from brim_cli.store import STORES, cache_root

    stores = [{"name": s.name, "folder": str(s.folder()), "entries": len(s.entries()),
               "bytes": s.size(), "description": s.description} for s in STORES.values()]
    total = {"entries": sum(s["entries"] for s in stores),
             "bytes": sum(s["bytes"] for s in stores)}
    if as_json:
        print(json.dumps({"folder": str(cache_root()), "stores": stores, "total": total},
                         indent=2))
        return
    print(f"cache folder {cache_root()}")
    rows = [("store", "entries", "size", "folder"),
            *((s["name"], str(s["entries"]), _size(s["bytes"]), s["folder"]) for s in stores),
            ("total", str(total["entries"]), _size(total["bytes"]), "")]
    width = max(len(row[0]) for row in rows)
    for name, entries, size, folder in rows:
        print(f"  {name:<{width}}  {entries:>7}  {size:>9}  {folder}".rstrip())


@app.command("list-components")
@handle_errors
def list_components(
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON only.")] = False,
) -> None:
    """The components a model can be built from, with their slots."""
    import brim_cli  # noqa: F401  (registers the components)
    from brim_cli.core import REGISTRY
    from brim_cli.core.catalog import describe_component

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
        entry["symbols"] = describe_component(cls)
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
            for symbol in entry["symbols"]:
                print(f"      <name>_{symbol['key']} ({symbol['kind']}): "
                      f"{symbol['description']}")


# The linear-analysis, regression and sweep commands live in their own modules; they
# import only `brim_cli.cli.common`, and importing them registers them on `app`.
from brim_cli.cli import check as _check  # noqa: E402,F401
from brim_cli.cli import linear as _linear  # noqa: E402,F401
from brim_cli.cli import optimize as _optimize  # noqa: E402,F401
from brim_cli.cli import sweep as _sweep  # noqa: E402,F401


def main(argv: list[str] | None = None) -> int:
    """Run the ``brim`` command; returns the exit code."""
    import signal
    import threading

    from brim_cli import interrupts

    argv = list(sys.argv[1:] if argv is None else argv)
    previous: dict[int, Any] = {}
    if threading.current_thread() is threading.main_thread():
        # A terminated run (kill, a batch system's time limit) cleans up as an
        # interrupted one: no scratch folder left, nothing half moved into place.
        # Both signals are also recorded (`brim_cli.interrupts`): one that falls
        # inside a CasADi call would otherwise be lost there.
        interrupts.reset()
        for number in (signal.SIGTERM, signal.SIGINT):
            if signal.getsignal(number) not in (signal.SIG_IGN, None):
                previous[number] = signal.signal(number, interrupts.handler)
    try:
        app(args=argv, prog_name="brim", standalone_mode=True)
    except SystemExit as exc:
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else 1)
    except KeyboardInterrupt:  # outside a command (while typer parses the options)
        print("brim: interrupted", file=sys.stderr)
        return 130
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
    return 0


def run() -> int:
    """`main` for a process that ends when it returns (the ``brim`` script, ``python
    -m brim_cli``): what the command made is left to the exit, not to the garbage
    collector, whose passes over sympy's and CasADi's objects while the interpreter
    shuts down cost 0.2-0.6 s after a sweep or a simulation (objects are still freed
    and every exit handler runs; only the collector's scan is skipped)."""
    import gc

    code = main()
    gc.freeze()
    return code


if __name__ == "__main__":
    sys.exit(run())
