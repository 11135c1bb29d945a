"""Wheels: rigid bodies that roll, described by their shape."""

from __future__ import annotations

from typing import Any

from sympy import Symbol, symbols
from sympy.physics.mechanics import Point, Vector, inertia

from brim_cli.core import ModelBase, NewtonianBodyMixin
from brim_cli.core.base import inertia_entries
from brim_cli.core.drawing import Circle
from brim_cli.parameters.values import ParameterValues, benchmark_parameters, plain

__all__ = ["KnifeEdgeWheel", "ToroidalWheel", "WheelBase"]


class WheelBase(NewtonianBodyMixin, ModelBase, abstract=True):
    """Base class of wheels: an axisymmetric body about its rotation axis.

    A subclass describes the wheel's shape (how the tyres find the contact
    point); the centre is the mass centre and the axis the body's y axis.

    The central inertia is ``inertia(frame, ixx, iyy, ixx)``: the moments about
    the two in-plane axes x and z are the same symbol.
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        ixx, iyy = symbols(self._add_prefix("ixx iyy"))
        self._body.central_inertia = inertia(self.frame, ixx, iyy, ixx)

    @property
    def center(self) -> Point:
        """Centre of the wheel (its mass centre unless a subclass says otherwise)."""
        return self.body.masscenter

    @property
    def rotation_axis(self) -> Vector:
        """Axis the wheel spins about (its body y axis unless a subclass says otherwise)."""
        return self.frame.y

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> dict:
        position = options.get("position")
        if position not in ("rear", "front"):
            raise ValueError(f"{self!r} needs position='rear' or position='front' to pick "
                             "its parameters; a bicycle passes it to its wheels.")
        par = benchmark_parameters(bicycle_parameters, include_rider=True)
        letter = "R" if position == "rear" else "F"
        entries = inertia_entries(self.body)
        values = ParameterValues({self.body.mass: plain(par[f"m{letter}"]),
                                  entries[(0, 0)]: plain(par[f"I{letter}xx"]),
                                  entries[(1, 1)]: plain(par[f"I{letter}yy"])})
        return values.symbols_only()


class KnifeEdgeWheel(WheelBase):
    """A wheel with a knife-edge crown: it touches the ground in one point of a circle.

    Examples
    --------
    >>> wheel = KnifeEdgeWheel("rear_wheel")
    >>> wheel.define_all()
    >>> wheel.radius
    rear_wheel_r
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("r", "Radius of the wheel.", positive=True, unit="m")

    @property
    def radius(self) -> Any:
        """Radius of the wheel, ``symbols["r"]``."""
        return self.symbols["r"]

    def _plot_items(self) -> list:
        return [Circle(self.center, self.rotation_axis, self.radius)]

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> dict:
        values = super().get_param_values(bicycle_parameters, **options)
        par = benchmark_parameters(bicycle_parameters, include_rider=True)
        if isinstance(self.radius, Symbol):
            values[self.radius] = plain(par["rR" if options["position"] == "rear" else "rF"])
        return values


class ToroidalWheel(WheelBase):
    """A wheel with a toroidal crown (a tyre of circular cross section).

    ``r`` is the radius from the wheel centre to the centre of the crown's
    cross section and ``tr`` that cross section's radius, so the rolling radius
    of the upright wheel is ``r + tr``. The measured data give only the rolling
    radius, so ``r`` and ``tr`` are left to the user.
    """

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("r", "Radius from the wheel centre to the centre of the crown's "
                         "cross section (major radius of the torus).", positive=True, unit="m")
        self._add_symbol("tr", "Transverse radius of curvature of the crown (minor radius "
                         "of the torus).", unit="m")

    @property
    def radius(self) -> Any:
        """Major radius of the torus, ``symbols["r"]``."""
        return self.symbols["r"]

    @property
    def transverse_radius(self) -> Any:
        """Minor radius of the torus, ``symbols["tr"]``."""
        return self.symbols["tr"]

    def _plot_items(self) -> list:
        return [Circle(self.center, self.rotation_axis, self.radius + self.transverse_radius)]

