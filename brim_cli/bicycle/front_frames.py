"""Front frames: the steered assembly of fork and handlebar."""

from __future__ import annotations

from typing import Any

import sympy as sm
from sympy.physics.mechanics import Force, Point, RigidBody, System, dynamicsymbols, inertia

from brim_cli.bicycle.hubs import WheelAndSteerHubs
from brim_cli.core import Attachment, Hub, ModelBase, set_default_convention
from brim_cli.core.base import inertia_matrix
from brim_cli.core.drawing import Line
from brim_cli.parameters.values import ParameterValues, hand_grip_offsets, moore_parameters

__all__ = ["FrontFrameBase", "RigidFrontFrame", "RigidFrontFrameMoore",
           "SuspensionRigidFrontFrame", "SuspensionRigidFrontFrameMoore"]


class FrontFrameBase(WheelAndSteerHubs, ModelBase, abstract=True):
    """Base class of front frames.

    A front frame offers a ``steer_hub`` (joined to the rear frame's), a
    ``wheel_hub`` (for the front wheel) and two hand grips.
    """

    @property
    def left_hand_grip(self) -> Attachment:
        """Attachment of the left hand."""
        return self._left_hand_grip

    @property
    def right_hand_grip(self) -> Attachment:
        """Attachment of the right hand."""
        return self._right_hand_grip

    def _plot_items(self) -> list:
        return [Line([self.wheel_hub.point, self.steer_hub.point, self.left_hand_grip.point]),
                Line([self.steer_hub.point, self.right_hand_grip.point])]


class _RigidBodyFrontFrame:
    """The rigid body of a front frame: mass, inertia and the two grips."""

    def _define_objects(self) -> None:
        super()._define_objects()
        body = RigidBody(f"{self.name}_body")
        ixx, iyy, izz, izx = sm.symbols(self._add_prefix("ixx iyy izz izx"))
        body.central_inertia = inertia(body.frame, ixx, iyy, izz, izx=izx)
        self._body = self._add_body(body, f"front frame {self.name!r}")
        self._left_hand_grip = Attachment(body.frame, Point(f"{self.name}_left_hand_grip"))
        self._right_hand_grip = Attachment(body.frame, Point(f"{self.name}_right_hand_grip"))
        self._system = System.from_newtonian(body)

    @property
    def body(self) -> RigidBody:
        """The rigid body of the front frame."""
        return self._body

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> ParameterValues:
        """Mass and inertia of the front frame (fork and handlebar)."""
        moore = moore_parameters(bicycle_parameters)
        matrix = inertia_matrix(self._body)
        values = ParameterValues({self._body.mass: moore["me"], matrix[0, 0]: moore["ie11"],
                                  matrix[1, 1]: moore["ie22"], matrix[2, 2]: moore["ie33"],
                                  matrix[2, 0]: moore["ie31"]})
        return values.symbols_only()


@set_default_convention("moore")
class RigidFrontFrame(_RigidBodyFrontFrame, FrontFrameBase):
    """A rigid front frame (instantiating it gives the Moore convention).

    The body ``<name>_body`` has mass ``<name>_body_mass`` and a central
    inertia ``<name>_ixx, _iyy, _izz, _izx`` (symmetric in its plane).
    """


class _MooreGeometry:
    """Symbols and parameters shared by the Moore front frames."""

    def _add_moore_symbols(self, wheel_note: str = "") -> None:
        frame = self._body.frame
        self._add_symbol("d2", "Distance between the wheels along the steer axis"
                         f"{wheel_note}.", unit="m")
        self._add_symbol("d3", "Perpendicular distance from the steer axis to the front "
                         "wheel center (fork offset).", unit="m")
        self._add_symbol("l3", f"Distance along {frame}.x from the front wheel center to "
                         "the front frame mass center.", unit="m")
        self._add_symbol("l4", f"Distance along {frame}.z from the front wheel center to "
                         f"the front frame mass center{wheel_note}.", unit="m")
        self._add_symbol("d6", "Perpendicular distance from the steer axis to the hand "
                         "grips; the grips are in front of the steer axis if positive.", unit="m")
        self._add_symbol("d7", "Half of the distance between the hand grips.", unit="m")
        self._add_symbol("d8", "Distance of the hand grips from the steer point along the "
                         "steer axis; below the steer point if positive.", unit="m")

    def _set_grips(self) -> None:
        frame, s = self._body.frame, self.symbols
        steer = self.steer_hub.point
        self.left_hand_grip.point.set_pos(steer, s["d6"] * frame.x - s["d7"] * frame.y
                                          + s["d8"] * frame.z)
        self.right_hand_grip.point.set_pos(steer, s["d6"] * frame.x + s["d7"] * frame.y
                                           + s["d8"] * frame.z)

    def _moore_values(self, bicycle_parameters: Any) -> ParameterValues:
        moore = moore_parameters(bicycle_parameters)
        s = self.symbols
        values = ParameterValues({s["d2"]: moore["d2"], s["d3"]: moore["d3"],
                                  s["l3"]: moore["l3"], s["l4"]: moore["l4"]})
        values.set_measured([s["d6"], s["d7"], s["d8"]],
                            lambda: hand_grip_offsets(bicycle_parameters))
        return values


