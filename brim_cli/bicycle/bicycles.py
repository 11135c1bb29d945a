"""Assembled bicycles: the Carvallo-Whipple bicycle and a stationary bicycle."""

from __future__ import annotations

from typing import Any

import sympy as sm
from sympy.physics.mechanics import System, dynamicsymbols

from brim_cli.bicycle.cranks import CranksBase
from brim_cli.bicycle.front_frames import FrontFrameBase, RigidFrontFrame
from brim_cli.bicycle.grounds import FlatGround, GroundBase
from brim_cli.bicycle.rear_frames import RearFrameBase, RigidRearFrame
from brim_cli.bicycle.tires import NonHolonomicTire, TireBase
from brim_cli.bicycle.wheels import KnifeEdgeWheel, ToroidalWheel, WheelBase
from brim_cli.core import ConnectionSlot, ModelBase, ModelSlot, set_default_convention
from brim_cli.core.joints import pin_joint

__all__ = ["BicycleBase", "StationaryBicycle", "WhippleBicycle", "WhippleBicycleMoore",
           "default_whipple_bicycle"]

_t = dynamicsymbols._t


class BicycleBase(ModelBase, abstract=True):
    """Base class of bicycles: frames, wheels and optionally cranks."""

    rear_frame = ModelSlot(RearFrameBase, "Rear frame of the bicycle.")
    front_frame = ModelSlot(FrontFrameBase, "Front frame (fork and handlebar).",
                            required=False)
    rear_wheel = ModelSlot(WheelBase, "Rear wheel.", required=False)
    front_wheel = ModelSlot(WheelBase, "Front wheel.", required=False)
    cranks = ModelSlot(CranksBase, "Cranks with the pedals.", required=False)

    def _child_param_options(self, child: Any) -> dict[str, Any]:
        if child is self.rear_wheel:
            return {"position": "rear"}
        if child is self.front_wheel:
            return {"position": "front"}
        return {}

    def _couple_cranks(self, angle: Any) -> None:
        """Turn the cranks with the rear wheel: crank angle = wheel angle / gear ratio."""
        hub = self.rear_frame.wheel_hub
        ratio = self.symbols["gear_ratio"]
        self.cranks.frame.orient_axis(hub.frame, hub.axis, angle / ratio)
        self.cranks.center_point.set_pos(self.rear_frame.bottom_bracket, 0)


@set_default_convention("moore")
class WhippleBicycle(BicycleBase):
    """The Carvallo-Whipple bicycle (instantiating it gives the Moore convention).

    Two rigid frames joined at the steer axis, two wheels and two tyres on
    the ground; optionally cranks turned by the rear wheel.
    """

    ground = ModelSlot(GroundBase, "Ground the bicycle rolls on.")
    rear_frame = ModelSlot(RearFrameBase, "Rear frame of the bicycle.")
    front_frame = ModelSlot(FrontFrameBase, "Front frame (fork and handlebar).")
    rear_wheel = ModelSlot(WheelBase, "Rear wheel.")
    front_wheel = ModelSlot(WheelBase, "Front wheel.")
    rear_tire = ConnectionSlot(TireBase, "Tyre between the rear wheel and the ground.")
    front_tire = ConnectionSlot(TireBase, "Tyre between the front wheel and the ground.")

    def _define_connections(self) -> None:
        super()._define_connections()
        self.rear_tire.ground = self.ground
        self.rear_tire.wheel = self.rear_wheel
        self.front_tire.ground = self.ground
        self.front_tire.wheel = self.front_wheel


_Q_DESCRIPTIONS = {
    1: "Position of the rear contact point along the ground's first tangent (x).",
    2: "Position of the rear contact point along the ground's second tangent (y).",
    3: "Yaw angle of the rear frame (about the ground normal).",
    4: "Roll angle of the rear frame (about the yawed x axis).",
    5: "Pitch angle of the rear frame (about the rolled y axis).",
    6: "Rotation angle of the rear wheel relative to the rear frame.",
    7: "Steer angle of the front frame relative to the rear frame.",
    8: "Rotation angle of the front wheel relative to the front frame.",
}


