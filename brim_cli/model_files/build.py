"""From a validated model file to a defined model, its System and parameter values.

`build_model` runs the same steps as the tutorial does in Python: instantiate
the components, run the definition phases (applying symbol overrides after
define_objects), export the System, apply gravity, add the extra loads and
actuators, set the split, check every feature section of the file against the
model (`brim_cli.model_files.sections`) and collect parameter values. Every
problem becomes a located `Diagnostic`; all problems of a stage are reported
together (the sections' with the loads', gravity's and the split's).
"""

from __future__ import annotations

import contextlib
import io
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import sympy as sm
from sympy.physics.mechanics import Force, System, Torque, TorqueActuator, dynamicsymbols

from brim_cli.bicycle.grounds import GroundBase
from brim_cli.core import REGISTRY, BrimBase, ModelBase
from brim_cli import forked
from brim_cli.model_files.expressions import ExpressionError, evaluate, parse_expression
from brim_cli.model_files.loader import LIST_HINT, LoadedFile, suggest
from brim_cli.model_files.paths import PathError, resolve_path
from brim_cli.model_files.sections import Section, SectionContext
from brim_cli.model_files.sources import Diagnostic, FileError, KeyPath, read_document
from brim_cli.naming import symbol_name
from brim_cli.parameters import BicycleParameterError, load_bicycle
from brim_cli.parameters.stored import StoredValues
from brim_cli.parameters.values import ParameterValues, gravity_given
from brim_cli.store import PARAMETERS, versions

__all__ = ["BuiltModel", "build_model", "load_input_units"]

_t = dynamicsymbols._t
DEFAULT_GRAVITY = 9.81


@dataclass
class BuiltModel:
    """A model built from a file, defined and exported."""

    file: LoadedFile
    root: ModelBase
    system: System
    components: dict[str, BrimBase]
    paths: dict[str, KeyPath]
    values: ParameterValues
    """Parameter values; ``values.unavailable`` says why a symbol has none."""
    gravity: sm.Symbol | None
    extra_inputs: list[sm.Basic] = field(default_factory=list)
    sections: tuple[Section, ...] = ()
    """The feature sections the file was validated and checked with."""
    section_data: dict[str, Any] = field(default_factory=dict)
    """What the checks of the file's sections returned, by section key (e.g. the
    simulation's animation vectors, resolved)."""
    sources: dict[sm.Basic, str] = field(default_factory=dict)
    """Where each value came from, e.g. ``"bicycle Balanceassistv1 (its g)"``."""
    origins: dict[sm.Basic, KeyPath] = field(default_factory=dict)
    """The key of the file that gave each value (for diagnostics)."""
    load_units: dict[sm.Basic, str] = field(default_factory=dict)
    """Units of the inputs of the file's loads and actuators: the magnitude of a
    ``force`` load is N, of a ``torque`` load or an actuator N m (`load_input_units`)."""

    @property
    def symbols(self) -> set[sm.Basic]:
        """Every symbol that needs a value or an input, gravity included."""
        found = set(self.root.get_all_symbols()) | set(self.extra_inputs)
        if self.gravity is not None:
            found.add(self.gravity)
        return found

    def missing_values(self) -> list[sm.Basic]:
        """Constants without a value (inputs are given at simulation time)."""
        return sorted((s for s in self.symbols if not _is_input(s) and s not in self.values),
                      key=str)

    def describe(self, symbol: sm.Basic) -> str:
        """Description of a symbol of the model."""
        if symbol == self.gravity:
            return "Gravitational acceleration."
        if symbol in self.extra_inputs:
            return "Input of a load given in the model file."
        return self.root.get_description(symbol) or ""

    def unit(self, symbol: sm.Basic) -> str | None:
        """Unit of a symbol of the model (`brim_cli.core.units.UNITS`), None when
        nothing declares one: gravity is m/s^2, a load's input has its load's
        unit, every other symbol the unit its component declares.

        Coordinates and speeds declare none; `brim_cli.simulation.units`
        tells them from the equations.
        """
        if symbol == self.gravity:
            return "m/s^2"
        if symbol in self.load_units:
            return self.load_units[symbol]
        return self.root.get_unit(symbol)

    def units_by_name(self, symbols: Sequence[sm.Basic]) -> dict[str, str]:
        """`unit` of each of ``symbols`` that has one, by `symbol_name`."""
        found = {symbol_name(s): self.unit(s) for s in symbols}
        return {name: unit for name, unit in found.items() if unit is not None}


