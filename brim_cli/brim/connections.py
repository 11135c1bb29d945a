"""Connections between a bicycle and its rider: seats, hand grips and pedals."""

from __future__ import annotations

from typing import Any

import sympy as sm
from sympy.physics.mechanics import (
    Force, PinJoint, Point, ReferenceFrame, System, Vector, WeldJoint, dynamicsymbols,
    find_dynamicsymbols)

from brim_cli.bicycle.cranks import CranksBase
from brim_cli.bicycle.front_frames import FrontFrameBase
from brim_cli.bicycle.rear_frames import RearFrameBase
from brim_cli.core import ConnectionBase, ModelSlot, check_zero
from brim_cli.core.checks import require_expressible
from brim_cli.rider.segments import LeftArmBase, LeftLegBase, PelvisBase, RightArmBase, \
    RightLegBase

__all__ = [
    "FixedSeat", "HandGripsBase", "HolonomicHandGrips", "HolonomicPedals", "PedalsBase",
    "RedundantConstraintError", "SeatBase", "SideLeanSeat", "SpringDamperHandGrips",
    "SpringDamperPedals",
]


class RedundantConstraintError(ValueError):
    """A holonomic constraint can never hold, or holds whatever the motion."""


# Seats ---------------------------------------------------------------------------
class SeatBase(ConnectionBase, abstract=True):
    """Base class of seats: the connection between the rear frame's saddle and the pelvis.

    The pelvis is attached at ``pelvis_interpoint``: by default midway between
    the hip points; set it (a Point fixed in the pelvis, or a Vector from the
    pelvis segment's mass centre, `PelvisBase.segment_mass_center`, which is the
    pelvis's mass centre unless the legs are lumped in) before
    define_kinematics to change it.
    """

    rear_frame = ModelSlot(RearFrameBase, "Rear frame with the saddle.")
    pelvis = ModelSlot(PelvisBase, "Pelvis of the rider.")

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._pelvis_interpoint: Point | Vector | None = None

    def _define_objects(self) -> None:
        super()._define_objects()
        self._system = System(self.rear_frame.system.frame, self.rear_frame.system.fixed_point)

    @property
    def pelvis_interpoint(self) -> Point | Vector | None:
        """Point of the pelvis that sits on the saddle, as it was set.

        A Point fixed in the pelvis or a Vector from the pelvis segment's mass
        centre; ``None`` until define_kinematics puts in the default, the vector
        to the midpoint of the hip points (as in SymBRiM).
        """
        return self._pelvis_interpoint

    @pelvis_interpoint.setter
    def pelvis_interpoint(self, value: Point | Vector) -> None:
        if not isinstance(value, Point | Vector):
            raise TypeError(f"pelvis_interpoint must be a Point or a Vector, not {value!r}.")
        if "define_objects" in self._phases_done:
            vector = value if isinstance(value, Vector) else \
                value.pos_from(self.pelvis.segment_mass_center)
            require_expressible(vector, self.pelvis.frame, "pelvis_interpoint")
        self._pelvis_interpoint = value

    def _pelvis_point(self) -> Point:
        """The pelvis interpoint as a Point fixed in the pelvis (the joints' child point)."""
        pelvis = self.pelvis
        center = pelvis.segment_mass_center
        if self._pelvis_interpoint is None:
            self._pelvis_interpoint = (pelvis.left_hip_point.pos_from(center)
                                       + pelvis.right_hip_point.pos_from(center)) / 2
        if isinstance(self._pelvis_interpoint, Point):
            return self._pelvis_interpoint
        point = center.locatenew(f"{self.name}_pelvis_interpoint", self._pelvis_interpoint)
        point.set_vel(pelvis.frame, 0)
        return point


