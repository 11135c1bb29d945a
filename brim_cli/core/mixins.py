"""Mixins shared by components."""

from __future__ import annotations

from sympy.physics.mechanics import ReferenceFrame, RigidBody, System, Vector

__all__ = ["NewtonianBodyMixin"]


class NewtonianBodyMixin:
    """A component that is one rigid body named after the component.

    ``_define_objects`` creates ``RigidBody(name)`` (mass ``<name>_mass``,
    inertia ``<name>_ixx`` ...) and the component's System with that body.
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        self._body = self._add_body(RigidBody(self.name), self.name.replace("_", " "))
        self._system = System.from_newtonian(self._body)

    @property
    def body(self) -> RigidBody:
        """The rigid body of the component."""
        return self._body

    @property
    def frame(self) -> ReferenceFrame:
        """The body-fixed frame."""
        return self._body.frame

    @property
    def x(self) -> Vector:
        """Body-fixed x axis."""
        return self._body.frame.x

    @property
    def y(self) -> Vector:
        """Body-fixed y axis."""
        return self._body.frame.y

    @property
    def z(self) -> Vector:
        """Body-fixed z axis."""
        return self._body.frame.z