def _is_input(symbol: sm.Basic) -> bool:
    return isinstance(symbol, sm.core.function.AppliedUndef)


class _Collector:
    def __init__(self, loaded: LoadedFile) -> None:
        self.loaded = loaded
        self.problems: list[Diagnostic] = []

    def add(self, path: KeyPath, message: str) -> None:
        self.problems.append(self.loaded.diagnostic(path, message))

    def check(self) -> None:
        if self.problems:
            raise FileError(self.problems)


def _instantiate(data: dict, path: KeyPath, out: _Collector, made: list) -> Any:
    from brim_cli.model_files.schema import option_fields

    cls = REGISTRY.get(data["type"])
    options = {k: data[k] for k in option_fields(cls) if k in data and data[k] is not None}
    try:
        if data.get("convention"):
            obj = cls.from_convention(data["convention"], data["name"], **options)
        else:
            obj = cls(data["name"], **options)
    except (ValueError, TypeError) as exc:
        key = next((k for k in options if k in str(exc)), None)
        out.add((*path, key) if key else path, str(exc))
        return None
    made.append((obj, path, data))
    if isinstance(obj, ModelBase):
        for key, slot in type(obj).slots().items():
            if key in data and data[key] is not None:
                child = _instantiate(data[key], (*path, key), out, made)
                if child is not None:
                    try:
                        setattr(obj, key, child)
                    except TypeError as exc:
                        out.add((*path, key), str(exc))
            elif slot.required and slot.kind == "model" or (
                    slot.required and slot.kind == "connection"):
                fits = ", ".join(c.__name__ for c in REGISTRY.candidates(slot))
                out.add(path, f"missing required slot {key!r} of {type(obj).__name__} "
                        f"({slot.description} Types that fit: {fits}) {LIST_HINT}")
    for i, group in enumerate(data.get("load_groups") or []):
        child = _instantiate(group, (*path, "load_groups", i), out, made)
        if child is not None:
            try:
                obj.add_load_groups(child)
            except (TypeError, ValueError) as exc:
                out.add((*path, "load_groups", i), str(exc))
    return obj


def _check_names(made: list, out: _Collector) -> None:
    seen: dict[str, KeyPath] = {}
    for obj, path, _ in made:
        if obj.name in seen:
            first = seen[obj.name]
            where = out.loaded.locate((*first, "name"))
            out.add((*path, "name"),
                    f"name {obj.name!r} is already used at {where} "
                    f"({'.'.join(map(str, first))}); names prefix the symbols, so every "
                    "component needs its own")
        else:
            seen[obj.name] = path


def _symbol_resolver(known: dict[str, sm.Basic], allow_new: str) -> Any:
    """Names in expressions: known symbols by name, time ``t``, or new ones."""
    def resolve(name: str) -> sm.Basic:
        if name == "t":
            return _t
        if name in known:
            return known[name]
        if allow_new == "symbol":
            return sm.Symbol(name)
        if allow_new == "input":
            return dynamicsymbols(name)
        raise KeyError(f"unknown symbol {name!r}{suggest(name, known)}")

    return resolve


def _known_symbols(root: ModelBase, extra: list[sm.Basic] = ()) -> dict[str, sm.Basic]:
    known: dict[str, sm.Basic] = {}
    for comp in root.walk():
        for sym in [*comp.q, *comp.u, *comp.symbol_info]:
            known[symbol_name(sym)] = sym
    for sym in [*root.get_all_symbols(), *extra]:
        known[symbol_name(sym)] = sym
    return known


class _ParameterSet:
    """A bicycleparameters YAML parameter set posing as a Bicycle (no measurements)."""

    def __init__(self, name: str, values: dict[str, float]) -> None:
        self.bicycleName = name
        self.parameters = {"Benchmark": values}
        self.human = None
        self.hasRider = False


