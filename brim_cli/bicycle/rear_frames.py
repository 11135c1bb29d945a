"""Rear frames: the main frame of the bicycle, carrying the rear wheel and the steer."""

from __future__ import annotations

from typing import Any

import sympy as sm
from sympy.physics.mechanics import Point, RigidBody, System, inertia

from brim_cli.bicycle.hubs import WheelAndSteerHubs
from brim_cli.core import Attachment, Hub, ModelBase, set_default_convention
from brim_cli.core.base import inertia_matrix
from brim_cli.core.drawing import Line
from brim_cli.parameters.values import (
    ParameterValues, bottom_bracket_offsets, moore_parameters, saddle_offsets)

__all__ = ["RearFrameBase", "RigidRearFrame", "RigidRearFrameMoore"]


class RearFrameBase(WheelAndSteerHubs, ModelBase, abstract=True):
    """Base class of rear frames.

    A rear frame offers a ``wheel_hub`` (for the rear wheel), a ``steer_hub``
    (for the front frame), a ``saddle`` (for the rider's pelvis) and a
    ``bottom_bracket`` point (for the cranks).
    """

    @property
    def saddle(self) -> Attachment:
        """Attachment of the rider's pelvis."""
        return self._saddle

    @property
    def bottom_bracket(self) -> Point:
        """Centre of the cranks."""
        return self._bottom_bracket

    def _plot_items(self) -> list:
        return [Line([self.bottom_bracket, self.saddle.point, self.wheel_hub.point,
                      self.steer_hub.point, self.bottom_bracket])]


@set_default_convention("moore")
class RigidRearFrame(RearFrameBase):
    """A rigid rear frame (instantiating it gives the Moore convention).

    The body ``<name>_body`` has mass ``<name>_body_mass`` and a central
    inertia with the products about x and z only (the frame is symmetric in
    its plane): ``<name>_ixx``, ``<name>_iyy``, ``<name>_izz``, ``<name>_izx``.
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        body = RigidBody(f"{self.name}_body")
        ixx, iyy, izz, izx = sm.symbols(self._add_prefix("ixx iyy izz izx"))
        body.central_inertia = inertia(body.frame, ixx, iyy, izz, izx=izx)
        self._body = self._add_body(body, f"rear frame {self.name!r}")
        self._saddle = Attachment(body.frame, Point(f"{self.name}_saddle"))
        self._bottom_bracket = Point(f"{self.name}_bottom_bracket")
        self._system = System.from_newtonian(body)
        self._add_symbol("l_bbx", f"Distance between the rear hub and the bottom bracket "
                         f"along {body.frame}.x.", unit="m")
        self._add_symbol("l_bbz", f"Distance between the rear hub and the bottom bracket "
                         f"along {body.frame}.z.", unit="m")

    @property
    def body(self) -> RigidBody:
        """The rigid body of the rear frame."""
        return self._body

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        frame = self._body.frame
        self._bottom_bracket.set_pos(self.wheel_hub.point, self.symbols["l_bbx"] * frame.x
                                     + self.symbols["l_bbz"] * frame.z)

    def _inertia_values(self, moore: dict[str, float]) -> ParameterValues:
        matrix = inertia_matrix(self._body)
        return ParameterValues({self._body.mass: moore["mc"], matrix[0, 0]: moore["ic11"],
                matrix[1, 1]: moore["ic22"], matrix[2, 2]: moore["ic33"],
                matrix[2, 0]: moore["ic31"]})

    def get_param_values(self, bicycle_parameters: Any, *, include_rider: bool = False,
                         **options: Any) -> ParameterValues:
        """Mass, inertia and attachment offsets of the rear frame.

        The bottom bracket comes from the raw measurements; without them (or
        without ``hbb`` and ``lcs``) ``l_bbx`` and ``l_bbz`` get no value, and
        the returned `ParameterValues` says why.

        Parameters
        ----------
        bicycle_parameters : bicycleparameters.Bicycle
            The measured bicycle.
        include_rider : bool, optional
            Lump a rider that was added to the bicycle into the rear frame (as
            bicycleparameters does). Default False: the rear frame is the
            bicycle alone, for models that have the rider as bodies of their own.
        """
        moore = moore_parameters(bicycle_parameters, include_rider=include_rider)
        values = self._inertia_values(moore)
        values.set_measured([self.symbols["l_bbx"], self.symbols["l_bbz"]],
                            lambda: bottom_bracket_offsets(bicycle_parameters))
        return values.symbols_only()


class RigidRearFrameMoore(RigidRearFrame):
    """A rigid rear frame in Moore's convention.

    The frame's z axis is the steer axis, pointing down; x points forward and
    y to the right. Everything is located from the rear wheel centre: the steer
    point ``d1`` along x, the mass centre ``(l1, l2)`` and the saddle
    ``(d4, d5)`` in x and z, the bottom bracket ``(l_bbx, l_bbz)``.
    """

    convention = "moore"

    def _define_objects(self) -> None:
        super()._define_objects()
        frame = self._body.frame
        self._add_symbol("d1", "Perpendicular distance from the steer axis to the rear "
                         "wheel center (rear offset).", unit="m")
        self._add_symbol("l1", f"Distance along {frame}.x from the rear wheel center to "
                         "the rear frame mass center.", unit="m")
        self._add_symbol("l2", f"Distance along {frame}.z from the rear wheel center to "
                         "the rear frame mass center.", unit="m")
        self._add_symbol("d4", f"Distance along {frame}.x from the rear wheel center to "
                         "the saddle point.", unit="m")
        self._add_symbol("d5", f"Distance along {frame}.z from the rear wheel center to "
                         "the saddle point.", unit="m")
        self._wheel_hub = Hub(frame, Point(f"{self.name}_wheel_hub_point"), "y")
        self._steer_hub = Hub(frame, Point(f"{self.name}_steer_hub_point"), "z")

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        frame, s = self._body.frame, self.symbols
        hub = self.wheel_hub.point
        self.steer_hub.point.set_pos(hub, s["d1"] * frame.x)
        self._body.masscenter.set_pos(hub, s["l1"] * frame.x + s["l2"] * frame.z)
        self.saddle.point.set_pos(hub, s["d4"] * frame.x + s["d5"] * frame.z)

    def get_param_values(self, bicycle_parameters: Any, *, include_rider: bool = False,
                         **options: Any) -> ParameterValues:
        values = super().get_param_values(bicycle_parameters, include_rider=include_rider,
                                          **options)
        moore = moore_parameters(bicycle_parameters, include_rider=include_rider)
        s = self.symbols
        values.update({s["d1"]: moore["d1"], s["l1"]: moore["l1"], s["l2"]: moore["l2"]})
        values.set_measured([s["d4"], s["d5"]], lambda: saddle_offsets(bicycle_parameters))
        return values.symbols_only()
