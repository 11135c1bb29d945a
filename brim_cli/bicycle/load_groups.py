"""Load groups of bicycles: steer torque, rear-wheel drive torque, lateral saddle force.

SymBRiM leaves these to code added to the exported System; here they are load
groups, so model files can name them.
"""

from __future__ import annotations

from sympy.physics.mechanics import Force, TorqueActuator

from brim_cli.bicycle.bicycles import StationaryBicycle, WhippleBicycle
from brim_cli.core import LoadGroupBase

__all__ = ["LateralSaddleForce", "RearWheelDriveTorque", "SteerTorque"]


class SteerTorque(LoadGroupBase):
    """A torque about the steer axis on the front frame, reacted by the rear frame.

    A positive torque turns the front frame in the positive steer direction.
    (The SymBRiM tutorial's actuator has target and reaction the other way
    round, so its ``steer_torque`` is the negative of this ``T``.)
    """

    required_parent_type = (WhippleBicycle, StationaryBicycle)

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("T", f"Steer torque of {self.parent_name} on the front frame, "
                         "about the steer axis.", kind="input", unit="N m")

    def _define_loads(self) -> None:
        super()._define_loads()
        rear, front = self.parent.rear_frame, self.parent.front_frame
        if front is None:
            raise ValueError(f"{self!r} needs a front frame on {self.parent!r}.")
        self.system.add_actuators(TorqueActuator(
            self.symbols["T"], rear.steer_hub.axis, front.steer_hub.frame,
            rear.steer_hub.frame))


class RearWheelDriveTorque(LoadGroupBase):
    """The drive (pedalling) torque on the rear wheel, reacted by the rear frame.

    A positive torque drives the bicycle forward (the rear wheel turns
    negatively about its axis in Moore's convention).
    """

    required_parent_type = (WhippleBicycle, StationaryBicycle)

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("T", f"Drive torque on the rear wheel of {self.parent_name}, "
                         "positive forward.", kind="input", unit="N m")

    def _define_loads(self) -> None:
        super()._define_loads()
        bike = self.parent
        if bike.rear_wheel is None:
            raise ValueError(f"{self!r} needs a rear wheel on {bike!r}.")
        hub = bike.rear_frame.wheel_hub
        self.system.add_actuators(TorqueActuator(
            -self.symbols["T"], hub.axis, bike.rear_wheel.frame, hub.frame))


class LateralSaddleForce(LoadGroupBase):
    """A lateral force at the saddle, along the rear frame's y axis (to the right).

    The tutorial's disturbance force.
    """

    required_parent_type = WhippleBicycle

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("F", f"Lateral force at the saddle of {self.parent_name}, "
                         "positive to the right.", kind="input", unit="N")

    def _define_loads(self) -> None:
        super()._define_loads()
        rear = self.parent.rear_frame
        self.system.add_loads(Force(rear.saddle.point,
                                    self.symbols["F"] * rear.wheel_hub.axis))
