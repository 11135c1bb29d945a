"""Velocities of all points, and auxiliary speeds for noncontributing forces.

Components only *position* points and *orient* frames. When the root model has
defined its kinematics, this module computes the velocity of every point
connected to the inertial point, breadth first along the tree of positions: a
point's velocity is its tree parent's velocity plus the time derivative of the
relative position in the inertial frame (sympy applies the two-point theorem
for vectors fixed in a frame). Every velocity is therefore the true time
derivative of a position: no component embeds a constraint in a velocity, which
is what lets the equations of motion be formed without constraints and the
constraints be enforced numerically (see `brim_cli.dynamics`).

A noncontributing force, such as a tyre's normal force, is made visible to
Kane's method by an auxiliary speed: a virtual velocity ``u_aux * direction``
of the point where the force acts, carried along by every point positioned
from it. The auxiliary speed is zero in every motion; its generalized
equation determines the force.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from sympy import Expr
from sympy.physics.mechanics import Force, Point, ReferenceFrame, Vector, dynamicsymbols

__all__ = ["AuxiliaryData", "AuxiliaryDataHandler", "VelocityOrderError"]


class VelocityOrderError(RuntimeError, ValueError):
    """`AuxiliaryDataHandler.apply_speeds` called twice, or its results asked before it.

    A call out of order (a RuntimeError); also a ValueError, which is what
    SymBRiM's handler raises, so code written for either catches it.
    """


@dataclass(frozen=True)
class AuxiliaryData:
    """A noncontributing force: where it acts, along what, with which symbols."""

    location: Point
    direction: Vector
    speed_symbol: Expr
    load_symbol: Expr

    def __post_init__(self) -> None:
        if isinstance(self.location, ReferenceFrame):
            raise NotImplementedError("Noncontributing torques are not supported.")
        if not isinstance(self.location, Point):
            raise TypeError(f"A noncontributing force acts at a Point, not {self.location!r}.")
        if not isinstance(self.direction, Vector):
            raise TypeError(f"The direction must be a Vector, not {self.direction!r}.")

    @property
    def is_force(self) -> bool:
        """Always true: only noncontributing forces are supported."""
        return True

    @property
    def is_torque(self) -> bool:
        """Always false: noncontributing torques are not supported."""
        return False

    @property
    def auxiliary_velocity(self) -> Vector:
        """The virtual velocity ``speed * direction`` of the location."""
        return self.speed_symbol * self.direction

    def get_load(self, inertial_frame: ReferenceFrame) -> Force:
        """The force, at a point that moves with the auxiliary speed only.

        The point is not positioned (as in SymBRiM): it exists only to give the
        force its virtual velocity, and a position would put it into the tree of
        points whose velocities `AuxiliaryDataHandler.apply_speeds` computes.
        """
        point = Point(f"{self.location.name}_aux")
        point.set_vel(inertial_frame, self.speed_symbol * self.direction)
        return Force(point, self.load_symbol * self.direction)


def _spin_frame_rate(offset: Vector, frame: ReferenceFrame) -> Vector:
    """``offset.dt(frame)`` with each spin term written in the frames of the spin.

    sympy writes ``w x r`` for a component ``r`` in frame ``F`` in ``F`` itself,
    so a point at the end of a chain of bodies gets a velocity with components
    in every frame of the chain; written as ``-r x w`` it lands in the frames of
    the angular velocity ``w`` (the two-point theorem as SymBRiM applies it),
    which are few and shared by the whole chain. The vector is the same.
    """
    rate = Vector(0)
    for components, part_frame in offset.args:
        rate += Vector([(components.diff(dynamicsymbols._t), part_frame)])
        if part_frame != frame:
            rate -= Vector([(components, part_frame)]).cross(part_frame.ang_vel_in(frame))
    return rate


class AuxiliaryDataHandler:
    """Computes every point's velocity and adds the auxiliary velocities.

    Parameters
    ----------
    inertial_frame : ReferenceFrame
        The Newtonian frame of the root model.
    inertial_point : Point
        A point fixed in it, the root of the position tree.
    """

    def __init__(self, inertial_frame: ReferenceFrame, inertial_point: Point) -> None:
        if not isinstance(inertial_frame, ReferenceFrame):
            raise TypeError(f"The inertial frame must be a ReferenceFrame, not "
                            f"{inertial_frame!r}.")
        if not isinstance(inertial_point, Point):
            raise TypeError(f"The inertial point must be a Point, not {inertial_point!r}.")
        self.inertial_frame = inertial_frame
        self.inertial_point = inertial_point
        self.auxiliary_data: list[AuxiliaryData] = []
        self._parent: dict[Point, Point | None] | None = None
        self._aux_velocity: dict[Point, Vector] = {}
        self._chain_velocity: dict[Point, Vector] = {}
        self._exported: dict[Point, Vector] | None = None

    @classmethod
    def from_system(cls, system) -> AuxiliaryDataHandler:
        """Handler for the frame and fixed point of a sympy System."""
        return cls(system.frame, system.fixed_point)

    @property
    def applied(self) -> bool:
        """Whether `apply_speeds` has run."""
        return self._parent is not None

    def add_noncontributing_force(self, point: Point, direction: Vector,
                                  speed_symbol: Expr, force_symbol: Expr) -> None:
        """Register a noncontributing force of magnitude ``force_symbol``."""
        if self.applied:
            raise RuntimeError("Noncontributing forces must be added before the "
                               "velocities are computed (in define_kinematics).")
        self.auxiliary_data.append(
            AuxiliaryData(point, direction, speed_symbol, force_symbol))

    @property
    def auxiliary_data_list(self) -> list[AuxiliaryData]:
        """The registered noncontributing forces (SymBRiM's name; the list itself)."""
        return self.auxiliary_data

    @property
    def auxiliary_forces_data(self) -> tuple[AuxiliaryData, ...]:
        """The registered noncontributing forces."""
        return tuple(data for data in self.auxiliary_data if data.is_force)

    @property
    def auxiliary_torques_data(self) -> tuple[AuxiliaryData, ...]:
        """Noncontributing torques: always empty (not supported)."""
        return ()

    @property
    def auxiliary_speeds(self) -> tuple[Expr, ...]:
        """The auxiliary speeds of all registered forces."""
        return tuple(data.speed_symbol for data in self.auxiliary_data)

    def position_tree(self) -> dict[Point, Point | None]:
        """Tree parent of every point connected to the inertial point.

        Raises
        ------
        ValueError
            If the positions form a loop: a point positioned from two points
            that are already connected gives two velocities that need not agree.
        """
        parent: dict[Point, Point | None] = {self.inertial_point: None}
        queue = deque([self.inertial_point])
        while queue:
            point = queue.popleft()
            for neighbor in point._pos_dict:
                if neighbor is parent[point]:
                    continue
                if neighbor in parent:
                    raise ValueError(
                        f"The positions of points form a loop through {point.name} and "
                        f"{neighbor.name}: position each point from one other point "
                        "only and close kinematic loops with constraints.")
                parent[neighbor] = point
                queue.append(neighbor)
        return parent

    def apply_speeds(self) -> None:
        """Set the inertial velocity of every point in the position tree."""
        if self.applied:
            raise VelocityOrderError("The velocities have already been computed.")
        frame = self.inertial_frame
        parent = self.position_tree()
        children: dict[Point, list[Point]] = {p: [] for p in parent}
        for point, par in parent.items():
            if par is not None:
                children[par].append(point)
        aux_velocity = dict.fromkeys(parent, Vector(0))
        for data in self.auxiliary_data:
            if data.location not in parent:
                raise ValueError(f"The noncontributing force at {data.location.name} acts "
                                 "on a point that is not positioned from the ground.")
            stack = [data.location]
            while stack:
                point = stack.pop()
                aux_velocity[point] += data.speed_symbol * data.direction
                stack.extend(children[point])
        self.inertial_point.set_vel(frame, 0)
        true_velocity = {self.inertial_point: Vector(0)}
        queue = deque(children[self.inertial_point])
        while queue:
            point = queue.popleft()
            par = parent[point]
            true_velocity[point] = true_velocity[par] + point.pos_from(par).dt(frame)
            point.set_vel(frame, true_velocity[point] + aux_velocity[point])
            self._chain_velocity[point] = point.vel(frame)
            queue.extend(children[point])
        self._parent = parent
        self._aux_velocity = aux_velocity

    def export_velocities(self) -> dict[Point, tuple[Vector, Vector]]:
        """Give every point the velocity written for sympy's vector algebra.

        `apply_speeds` writes each velocity along its position chain: ``w x r``
        of every link in that link's own frame (sympy's ``dt``), so a forearm's
        velocity has components in seven frames. That is the form
        `brim_cli.dynamics.form_eoms` wants (it takes body-frame components, and
        frames near the body have short direction cosines). sympy's own Kane's
        method instead takes dot products of velocities with partial velocities,
        one direction-cosine product per pair of frames, so the exported System
        gets the same vectors with the spin terms in the frames of the angular
        velocities (`_spin_frame_rate`): on the tutorial bicycle-rider 47 frame
        components over the bodies instead of 72 (SymBRiM's: 50), and
        ``System.form_eoms(constraint_solver="CRAMER")`` about 40 % less time
        in its inertia forces (benchmarks/bench_kane_cramer.py).

        Returns ``{point: (exported velocity, chain velocity)}``; idempotent.
        """
        if not self.applied:
            raise RuntimeError("The velocities have not been computed yet.")
        frame = self.inertial_frame
        if self._exported is None:
            exported = {self.inertial_point: Vector(0)}
            queue = deque(p for p, par in self._parent.items() if par is self.inertial_point)
            children: dict[Point, list[Point]] = {p: [] for p in self._parent}
            for point, par in self._parent.items():
                if par is not None:
                    children[par].append(point)
            while queue:
                point = queue.popleft()
                par = self._parent[point]
                exported[point] = exported[par] + _spin_frame_rate(point.pos_from(par), frame)
                queue.extend(children[point])
            self._exported = {p: v + self._aux_velocity[p] for p, v in exported.items()
                              if p is not self.inertial_point}
        pairs = {}
        for point, velocity in self._exported.items():
            if point._vel_dict.get(frame) is self._chain_velocity[point]:
                point.set_vel(frame, velocity)
            if point._vel_dict.get(frame) is velocity:
                pairs[point] = (velocity, self._chain_velocity[point])
        return pairs

    def get_auxiliary_velocity(self, point: Point) -> Vector:
        """The auxiliary part of the velocity of ``point``."""
        if not self.applied:
            raise VelocityOrderError("The velocities have not been computed yet.")
        try:
            return self._aux_velocity[point]
        except KeyError:
            raise ValueError(f"Point {point.name} is not positioned from the ground.") from None

    def create_loads(self) -> list[Force]:
        """The noncontributing forces as loads."""
        return [data.get_load(self.inertial_frame) for data in self.auxiliary_data]
