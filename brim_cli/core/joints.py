"""Joints between hubs and bodies."""

from __future__ import annotations

from sympy import Basic
from sympy.physics.mechanics import PinJoint, Point, RigidBody, Vector

__all__ = ["pin_joint"]


def pin_joint(name: str, parent: RigidBody, child: RigidBody, coordinate: Basic, speed: Basic,
              parent_point: Point, child_point: Point, parent_axis: Vector,
              child_axis: Vector) -> PinJoint:
    """A pin joint that aligns ``child_axis`` with ``parent_axis``.

    When both axes have the same components in their own frames, the child
    frame is rotated about the axis directly (no intermediate frames, which
    keeps the expressions small); otherwise aligned interframes are used.
    """
    if parent_axis.to_matrix(parent.frame) == child_axis.to_matrix(child.frame):
        return PinJoint(name, parent, child, coordinate, speed, parent_point=parent_point,
                        child_point=child_point, joint_axis=parent_axis)
    return PinJoint(name, parent, child, coordinate, speed, parent_point=parent_point,
                    child_point=child_point, parent_interframe=parent_axis,
                    child_interframe=child_axis)
