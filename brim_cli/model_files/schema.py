"""The data model of model files, generated from the components' slot metadata.

Every registered component gets an entry model: ``type`` (its class name),
``name``, its constructor options, ``symbols`` (overrides applied after
define_objects), ``load_groups`` (the load groups that fit it) and, for models,
one field per slot whose allowed values are the entries of the registered
classes that fit the slot (a union discriminated by ``type``). A new component
therefore needs no schema code. The JSON Schema (`json_schema`) comes from the
same models.
"""

from __future__ import annotations

import inspect
import json
import typing
from functools import cache
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel, ConfigDict, Discriminator, Field, StrictBool, StrictInt, StrictStr, Tag,
    create_model)

import brim_cli  # noqa: F401  (registers every component)
from brim_cli.limits import MAX_ITEMS
from brim_cli.core import REGISTRY, ConnectionBase, LoadGroupBase, ModelBase

__all__ = ["SCHEMA_VERSION", "FiniteFloat", "ModelFile", "entry_model", "json_schema", "json_schema_text",
           "model_file_class", "option_fields"]

SCHEMA_VERSION = 1
FiniteFloat = Annotated[float, Field(strict=True, allow_inf_nan=False)]
"""A finite number: an integer or a float, not a boolean, not text, not nan or inf."""
Identifier = Annotated[str, Field(pattern=r"^(?:[A-Za-z]|_[A-Za-z0-9]|_$)[A-Za-z0-9_]*$",
                                  max_length=100,
                                  description="A Python identifier not starting with two "
                                  "underscores; it prefixes the symbols.")]
Expression = Annotated[StrictInt | FiniteFloat | StrictStr, Field(
    description="A number or an expression of numbers, symbol names, + - * / ** and "
                "elementary functions (sin, cos, sqrt, ...).")]
DottedPath = Annotated[str, Field(
    pattern=r"^-?[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$",
    description="A component name followed by attributes, e.g. rear_frame.saddle.point; "
                "a leading '-' negates a vector.")]


class Strict(BaseModel):
    """Base of all file models: unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", defer_build=True)


class _DeferredStrict(Strict):
    """`Strict`, its validator built only as part of the model that holds it: the
    component entries are built once, inside the file's model, not each on its own
    and again inside their parents (0.3 s of every command)."""

    model_config = ConfigDict(defer_build=True)


class Include(Strict):
    """Use the model of another file here (a path relative to this file)."""

    file: str = Field(description="Path of a model file whose 'model' goes here.")


def option_fields(cls: type) -> dict[str, tuple[Any, Any]]:
    """Constructor options of a component (keyword parameters besides ``name``)."""
    fields: dict[str, tuple[Any, Any]] = {}
    try:
        hints = typing.get_type_hints(cls.__init__)
    except Exception:  # pragma: no cover - unresolvable annotations
        hints = {}
    for parameter in list(inspect.signature(cls.__init__).parameters.values())[2:]:
        if parameter.kind in (parameter.VAR_POSITIONAL, parameter.VAR_KEYWORD):
            continue
        annotation = hints.get(parameter.name, Any)
        kind = {bool: StrictBool, str: StrictStr, int: StrictInt,
                float: FiniteFloat}.get(annotation, Any)
        default = None if parameter.default is parameter.empty else parameter.default
        fields[parameter.name] = (kind | None if kind is not Any else Any,
                                  Field(default=default, description=f"Option of {cls.__name__}."))
    return fields


def _union(models: list[type[BaseModel]], with_include: bool) -> Any:
    if not models:
        return None
    member: Any = models[0] if len(models) == 1 else Annotated[
        Union[tuple(models)], Field(discriminator="type")]  # noqa: UP007
    return Union[member, Include] if with_include else member  # noqa: UP007


@cache
def entry_model(cls: type, for_schema: bool = False) -> type[BaseModel]:
    """The file model of one registered component class.

    With ``for_schema`` a slot also accepts ``{file: ...}`` (an include); files are
    validated after their includes are resolved, so the validating models do not.
    """
    doc = (cls.__doc__ or "").strip().splitlines()
    fields: dict[str, Any] = {
        "type": (Literal[cls.__name__], Field(description=doc[0] if doc else cls.__name__)),
        "name": (Identifier, ...),
        "symbols": (dict[str, Expression], Field(
            default_factory=dict, max_length=MAX_ITEMS,
            description="Replace symbols after define_objects, e.g. {r: Rr} or {yaw: 0}.")),
    }
    fields.update(option_fields(cls))
    if issubclass(cls, ModelBase) and (getattr(cls, "default_convention", None) or cls.convention):
        conventions = sorted({c.convention for c in REGISTRY.models
                              if issubclass(c, cls) and c.convention})
        if conventions:
            fields["convention"] = (Literal[tuple(conventions)] | None, Field(  # type: ignore
                default=None, description="Modelling convention (from_convention)."))
    if not issubclass(cls, LoadGroupBase):
        groups = [entry_model(lg, for_schema) for lg in REGISTRY.load_groups_for(cls)]
        if groups:
            fields["load_groups"] = (list[_union(groups, False)], Field(  # type: ignore
                default_factory=list, max_length=MAX_ITEMS, description="Load groups attached to this component."))
    if issubclass(cls, ModelBase):  # a connection's model slots are filled by its parent
        for key, slot in cls.slots().items():
            candidates = [entry_model(c, for_schema) for c in REGISTRY.candidates(slot)]
            if not candidates:
                continue
            fields[key] = (_union(candidates, for_schema and slot.kind == "model") | None, Field(
                default=None, description=f"{slot.description} ({slot.type_names}"
                f"{'' if slot.required else ', optional'})."))
    return create_model(f"{cls.__name__}{'Schema' if for_schema else ''}Entry",
                        __base__=_DeferredStrict, **fields)


def _root_union(for_schema: bool) -> Any:
    models = [entry_model(c, for_schema) for c in REGISTRY.models
              if not issubclass(c, ConnectionBase)]
    return Annotated[Union[tuple(models)], Field(discriminator="type")]  # noqa: UP007


class Gravity(Strict):
    """Uniform gravity; by default along the ground's downward normal."""

    symbol: Identifier = "g"
    value: FiniteFloat | None = Field(
        default=None, description="Value of the gravity symbol. Without it, the g of the "
        "last bundled bicycle or parameter set that gives one, else 9.81; null for no "
        "value (give it under parameters).")
    direction: DottedPath | None = Field(
        default=None, description="Unit vector of the downward direction, when the model has "
        "no ground (e.g. a stationary bicycle).")