def _parameter_values(built: BuiltModel, out: _Collector) -> None:
    """The values of the parameter entries, later entries overriding earlier ones.

    A model whose values depend on others (``root.param_values_use_known``: a
    pelvis with the legs lumped in is posed with the seat's angles, which a later
    entry may give) has its entries read twice: the second time every bundled
    entry gets the values of the first reading as ``known_values``, so it poses
    with the final geometry whatever the order of the entries; only the second
    reading's values and diagnostics are kept.
    """
    if not getattr(built.root, "param_values_use_known", False):
        _read_parameter_entries(built, out)
        return
    values, start = built.values, built.values.copy()
    sources, origins, problems = dict(built.sources), dict(built.origins), len(out.problems)
    bicycles: dict[int, Any] = {}  # loaded once, read twice
    _read_parameter_entries(built, out, bicycles=bicycles)
    known = dict(values)
    dict.clear(values)
    dict.update(values, start)
    values.unavailable = dict(start.unavailable)
    built.sources, built.origins = sources, origins
    del out.problems[problems:]
    _read_parameter_entries(built, out, known_values=known, bicycles=bicycles)


def _read_parameter_entries(built: BuiltModel, out: _Collector, *,
                            known_values: dict | None = None,
                            bicycles: dict[int, Any] | None = None) -> None:
    loaded_bicycles = {} if bicycles is None else bicycles
    loaded, root = built.file, built.root
    base = loaded.path.parent
    values = built.values
    known = _known_symbols(root, [built.gravity] if built.gravity is not None else [])
    # A data set's g wins over the default, not over the file's own gravity.value.
    data_set_gravity = built.gravity is not None and built.sources.get(built.gravity) in (
        "default", None) and "value" not in (loaded.data.get("gravity") or {})

    def take(new: ParameterValues, source: str, key: KeyPath, data_set: Any = None) -> None:
        values.update(new)
        built.sources.update(dict.fromkeys(new, source))
        built.origins.update(dict.fromkeys(new, key))
        g = gravity_given(data_set) if data_set is not None else None
        if data_set_gravity and g is not None:
            values[built.gravity] = g
            built.sources[built.gravity] = f"{source} (its g)"
            built.origins[built.gravity] = key

    for i, entry in enumerate(loaded.data.get("parameters") or []):
        path = ("parameters", i)
        if "bicycle" in entry:
            data = entry.get("data")
            try:
                source = f"bicycle {entry['bicycle']}" + (
                    f" with rider {entry['rider']}" if entry.get("rider") else "")
                options = {"include_rider": bool(entry.get("include_rider", False))}
                if known_values is not None:
                    options["known_values"] = known_values
                stored = _stored_values(loaded, entry, base, known_values)
                cached = stored.read(known) if stored is not None else None
                if cached is not None:  # bicycleparameters need not even be imported
                    take(cached[0], source, (*path, "bicycle"), cached[1])
                    continue
                if i not in loaded_bicycles:
                    loaded_bicycles[i] = load_bicycle(
                        entry["bicycle"], rider=entry.get("rider"),
                        path=(base / data) if data else None)
                bicycle = loaded_bicycles[i]
                new_values = root.get_param_values(bicycle, **options)
                if stored is not None:
                    stored.write(new_values, gravity_given(bicycle))
                take(new_values, source, (*path, "bicycle"), bicycle)
            except BicycleParameterError as exc:
                key = "bicycle"
                if "rider" in str(exc) and "rider" in entry:
                    key = "rider"
                elif data and str(data) in str(exc):
                    key = "data"
                out.add((*path, key), str(exc))
            except OSError as exc:
                out.add((*path, "data"), f"cannot read the data folder: {exc}")
        elif "parameter_set" in entry:
            numbers = _read_parameter_set(base, entry["parameter_set"], (*path, "parameter_set"),
                                          out)
            if numbers is None:
                continue
            try:
                data_set = _ParameterSet(Path(entry["parameter_set"]).stem, numbers)
                take(root.get_param_values(data_set),
                     f"parameter set {entry['parameter_set']}", (*path, "parameter_set"),
                     data_set)
            except (ValueError, TypeError, KeyError, ZeroDivisionError,
                    BicycleParameterError) as exc:
                out.add((*path, "parameter_set"),
                        f"cannot use parameter set {entry['parameter_set']}: {exc}")
        else:
            resolve = _symbol_resolver(known, "none")
            for name, text in entry["values"].items():
                key_path = (*path, "values", name)
                if name not in known:
                    out.add(key_path, f"unknown symbol {name!r}{suggest(name, known)} "
                            "('brim describe-symbols FILE' lists the symbols)")
                    continue
                symbol = known[name]
                if _is_input(symbol):
                    out.add(key_path, f"{name} is an input (a function of time); inputs get "
                            "their values from a controller when simulating, not here")
                    continue
                try:
                    expr = parse_expression(text, resolve)
                    missing = [s for s in expr.free_symbols if s not in values]
                    if missing:
                        raise ExpressionError(
                            f"{', '.join(sorted(map(str, missing)))} has no value yet "
                            "(give it in an earlier entry)")
                    values[symbol] = evaluate(expr.xreplace(values))
                    built.sources[symbol] = f"parameters[{i}].values"
                    built.origins[symbol] = key_path
                except (ExpressionError, TypeError) as exc:
                    out.add(key_path, str(exc))
    for comp in root.walk():
        for symbol, info in comp.symbol_info.items():
            value = values.get(symbol)
            if info.positive and value is not None and not value > 0:
                out.add(built.origins.get(symbol, ("parameters",)),
                        f"{symbol_name(symbol)} = {value:g}: "
                        f"{info.description.rstrip('.').lower()} must be above zero")


