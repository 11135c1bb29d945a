"""The bicycle-rider model."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sympy.physics.mechanics import System

from brim_cli.bicycle.bicycles import BicycleBase
from brim_cli.brim.connections import HandGripsBase, PedalsBase, SeatBase
from brim_cli.core import ConnectionSlot, ModelBase, ModelSlot
from brim_cli.parameters.values import ParameterValues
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

    @property
    def param_values_use_known(self) -> bool:
        """Whether `get_param_values` computes some values from others, which it
        takes from ``known_values``: with a pelvis that has the legs lumped in."""
        rider = self.rider
        return bool(rider is not None and rider.pelvis is not None
                    and rider.pelvis.lumped_legs)

    def get_param_values(self, bicycle_parameters: Any, *,
                         known_values: Mapping | None = None, **options: Any
                         ) -> ParameterValues:
        """Values of the symbols from a ``bicycleparameters.Bicycle``.

        With a pelvis that has the legs lumped in (``PlanarPelvis(name,
        lumped_legs=True)``), the pelvis's mass, inertia and mass-centre offset
        are those of the pelvis segment and both legs posed with the feet on the
        bottom bracket (`brim_cli.brim.lumped_legs`). The pose needs the whole
        geometry: values the data do not give, such as the seat's angles, are
        taken from ``known_values`` (which win over the data's), or from the
        symbols replaced by numbers before define_kinematics; without them the
        pelvis's values are left out, the reason in ``unavailable``.

        Examples
        --------
        >>> import brim_cli as bc
        >>> model = bc.BicycleRider("bicycle_rider")
        >>> model.bicycle = bc.default_whipple_bicycle("bicycle")
        >>> model.rider = bc.Rider("rider")
        >>> model.rider.pelvis = bc.PlanarPelvis("pelvis", lumped_legs=True)
        >>> model.seat = bc.FixedSeat("seat")
        >>> model.define_connections()
        >>> model.define_objects()
        >>> model.seat.symbols.update(yaw=0, roll=0)
        >>> model.define_kinematics(); model.define_loads(); model.define_constraints()
        >>> bp = bc.load_bicycle("Browser", rider="Jason")
        >>> pitch = model.seat.symbols["pitch"]
        >>> values = model.get_param_values(bp, known_values={pitch: -0.7})
        >>> round(values[model.rider.pelvis.body.mass], 2)  # pelvis 17.66 kg, legs 34.67
        52.33
        """
        values = super().get_param_values(bicycle_parameters, **options)
        if not self.param_values_use_known:
            return values
        from brim_cli.brim.lumped_legs import lumped_legs_values

        pelvis = self.rider.pelvis
        lumped = lumped_legs_values(self, bicycle_parameters,
                                    {**values, **dict(known_values or {})})
        for symbol in pelvis.lumped_symbols():
            if symbol in lumped:
                values[symbol] = lumped[symbol]
                values.unavailable.pop(symbol, None)
            else:
                values.pop(symbol, None)
                values.unavailable[symbol] = lumped.unavailable.get(
                    symbol, values.unavailable.get(symbol, "not computed"))
        return values