class ForceLoad(Strict):
    """A force at a point: ``magnitude * direction``."""

    type: Literal["force"]
    point: DottedPath
    direction: DottedPath
    magnitude: Expression


class TorqueLoad(Strict):
    """A torque on a frame: ``magnitude * axis``."""

    type: Literal["torque"]
    frame: DottedPath
    axis: DottedPath
    magnitude: Expression


class TorqueActuatorEntry(Strict):
    """A torque ``magnitude * axis`` on ``target`` and its opposite on ``reaction``."""

    type: Literal["torque"]
    axis: DottedPath
    target: DottedPath
    reaction: DottedPath
    magnitude: Expression


class Split(Strict):
    """Which coordinates and speeds are dependent (the rest are independent)."""

    q_dependent: list[Identifier] = Field(default_factory=list, max_length=MAX_ITEMS)
    u_dependent: list[Identifier] = Field(default_factory=list, max_length=MAX_ITEMS)


class BundledParameters(Strict):
    """A measured bicycle (and rider), bundled or from a BicycleParameters data folder."""

    bicycle: str
    rider: str | None = None
    data: str | None = Field(default=None, description="A BicycleParameters data folder "
                             "(relative to this file); default the bundled data.")
    include_rider: StrictBool = Field(default=False, description="Lump the rider into the rear "
                                "frame (bicycleparameters' own model).")


class ParameterSetFile(Strict):
    """A bicycleparameters YAML parameter set (benchmark parametrization)."""

    parameter_set: str = Field(description="Path of the YAML file, relative to this file.")


class ExplicitValues(Strict):
    """Values of symbols by name; expressions may use other symbols."""

    values: dict[str, Expression] = Field(max_length=MAX_ITEMS)


def _parameter_kind(value: Any) -> str | None:
    if isinstance(value, dict):
        for key in ("bicycle", "parameter_set", "values"):
            if key in value:
                return key
    elif isinstance(value, BaseModel):
        return {BundledParameters: "bicycle", ParameterSetFile: "parameter_set",
                ExplicitValues: "values"}.get(type(value))
    return None


ParameterEntry = Annotated[
    Union[Annotated[BundledParameters, Tag("bicycle")],  # noqa: UP007
          Annotated[ParameterSetFile, Tag("parameter_set")],
          Annotated[ExplicitValues, Tag("values")]],
    Discriminator(_parameter_kind, custom_error_type="parameter_entry",
                  custom_error_message="a parameter entry has one of the keys 'bicycle', "
                                       "'parameter_set' or 'values'")]


