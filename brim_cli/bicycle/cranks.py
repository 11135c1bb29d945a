"""Cranks: the pedals' carrier, turned by the rear wheel through the drive train."""

from __future__ import annotations

from abc import abstractmethod

from sympy.physics.mechanics import Point, ReferenceFrame, System, Vector

from brim_cli.core import ModelBase
from brim_cli.core.drawing import Line

__all__ = ["CranksBase", "MasslessCranks"]


class CranksBase(ModelBase, abstract=True):
    """Base class of cranks: a frame, its centre and two pedal points fixed in it."""

    def _define_objects(self) -> None:
        super()._define_objects()
        self._frame = ReferenceFrame(f"{self.name}_frame")
        self._center_point = Point(f"{self.name}_CP")
        self._left_pedal_point = Point(f"{self.name}_LPP")
        self._right_pedal_point = Point(f"{self.name}_RPP")
        self._system = System(self._frame, self._center_point)

    @property
    def frame(self) -> ReferenceFrame:
        """Frame fixed in the cranks."""
        return self._frame

    @property
    def center_point(self) -> Point:
        """Centre of rotation (the bottom bracket)."""
        return self._center_point

    @property
    def left_pedal_point(self) -> Point:
        """Centre of the left pedal."""
        return self._left_pedal_point

    @property
    def right_pedal_point(self) -> Point:
        """Centre of the right pedal."""
        return self._right_pedal_point

    @property
    @abstractmethod
    def rotation_axis(self) -> Vector:
        """Axis the cranks turn about."""

    def _plot_items(self) -> list:
        return [Line([self.left_pedal_point, self.center_point, self.right_pedal_point],
                     color="0.4")]


class MasslessCranks(CranksBase):
    """Massless cranks with the pedals 180 degrees apart.

    The left pedal is at ``-offset*y - radius*x`` from the centre, the right
    pedal at ``+offset*y + radius*x``; the cranks turn about y.
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("radius", "Crank length: distance from the crank centre to a "
                         "pedal along the crank.", unit="m")
        self._add_symbol("offset", "Axial distance from the crank centre to a pedal point.",
                         unit="m")

    @property
    def rotation_axis(self) -> Vector:
        return self._frame.y

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        f, s = self._frame, self.symbols
        self._left_pedal_point.set_pos(self._center_point,
                                       -s["offset"] * f.y - s["radius"] * f.x)
        self._right_pedal_point.set_pos(self._center_point,
                                        s["offset"] * f.y + s["radius"] * f.x)
        for point in (self._center_point, self._left_pedal_point, self._right_pedal_point):
            point.set_vel(f, 0)
