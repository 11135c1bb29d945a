"""A rolling disc: one wheel on the ground, the classic nonholonomic example."""

from __future__ import annotations

import warnings

import sympy as sm
from sympy.physics.mechanics import (
    Point, ReferenceFrame, RigidBody, System, dynamicsymbols, inertia)

from brim_cli.bicycle.grounds import GroundBase
from brim_cli.bicycle.tires import TireBase
from brim_cli.bicycle.wheels import WheelBase
from brim_cli.core import ConnectionSlot, ModelBase, ModelSlot

__all__ = ["RollingDisc", "rolling_disc_manual"]

_t = dynamicsymbols._t

_Q = {
    1: "Position of the contact point along the ground's first tangent (x).",
    2: "Position of the contact point along the ground's second tangent (y).",
    3: "Yaw angle of the disc (about the ground normal).",
    4: "Roll angle of the disc (about the yawed x axis).",
    5: "Pitch (spin) angle of the disc about its rotation axis.",
}


class RollingDisc(ModelBase):
    """A disc (wheel) rolling on the ground.

    Coordinates ``<name>_q1 ... q5``: contact point x and y, yaw, roll and the
    wheel's spin; speeds ``u_i = q_i'``. With a no-slip tyre the contact
    speeds ``u1, u2`` are the dependent ones. Parametrized from a
    ``bicycleparameters.Bicycle``, the disc is that bicycle's rear wheel.
    """

    ground = ModelSlot(GroundBase, "Ground the disc rolls on.")
    wheel = ModelSlot(WheelBase, "The disc.")
    tire = ConnectionSlot(TireBase, "Tyre between the disc and the ground.")

    @property
    def disc(self) -> WheelBase | None:
        """Deprecated name of `wheel` (as in SymBRiM)."""
        warnings.warn("RollingDisc.disc is deprecated; use RollingDisc.wheel.",
                      DeprecationWarning, stacklevel=2)
        return self.wheel

    @disc.setter
    def disc(self, wheel: WheelBase) -> None:
        warnings.warn("RollingDisc.disc is deprecated; use RollingDisc.wheel.",
                      DeprecationWarning, stacklevel=2)
        self.wheel = wheel

    def _define_connections(self) -> None:
        super()._define_connections()
        self.tire.ground = self.ground
        self.tire.wheel = self.wheel

    def _define_objects(self) -> None:
        super()._define_objects()
        for i in range(1, 6):
            self._add_coordinate(f"q{i}", _Q[i])
        for i in range(1, 6):
            self._add_speed(f"u{i}", f"Generalized speed: the time derivative of "
                            f"{self.name}_q{i}.")
        self._yaw_frame = ReferenceFrame(f"{self.name}_yaw_frame")
        self._roll_frame = ReferenceFrame(f"{self.name}_roll_frame")
        self._system = System(self.ground.frame, self.ground.origin)

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        q, u = self.q, self.u
        normal = self.ground.get_normal()
        up = 1 if normal == -self.ground.frame.z else -1
        self._yaw_frame.orient_axis(self.ground.frame, self.ground.frame.z, q[2])
        self._roll_frame.orient_axis(self._yaw_frame, self._yaw_frame.x, q[3])
        self.wheel.frame.orient_axis(self._roll_frame, self._roll_frame.y, q[4])
        self.ground.set_pos_point(self.tire.contact_point, (q[0], q[1]))
        self.tire.on_ground = True
        if normal in (self.ground.frame.z, -self.ground.frame.z):
            self.tire._axes.update({"upward_radial": -up * self._roll_frame.z,
                                    "longitudinal": up * self._yaw_frame.x,
                                    "lateral": self._yaw_frame.y})
        self.system.add_coordinates(*q)
        self.system.add_speeds(*u)
        self.system.add_kdes(*[ui - qi.diff(_t) for qi, ui in zip(q, u)])
        self.system.add_bodies(self.wheel.body)

    def _child_param_options(self, child: object) -> dict:
        """Parametrized from a bicycle, the disc is its rear wheel."""
        return {"position": "rear"} if child is self.wheel else {}

    def _dependent_preference(self) -> tuple[list, list]:
        return [], [(0, self.u[0]), (0, self.u[1])]

    @property
    def roll_coordinate(self):
        """The roll angle of the disc (``q4``), for fall detection."""
        return self.q[3]

    @property
    def forward_speed(self):
        """The speed of the contact point along the ground's x axis (``u1``): the forward
        speed of upright rolling."""
        return self.u[0]

    @property
    def ground_velocity(self):
        """The contact point's velocity along the ground's x and y axes (``u1``, ``u2``)."""
        return self.u[0], self.u[1]

    def _upright_guess(self, speed, values):
        """Rolling upright along the ground x axis at ``speed`` (m/s); with
        ``values=None`` as expressions of the speed and the parameters."""
        radius = sm.sympify(self.wheel.symbols["r"])
        if "tr" in self.wheel.symbols:
            radius += sm.sympify(self.wheel.symbols["tr"])
        if values is not None:
            radius = float(radius.xreplace(values))
        guess = dict.fromkeys([*self.q, *self.u], 0.0)
        guess[self.u[4]] = -speed / radius
        guess[self.u[0]] = speed
        return guess