class SolverSettings(Strict):
    """How to integrate: ``cvodes`` (the default) or ``idas`` inside CasADi on the compiled
    equations (no Python in the loop), or scipy's methods with the Python engine."""

    method: Literal["cvodes", "idas", "DOP853", "RK45", "RK23", "Radau", "BDF", "LSODA"] = \
        "cvodes"
    rtol: FiniteFloat | None = Field(default=None, gt=0, description="Relative tolerance; "
                                     "default 1e-10 for cvodes and idas (as accurate as "
                                     "DOP853 at 1e-8 with projection), 1e-8 for scipy's.")
    atol: FiniteFloat | None = Field(default=None, gt=0, description="Absolute tolerance; "
                                     "defaults as rtol.")
    projection: StrictBool = Field(default=True, description="scipy's methods: project onto "
                             "the constraints at every output time (keeps the residuals at "
                             "1e-12). cvodes and idas solve the dependent states of every "
                             "output from the constraints.")
    max_step: FiniteFloat | None = Field(default=None, gt=0)


class FallSettings(Strict):
    """Stop when the bicycle falls: its roll angle beyond a limit."""

    roll_limit: FiniteFloat = Field(default=1.0, gt=0, description="Roll angle limit in rad.")


class VectorEntry(Strict):
    """A vector drawn in the animation: ``scale * magnitude * direction`` at ``point``."""

    point: DottedPath
    direction: DottedPath
    magnitude: Expression = 1
    scale: FiniteFloat = 1.0
    name: StrictStr | None = None
    color: StrictStr = "tab:red"


class AnimationSettings(Strict):
    """The 3D animation of the simulation."""

    enabled: StrictBool = True
    fps: FiniteFloat = Field(default=25.0, gt=0, le=100)
    vectors: list[VectorEntry] = Field(default_factory=list, max_length=MAX_ITEMS)


@cache
def _strict(model: type[BaseModel]) -> type[BaseModel]:
    """``model`` with strict types and finite numbers (a controller's parameters)."""
    return type(model.__name__, (model,), {
        "__module__": model.__module__, "__qualname__": model.__qualname__,
        "__doc__": model.__doc__,
        "model_config": ConfigDict(strict=True, allow_inf_nan=False)})


def _controller_union() -> Any:
    from brim_cli.simulation.controllers import CONTROLLERS

    models = [_strict(cls.Parameters) for cls in CONTROLLERS.values()]
    return Annotated[Union[tuple(models)], Field(discriminator="type")]  # noqa: UP007


@cache
def simulation_class() -> type[BaseModel]:
    """The ``simulation:`` section."""
    return create_model(
        "Simulation", __base__=Strict,
        __doc__="How to simulate the model with 'brim simulate'.",
        duration=(FiniteFloat, Field(gt=0, description="Simulated time in s.")),
        output_step=(FiniteFloat, Field(default=0.01, gt=0,
                                        description="Time between outputs, s.")),
        solver=(SolverSettings, Field(default_factory=SolverSettings)),
        initial_conditions=(dict[str, FiniteFloat], Field(
            default_factory=dict, max_length=MAX_ITEMS, description="Coordinates and speeds by name (guesses for the "
            "dependent ones); 'forward_speed' (m/s) sets the upright motion at that speed.")),
        inputs=(dict[str, _controller_union()], Field(
            default_factory=dict, max_length=MAX_ITEMS, description="A controller for each input, by input name.")),
        fall=(FallSettings | None, Field(default_factory=FallSettings)),
        animation=(AnimationSettings, Field(default_factory=AnimationSettings)),
    )


# The optimization section (brim optimize; see docs/optimal_control.md) ----------------------
class FreeDuration(Strict):
    """A duration the optimizer chooses within bounds."""

    min: FiniteFloat = Field(gt=0, description="Shortest duration, s.")
    max: FiniteFloat = Field(gt=0, description="Longest duration, s.")
    guess: FiniteFloat | None = Field(default=None, gt=0, description="Duration of the "
                                      "initial guess; default the middle of the bounds.")


class TrackingTerm(Strict):
    """``weight * integral of (signal - target)^2 dt``."""

    type: Literal["tracking"]
    name: Identifier | None = None
    signal: Identifier = Field(description="A state or input name.")
    target: Expression = Field(description="An expression of t, states, inputs and "
                               "parameters, e.g. lane_change(bicycle_q1, 7, 11, 1).")
    weight: FiniteFloat = Field(default=1.0, ge=0)


