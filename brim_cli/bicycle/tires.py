"""Tyres: the connection between a wheel and the ground.

A tyre locates the contact point from the wheel's shape, adds the no-slip
constraints it models, the tyre forces it does not constrain (as inputs) and,
optionally, the normal force as a noncontributing force (an auxiliary speed),
so that the equations of motion also give the contact normal force.
"""

from __future__ import annotations

from typing import Any

from sympy import Basic, atan2
from sympy.physics.mechanics import Force, Point, System, Torque, Vector

from brim_cli.bicycle.grounds import FlatGround, GroundBase
from brim_cli.bicycle.wheels import KnifeEdgeWheel, ToroidalWheel, WheelBase
from brim_cli.core import ConnectionBase, ModelSlot, check_zero

__all__ = ["InContactTire", "NonHolonomicTire", "TireBase"]


class TireBase(ConnectionBase, abstract=True):
    """Base class of tyres: a contact point between a wheel and the ground.

    The unit axes at the contact point (``upward_radial_axis`` from the contact
    point to the wheel centre in the wheel plane, ``longitudinal_axis`` along
    the rolling direction, ``lateral_axis`` in the ground plane perpendicular
    to it) are computed from the wheel's rotation axis and the ground normal; a
    parent model may set simpler but equal expressions for them.
    """

    ground = ModelSlot(GroundBase, "Ground the wheel rolls on.")
    wheel = ModelSlot(WheelBase, "Wheel in contact with the ground.")

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._axes: dict[str, Vector] = {}
        self._wheel_axis: Vector | None = None
        self._on_ground: bool | None = None

    def _define_objects(self) -> None:
        super()._define_objects()
        self._contact_point = Point(f"{self.name}_contact_point")
        self._system = System(self.ground.frame, self.ground.origin)

    @property
    def contact_point(self) -> Point:
        """The (geometric) contact point in the ground surface."""
        return self._contact_point

    # Axes ------------------------------------------------------------------------
    @property
    def wheel_axis(self) -> Vector:
        """The wheel's rotation axis as used for the contact geometry.

        Defaults to ``wheel.rotation_axis``; a parent may give the same vector
        expressed in the wheel's carrier frame, which is free of the wheel angle.
        """
        return self._wheel_axis if self._wheel_axis is not None else self.wheel.rotation_axis

    @wheel_axis.setter
    def wheel_axis(self, axis: Vector) -> None:
        if not check_zero(axis.cross(self.wheel.rotation_axis)) or \
                not check_zero(axis.magnitude() - 1):
            raise ValueError(f"The wheel axis of {self!r} must be a unit vector along the "
                             f"wheel's rotation axis, not {axis}.")
        self._wheel_axis = axis

    def _normal(self) -> Vector:
        return self.ground.get_normal(self._contact_point)

    def _default_axis(self, key: str) -> Vector:
        a, n = self.wheel_axis, self._normal()
        if key == "upward_radial":
            return a.cross(n.cross(a)).normalize()
        if key == "longitudinal":
            return n.cross(a).normalize()
        return n.cross(a).cross(n).normalize()

    def _axis(self, key: str) -> Vector:
        if key not in self._axes:
            self._axes[key] = self._default_axis(key)
        return self._axes[key]

    def _set_axis(self, key: str, axis: Vector) -> None:
        if not isinstance(axis, Vector):
            raise TypeError(f"The {key} axis of {self!r} must be a Vector, not {axis!r}.")
        if not check_zero(axis.magnitude() - 1):
            raise ValueError(f"The {key} axis of {self!r} must be a unit vector.")
        if not check_zero(axis.cross(self._default_axis(key))) or \
                not check_zero(axis.dot(self._default_axis(key)) - 1):
            raise ValueError(f"The {key} axis {axis} of {self!r} does not match the "
                             "contact geometry of its wheel and ground.")
        self._axes[key] = axis

    upward_radial_axis = property(
        lambda self: self._axis("upward_radial"),
        lambda self, axis: self._set_axis("upward_radial", axis),
        doc="Unit vector from the contact point towards the wheel centre, in the wheel plane.")
    longitudinal_axis = property(
        lambda self: self._axis("longitudinal"),
        lambda self, axis: self._set_axis("longitudinal", axis),
        doc="Unit vector in the ground plane along the heading of the wheel.")
    lateral_axis = property(
        lambda self: self._axis("lateral"),
        lambda self, axis: self._set_axis("lateral", axis),
        doc="Unit vector in the ground plane perpendicular to the longitudinal axis.")

    # Contact ---------------------------------------------------------------------
    @property
    def on_ground(self) -> bool:
        """Whether the contact point is placed in the ground surface by coordinates.

        Then no holonomic contact constraint is needed. The parent model may
        set it; otherwise it is determined from the contact point's position.
        """
        if self._on_ground is None:
            if not self._contact_point._pos_dict:
                return False
            try:
                height = self._contact_point.pos_from(self.ground.origin).dot(self._normal())
            except ValueError:  # positioned, but not (yet) from the ground: not on it
                return False
            self._on_ground = bool(check_zero(height))
        return self._on_ground

    @on_ground.setter
    def on_ground(self, value: bool) -> None:
        self._on_ground = bool(value)

    def _set_pos_contact_point(self) -> None:
        if not isinstance(self.ground, FlatGround):
            raise NotImplementedError(f"{type(self).__name__} supports flat ground only.")
        wheel = self.wheel
        if isinstance(wheel, KnifeEdgeWheel):
            offset = wheel.radius * self.upward_radial_axis
        elif isinstance(wheel, ToroidalWheel):
            offset = (wheel.radius * self.upward_radial_axis
                      + wheel.transverse_radius * self._normal())
        else:
            raise NotImplementedError(
                f"{type(self).__name__} does not know the shape of {type(wheel).__name__}.")
        wheel.center.set_pos(self._contact_point, offset)

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        self._set_pos_contact_point()

    # Outputs ---------------------------------------------------------------------
    @property
    def camber_angle(self) -> Basic:
        """Camber angle: from the ground normal to the wheel's upward radial axis,
        positive towards the lateral axis."""
        up, n = self.upward_radial_axis, self._normal()
        return atan2(up.dot(self.lateral_axis), up.dot(n))

    def material_point_velocity(self) -> Vector:
        """Inertial velocity of the wheel's material point at the contact point.

        It includes the contact point's auxiliary velocity (if any), so that it
        is the velocity of the point the contact force acts on.
        """
        frame = self.ground.frame
        wheel = self.wheel
        velocity = (wheel.center.vel(frame) + wheel.frame.ang_vel_in(frame).cross(
            self._contact_point.pos_from(wheel.center)))
        handler = self.auxiliary_handler
        if handler is not None and handler.applied:
            velocity += (handler.get_auxiliary_velocity(self._contact_point)
                         - handler.get_auxiliary_velocity(wheel.center))
        return velocity

    @property
    def slip_angle(self) -> Basic:
        """Angle between the wheel heading and the contact point's velocity."""
        v = self._contact_point.vel(self.ground.frame)
        return atan2(v.dot(-self.lateral_axis), v.dot(self.longitudinal_axis))


