"""The schema of a model file's ``simulation:`` section (see `brim_cli.simulation.section`).

Pydantic classes take time to build: this module is imported when the schema is
needed, not by the section's description.
"""

from __future__ import annotations

from functools import cache
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, StrictBool, StrictStr, create_model

from brim_cli.limits import MAX_ITEMS
from brim_cli.model_files.schema import DottedPath, Expression, FiniteFloat, Strict

__all__ = ["AnimationSettings", "FallSettings", "SolverSettings", "VectorEntry",
           "controller_union", "simulation_class", "strict_parameters"]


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
def strict_parameters(model: type[BaseModel]) -> type[BaseModel]:
    """``model`` with strict types and finite numbers (a controller's parameters)."""
    return type(model.__name__, (model,), {
        "__module__": model.__module__, "__qualname__": model.__qualname__,
        "__doc__": model.__doc__,
        "model_config": ConfigDict(strict=True, allow_inf_nan=False)})


def controller_union() -> Any:
    """The controllers' parameter models, discriminated by ``type``."""
    from brim_cli.simulation.controllers import CONTROLLERS

    models = [strict_parameters(cls.Parameters) for cls in CONTROLLERS.values()]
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
        inputs=(dict[str, controller_union()], Field(
            default_factory=dict, max_length=MAX_ITEMS, description="A controller for each input, by input name.")),
        fall=(FallSettings | None, Field(default_factory=FallSettings)),
        animation=(AnimationSettings, Field(default_factory=AnimationSettings)),
    )