class EffortTerm(Strict):
    """``weight * integral of the sum of the squared inputs dt``."""

    type: Literal["effort"]
    name: Identifier | None = None
    inputs: list[Identifier] | None = Field(default=None, max_length=MAX_ITEMS,
                                            description="Default: every optimized input.")
    weight: FiniteFloat = Field(default=1.0, ge=0)


class IntegralTerm(Strict):
    """``weight * integral of integrand dt``."""

    type: Literal["integral"]
    name: Identifier | None = None
    integrand: Expression = Field(description="An expression of t, states, inputs and "
                                  "parameters.")
    weight: FiniteFloat = Field(default=1.0, ge=0)


class InstanceConstraintEntry(Strict):
    """Values at one node (``node``, ``at`` or ``time``), and/or periodic signals."""

    node: StrictInt | None = Field(default=None, description="0-based node; negative "
                                   "counts from the end.")
    at: Literal["start", "end"] | None = None
    time: FiniteFloat | None = Field(default=None, ge=0, description="s; the nearest node.")
    values: dict[str, FiniteFloat] = Field(default_factory=dict, max_length=MAX_ITEMS)
    periodic: list[Identifier] = Field(default_factory=list, max_length=MAX_ITEMS,
                                       description="Equal at the first and the last node.")


class SimulationGuess(Strict):
    """A simulation of the file's simulation section over the nodes, with overrides."""

    type: Literal["simulation"] = "simulation"
    initial_conditions: dict[str, FiniteFloat] = Field(default_factory=dict,
                                                       max_length=MAX_ITEMS)
    inputs: dict[str, Any] = Field(default_factory=dict, max_length=MAX_ITEMS,
                                   description="Controllers replacing the file's, by input.")


class CsvGuess(Strict):
    """A CSV with a t column and every state (inputs optional), interpolated."""

    type: Literal["csv"]
    file: StrictStr = Field(description="Relative to this file.")


class ConstantGuess(Strict):
    """Constant values by name (others zero)."""

    type: Literal["constant"]
    values: dict[str, FiniteFloat] = Field(default_factory=dict, max_length=MAX_ITEMS)


class SolutionGuess(Strict):
    """An earlier 'brim optimize' output folder (its solution.csv)."""

    type: Literal["solution"]
    folder: StrictStr = Field(description="Relative to this file.")


class OptimizerSettings(Strict):
    """IPOPT's settings."""

    hessian: Literal["exact", "limited-memory"] = "exact"
    tolerance: FiniteFloat = Field(default=1e-8, gt=0)
    max_iterations: StrictInt = Field(default=3000, ge=1, le=1_000_000)


@cache
def optimization_class() -> type[BaseModel]:
    """The ``optimization:`` section."""
    controller = _controller_union()
    simulation_guess = create_model(
        "SimulationGuessEntry", __base__=SimulationGuess,
        inputs=(dict[str, controller], Field(default_factory=dict, max_length=MAX_ITEMS)))
    guess = Annotated[Union[simulation_guess, CsvGuess, ConstantGuess,  # noqa: UP007
                            SolutionGuess], Field(discriminator="type")]
    term = Annotated[Union[TrackingTerm, EffortTerm, IntegralTerm],  # noqa: UP007
                     Field(discriminator="type")]
    return create_model(
        "Optimization", __base__=Strict,
        __doc__="A trajectory optimization for 'brim optimize' (docs/optimal_control.md).",
        duration=(Annotated[FiniteFloat, Field(gt=0)] | FreeDuration, Field(
            description="Fixed duration in s (> 0), or {min, max, guess}.")),
        nodes=(StrictInt, Field(ge=2, le=100_000, description="Number of nodes.")),
        collocation=(Literal["backward_euler", "trapezoidal", "hermite_simpson"], Field(
            default="backward_euler", description="backward_euler (first order, as the "
            "SymBRiM paper), trapezoidal (second order) or hermite_simpson (fourth order, "
            "with a midpoint per interval); docs/optimal_control.md.")),
        consistent_start=(StrictBool | None, Field(default=None, description="backward_euler "
                          "only (default true): the first node satisfies the constraints "
                          "too; false leaves it free, as opty (and the SymBRiM paper) does. "
                          "The other collocations impose the constraints at every node.")),
        inputs=(list[Identifier] | None, Field(default=None, max_length=MAX_ITEMS,
                description="The inputs the optimizer chooses; default all not in "
                "fixed_inputs.")),
        fixed_inputs=(dict[str, controller], Field(default_factory=dict,
                      max_length=MAX_ITEMS, description="Controllers of the other inputs.")),
        objective=(list[term], Field(min_length=1, max_length=MAX_ITEMS)),
        bounds=(dict[str, tuple[FiniteFloat | None, FiniteFloat | None]], Field(
            default_factory=dict, max_length=MAX_ITEMS,
            description="State or input name -> [low, high] (null: unbounded).")),
        constraints=(list[InstanceConstraintEntry], Field(default_factory=list,
                                                          max_length=MAX_ITEMS)),
        initial_guess=(guess, Field(default_factory=simulation_guess)),
        solver=(OptimizerSettings, Field(default_factory=OptimizerSettings)),
    )


