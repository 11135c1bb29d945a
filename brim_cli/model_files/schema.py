"""The data model of model files, generated from the components' slot metadata.

Every registered component gets an entry model: ``type`` (its class name),
``name``, its constructor options, ``symbols`` (overrides applied after
define_objects), ``load_groups`` (the load groups that fit it) and, for models,
one field per slot whose allowed values are the entries of the registered
classes that fit the slot (a union discriminated by ``type``). A new component
therefore needs no schema code. The file's feature sections (``simulation:``,
...) come from the features (`brim_cli.model_files.sections`): each function
of the file's model takes them. The JSON Schema (`json_schema`) comes from the
same models.
"""

from __future__ import annotations

import inspect
import json
import typing
from functools import cache
from collections.abc import Sequence
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel, ConfigDict, Discriminator, Field, StrictBool, StrictInt, StrictStr, Tag,
    create_model)

import brim_cli  # noqa: F401  (registers every component)
from brim_cli.limits import MAX_ITEMS
from brim_cli.core import REGISTRY, ConnectionBase, LoadGroupBase, ModelBase
from brim_cli.model_files.sections import Section

__all__ = ["SCHEMA_VERSION", "DottedPath", "Expression", "FiniteFloat", "Identifier", "Strict",
           "entry_model", "json_schema", "json_schema_text", "model_file_class",
           "option_fields"]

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


@cache
def _model_file_class(sections: tuple[Section, ...], for_schema: bool) -> type[BaseModel]:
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
        **{section.key: (section.model() | None, None) for section in sections},
    )


def model_file_class(sections: Sequence[Section], for_schema: bool = False
                     ) -> type[BaseModel]:
    """The top-level model of a model file with the feature ``sections`` (see
    `entry_model` for ``for_schema``)."""
    return _model_file_class(tuple(sections), for_schema)


def json_schema(sections: Sequence[Section]) -> dict[str, Any]:
    """The JSON Schema of model files with the feature ``sections``."""
    schema = model_file_class(sections, for_schema=True).model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "brim_cli model file"
    return schema


def json_schema_text(sections: Sequence[Section]) -> str:
    """The JSON Schema as committed in ``schemas/brim-model.schema.json`` (with every
    feature's section)."""
    return json.dumps(json_schema(sections), indent=2, sort_keys=True) + "\n"