def rolling_disc_manual() -> System:
    """The rolling disc written out by hand, to check `RollingDisc` against.

    The same coordinates as `RollingDisc` (contact point ``q1, q2`` along the
    ground's x and y, yaw ``q3``, roll ``q4``, spin ``q5``; ``u_i = q_i'``), the
    ground's z axis pointing down, gravity ``m g`` along it, no slip at the contact
    point (``u1, u2`` dependent). Symbols ``m, r, g, ixx, iyy`` (``izz = ixx``).

    Examples
    --------
    >>> system = rolling_disc_manual()
    >>> system.q.T, system.u_dep.T
    (Matrix([[q1(t), q2(t), q3(t), q4(t), q5(t)]]), Matrix([[u1(t), u2(t)]]))
    """
    q = dynamicsymbols("q1:6")
    u = dynamicsymbols("u1:6")
    m, r, g, ixx, iyy = sm.symbols("m r g ixx iyy")
    ground = ReferenceFrame("ground")
    origin = Point("origin")
    origin.set_vel(ground, 0)
    yaw, roll, disc_frame = (ReferenceFrame(name) for name in ("yaw", "roll", "disc_frame"))
    yaw.orient_axis(ground, ground.z, q[2])
    roll.orient_axis(yaw, yaw.x, q[3])
    disc_frame.orient_axis(roll, roll.y, q[4])
    speeds = {qi.diff(_t): ui for qi, ui in zip(q, u)}
    disc_frame.set_ang_vel(ground, disc_frame.ang_vel_in(ground).xreplace(speeds))

    contact = origin.locatenew("contact_point", q[0] * ground.x + q[1] * ground.y)
    contact.set_vel(ground, u[0] * ground.x + u[1] * ground.y)
    center = contact.locatenew("disc_center", -r * roll.z)
    center.set_vel(ground, center.pos_from(origin).dt(ground).xreplace(speeds))
    disc = RigidBody("disc", center, disc_frame, m, (inertia(disc_frame, ixx, iyy, ixx),
                                                     center))

    # No slip: the disc's material point at the contact is at rest.
    slip = center.vel(ground) + disc_frame.ang_vel_in(ground).cross(contact.pos_from(center))
    system = System(ground, origin)
    system.add_coordinates(*q)
    system.add_speeds(*u[2:])
    system.add_speeds(*u[:2], independent=False)
    system.add_kdes(*[ui - qi.diff(_t) for qi, ui in zip(q, u)])
    system.add_nonholonomic_constraints(slip.dot(ground.x), slip.dot(ground.y))
    system.add_bodies(disc)
    system.add_loads((center, m * g * ground.z))
    return system