class FixedSeat(SeatBase):
    """The pelvis welded to the saddle at a fixed yaw, pitch and roll.

    The symbols may be replaced (e.g. by 0) between define_objects and
    define_kinematics; the tutorial sets yaw and roll to 0.
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("yaw", "Yaw angle of the pelvis w.r.t. the rear frame.", unit="rad")
        self._add_symbol("pitch", "Pitch angle of the pelvis w.r.t. the rear frame.", unit="rad")
        self._add_symbol("roll", "Roll angle of the pelvis w.r.t. the rear frame.", unit="rad")
        self._rear_interframe = ReferenceFrame(f"{self.name}_rear_interframe")

    @property
    def rear_interframe(self) -> ReferenceFrame:
        """Frame fixed in the rear frame that the pelvis frame is welded to."""
        return self._rear_interframe

    @rear_interframe.setter
    def rear_interframe(self, frame: ReferenceFrame) -> None:
        if not isinstance(frame, ReferenceFrame):
            raise TypeError(f"rear_interframe must be a ReferenceFrame, not {frame!r}.")
        try:
            frame.dcm(self.rear_frame.saddle.frame)
        except ValueError as error:
            raise ValueError("rear_interframe must be oriented w.r.t. the saddle's "
                             "frame.") from error
        self._rear_interframe = frame

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        saddle = self.rear_frame.saddle
        if not self._rear_interframe._dcm_dict:
            s = self.symbols
            self._rear_interframe.orient_body_fixed(saddle.frame, (s["yaw"], s["pitch"],
                                                                   s["roll"]), "zyx")
        joint = WeldJoint(f"{self.name}_weld_joint",
                          saddle.to_valid_joint_arg(f"{self.name}_saddle"), self.pelvis.body,
                          parent_point=saddle.point, child_point=self._pelvis_point(),
                          parent_interframe=self._rear_interframe,
                          child_interframe=self.pelvis.frame)
        self.system.add_joints(joint)


class SideLeanSeat(SeatBase):
    """The pelvis pinned to the saddle, leaning about an axis in the rear frame's plane.

    The lean axis is the saddle's x axis pitched by ``alpha`` (``cos(alpha) x -
    sin(alpha) z``); the pelvis's x axis lies along it.
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_coordinate("q", "Lean angle of the pelvis about the lean axis.")
        self._add_speed("u", "Lean angular velocity of the pelvis.")
        self._add_symbol("alpha", "Angle of the rider lean axis (pitched from the saddle's x "
                         "axis).", unit="rad")
        self._lean_frame = ReferenceFrame(f"{self.name}_lean_frame")

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._frame_lean_axis: Vector | None = None
        self._pelvis_lean_axis: Vector | None = None

    @property
    def frame_lean_axis(self) -> Vector:
        """The lean axis, fixed in the rear frame (default: the lean frame's x axis)."""
        return self._lean_frame.x if self._frame_lean_axis is None else self._frame_lean_axis

    @frame_lean_axis.setter
    def frame_lean_axis(self, axis: Vector) -> None:
        if not isinstance(axis, Vector):
            raise TypeError(f"frame_lean_axis must be a Vector, not {axis!r}.")
        require_expressible(axis, self.rear_frame.saddle.frame, "frame_lean_axis")
        self._frame_lean_axis = axis

    @property
    def pelvis_lean_axis(self) -> Vector:
        """The lean axis in the pelvis (default: its x axis)."""
        return self.pelvis.frame.x if self._pelvis_lean_axis is None else \
            self._pelvis_lean_axis

    @pelvis_lean_axis.setter
    def pelvis_lean_axis(self, axis: Vector) -> None:
        if not isinstance(axis, Vector):
            raise TypeError(f"pelvis_lean_axis must be a Vector, not {axis!r}.")
        require_expressible(axis, self.pelvis.frame, "pelvis_lean_axis")
        self._pelvis_lean_axis = axis

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        saddle = self.rear_frame.saddle
        self._lean_frame.orient_axis(saddle.frame, saddle.frame.y, self.symbols["alpha"])
        # Axes that were set become interframes aligned with them (sympy's PinJoint
        # turns about the parent interframe's x); the defaults are the frames themselves.
        parent = self._lean_frame if self._frame_lean_axis is None else self._frame_lean_axis
        child = self.pelvis.frame if self._pelvis_lean_axis is None else self._pelvis_lean_axis
        axis = {"joint_axis": self._lean_frame.x} if self._frame_lean_axis is None else {}
        joint = PinJoint(f"{self.name}_lean_joint",
                         saddle.to_valid_joint_arg(f"{self.name}_saddle"), self.pelvis.body,
                         self.q[0], self.u[0], parent_point=saddle.point,
                         child_point=self._pelvis_point(), parent_interframe=parent,
                         child_interframe=child, **axis)
        self.system.add_joints(joint)

    def _dependent_preference(self) -> tuple[list, list]:
        return [(7, self.q[0])], [(7, self.u[0])]