def _stored_values(loaded: LoadedFile, entry: dict, base: Path,
                   known_values: dict | None) -> StoredValues | None:
    """Where the values of a ``bicycle:`` entry are kept (None: not kept)."""
    import hashlib
    import json
    from importlib import metadata

    from brim_cli.parameters import data_path

    try:
        folder = (base / entry["data"]) if entry.get("data") else data_path()
        digest = hashlib.sha256()
        parts = [folder / "bicycles" / str(entry["bicycle"])]
        if entry.get("rider"):
            parts.append(folder / "riders" / str(entry["rider"]))
        for part in parts:
            for path in sorted(part.rglob("*")):
                if path.is_file():
                    digest.update(path.relative_to(folder).as_posix().encode())
                    digest.update(path.read_bytes())
        packages = {}
        for name in ("bicycleparameters", "yeadon", "DynamicistToolKit"):
            try:
                packages[name] = metadata.version(name)
            except metadata.PackageNotFoundError:
                packages[name] = None
        key = json.dumps({
            "entry": {k: entry.get(k) for k in ("bicycle", "rider", "include_rider")},
            "data": digest.hexdigest(), "model": loaded.data.get("model"),
            "known": None if known_values is None else sorted(
                (symbol_name(s), float(v)) for s, v in known_values.items()),
            "versions": versions(), "packages": packages}, sort_keys=True, default=str)
    except (OSError, TypeError, ValueError):
        return None
    return StoredValues(PARAMETERS.path(key=hashlib.sha256(key.encode()).hexdigest()[:32]))


def _read_parameter_set(base: Path, name: str, path: KeyPath, out: _Collector
                        ) -> dict[str, float] | None:
    """The numbers of a bicycleparameters YAML parameter set, each checked where it is."""
    target = base / name
    if Path(name).suffix.lower() not in (".yml", ".yaml"):
        out.add(path, f"cannot use parameter set {name}: a parameter set is a YAML file "
                "(.yml or .yaml)")
        return None
    try:
        document = read_document(target)
    except OSError as exc:
        out.add(path, f"cannot read parameter set {name}: {exc.strerror or exc}")
        return None
    except FileError as exc:
        first = exc.diagnostics[0]
        out.add(path, f"parameter set {name} cannot be used: {first.key}: {first.message} "
                f"(at {first.location})")
        out.problems.extend(exc.diagnostics)
        return None
    content = document.data
    kind = content.get("parameterization") if isinstance(content, dict) else None
    if kind is not None and str(kind).lower() not in ("benchmark", "meijaard2007"):
        where = document.diagnostic(("parameterization",), "")
        out.add(path, f"cannot use parameter set {name}: its parameterization is {kind!r} "
                f"(at {where.location}); brim_cli reads benchmark (Meijaard 2007) parameter "
                "sets: parameterization: Benchmark")
        return None
    inner: KeyPath = ("values",) if isinstance(content, dict) and "values" in content else ()
    raw = content.get("values") if inner else content
    if not isinstance(raw, dict) or not raw:
        out.add(path, f"cannot use parameter set {name}: it has no 'values' mapping of "
                "names to numbers")
        return None
    numbers: dict[str, float] = {}
    bad: list[Diagnostic] = []
    for key, value in raw.items():
        if isinstance(value, bool) or not isinstance(value, int | float):
            bad.append(document.diagnostic((*inner, key), f"{key} must be a number, not "
                                           f"{value!r}"[:200]))
        else:
            numbers[str(key)] = float(value)
    if bad:
        out.add(path, f"parameter set {name} cannot be used: {bad[0].key}: {bad[0].message} "
                f"(at {bad[0].location})")
        out.problems.extend(bad)
        return None
    return numbers