class RigidFrontFrameMoore(_MooreGeometry, RigidFrontFrame):
    """A rigid front frame in Moore's convention.

    Its z axis is the steer axis, pointing down. From the steer point (on the
    steer axis, level with the rear offset ``d1``) the front wheel centre is
    ``d3`` along x and ``d2`` along z; the mass centre is ``(l3, l4)`` from the
    wheel centre; the grips are at ``d6`` along x, ``-+d7`` along y and ``d8``
    along z from the steer point.
    """

    convention = "moore"

    def _define_objects(self) -> None:
        super()._define_objects()
        frame = self._body.frame
        self._add_moore_symbols()
        self._wheel_hub = Hub(frame, Point(f"{self.name}_wheel_hub_point"), "y")
        self._steer_hub = Hub(frame, Point(f"{self.name}_steer_hub_point"), "z")

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        frame, s = self._body.frame, self.symbols
        self.wheel_hub.point.set_pos(self.steer_hub.point,
                                     s["d3"] * frame.x + s["d2"] * frame.z)
        self._body.masscenter.set_pos(self.wheel_hub.point,
                                      s["l3"] * frame.x + s["l4"] * frame.z)
        self._set_grips()

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> ParameterValues:
        values = super().get_param_values(bicycle_parameters, **options)
        values.update(self._moore_values(bicycle_parameters))
        return values.symbols_only()


@set_default_convention("moore")
class SuspensionRigidFrontFrame(_RigidBodyFrontFrame, FrontFrameBase):
    """A front frame with a telescopic fork: a spring-damper along the steer axis.

    Coordinate ``<name>_q`` is the compression of the suspension (the wheel
    moves up the steer axis); the fork force is ``-k q - c u``.
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_coordinate("q", "Compression of the front suspension.")
        self._add_speed("u", "Compression rate of the front suspension.")
        self._add_symbol("k", "Spring stiffness of the front suspension.", unit="N/m")
        self._add_symbol("c", "Damping coefficient of the front suspension.", unit="N s/m")

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        self.system.add_coordinates(self.q[0])
        self.system.add_speeds(self.u[0])
        self.system.add_kdes(self.u[0] - self.q[0].diff(dynamicsymbols._t))


class SuspensionRigidFrontFrameMoore(_MooreGeometry, SuspensionRigidFrontFrame):
    """A suspension front frame in Moore's convention.

    As `RigidFrontFrameMoore`, with ``d2`` and ``l4`` measured at zero
    compression. The wheel hub slides up the steer axis by the compression
    ``q``, so the wheel centre is ``d3`` along x and ``d2 - q`` along z from the
    steer point; the suspension acts between the stanchions (``d9`` along x
    from the steer point, fixed in the frame) and the lowers (``q`` above them,
    moving with the wheel).
    """

    convention = "moore"

    def _define_objects(self) -> None:
        super()._define_objects()
        frame = self._body.frame
        self._add_moore_symbols(wheel_note=" at zero compression")
        self._add_symbol("d9", "Perpendicular distance from the steer axis to the "
                         "suspension.", unit="m")
        self._wheel_hub = Hub.from_name(f"{self.name}_wheel", "y")
        self._steer_hub = Hub(frame, Point(f"{self.name}_steer_hub_point"), "z")
        self._stanchions = Point(f"{self.name}_suspension_stanchions")
        self._lowers = Point(f"{self.name}_suspension_lowers")

    @property
    def suspension_stanchions(self) -> Point:
        """Upper attachment of the suspension, fixed in the front frame."""
        return self._stanchions

    @property
    def suspension_lowers(self) -> Point:
        """Lower attachment of the suspension, moving with the wheel hub."""
        return self._lowers

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        frame, s, q = self._body.frame, self.symbols, self.q[0]
        self._wheel_hub.frame.orient_axis(frame, frame.z, 0)
        self._wheel_hub.frame.set_ang_vel(frame, 0)
        self.wheel_hub.point.set_pos(self.steer_hub.point,
                                     s["d3"] * frame.x + (s["d2"] - q) * frame.z)
        self._body.masscenter.set_pos(self.steer_hub.point, (s["d3"] + s["l3"]) * frame.x
                                      + (s["d2"] + s["l4"]) * frame.z)
        self._stanchions.set_pos(self.steer_hub.point, s["d9"] * frame.x)
        self._lowers.set_pos(self._stanchions, -q * frame.z)
        self._set_grips()

    def _define_loads(self) -> None:
        super()._define_loads()
        frame, s = self._body.frame, self.symbols
        force = -s["k"] * self.q[0] - s["c"] * self.u[0]
        self.system.add_loads(Force(self._stanchions, force * frame.z),
                              Force(self._lowers, -force * frame.z))
        self._add_spring_energy(s["k"] * self.q[0] ** 2 / 2)

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> ParameterValues:
        """As the rigid front frame; ``d9``, ``k`` and ``c`` are not measured."""
        values = super().get_param_values(bicycle_parameters, **options)
        values.update(self._moore_values(bicycle_parameters))
        return values.symbols_only()