class InContactTire(TireBase):
    """A tyre that stays in contact with flat ground, optionally slipping.

    Parameters
    ----------
    name : str
        Name of the tyre.
    compute_normal_force : bool, optional
        Add the normal force ``Fz`` as a noncontributing force with an
        auxiliary speed, so that the equations give its value. Default True.
    no_lateral_slip, no_longitudinal_slip : bool, optional
        Constrain the contact point's material velocity laterally and/or
        longitudinally. A direction that is not constrained gets a tyre force
        input instead (``Fy`` with self-aligning moment ``Mz``, or ``Fx``), and a
        slipping tyre a rolling resistance moment ``Mx``. Default False.
    substitute_loads : bool, optional
        Replace the force inputs by the expressions of `load_equations` (a
        hook for tyre models). Default False.

    Notes
    -----
    The tyre forces act on the wheel at its material contact point. The
    normal force is positive when the ground pushes the wheel up.
    """

    ground = ModelSlot(FlatGround, "Flat ground the wheel rolls on.")
    wheel = ModelSlot((KnifeEdgeWheel, ToroidalWheel), "Wheel in contact with the ground.")

    def __init__(self, name: str, *, compute_normal_force: bool = True,
                 no_lateral_slip: bool = False, no_longitudinal_slip: bool = False,
                 substitute_loads: bool = False) -> None:
        super().__init__(name)
        self.compute_normal_force = compute_normal_force
        self.no_lateral_slip = no_lateral_slip
        self.no_longitudinal_slip = no_longitudinal_slip
        self.substitute_loads = substitute_loads

    @property
    def options(self) -> dict[str, bool]:
        """The modelling options of the tyre."""
        return {"compute_normal_force": self.compute_normal_force,
                "no_lateral_slip": self.no_lateral_slip,
                "no_longitudinal_slip": self.no_longitudinal_slip,
                "substitute_loads": self.substitute_loads}

    def _define_objects(self) -> None:
        super()._define_objects()
        wheel = f"'{self.wheel.name}'"
        if not self.no_longitudinal_slip:
            self._add_symbol("Fx", f"Longitudinal tyre force on wheel {wheel}.", kind="input",
                             unit="N")
        if not self.no_lateral_slip:
            self._add_symbol("Fy", f"Lateral tyre force on wheel {wheel}.", kind="input", unit="N")
            self._add_symbol("Mz", f"Self-aligning moment of the tyre of wheel {wheel}.",
                             kind="input", unit="N m")
        if not (self.no_lateral_slip and self.no_longitudinal_slip):
            self._add_symbol("Mx", f"Rolling resistance moment of the tyre of wheel {wheel}.",
                             kind="input", unit="N m")
        if self.compute_normal_force:
            self._add_symbol("Fz", f"Normal force of the ground on wheel {wheel} (positive "
                             "pushing up).", kind="reaction", unit="N")
            self._add_auxiliary_speed(
                "uaux_z", f"Auxiliary generalized speed to determine the normal force on "
                f"wheel {wheel}.")

    @property
    def load_equations(self) -> dict[Basic, Basic]:
        """Expressions that replace the force inputs when ``substitute_loads`` is set."""
        return {}

    def _load(self, key: str) -> Basic:
        sym = self.symbols.get(key, 0)
        if self.substitute_loads and sym in self.load_equations:
            return self.load_equations[sym]
        return sym

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        if self.compute_normal_force:
            direction = self._normal() if self.on_ground else -self._normal()
            self.auxiliary_handler.add_noncontributing_force(
                self._contact_point, direction, self.u_aux[0], self.symbols["Fz"])

    def _define_loads(self) -> None:
        super()._define_loads()
        force = (self._load("Fx") * self.longitudinal_axis
                 + self._load("Fy") * self.lateral_axis)
        if force != Vector(0):
            frame = self.ground.frame
            material = self.wheel.center.locatenew(
                f"{self.name}_wheel_contact", self._contact_point.pos_from(self.wheel.center))
            material.set_vel(frame, self.material_point_velocity())
            self.system.add_loads(Force(material, force))
        torque = (self._load("Mx") * self.longitudinal_axis
                  + self._load("Mz") * -self._normal())
        if torque != Vector(0):
            self.system.add_loads(Torque(self.wheel.frame, torque))

    def _define_constraints(self) -> None:
        super()._define_constraints()
        n = self._normal()
        if self.no_lateral_slip and self.no_longitudinal_slip:
            directions = list(self.ground.get_tangent_vectors(self._contact_point))
        elif self.no_lateral_slip:
            directions = [self.lateral_axis]
        elif self.no_longitudinal_slip:
            directions = [self.longitudinal_axis]
        else:
            directions = []
        velocity = self.material_point_velocity()
        nonholonomic = [velocity.dot(e) for e in directions]
        if not self.on_ground:
            height = self._contact_point.pos_from(self.ground.origin).dot(n)
            self.system.add_holonomic_constraints(height)
            self.system.add_nonholonomic_constraints(*nonholonomic)
            # The rate of the contact height. The geometric contact point moves
            # relative to the wheel along the tangent of the crown, which is
            # horizontal, so its rate along n equals the material point's: the
            # same derivative with much smaller expressions.
            self.system.velocity_constraints = [velocity.dot(n), *nonholonomic]
        elif nonholonomic:
            self.system.add_nonholonomic_constraints(*nonholonomic)


class NonHolonomicTire(InContactTire):
    """A tyre that rolls without slipping: two nonholonomic constraints, no forces.

    Examples
    --------
    >>> tire = NonHolonomicTire("rear_tire")
    >>> tire.no_lateral_slip, tire.no_longitudinal_slip, tire.compute_normal_force
    (True, True, False)
    """

    def __init__(self, name: str, *, compute_normal_force: bool = False) -> None:
        super().__init__(name, compute_normal_force=compute_normal_force,
                         no_lateral_slip=True, no_longitudinal_slip=True)