class WhippleBicycleMoore(WhippleBicycle):
    """The Carvallo-Whipple bicycle in Moore's (2012) convention.

    Coordinates ``<name>_q1 ... q8``: rear contact x and y, yaw, roll and
    pitch of the rear frame, rear wheel angle, steer angle, front wheel angle;
    speeds ``u_i = q_i'``. The ground's z axis points down. With no-slip tyres
    the usual split is used: pitch ``q5`` dependent (front contact), and the
    roll, rear-wheel and steer rates ``u4, u6, u7`` independent. Forward
    motion has a *negative* rear wheel rate: ``v = -u6 * rR``.

    Examples
    --------
    >>> import brim_cli as bc
    >>> bike = bc.WhippleBicycle("bike")
    >>> type(bike).__name__
    'WhippleBicycleMoore'
    """

    convention = "moore"

    def _define_objects(self) -> None:
        super()._define_objects()
        for i in range(1, 9):
            self._add_coordinate(f"q{i}", _Q_DESCRIPTIONS[i])
        for i in range(1, 9):
            self._add_speed(f"u{i}", "Generalized speed: the time derivative of "
                            f"{self.name}_q{i} ({_Q_DESCRIPTIONS[i][0].lower()}"
                            f"{_Q_DESCRIPTIONS[i][1:-1]}).")
        if self.cranks is not None:
            self._add_symbol("gear_ratio", "Ratio between the angle of the rear wheel and "
                             "the angle of the cranks.", unit="1")
        self._roll_frame = sm.physics.mechanics.ReferenceFrame(f"{self.name}_roll_frame")
        self._system = System(self.ground.frame, self.ground.origin)

    @property
    def roll_frame(self) -> Any:
        """Frame of the yawed and rolled (not pitched) rear frame."""
        return self._roll_frame

    def _rear_tire_axes(self) -> None:
        """Contact axes of the rear tyre in the roll frame (small expressions)."""
        if not isinstance(self.ground, FlatGround) or self.ground.normal_option[1] != "z":
            return
        roll, q4 = self._roll_frame, self.q[3]
        up = 1 if self.ground.normal_option[0] == "-" else -1
        tire = self.rear_tire
        tire._axes.update({
            "upward_radial": -up * roll.z,
            "longitudinal": up * roll.x,
            "lateral": sm.cos(q4) * roll.y - sm.sin(q4) * roll.z,
        })

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        q, u = self.q, self.u
        ground, rear, front = self.ground, self.rear_frame, self.front_frame
        ground.set_pos_point(self.rear_tire.contact_point, (q[0], q[1]))
        self._roll_frame.orient_body_fixed(ground.frame, (q[2], q[3], 0), "zxy")
        rear.wheel_hub.frame.orient_axis(self._roll_frame, self._roll_frame.y, q[4])
        self.rear_tire.on_ground = True
        self._rear_tire_axes()
        joints = [
            pin_joint(f"{self.name}_rear_wheel_joint",
                      rear.wheel_hub.to_valid_joint_arg(f"{rear.name}_wheel_hub"),
                      self.rear_wheel.body, q[5], u[5], rear.wheel_hub.point,
                      self.rear_wheel.center, rear.wheel_hub.axis,
                      self.rear_wheel.rotation_axis),
            pin_joint(f"{self.name}_steer_joint",
                      rear.steer_hub.to_valid_joint_arg(f"{rear.name}_steer_hub"),
                      front.steer_hub.to_valid_joint_arg(f"{front.name}_steer_hub"),
                      q[6], u[6], rear.steer_hub.point, front.steer_hub.point,
                      rear.steer_hub.axis, front.steer_hub.axis),
            pin_joint(f"{self.name}_front_wheel_joint",
                      front.wheel_hub.to_valid_joint_arg(f"{front.name}_wheel_hub"),
                      self.front_wheel.body, q[7], u[7], front.wheel_hub.point,
                      self.front_wheel.center, front.wheel_hub.axis,
                      self.front_wheel.rotation_axis),
        ]
        self.front_tire.wheel_axis = front.wheel_hub.axis
        self.system.add_coordinates(*q[:5])
        self.system.add_speeds(*u[:5])
        self.system.add_kdes(*[u[i] - q[i].diff(_t) for i in range(5)])
        self.system.add_joints(*joints)
        if self.cranks is not None:
            self._couple_cranks(q[5])

    def _dependent_preference(self) -> tuple[list, list]:
        q, u = self.q, self.u
        return [(0, q[4])], [(0, u[i]) for i in (0, 1, 2, 4, 7)]

    @property
    def roll_coordinate(self) -> Any:
        """The roll angle of the rear frame (``q4``), for fall detection."""
        return self.q[3]

    @property
    def forward_speed(self) -> Any:
        """The speed of the rear contact point along the ground's x axis (``u1``): the
        forward speed of upright, straight-ahead motion."""
        return self.u[0]

    @property
    def ground_velocity(self) -> tuple[Any, Any]:
        """The rear contact point's velocity along the ground's x and y axes (``u1``,
        ``u2``): its length is the speed of travel in any direction."""
        return self.u[0], self.u[1]

    def _upright_guess(self, speed: Any, values: dict | None) -> dict:
        """Guess of the upright, straight-ahead motion at ``speed`` (m/s); with
        ``values=None`` as expressions of the speed and the parameters."""
        def rolling_radius(wheel: WheelBase) -> Any:
            radius = sm.sympify(wheel.radius)
            if isinstance(wheel, ToroidalWheel):
                radius += sm.sympify(wheel.transverse_radius)
            return radius if values is None else float(radius.xreplace(values))

        guess = dict.fromkeys([*self.q, *self.u], 0.0)
        guess[self.q[4]] = 0.314
        if isinstance(self.rear_wheel, KnifeEdgeWheel | ToroidalWheel):
            guess[self.u[5]] = -speed / rolling_radius(self.rear_wheel)
        if isinstance(self.front_wheel, KnifeEdgeWheel | ToroidalWheel):
            guess[self.u[7]] = -speed / rolling_radius(self.front_wheel)
        guess[self.u[0]] = speed
        return guess


