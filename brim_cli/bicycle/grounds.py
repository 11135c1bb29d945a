"""Grounds: the Newtonian body a bicycle rolls on."""

from __future__ import annotations

from abc import abstractmethod
from typing import Any

from sympy.physics.mechanics import Point, ReferenceFrame, System, Vector

from brim_cli.core import MasslessBody, ModelBase

__all__ = ["FlatGround", "GroundBase"]


class GroundBase(ModelBase, abstract=True):
    """Base class of grounds: an inertial frame and an origin fixed in it.

    The ground is massless: it is the Newtonian reference, so no mass or
    inertia of it appears in the equations of motion.
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        self._body = MasslessBody(self.name, Point(f"{self.name}_origin"),
                                  ReferenceFrame(f"{self.name}_frame"))
        self._system = System(self._body.frame, self._body.masscenter)

    @property
    def body(self) -> MasslessBody:
        """The (massless) body of the ground."""
        return self._body

    @property
    def frame(self) -> ReferenceFrame:
        """The inertial frame."""
        return self._body.frame

    @property
    def origin(self) -> Point:
        """The origin, fixed in the ground."""
        return self._body.masscenter

    @abstractmethod
    def get_normal(self, position: Any = None) -> Vector:
        """Unit normal pointing up, away from the ground, at ``position``."""

    @abstractmethod
    def get_tangent_vectors(self, position: Any = None) -> tuple[Vector, Vector]:
        """Two orthonormal tangent vectors of the ground at ``position``."""

    @abstractmethod
    def set_pos_point(self, point: Point, position: tuple[Any, ...]) -> None:
        """Position ``point`` in the ground surface at surface coordinates ``position``."""


_NORMALS = {"x": 0, "y": 1, "z": 2}


class FlatGround(GroundBase):
    """Flat ground; by default its z axis points down (Moore's convention).

    Parameters
    ----------
    name : str
        Name of the ground.
    normal : str, optional
        The upward normal of the ground as an axis of the ground frame, one of
        ``"x"``, ``"y"``, ``"z"`` with an optional sign. The default ``"-z"``
        (upward normal -z) means that z points down, as in Moore's convention.

    Examples
    --------
    >>> ground = FlatGround("ground")
    >>> ground.define_all()
    >>> ground.get_normal()
    - ground_frame.z
    """

    def __init__(self, name: str, normal: str = "-z") -> None:
        super().__init__(name)
        text = normal.strip().lower() if isinstance(normal, str) else ""
        if text.lstrip("+-") not in _NORMALS or len(text.lstrip("+-")) != 1 or \
                len(text) - len(text.lstrip("+-")) > 1:
            raise ValueError(f"The normal of a flat ground must be one of x, y, z with an "
                             f"optional sign (default '-z'), not {normal!r}.")
        self._normal_sign = -1 if text.startswith("-") else 1
        self._normal_index = _NORMALS[text.lstrip("+-")]

    @property
    def normal_option(self) -> str:
        """The normal option as given, normalized (e.g. ``"-z"``)."""
        return ("-" if self._normal_sign < 0 else "+") + "xyz"[self._normal_index]

    def _axes(self) -> list[Vector]:
        return [self.frame.x, self.frame.y, self.frame.z]

    def get_normal(self, position: Any = None) -> Vector:
        return self._normal_sign * self._axes()[self._normal_index]

    def get_tangent_vectors(self, position: Any = None) -> tuple[Vector, Vector]:
        axes = self._axes()
        first, second = (i for i in range(3) if i != self._normal_index)
        return axes[first], axes[second]

    def set_pos_point(self, point: Point, position: tuple[Any, ...]) -> None:
        """Position ``point`` at ``origin + a*t1 + b*t2`` for ``position = (a, b)``."""
        if isinstance(position, Point | Vector) or len(position) != 2:
            raise ValueError("A point in a flat ground is given by its two surface "
                             f"coordinates (a, b), not {position!r}.")
        t1, t2 = self.get_tangent_vectors()
        point.set_pos(self.origin, position[0] * t1 + position[1] * t2)
