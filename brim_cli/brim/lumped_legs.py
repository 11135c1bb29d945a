"""Legs lumped rigidly into the pelvis, posed with the feet on the bottom bracket.

The bicycle-rider of Stienstra, Brockie and Moore (BMD 2023, problems 5 and 6)
does not model the legs as bodies: each leg, a brim_cli `TwoPinStickLeftLeg` /
`TwoPinStickRightLeg` with the rider's yeadon parameters, hangs from its hip
point in the bicycle's sagittal plane (the rear frame's x-z plane through the
hip), the ankle straight, with the hip and knee angles such that the foot point
lies on the bottom bracket (in the rear frame's x and z). The legs' masses,
mass centres and inertias are then combined with the pelvis segment into one
rigid body: the total mass, the combined mass centre and the central inertia
about it (parallel-axis theorem), in the pelvis frame. The pelvis (created with
``lumped_legs=True``) carries that body; its hips and the torso stay located
from the pelvis segment's own mass centre.

The paper (its ``src/model.py``) added the legs to the *rear frame* instead: their
mass to the rear frame's, their inertia about the rear frame's mass centre, which
it left where it was; so the legs' mass acted at the rear frame's mass centre. With
a fixed seat pelvis and rear frame are welded together, so lumping into either is
the same physics when the mass centre moves with the mass, as here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import sympy as sm

from brim_cli.core.base import inertia_matrix
from brim_cli.parameters.values import BicycleParameterError, ParameterValues

__all__ = ["LegPose", "LumpedLegs", "MissingGeometry", "combine", "lump_legs",
           "lumped_legs_values"]


class MissingGeometry(BicycleParameterError):
    """Posing the legs needs values that are not known (e.g. the seat's pitch)."""

    def __init__(self, symbols: list[sm.Basic]) -> None:
        self.symbols = sorted(symbols, key=str)
        names = ", ".join(map(str, self.symbols))
        have = "has" if len(self.symbols) == 1 else "have"
        super().__init__(f"the lumped legs are posed with {names}, which {have} no value")


@dataclass(frozen=True)
class LegPose:
    """A leg's pose: the thigh's angle about the rear frame's y axis (from the rear
    frame's z axis, positive swinging the knee forward), the knee flexion (the
    leg's coordinate, positive bending the shank backward) and the ankle's (0)."""

    side: str
    hip_angle: float
    knee_flexion: float
    ankle_flexion: float = 0.0


@dataclass(frozen=True)
class LumpedLegs:
    """The pelvis with both legs as one rigid body.

    ``mass_center`` is from the pelvis segment's mass centre and ``inertia`` is
    the central inertia, both in pelvis axes. ``legs_mass`` is the mass of both
    legs, ``poses`` their poses.
    """

    mass: float
    mass_center: np.ndarray
    inertia: np.ndarray
    legs_mass: float
    poses: tuple[LegPose, ...]

    def values(self, pelvis: Any) -> ParameterValues:
        """The values of a lumped-legs pelvis's symbols (mass, inertia, offset)."""
        values = ParameterValues()
        if isinstance(pelvis.body.mass, sm.Symbol):
            values[pelvis.body.mass] = float(self.mass)
        matrix = inertia_matrix(pelvis.body)
        for i in range(3):
            for j in range(i + 1):
                if isinstance(matrix[i, j], sm.Symbol):
                    values[matrix[i, j]] = float(self.inertia[i, j])
        for k, axis in enumerate("xyz"):
            symbol = pelvis.symbols[f"com_offset_{axis}"]
            if isinstance(symbol, sm.Symbol):
                values[symbol] = float(self.mass_center[k])
        return values


def _rotation_y(angle: float) -> np.ndarray:
    """Components in the parent of the axes of a frame turned by ``angle`` about y
    (``orient_axis(parent, parent.y, angle)``): columns x, y, z."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _leg_data(leg_class: type, name: str, bicycle_parameters: Any) -> dict[str, Any]:
    """Masses, central inertias (body axes) and lengths of a brim_cli stick leg."""
    leg = leg_class(name)
    leg.define_all()
    values = leg.get_param_values(bicycle_parameters)
    s = leg.symbols
    data = {key: float(values[s[key]]) for key in
            ("l_thigh", "l_thigh_com", "l_shank", "l_shank_com", "l_foot", "l_foot_com")}
    for part, body in (("thigh", leg.thigh), ("shank", leg.shank), ("foot", leg.foot)):
        data[f"{part}_mass"] = float(sm.sympify(body.mass).xreplace(values))
        data[f"{part}_inertia"] = np.array(
            inertia_matrix(body).xreplace(values).tolist(), dtype=float)
    return data


def _pose(side: str, hip: np.ndarray, foot: np.ndarray, leg: dict[str, Any]) -> LegPose:
    """Hip angle and knee flexion that put the foot point on ``foot`` (x and z of the
    rear frame), the ankle straight; the knee in front (positive flexion)."""
    l_t = leg["l_thigh"]
    # Shank and foot with a straight ankle are one rigid link from the knee to the foot
    # point, at the angle beta ahead of the shank's z axis.
    l_2 = math.hypot(leg["l_shank"], leg["l_foot"])
    beta = math.atan2(leg["l_foot"], leg["l_shank"])
    dx, dz = foot[0] - hip[0], foot[2] - hip[2]
    reach = math.hypot(dx, dz)
    cos_gamma = (reach ** 2 - l_t ** 2 - l_2 ** 2) / (2 * l_t * l_2)
    if not -1.0 <= cos_gamma <= 1.0:
        raise BicycleParameterError(
            f"the {side} foot cannot reach the bottom bracket: it is {reach:.3f} m from the "
            f"hip in the rear frame's x-z plane, and the leg (thigh {l_t:.3f} m, shank and "
            f"foot {l_2:.3f} m) reaches from {abs(l_t - l_2):.3f} m to {l_t + l_2:.3f} m")
    gamma = -math.acos(cos_gamma)  # the shank-foot link turned back from the thigh
    delta = math.atan2(dx, dz)
    hip_angle = delta - math.atan2(l_2 * math.sin(gamma), l_t + l_2 * math.cos(gamma))
    return LegPose(side, hip_angle, beta - gamma)


def _leg_bodies(hip: np.ndarray, pose: LegPose, leg: dict[str, Any]
                ) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """Mass, mass centre and central inertia (rear-frame components) of thigh, shank
    and foot of a posed leg (brim_cli's stick leg: knee and ankle pins about -y)."""
    thigh = _rotation_y(pose.hip_angle)
    shank = _rotation_y(pose.hip_angle - pose.knee_flexion)
    foot = _rotation_y(pose.hip_angle - pose.knee_flexion - pose.ankle_flexion)
    knee = hip + leg["l_thigh"] * thigh[:, 2]
    ankle = knee + leg["l_shank"] * shank[:, 2]
    centres = (hip + leg["l_thigh_com"] * thigh[:, 2],
               knee + leg["l_shank_com"] * shank[:, 2],
               ankle + leg["l_foot_com"] * foot[:, 0])
    return [(leg[f"{part}_mass"], centre, rotation @ leg[f"{part}_inertia"] @ rotation.T)
            for part, centre, rotation in zip(("thigh", "shank", "foot"), centres,
                                              (thigh, shank, foot))]


def combine(bodies: list[tuple[float, np.ndarray, np.ndarray]]
            ) -> tuple[float, np.ndarray, np.ndarray]:
    """Total mass, mass centre and central inertia of rigid bodies given as (mass,
    mass centre, central inertia) in one frame (parallel-axis theorem)."""
    mass = sum(m for m, _, _ in bodies)
    centre = sum(m * c for m, c, _ in bodies) / mass
    inertia = np.zeros((3, 3))
    for m, c, i in bodies:
        d = c - centre
        inertia += i + m * (d @ d * np.eye(3) - np.outer(d, d))
    return mass, centre, inertia


def _numbers(expressions: Any, values: Mapping, fixed: dict) -> np.ndarray:
    matrix = sm.Matrix(expressions).xreplace(fixed)
    missing = {s for s in matrix.free_symbols if s not in values}
    if missing:
        raise MissingGeometry(sorted(missing, key=str))
    return np.array(matrix.xreplace(dict(values)).evalf().tolist(), dtype=float)


def lump_legs(model: Any, bicycle_parameters: Any, values: Mapping) -> LumpedLegs:
    """The pelvis of a `BicycleRider` with both legs lumped in, as one rigid body.

    Parameters
    ----------
    model : BicycleRider
        A bicycle-rider whose kinematics are defined; its rider's pelvis has hip
        points (it need not have ``lumped_legs`` itself).
    bicycle_parameters : bicycleparameters.Bicycle
        With a rider (``load_bicycle(name, rider=...)``): the legs' and the pelvis
        segment's masses, inertias and lengths come from its yeadon human.
    values : mapping
        Values of the geometry's symbols: saddle, bottom bracket, the seat's angles,
        the pelvis's hip width and height. Coordinates of the seat (a leaning
        seat) are taken as zero.

    Raises
    ------
    MissingGeometry
        When a symbol of the geometry has no value.
    BicycleParameterError
        Without a rider, or when a foot cannot reach the bottom bracket.

    Examples
    --------
    >>> import brim_cli as bc
    >>> model = bc.BicycleRider("bicycle_rider")
    >>> model.bicycle = bc.default_whipple_bicycle("bicycle")
    >>> model.rider = bc.Rider("rider")
    >>> model.rider.pelvis = bc.PlanarPelvis("pelvis", lumped_legs=True)
    >>> model.seat = bc.FixedSeat("seat")
    >>> model.define_all()
    >>> bp = bc.load_bicycle("Browser", rider="Jason")
    >>> values = model.get_param_values(bp)
    >>> values.update({s: 0.0 for s in model.seat.symbols.values()})
    >>> lumped = lump_legs(model, bp, values)
    >>> round(lumped.legs_mass, 2)
    34.67
    """
    from brim_cli.rider.segments import TwoPinStickLeftLeg, TwoPinStickRightLeg

    rider = model.rider
    if rider is None or rider.pelvis is None:
        raise BicycleParameterError(f"{model!r} has no rider whose pelvis could carry the legs")
    pelvis, rear = rider.pelvis, model.bicycle.rear_frame
    frame, origin = rear.wheel_hub.frame, rear.wheel_hub.point
    fixed = {q: 0 for q in (model.seat.q if model.seat is not None else [])}
    try:
        expressions = [*pelvis.left_hip_point.pos_from(origin).to_matrix(frame),
                       *pelvis.right_hip_point.pos_from(origin).to_matrix(frame),
                       *pelvis.segment_mass_center.pos_from(origin).to_matrix(frame),
                       *rear.bottom_bracket.pos_from(origin).to_matrix(frame),
                       *frame.dcm(pelvis.frame)]
    except ValueError as exc:  # no path between the points: the pelvis is not seated
        raise BicycleParameterError(
            f"the pelvis of {model!r} is not located on the rear frame ({exc}); the legs "
            "are posed from the hips to the bottom bracket, which needs a seat") from None
    geometry = _numbers(expressions, values, fixed).ravel()
    left_hip, right_hip, segment, bottom_bracket = (geometry[3 * k:3 * k + 3]
                                                    for k in range(4))
    to_rear = geometry[12:].reshape(3, 3)  # rear components = to_rear @ pelvis components
    mass, inertia = pelvis.segment_parameters(bicycle_parameters)
    bodies = [(mass, segment, to_rear @ inertia @ to_rear.T)]
    poses, legs_mass = [], 0.0
    for side, leg_class, hip in (("left", TwoPinStickLeftLeg, left_hip),
                                 ("right", TwoPinStickRightLeg, right_hip)):
        leg = _leg_data(leg_class, f"{pelvis.name}_{side}_leg", bicycle_parameters)
        foot = np.array([bottom_bracket[0], hip[1], bottom_bracket[2]])
        pose = _pose(side, hip, foot, leg)
        parts = _leg_bodies(hip, pose, leg)
        poses.append(pose)
        legs_mass += sum(m for m, _, _ in parts)
        bodies.extend(parts)
    total, centre, central = combine(bodies)
    return LumpedLegs(total, to_rear.T @ (centre - segment), to_rear.T @ central @ to_rear,
                      legs_mass, tuple(poses))


def lumped_legs_values(model: Any, bicycle_parameters: Any, values: Mapping
                       ) -> ParameterValues:
    """The values of a lumped-legs pelvis's mass, inertia and mass-centre offset.

    Like `lump_legs`; a geometry value that is missing leaves these symbols
    without values, with the reason in ``unavailable``.
    """
    pelvis = model.rider.pelvis
    try:
        return lump_legs(model, bicycle_parameters, values).values(pelvis)
    except MissingGeometry as exc:
        out = ParameterValues()
        for symbol in pelvis.lumped_symbols():
            out.unavailable[symbol] = str(exc)
        return out
