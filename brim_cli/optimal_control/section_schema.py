"""The schema of a model file's ``optimization:`` section (see docs/optimal_control.md
and `brim_cli.optimal_control.section`).

Pydantic classes take time to build: this module is imported when the schema is
needed, not by the section's description.
"""

from __future__ import annotations

from functools import cache
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, Field, StrictBool, StrictInt, StrictStr, create_model

from brim_cli.limits import MAX_ITEMS
from brim_cli.model_files.schema import Expression, FiniteFloat, Identifier, Strict
from brim_cli.simulation.section_schema import controller_union

__all__ = ["ConstantGuess", "CsvGuess", "EffortTerm", "FreeDuration", "InstanceConstraintEntry",
           "IntegralTerm", "OptimizerSettings", "SimulationGuess", "SolutionGuess",
           "TrackingTerm", "optimization_class"]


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
    controller = controller_union()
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