class StationaryBicycle(BicycleBase):
    """A bicycle on a stationary trainer: the rear frame is fixed in space.

    Coordinates ``<name>_q1`` (rear wheel angle), ``q2`` (steer angle) and
    ``q3`` (front wheel angle). ``q`` always holds all three (as in SymBRiM); the
    System has those of the parts present (the rear wheel angle also with cranks
    but no rear wheel, since the cranks turn with it).
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_coordinate("q1", "Rotation angle of the rear wheel relative to the "
                             "rear frame.")
        self._add_coordinate("q2", "Steer angle of the front frame relative to the rear "
                             "frame.")
        self._add_coordinate("q3", "Rotation angle of the front wheel relative to the "
                             "front frame.")
        for i, what in enumerate(("rear wheel angle", "steer angle", "front wheel angle"),
                                 start=1):
            self._add_speed(f"u{i}", f"Generalized speed: the time derivative of the {what}.")
        self._add_symbol("gear_ratio", "Ratio between the angle of the rear wheel and the "
                         "angle of the cranks.", unit="1")
        self._system = System(self.rear_frame.system.frame, self.rear_frame.system.fixed_point)

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        q, u = self.q, self.u
        rear, front = self.rear_frame, self.front_frame
        joints = []
        if front is not None:
            joints.append(pin_joint(
                f"{self.name}_steer_joint",
                rear.steer_hub.to_valid_joint_arg(f"{rear.name}_steer_hub"),
                front.steer_hub.to_valid_joint_arg(f"{front.name}_steer_hub"),
                q[1], u[1], rear.steer_hub.point, front.steer_hub.point,
                rear.steer_hub.axis, front.steer_hub.axis))
        if self.rear_wheel is not None:
            joints.append(pin_joint(
                f"{self.name}_rear_wheel_joint",
                rear.wheel_hub.to_valid_joint_arg(f"{rear.name}_wheel_hub"),
                self.rear_wheel.body, q[0], u[0], rear.wheel_hub.point,
                self.rear_wheel.center, rear.wheel_hub.axis, self.rear_wheel.rotation_axis))
        elif self.cranks is not None:  # the cranks turn with the rear wheel's angle
            self.system.add_coordinates(q[0])
            self.system.add_speeds(u[0])
            self.system.add_kdes(u[0] - q[0].diff(_t))
        if front is not None and self.front_wheel is not None:
            joints.append(pin_joint(
                f"{self.name}_front_wheel_joint",
                front.wheel_hub.to_valid_joint_arg(f"{front.name}_wheel_hub"),
                self.front_wheel.body, q[2], u[2], front.wheel_hub.point,
                self.front_wheel.center, front.wheel_hub.axis,
                self.front_wheel.rotation_axis))
        self.system.add_joints(*joints)
        if self.cranks is not None:
            self._couple_cranks(q[0])


def default_whipple_bicycle(name: str = "bicycle") -> WhippleBicycle:
    """The default Carvallo-Whipple bicycle of the SymBRiM tutorial, not yet defined.

    Flat ground, rigid rear and front frames and knife-edge wheels in Moore's
    convention, and no-slip tyres, named ``ground``, ``rear_frame``,
    ``front_frame``, ``rear_wheel``, ``front_wheel``, ``rear_tire`` and
    ``front_tire``.

    Examples
    --------
    >>> bike = default_whipple_bicycle()
    >>> len(bike.submodels), len(bike.connections)
    (5, 2)
    """
    bike = WhippleBicycle(name)
    bike.ground = FlatGround("ground")
    bike.rear_frame = RigidRearFrame("rear_frame")
    bike.front_frame = RigidFrontFrame("front_frame")
    bike.rear_wheel = KnifeEdgeWheel("rear_wheel")
    bike.front_wheel = KnifeEdgeWheel("front_wheel")
    bike.rear_tire = NonHolonomicTire("rear_tire")
    bike.front_tire = NonHolonomicTire("front_tire")
    return bike
