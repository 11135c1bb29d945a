"""Load groups of the bicycle-rider connections."""

from __future__ import annotations

from sympy.physics.mechanics import TorqueActuator

from brim_cli.brim.connections import SideLeanSeat
from brim_cli.core import LoadGroupBase

__all__ = ["SideLeanSeatSpringDamper", "SideLeanSeatTorque"]


class SideLeanSeatTorque(LoadGroupBase):
    """A torque about the lean axis between the saddle and the pelvis."""

    required_parent_type = SideLeanSeat

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("T", f"Lean torque of the pelvis at seat {self.parent_name}.",
                         kind="input", unit="N m")

    def _define_loads(self) -> None:
        super()._define_loads()
        seat = self.parent
        self.system.add_actuators(TorqueActuator(
            self.symbols["T"], seat.frame_lean_axis, seat.pelvis.frame,
            seat.rear_frame.saddle.frame))


class SideLeanSeatSpringDamper(LoadGroupBase):
    """A torsional spring-damper about the lean axis."""

    required_parent_type = SideLeanSeat

    def _define_objects(self) -> None:
        super()._define_objects()
        name = self.parent_name
        self._add_symbol("k", f"Stiffness of the lean of seat {name}.", kind="input",
                         unit="N m/rad")
        self._add_symbol("c", f"Damping coefficient of the lean of seat {name}.", kind="input",
                         unit="N m s/rad")
        self._add_symbol("q_ref", f"Reference lean angle of seat {name}.", kind="input",
                         unit="rad")

    def _define_loads(self) -> None:
        super()._define_loads()
        seat, s = self.parent, self.symbols
        torque = -s["k"] * (seat.q[0] - s["q_ref"]) - s["c"] * seat.u[0]
        self._add_spring_energy(s["k"] * (seat.q[0] - s["q_ref"]) ** 2 / 2)
        self.system.add_actuators(TorqueActuator(
            torque, seat.frame_lean_axis, seat.pelvis.frame, seat.rear_frame.saddle.frame))
