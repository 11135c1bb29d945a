"""Attachments: a frame and a point that other components connect to."""

from __future__ import annotations

from sympy import S
from sympy.physics.mechanics import (
    Dyadic, Point, ReferenceFrame, RigidBody, Vector, inertia)

__all__ = ["Attachment", "Hub", "MasslessBody"]


class MasslessBody(RigidBody):
    """A rigid body without mass or inertia.

    sympy's joints connect bodies, not bare frame-point pairs; a massless body
    wraps an attachment for them and contributes nothing to the dynamics.
    """

    def __init__(self, name: str, masscenter: Point | None = None,
                 frame: ReferenceFrame | None = None) -> None:
        frame = frame if frame is not None else ReferenceFrame(f"{name}_frame")
        masscenter = masscenter if masscenter is not None else Point(f"{name}_masscenter")
        super().__init__(name, masscenter, frame, S.Zero, (inertia(frame, 0, 0, 0),
                                                        masscenter))

    # Mass, inertia and potential energy are fixed at zero: setting them is an
    # AttributeError, as for a read-only attribute (SymBRiM's behaviour).
    @RigidBody.mass.setter
    def mass(self, mass):  # noqa: D102
        if S(mass) != 0:
            raise AttributeError(f"A massless body cannot have mass {mass}.")
        self._mass = S.Zero

    @RigidBody.inertia.setter
    def inertia(self, inertia_value):  # noqa: D102
        dyadic = inertia_value[0]
        if isinstance(dyadic, Dyadic) and dyadic != Dyadic(0):
            raise AttributeError("A massless body cannot have inertia.")
        RigidBody.inertia.fset(self, inertia_value)

    @RigidBody.potential_energy.setter
    def potential_energy(self, energy):  # noqa: D102
        if S(energy) != 0:
            raise AttributeError("A massless body cannot have potential energy.")
        RigidBody.potential_energy.fset(self, S.Zero)

    def kinetic_energy(self, frame: ReferenceFrame) -> S.Zero:
        """Zero: without mass or inertia there is no kinetic energy (no velocity needed)."""
        return S.Zero

    def linear_momentum(self, frame: ReferenceFrame) -> Vector:
        """Zero, without asking for the mass centre's velocity."""
        return Vector(0)

    def angular_momentum(self, point: Point, frame: ReferenceFrame) -> Vector:
        """Zero, without asking for velocities."""
        return Vector(0)


def _checked_name(name: object) -> str:
    text = str(name)
    if not text.isidentifier():
        raise ValueError(f"An attachment name must be a valid identifier, not {name!r}.")
    return text


class Attachment:
    """A frame and a point fixed in it, where another component attaches.

    Parameters
    ----------
    frame : ReferenceFrame
        Orientation of the attachment.
    point : Point
        Location of the attachment; it is fixed in ``frame``.

    Examples
    --------
    >>> a = Attachment.from_name("saddle")
    >>> a.frame, a.point
    (saddle_frame, saddle_point)
    """

    __slots__ = ("_frame", "_point")

    def __init__(self, frame: ReferenceFrame, point: Point) -> None:
        if not isinstance(frame, ReferenceFrame):
            raise TypeError(f"An attachment frame must be a ReferenceFrame, not {frame!r}.")
        if not isinstance(point, Point):
            raise TypeError(f"An attachment point must be a Point, not {point!r}.")
        self._frame = frame
        self._point = point
        point.set_vel(frame, 0)

    @classmethod
    def from_name(cls, name: str) -> Attachment:
        """Create an attachment with frame ``<name>_frame`` and point ``<name>_point``."""
        name = _checked_name(name)
        return cls(ReferenceFrame(f"{name}_frame"), Point(f"{name}_point"))

    @property
    def frame(self) -> ReferenceFrame:
        """Orientation of the attachment."""
        return self._frame

    @property
    def point(self) -> Point:
        """Location of the attachment."""
        return self._point

    def to_valid_joint_arg(self, name: str = "massless_body") -> MasslessBody:
        """The attachment as a massless body, which sympy joints accept."""
        return MasslessBody(name, self.point, self.frame)

    def __iter__(self):
        return iter((self._frame, self._point))

    def __getitem__(self, index: int) -> ReferenceFrame | Point:
        """``attachment[0]`` is the frame, ``attachment[1]`` the point (as unpacking)."""
        return (self._frame, self._point)[index]

    def __repr__(self) -> str:
        return f"{type(self).__name__}(frame={self._frame}, point={self._point})"


_AXES = {"x": 0, "y": 1, "z": 2}


class Hub(Attachment):
    """An attachment with a rotation axis, for a wheel or a steer joint.

    Parameters
    ----------
    frame, point
        As for `Attachment`.
    axis : str or Vector
        ``"x"``, ``"+y"``, ``"-z"`` (an axis of ``frame``) or a Vector fixed in
        ``frame``.
    """

    __slots__ = ("_axis",)

    def __init__(self, frame: ReferenceFrame, point: Point, axis: str | Vector) -> None:
        super().__init__(frame, point)
        if isinstance(axis, str):
            text = axis.strip().lower()
            sign = -1 if text.startswith("-") else 1
            key = text.lstrip("+-")
            if key not in _AXES:
                raise ValueError(f"A hub axis must be one of x, y, z with an optional "
                                 f"sign, not {axis!r}.")
            axis = sign * [frame.x, frame.y, frame.z][_AXES[key]]
        elif not isinstance(axis, Vector):
            raise TypeError(f"A hub axis must be a string or a Vector, not {axis!r}.")
        elif axis.dt(frame) != 0:
            raise ValueError(f"The hub axis {axis} is not fixed in {frame}.")
        self._axis = axis

    @classmethod
    def from_name(cls, name: str, axis: str | Vector = "y") -> Hub:  # type: ignore[override]
        """Create a hub with frame ``<name>_frame`` and point ``<name>_point``."""
        name = _checked_name(name)
        frame = ReferenceFrame(f"{name}_frame")
        return cls(frame, Point(f"{name}_point"), axis)

    @property
    def axis(self) -> Vector:
        """Rotation axis of the hub."""
        return self._axis

    def __repr__(self) -> str:
        return f"Hub(frame={self._frame}, point={self._point}, axis={self._axis})"