def build_model(loaded: LoadedFile, sections: Sequence[Section], *,
                with_parameters: bool = True) -> BuiltModel:
    """Build, define and export the model of a validated file, and check its
    ``sections`` (`brim_cli.model_files.sections`) against it.

    Raises
    ------
    FileError
        With every problem of the first stage that has any.
    """
    out = _Collector(loaded)
    data = loaded.data
    made: list = []
    root = _instantiate(data["model"], ("model",), out, made)
    _check_names(made, out)
    out.check()
    components = {obj.name: obj for obj, _, _ in made}
    paths = {obj.name: path for obj, path, _ in made}
    try:
        root.define_connections()
        root.define_objects()
    except Exception as exc:  # noqa: BLE001 - reported with its location
        out.add(_definition_error_path(exc, paths), f"{type(exc).__name__}: {exc}")
        out.check()
    known = _known_symbols(root)
    for obj, path, entry in made:
        for key, text in (entry.get("symbols") or {}).items():
            if key not in obj.symbols:
                names = sorted(obj.symbols)
                out.add((*path, "symbols", key),
                        f"{type(obj).__name__} {obj.name!r} has no symbol {key!r}"
                        f"{suggest(key, names)} (its symbols: {', '.join(names) or 'none'})")
                continue
            try:
                obj.symbols[key] = parse_expression(text, _symbol_resolver(known, "symbol"))
            except ExpressionError as exc:
                out.add((*path, "symbols", key), str(exc))
    out.check()
    prefetch = _prefetch_parameters(loaded, root) if with_parameters else None
    try:
        return _build_rest(loaded, sections, root, components, paths, out, prefetch,
                           with_parameters)
    finally:
        if prefetch is not None:
            prefetch.stop()


