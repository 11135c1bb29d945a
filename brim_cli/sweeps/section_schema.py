"""The schema of a model file's ``sweep:`` section (see docs/sweeps.md and
`brim_cli.sweeps.section`).

Pydantic classes take time to build: this module is imported when the schema is
needed, not by the section's description.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, StrictBool, StrictInt, StrictStr

from brim_cli.limits import MAX_ITEMS
from brim_cli.model_files.schema import Expression, FiniteFloat, Strict

__all__ = ["RandomSamples", "SweepRange", "SweepSettings"]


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