# Holonomic attachments shared by hand grips and pedals ---------------------------
def _attachment_constraints(connection: ConnectionBase, pairs: list[tuple[str, Point, Point]],
                            frame: ReferenceFrame) -> None:
    """Constrain each body point to its attachment point along the frame's axes.

    A component that is identically zero is left out (the joints already keep
    it); one that is constant but not zero can never be satisfied by moving,
    which is an error naming the symbols to change.
    """
    holonomic, velocity = [], []
    for label, body_point, attachment in pairs:
        offset = body_point.pos_from(attachment)
        for axis_name, axis in zip("xyz", (frame.x, frame.y, frame.z)):
            constraint = offset.dot(axis)
            if check_zero(constraint):
                continue
            # The rate is the time derivative of the constraint itself, a function of the
            # few coordinates between the two points (steer and arm angles for a hand).
            # Written as relative velocity plus the frame's spin instead, the same rate
            # carries the bicycle's yaw and pitch rates in terms that cancel but are never
            # cancelled: on the tutorial bicycle-rider 4x the operations, two more
            # dependent speeds in each hand's rows, and a 30 % slower Cramer solve in
            # System.form_eoms(constraint_solver="CRAMER") (bench_kane_cramer.py).
            rate = constraint.diff(dynamicsymbols._t)
            if check_zero(rate):
                states = find_dynamicsymbols(constraint)
                value = sm.simplify(constraint.xreplace(dict.fromkeys(states, 0)))
                names = ", ".join(sorted(map(str, value.free_symbols)))
                raise RedundantConstraintError(
                    f"{type(connection).__name__} {connection.name!r}: the {label} along "
                    f"{frame}.{axis_name} is the constant {value}, so it can never be "
                    f"satisfied by moving (or is always satisfied). Change the symbols "
                    f"({names}) before define_kinematics so that it is zero, e.g. make the "
                    "shoulder width equal to the grip width, or give the joints more freedom.")
            holonomic.append(constraint)
            velocity.append(rate)
    connection.system.add_holonomic_constraints(*holonomic)
    connection.system.velocity_constraints = velocity


class HandGripsBase(ConnectionBase, abstract=True):
    """Base class of the connection between the handlebar grips and the hands."""

    front_frame = ModelSlot(FrontFrameBase, "Front frame with the hand grips.")
    left_arm = ModelSlot(LeftArmBase, "Left arm of the rider.", required=False)
    right_arm = ModelSlot(RightArmBase, "Right arm of the rider.", required=False)

    def _define_objects(self) -> None:
        super()._define_objects()
        self._system = System(self.front_frame.system.frame,
                              self.front_frame.system.fixed_point)

    def _pairs(self) -> list[tuple[str, Point, Point]]:
        front = self.front_frame
        pairs = []
        for side, arm, grip in (("left", self.left_arm, front.left_hand_grip),
                                ("right", self.right_arm, front.right_hand_grip)):
            if arm is not None:
                pairs.append((f"{side} hand grip", arm.hand_interpoint, grip.point))
        return pairs


class HolonomicHandGrips(HandGripsBase):
    """The hands held at the grips by holonomic constraints (up to three per hand)."""

    def _define_constraints(self) -> None:
        super()._define_constraints()
        _attachment_constraints(self, self._pairs(), self.front_frame.left_hand_grip.frame)


class _SpringDampers:
    """A linear spring-damper of zero rest length between each pair of points.

    The force ``-k r - c v`` on the body point (``r``, ``v`` its position and
    velocity relative to the attachment) and the opposite force on the
    attachment: isotropic, so it is smooth when the points coincide, and it
    always dissipates.
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("k", f"Stiffness of the {self._what} spring-dampers.", unit="N/m")
        self._add_symbol("c", f"Damping coefficient of the {self._what} spring-dampers.",
                         unit="N s/m")

    def _define_loads(self) -> None:
        super()._define_loads()
        inertial = self.auxiliary_handler.inertial_frame
        k, c = self.symbols["k"], self.symbols["c"]
        for _, body_point, attachment in self._pairs():
            offset = body_point.pos_from(attachment)
            force = -k * offset - c * (body_point.vel(inertial) - attachment.vel(inertial))
            self.system.add_loads(Force(body_point, force), Force(attachment, -force))
            self._add_spring_energy(k * offset.dot(offset) / 2)


class SpringDamperHandGrips(_SpringDampers, HandGripsBase):
    """The hands held at the grips by spring-dampers."""

    _what = "hand grip"


class PedalsBase(ConnectionBase, abstract=True):
    """Base class of the connection between the pedals and the feet."""

    left_leg = ModelSlot(LeftLegBase, "Left leg of the rider.", required=False)
    right_leg = ModelSlot(RightLegBase, "Right leg of the rider.", required=False)
    cranks = ModelSlot(CranksBase, "Cranks with the pedals.")

    def _define_objects(self) -> None:
        super()._define_objects()
        self._system = System(self.cranks.system.frame, self.cranks.system.fixed_point)

    def _pairs(self) -> list[tuple[str, Point, Point]]:
        pairs = []
        for side, leg, pedal in (("left", self.left_leg, self.cranks.left_pedal_point),
                                 ("right", self.right_leg, self.cranks.right_pedal_point)):
            if leg is not None:
                pairs.append((f"{side} pedal", leg.foot_interpoint, pedal))
        return pairs


class HolonomicPedals(PedalsBase):
    """The feet held on the pedals by holonomic constraints (up to three per foot)."""

    def _define_constraints(self) -> None:
        super()._define_constraints()
        _attachment_constraints(self, self._pairs(), self.cranks.frame)


class SpringDamperPedals(_SpringDampers, PedalsBase):
    """The feet held on the pedals by spring-dampers."""

    _what = "pedal"