def _build_rest(loaded: LoadedFile, sections: Sequence[Section], root: ModelBase,
                components: dict, paths: dict, out: _Collector, prefetch: Any,
                with_parameters: bool) -> BuiltModel:
    """`build_model` from the kinematics on (``prefetch``: `_prefetch_parameters`)."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            root.define_kinematics()
            root.define_loads()
            root.define_constraints()
            system = root.to_system()
    except Exception as exc:  # noqa: BLE001 - modelling errors, reported at the model
        out.add(_definition_error_path(exc, paths), f"{type(exc).__name__}: {exc}")
        out.check()
    if not system.q and not system.u:
        out.add(("model", "type"), f"{type(root).__name__} {root.name!r} has no coordinates "
                "or speeds: nothing in the model moves (a model is e.g. a WhippleBicycle, a "
                "BicycleRider or a RollingDisc; 'brim list-components' lists them)")
        out.check()
    gravity_symbol = _apply_gravity(loaded, root, system, components, out)
    extra, load_units = _apply_loads(loaded, root, system, components, out)
    _apply_split(loaded, system, out)
    section_data = _check_sections(sections, SectionContext(
        loaded, root, system, components, extra, gravity_symbol, _known_symbols(root, extra),
        out.add))
    out.check()
    built = BuiltModel(loaded, root, system, components, paths, ParameterValues(),
                       gravity_symbol, extra, tuple(sections), section_data)
    built.load_units = load_units
    if gravity_symbol is not None:
        entry = loaded.data.get("gravity") or {}
        if "value" not in entry:
            built.values[gravity_symbol] = DEFAULT_GRAVITY
            built.sources[gravity_symbol] = "default"
        elif entry["value"] is not None:
            built.values[gravity_symbol] = float(entry["value"])  # finite: schema.FiniteFloat
            built.sources[gravity_symbol] = "gravity.value"
    if with_parameters:
        forked.result(prefetch)  # its values are in the cache now, or it failed: read them below
        with contextlib.redirect_stdout(io.StringIO()):
            _parameter_values(built, out)
        out.check()
    return built


def _check_sections(sections: Sequence[Section], context: SectionContext) -> dict[str, Any]:
    """Every section of the file checked against the model, in the order of
    ``sections``; what each check returned, by key."""
    found: dict[str, Any] = {}
    for section in sections:
        if section.check is not None and section.key in context.loaded.data:
            result = section.check(context)
            if result is not None:
                found[section.key] = result
    return found


def _prefetch_parameters(loaded: LoadedFile, root: ModelBase) -> Any:
    """Start loading the measured bicycles whose values are not in the cache yet.

    bicycleparameters (its import, the data files, yeadon for a rider) takes one
    to two seconds, about as long as defining the model's kinematics and
    constraints, which its values do not depend on. A forked copy of the process
    therefore loads each such bicycle and writes the values the root gives for
    it into the parameter cache (`StoredValues`), where `_parameter_values`
    finds them. Returns the `brim_cli.forked.Job`, or None (nothing to load, no
    fork, or a model whose values depend on other values: read in order). A
    failure is not reported here: the entry is then read again in order, and
    its error reported at its key.
    """
    if getattr(root, "param_values_use_known", False) or not forked.available():
        return None
    base = loaded.path.parent
    todo = []
    for entry in loaded.data.get("parameters") or []:
        if "bicycle" not in entry:
            continue
        stored = _stored_values(loaded, entry, base, None)
        if stored is not None and not stored.path.is_file():
            todo.append((entry, stored))
    if not todo:
        return None

    def load() -> None:
        for entry, stored in todo:
            data = entry.get("data")
            bicycle = load_bicycle(entry["bicycle"], rider=entry.get("rider"),
                                   path=(base / data) if data else None)
            values = root.get_param_values(
                bicycle, include_rider=bool(entry.get("include_rider", False)))
            stored.write(values, gravity_given(bicycle))

    return forked.start(load, quiet=True)


def _definition_error_path(exc: Exception, paths: dict[str, KeyPath]) -> KeyPath:
    """Where a definition error is: the component (and option) it names, else the model."""
    component = getattr(exc, "component", None)
    path = paths.get(getattr(component, "name", None)) if component is not None else None
    if path is None:
        return ("model",)
    option = getattr(exc, "option", None)
    return (*path, option) if option else path


def _apply_gravity(loaded: LoadedFile, root: ModelBase, system: System,
                   components: dict[str, BrimBase], out: _Collector) -> sm.Symbol | None:
    if "gravity" in loaded.data and loaded.data["gravity"] is None:
        return None
    entry = loaded.data.get("gravity") or {}
    symbol = sm.Symbol(entry.get("symbol", "g"))
    known = _known_symbols(root)
    if str(symbol) in known:
        other = known[str(symbol)]
        what = "an input" if _is_input(other) else "a symbol"
        out.add(("gravity", "symbol") if "symbol" in entry else ("gravity",),
                f"{symbol} is already {what} of the model ({root.get_description(other) or ''}"
                f"); give gravity its own symbol, e.g. gravity: {{symbol: g_gravity}}")
    if entry.get("direction"):
        try:
            down = resolve_path(entry["direction"], components, "vector")
        except PathError as exc:
            out.add(("gravity", "direction"), str(exc))
            return symbol
    else:
        grounds = [c for c in root.walk() if isinstance(c, GroundBase)]
        if len(grounds) != 1:
            out.add(("gravity",), "the model has no ground (or several): give "
                    "gravity.direction, a dotted path to the downward unit vector, or "
                    "'gravity: null' for no gravity")
            return symbol
        down = -grounds[0].get_normal()
    system.apply_uniform_gravity(symbol * down)
    return symbol


def load_input_units(magnitudes: Sequence[tuple[sm.Expr, str]],
                     inputs: Sequence[sm.Basic]) -> dict[sm.Basic, str]:
    """Units of ``inputs`` from the loads whose magnitudes they are.

    ``magnitudes`` holds each load's magnitude with the load's unit (N for a
    force, N m for a torque). An input is a magnitude times a pure number
    (``disturbance``, ``-2*u(t)``) in every load it appears in, with the same
    unit in each: it gets that unit. An input that is only part of a magnitude
    (``k*x(t)``, ``a(t) + b(t)``) or that is a force in one load and a torque
    in another gets none.

    Examples
    --------
    >>> from sympy.physics.mechanics import dynamicsymbols
    >>> f, x = dynamicsymbols("f x")
    >>> load_input_units([(2 * f, "N"), (3 * x + 1, "N m")], [f, x])
    {f(t): 'N'}
    """
    units: dict[sm.Basic, str] = {}
    bad: set[sm.Basic] = set()
    for expr, unit in magnitudes:
        for symbol in expr.atoms(sm.core.function.AppliedUndef):
            if symbol not in inputs:
                continue
            ratio = sm.simplify(expr / symbol)
            if not ratio.is_number or ratio == 0 or units.get(symbol, unit) != unit:
                bad.add(symbol)
            else:
                units[symbol] = unit
    return {symbol: unit for symbol, unit in units.items() if symbol not in bad}


def _apply_loads(loaded: LoadedFile, root: ModelBase, system: System,
                 components: dict[str, BrimBase], out: _Collector
                 ) -> tuple[list[sm.Basic], dict[sm.Basic, str]]:
    known = _known_symbols(root)
    before = set(known)
    resolve = _symbol_resolver(known, "input")
    extra: list[sm.Basic] = []
    magnitudes: list[tuple[sm.Expr, str]] = []

    def magnitude(path: KeyPath, text: Any) -> Any:
        try:
            expr = parse_expression(text, resolve)
        except ExpressionError as exc:
            out.add(path, str(exc))
            return None
        for sym in expr.atoms(sm.core.function.AppliedUndef):
            if symbol_name(sym) not in before and sym not in extra:
                extra.append(sym)
        return expr

    def where(path: KeyPath, text: str, want: str) -> Any:
        try:
            return resolve_path(text, components, want)
        except PathError as exc:
            out.add(path, str(exc))
            return None

    for i, entry in enumerate(loaded.data.get("loads") or []):
        path = ("loads", i)
        size = magnitude((*path, "magnitude"), entry["magnitude"])
        if size is not None:
            magnitudes.append((size, "N" if entry["type"] == "force" else "N m"))
        if entry["type"] == "force":
            point = where((*path, "point"), entry["point"], "point")
            direction = where((*path, "direction"), entry["direction"], "vector")
            if None not in (size, point, direction):
                system.add_loads(Force(point, size * direction))
        else:
            frame = where((*path, "frame"), entry["frame"], "frame")
            axis = where((*path, "axis"), entry["axis"], "vector")
            if None not in (size, frame, axis):
                system.add_loads(Torque(frame, size * axis))
    for i, entry in enumerate(loaded.data.get("actuators") or []):
        path = ("actuators", i)
        size = magnitude((*path, "magnitude"), entry["magnitude"])
        if size is not None:
            magnitudes.append((size, "N m"))
        axis = where((*path, "axis"), entry["axis"], "vector")
        target = where((*path, "target"), entry["target"], "frame")
        reaction = where((*path, "reaction"), entry["reaction"], "frame")
        if None not in (size, axis, target, reaction):
            system.add_actuators(TorqueActuator(size, axis, target, reaction))
    return extra, load_input_units(magnitudes, extra)


def _apply_split(loaded: LoadedFile, system: System, out: _Collector) -> None:
    split = loaded.data.get("split")
    if not split:
        return
    for kind, states, count, what in (
            ("q_dependent", list(system.q), len(system.holonomic_constraints),
             "holonomic constraints"),
            ("u_dependent", list(system.u), len(system.velocity_constraints),
             "velocity constraints")):
        if kind not in split:
            continue
        names = {symbol_name(s): s for s in states}
        chosen = []
        first: dict[str, int] = {}
        for i, name in enumerate(split[kind]):
            if name in first:
                out.add(("split", kind, i), f"{name!r} is listed twice (also at "
                        f"{kind}[{first[name]}])")
                continue
            first[name] = i
            if name not in names:
                out.add(("split", kind, i), f"{name!r} is not a "
                        f"{'coordinate' if kind[0] == 'q' else 'speed'} of the model"
                        f"{suggest(name, names)}")
            else:
                chosen.append(names[name])
        if len(chosen) != len(split[kind]):
            continue
        if len(chosen) != count:
            out.add(("split", kind), f"{len(chosen)} dependent for {count} {what}")
            continue
        independent = [s for s in states if s not in chosen]
        if kind == "q_dependent":
            system.q_ind, system.q_dep = independent, chosen
        else:
            system.u_ind, system.u_dep = independent, chosen


