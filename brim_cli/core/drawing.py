"""What a component looks like: the drawing primitives of its ``_plot_items()`` hook.

A component that can be drawn returns a list of these items from
``_plot_items()``: `Line` objects through its points (frames as sticks, rider
segments) and `Circle` objects (wheels). They are plain descriptions in the
model's own points, vectors and expressions; the plotter of
`brim_cli.simulation.plotter` turns them into numbers and draws them, so the
components need nothing from the layers above them to say how they look.

Examples
--------
>>> from sympy.physics.mechanics import Point, ReferenceFrame
>>> frame, hub, top = ReferenceFrame("N"), Point("hub"), Point("top")
>>> [Line([hub, top]), Circle(hub, frame.y, 0.3)][1].radius
0.3
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from sympy.physics.mechanics import Point, Vector

__all__ = ["Circle", "Line"]


@dataclass
class Line:
    """A polyline through points."""

    points: list[Point]
    color: str = "k"
    width: float = 2.0


@dataclass
class Circle:
    """A circle: centre, normal axis (a Vector) and radius (an expression)."""

    center: Point
    axis: Vector
    radius: Any
    color: str = "k"
    width: float = 1.5
