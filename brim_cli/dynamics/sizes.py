"""The sizes of an engine spec, read the same way by every object that holds one.

`NumericEquationsOfMotion` (`brim_cli.dynamics.eoms`) and `CompiledModel`
(`brim_cli.dynamics.compiled`) both keep the spec of `brim_cli.dynamics.runtime`
as ``spec``; their sizes come from this one mixin. (The runtime module itself
is copied verbatim into ``brim derive --output`` modules, so it stays as it is.)

Examples
--------
>>> class Held(SpecSizes):
...     spec = {"n_q": 8, "n_u": 3, "n_aux": 0, "n_constraints": 5, "n_holonomic": 1,
...             "n_bodies": 4}
>>> Held().n_q, Held().n_states
(8, 11)
"""

from __future__ import annotations

from typing import Any

__all__ = ["SpecSizes"]


class SpecSizes:
    """Sizes of the equations, read from ``self.spec`` (a `brim_cli.dynamics.runtime` spec)."""

    spec: dict[str, Any]

    @property
    def n_q(self) -> int:
        """Number of coordinates."""
        return self.spec["n_q"]

    @property
    def n_u(self) -> int:
        """Number of speeds."""
        return self.spec["n_u"]

    @property
    def n_states(self) -> int:
        """Number of states, coordinates and speeds."""
        return self.spec["n_q"] + self.spec["n_u"]

    @property
    def n_aux(self) -> int:
        """Number of auxiliary speeds."""
        return self.spec["n_aux"]

    @property
    def n_constraints(self) -> int:
        """Number of velocity constraints."""
        return self.spec["n_constraints"]

    @property
    def n_holonomic(self) -> int:
        """Number of holonomic constraints."""
        return self.spec["n_holonomic"]

    @property
    def n_bodies(self) -> int:
        """Number of bodies with mass."""
        return self.spec["n_bodies"]
