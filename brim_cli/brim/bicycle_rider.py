"""The bicycle-rider model."""

from __future__ import annotations

from sympy.physics.mechanics import System

from brim_cli.bicycle.bicycles import BicycleBase
from brim_cli.brim.connections import HandGripsBase, PedalsBase, SeatBase
from brim_cli.core import ConnectionSlot, ModelBase, ModelSlot
from brim_cli.rider.rider import Rider

__all__ = ["BicycleRider"]


class BicycleRider(ModelBase):
    """A bicycle and its rider, joined by a seat, hand grips and pedals."""

    bicycle = ModelSlot(BicycleBase, "The bicycle.")
    rider = ModelSlot(Rider, "The rider.", required=False)
    seat = ConnectionSlot(SeatBase, "Connection between saddle and pelvis.", required=False)
    pedals = ConnectionSlot(PedalsBase, "Connection between pedals and feet.", required=False)
    hand_grips = ConnectionSlot(HandGripsBase, "Connection between handlebar and hands.",
                                required=False)

    def _define_connections(self) -> None:
        super()._define_connections()
        bicycle, rider = self.bicycle, self.rider
        if self.seat is not None:
            self.seat.rear_frame = bicycle.rear_frame
            self.seat.pelvis = rider.pelvis if rider is not None else None
        if self.pedals is not None:
            self.pedals.cranks = bicycle.cranks
            if rider is not None:
                self.pedals.left_leg = rider.left_leg
                self.pedals.right_leg = rider.right_leg
        if self.hand_grips is not None:
            self.hand_grips.front_frame = bicycle.front_frame
            if rider is not None:
                self.hand_grips.left_arm = rider.left_arm
                self.hand_grips.right_arm = rider.right_arm

    def _define_objects(self) -> None:
        super()._define_objects()
        self._system = System(self.bicycle.system.frame, self.bicycle.system.fixed_point)