class SweepRange(Strict):
    """Evenly spaced values from ``start`` to ``stop`` (both included)."""

    start: FiniteFloat
    stop: FiniteFloat
    count: StrictInt = Field(ge=1, le=100_000)


class RandomSamples(Strict):
    """Seeded samples, uniform in each range; combined with every grid point."""

    count: StrictInt = Field(ge=1, le=100_000)
    seed: StrictInt = Field(default=0, ge=0)
    ranges: dict[str, tuple[FiniteFloat, FiniteFloat]] = Field(
        max_length=MAX_ITEMS,
        description="Swept name -> [low, high] (low <= high).")


class SweepSettings(Strict):
    """What 'brim sweep' varies and computes (see docs/sweeps.md).

    Swept names are parameters (symbol names), free variables used in ``set``,
    ``initial_conditions.<name>``, ``inputs.<input>.<parameter>`` or ``duration``
    (the last three for simulations).
    """

    compute: Literal["eigenvalues", "simulation"] = Field(
        description="Per point: eigenvalues and critical speeds, or a simulation with "
        "summary metrics.")
    speeds: StrictStr | list[FiniteFloat] | None = Field(
        default=None, description="For eigenvalues: start:stop:step (m/s) or a list.")
    grid: dict[str, SweepRange | list[FiniteFloat]] = Field(
        max_length=MAX_ITEMS,
        default_factory=dict, description="Swept name -> values; every combination.")
    random: RandomSamples | None = None
    set: dict[str, Expression] = Field(
        max_length=MAX_ITEMS,
        default_factory=dict, description="Parameter -> expression of the swept names and "
        "the other parameters, evaluated in order at each point.")
    save_trajectories: StrictBool = Field(default=False, description="Simulations: write each "
                                    "point's trajectory CSV too.")


@cache
def model_file_class(for_schema: bool = False) -> type[BaseModel]:
    """The top-level model of a model file (see `entry_model` for ``for_schema``)."""
    return create_model(
        "ModelFile" if not for_schema else "BrimModelFile", __base__=Strict,
        schema_version=(Literal[SCHEMA_VERSION], Field(
            description="Version of the model-file format.")),
        description=(StrictStr | None, None),
        model=(_root_union(for_schema), Field(description="The root component of the model.")),
        gravity=(Gravity | None, Field(default_factory=Gravity)),
        loads=(list[Annotated[Union[ForceLoad, TorqueLoad],  # noqa: UP007
                              Field(discriminator="type")]], Field(
            default_factory=list, max_length=MAX_ITEMS)),
        actuators=(list[TorqueActuatorEntry], Field(default_factory=list,
                                                     max_length=MAX_ITEMS)),
        split=(Split | None, None),
        parameters=(list[ParameterEntry], Field(default_factory=list, max_length=MAX_ITEMS,
                                                description=(
            "Parameter sources; later entries override earlier ones."))),
        simulation=(simulation_class() | None, None),
        sweep=(SweepSettings | None, None),
        optimization=(optimization_class() | None, None),
    )


class _ModelFileAlias:
    def __getattr__(self, name: str) -> Any:
        return getattr(model_file_class(), name)

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return model_file_class()(*args, **kwargs)


ModelFile = _ModelFileAlias()


def json_schema() -> dict[str, Any]:
    """The JSON Schema of model files."""
    schema = model_file_class(for_schema=True).model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "brim_cli model file"
    return schema


def json_schema_text() -> str:
    """The JSON Schema as committed in ``schemas/brim-model.schema.json``."""
    return json.dumps(json_schema(), indent=2, sort_keys=True) + "\n"
