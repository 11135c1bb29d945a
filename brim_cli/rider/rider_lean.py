"""A rider as one leaning body: the simplest rider model (SymBRiM's ``RiderLean``).

The whole rider is a single rigid body pinned to the rear frame's saddle. It leans
about an axis fixed in the rear frame (the saddle's x axis by default, i.e. in the
roll direction) through a lean point at ``d_lp_x`` forward and ``d_lp_z`` down from
the saddle; the rider's own lean point is ``d_lp`` along its z axis from its mass
centre.
"""

from __future__ import annotations

from sympy.physics.mechanics import PinJoint, Point, System, Vector

from brim_cli.bicycle.rear_frames import RearFrameBase
from brim_cli.core import ConnectionBase, ModelBase, ModelSlot, NewtonianBodyMixin

__all__ = ["RiderLean", "RiderLeanConnection"]


def _axis_in(axis: object, frame: object, what: str) -> Vector:
    """``axis`` if it is a Vector expressible in ``frame``, else ``ValueError`` (SymBRiM)."""
    try:
        axis.express(frame)  # type: ignore[attr-defined]
    except (AttributeError, ValueError) as error:
        raise ValueError(f"{what} must be a Vector expressible in {frame}, not "
                         f"{axis!r}.") from error
    return axis  # type: ignore[return-value]


class RiderLean(NewtonianBodyMixin, ModelBase):
    """The rider as one rigid body that leans about a point ``d_lp`` below its mass centre.

    ``lean_axis`` is the axis in the rider's frame that stays on the rear frame's
    lean axis (default: the rider's x axis); set it after define_objects.
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("d_lp", "Distance of the lean point from the rider's center of "
                         "mass along the rider's z axis.", unit="m")
        self._lean_point = Point(f"{self.name}_lean_point")
        self._lean_axis = self.x

    @property
    def lean_point(self) -> Point:
        """Point of the rider about which it leans."""
        return self._lean_point

    @property
    def lean_axis(self) -> Vector:
        """Lean axis, fixed in the rider's frame."""
        return self._lean_axis

    @lean_axis.setter
    def lean_axis(self, axis: Vector) -> None:
        self._lean_axis = _axis_in(axis, self.frame, "The rider's lean axis")

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        self._lean_point.set_pos(self.body.masscenter, self.symbols["d_lp"] * self.z)


class RiderLeanConnection(ConnectionBase):
    """A pin joint between the rear frame's saddle and a `RiderLean` rider.

    ``lean_axis`` is the lean axis in the rear frame (default: the saddle's x
    axis); set it after define_objects.
    """

    rider = ModelSlot(RiderLean, "Leaning rider model.")
    rear_frame = ModelSlot(RearFrameBase, "Rear frame model.")

    def _define_objects(self) -> None:
        super()._define_objects()
        self._system = System(self.rear_frame.system.frame, self.rear_frame.system.fixed_point)
        self._add_symbol("d_lp_x", "Distance of the lean point from the saddle along the "
                         "saddle's x axis.", unit="m")
        self._add_symbol("d_lp_z", "Distance of the lean point from the saddle along the "
                         "saddle's z axis.", unit="m")
        self._add_coordinate("q_lean", "Rider lean angle in the roll direction of the rear "
                             "frame.")
        self._add_speed("u_lean", "Rider lean angular velocity.")
        self._lean_point = Point(f"{self.name}_lean_point")
        self._lean_axis = self.rear_frame.saddle.frame.x

    @property
    def lean_point(self) -> Point:
        """Point of the rear frame about which the rider leans."""
        return self._lean_point

    @property
    def lean_axis(self) -> Vector:
        """Lean axis, fixed in the rear frame."""
        return self._lean_axis

    @lean_axis.setter
    def lean_axis(self, axis: Vector) -> None:
        self._lean_axis = _axis_in(axis, self.rear_frame.saddle.frame,
                                   "The rear frame's lean axis")

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        saddle, s = self.rear_frame.saddle, self.symbols
        self._lean_point.set_pos(saddle.point,
                                 s["d_lp_x"] * saddle.frame.x + s["d_lp_z"] * saddle.frame.z)
        self.system.add_joints(PinJoint(
            f"{self.name}_lean_joint", saddle.to_valid_joint_arg(f"{self.name}_saddle"),
            self.rider.body, self.q[0], self.u[0], parent_point=self._lean_point,
            child_point=self.rider.lean_point, parent_interframe=self._lean_axis,
            child_interframe=self.rider.lean_axis))
