"""Rider segments: pelvis, torso, arms and legs.

The rider's frames have x forward, y to the right and z down. Every segment
is a rigid body (or a chain of them) with attachment points for the joints.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import sympy as sm
from sympy.physics.mechanics import PinJoint, Point, ReferenceFrame, RigidBody, System

from brim_cli.core import ModelBase, NewtonianBodyMixin
from brim_cli.core.base import inertia_entries
from brim_cli.core.drawing import Line
from brim_cli.parameters.rider_values import (
    combined, distance, human_of, inertia_values, segment_inertia)
from brim_cli.parameters.values import ParameterValues

__all__ = [
    "ArmBase", "LeftArmBase", "LegBase", "LeftLegBase", "PelvisBase", "PinElbowStickLeftArm",
    "PinElbowStickRightArm", "PlanarPelvis", "PlanarTorso", "RightArmBase", "RightLegBase",
    "TorsoBase", "TwoPinStickLeftLeg", "TwoPinStickRightLeg",
]


def _body_values(body: RigidBody, mass: float, inertia: Any) -> dict[sm.Basic, float]:
    values = inertia_values(inertia_entries(body), inertia)
    if isinstance(body.mass, sm.Symbol):
        values[body.mass] = float(mass)
    return values


# Pelvis ---------------------------------------------------------------------------
_LUMPED_REASON = ("pelvis {name!r} has the legs lumped in (lumped_legs=True): its mass, "
                  "inertia and mass-centre offset come from posing the legs on a bicycle, "
                  "which only a BicycleRider's get_param_values does")


class PelvisBase(NewtonianBodyMixin, ModelBase, abstract=True):
    """Base class of pelves: a body with a left and a right hip point.

    Parameters
    ----------
    name : str
        Name of the pelvis.
    lumped_legs : bool, optional
        The legs are not modelled as bodies but lumped rigidly into the pelvis
        (the bicycle-rider of Stienstra et al. 2023, problems 5 and 6): the body
        is then the pelvis with both legs, whose mass centre lies
        ``com_offset_x``, ``com_offset_y``, ``com_offset_z`` (pelvis axes) from
        the pelvis segment's own mass centre, `segment_mass_center`, from which
        the hips (and, through the sacrum, the torso) are located. A
        `brim_cli.BicycleRider` gives the values of the combined body, with the
        legs posed so that the feet rest on the bottom bracket. The rider
        cannot then have leg models. Default False.
    """

    def __init__(self, name: str, *, lumped_legs: bool = False) -> None:
        super().__init__(name)
        if not isinstance(lumped_legs, bool):
            raise TypeError(f"lumped_legs of {type(self).__name__} {name!r} must be True or "
                            f"False, not {lumped_legs!r}.")
        self._lumped_legs = lumped_legs

    @property
    def lumped_legs(self) -> bool:
        """Whether the legs are lumped into the pelvis body."""
        return self._lumped_legs

    def _define_objects(self) -> None:
        super()._define_objects()
        self._left_hip_point = Point(f"{self.name}_LHP")
        self._right_hip_point = Point(f"{self.name}_RHP")
        if self._lumped_legs:
            self._bodies[-1] = (self._body, f"{self.name.replace('_', ' ')} with the legs "
                                "lumped in")
            self._segment_mass_center = Point(f"{self.name}_segment_masscenter")
            for axis in "xyz":
                self._add_symbol(f"com_offset_{axis}", f"Distance along the {axis} axis from "
                                 "the pelvis segment's mass centre to the mass centre of the "
                                 "pelvis with the lumped legs.", unit="m")
        else:
            self._segment_mass_center = self._body.masscenter

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        if self._lumped_legs:
            s = self.symbols
            offset = (s["com_offset_x"] * self.x + s["com_offset_y"] * self.y
                      + s["com_offset_z"] * self.z)
            self._segment_mass_center.set_pos(self.body.masscenter, -offset)
            self._segment_mass_center.set_vel(self.frame, 0)

    @property
    def segment_mass_center(self) -> Point:
        """Mass centre of the pelvis segment alone, fixed in the pelvis.

        The hip points are located from it, and the sacrum locates the torso
        from it. It is the body's mass centre unless the legs are lumped in.
        """
        return self._segment_mass_center

    @property
    def left_hip_point(self) -> Point:
        """Centre of the left hip joint."""
        return self._left_hip_point

    @property
    def right_hip_point(self) -> Point:
        """Centre of the right hip joint."""
        return self._right_hip_point

    def _plot_items(self) -> list:
        center = self.segment_mass_center
        return [Line([self.left_hip_point, center, self.right_hip_point, self.left_hip_point],
                     color="tab:blue")]

    def segment_parameters(self, bicycle_parameters: Any) -> tuple[float, np.ndarray]:
        """Mass and central inertia (pelvis axes) of the pelvis segment alone, from yeadon."""
        human = human_of(bicycle_parameters, f"Pelvis {self.name!r}")
        return float(human.P.mass), segment_inertia(human.P)

    def lumped_symbols(self) -> list[sm.Symbol]:
        """The symbols a lumped-legs pelvis gets from posing the legs: mass, inertia,
        mass-centre offset (empty without lumped legs)."""
        if not self._lumped_legs:
            return []
        inertia = [v for v in inertia_entries(self.body).values() if isinstance(v, sm.Symbol)]
        return [self.body.mass, *inertia,
                *(self.symbols[f"com_offset_{axis}"] for axis in "xyz")]

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> ParameterValues:
        mass, inertia = self.segment_parameters(bicycle_parameters)
        if not self._lumped_legs:
            return ParameterValues(_body_values(self.body, mass, inertia))
        values = ParameterValues()
        for symbol in self.lumped_symbols():
            if isinstance(symbol, sm.Symbol):
                values.unavailable[symbol] = _LUMPED_REASON.format(name=self.name)
        return values


class PlanarPelvis(PelvisBase):
    """A pelvis whose hip points lie on a line below the mass centre, symmetric in y."""

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("hip_width", "Distance between the left and right hip points.", unit="m")
        if self.lumped_legs:
            self._add_symbol("com_height", "Distance along the z axis between the pelvis "
                             "segment's center of mass and the hip joints.", unit="m")
        else:
            self._add_symbol("com_height", "Distance along the z axis between the center of "
                             "mass and the hip joints.", unit="m")

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        s, center = self.symbols, self.segment_mass_center
        self._left_hip_point.set_pos(center,
                                     -s["hip_width"] / 2 * self.y + s["com_height"] * self.z)
        self._right_hip_point.set_pos(center,
                                      s["hip_width"] / 2 * self.y + s["com_height"] * self.z)

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> ParameterValues:
        values = super().get_param_values(bicycle_parameters, **options)
        human = human_of(bicycle_parameters)
        values[self.symbols["com_height"]] = float(human.P.rel_center_of_mass[2, 0])
        values[self.symbols["hip_width"]] = distance(human.J1.pos, human.K1.pos)
        return values.symbols_only()


# Torso ------------------------------------------------------------------------------
class TorsoBase(NewtonianBodyMixin, ModelBase, abstract=True):
    """Base class of torsos (thorax, chest and head): a body with two shoulder points."""

    def _define_objects(self) -> None:
        super()._define_objects()
        self._left_shoulder_point = Point(f"{self.name}_LSP")
        self._right_shoulder_point = Point(f"{self.name}_RSP")

    @property
    def left_shoulder_point(self) -> Point:
        """Centre of the left shoulder joint."""
        return self._left_shoulder_point

    @property
    def right_shoulder_point(self) -> Point:
        """Centre of the right shoulder joint."""
        return self._right_shoulder_point

    @property
    def left_shoulder_frame(self) -> ReferenceFrame:
        """Frame of the left shoulder joint on the torso."""
        return self.frame

    @property
    def right_shoulder_frame(self) -> ReferenceFrame:
        """Frame of the right shoulder joint on the torso."""
        return self.frame

    def _plot_items(self) -> list:
        com = self.body.masscenter
        return [Line([self.left_shoulder_point, com, self.right_shoulder_point,
                      self.left_shoulder_point], color="tab:blue")]

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> dict:
        human = human_of(bicycle_parameters, f"Torso {self.name!r}")
        mass, _, inertia = combined(human, ("T", "C"), human.T)
        return _body_values(self.body, mass, inertia)


class PlanarTorso(TorsoBase):
    """A torso with the shoulders symmetric in y at one height above the mass centre."""

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("shoulder_width", "Distance between the left and right shoulder "
                         "joints.", unit="m")
        self._add_symbol("shoulder_height", "Distance along the z axis from the center of "
                         "mass to the shoulder joints.", unit="m")

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        s, com = self.symbols, self.body.masscenter
        self._left_shoulder_point.set_pos(
            com, -s["shoulder_width"] / 2 * self.y - s["shoulder_height"] * self.z)
        self._right_shoulder_point.set_pos(
            com, s["shoulder_width"] / 2 * self.y - s["shoulder_height"] * self.z)

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> dict:
        values = super().get_param_values(bicycle_parameters, **options)
        human = human_of(bicycle_parameters)
        _, com, _ = combined(human, ("T", "C"), human.T)
        shoulders = (human.A1.pos + human.B1.pos) / 2
        values[self.symbols["shoulder_height"]] = distance(shoulders, com)
        values[self.symbols["shoulder_width"]] = distance(human.A1.pos, human.B1.pos)
        return {k: v for k, v in values.items() if isinstance(k, sm.Symbol)}


# Arms -------------------------------------------------------------------------------
class ArmBase(ModelBase, abstract=True):
    """Base class of arms: a shoulder end and a hand end, each a body and a point."""

    side = ""

    def _define_objects(self) -> None:
        super()._define_objects()
        self._shoulder_interpoint = Point(f"{self.name}_SP")
        self._hand_interpoint = Point(f"{self.name}_HP")

    @property
    def shoulder_interpoint(self) -> Point:
        """Point of the arm at the shoulder joint."""
        return self._shoulder_interpoint

    @property
    def hand_interpoint(self) -> Point:
        """Point of the arm at the hand (where it holds the grip)."""
        return self._hand_interpoint

    @property
    def shoulder(self) -> RigidBody:
        """Body of the arm at the shoulder."""
        return self._shoulder_body

    @property
    def hand(self) -> RigidBody:
        """Body of the arm at the hand."""
        return self._hand_body

    @property
    def shoulder_interframe(self) -> ReferenceFrame:
        """Frame of the arm at the shoulder joint."""
        return self._shoulder_body.frame

    @property
    def hand_interframe(self) -> ReferenceFrame:
        """Frame of the arm at the hand."""
        return self._hand_body.frame


class LeftArmBase(ArmBase, abstract=True):
    """Base class of left arms."""

    side = "left"


class RightArmBase(ArmBase, abstract=True):
    """Base class of right arms."""

    side = "right"


class _PinElbowStickArm:
    """Upper arm and forearm (with the hand) joined by a pin elbow about the upper arm's y."""

    def _define_objects(self) -> None:
        super()._define_objects()
        self._shoulder_body = self._add_body(RigidBody(f"{self.name}_upper_arm"),
                                             f"upper arm of {self.name}")
        self._hand_body = self._add_body(RigidBody(f"{self.name}_forearm"),
                                         f"forearm and hand of {self.name}")
        self._add_coordinate("q_elbow_flexion", "Flexion angle of the elbow.")
        self._add_speed("u_elbow_flexion", "Flexion angular velocity of the elbow.")
        self._add_symbol("l_upper_arm", "Distance from the shoulder to the elbow.", unit="m")
        self._add_symbol("l_upper_arm_com", "Distance from the shoulder to the upper arm's "
                         "center of mass.", unit="m")
        self._add_symbol("l_forearm", "Distance from the elbow to the hand.", unit="m")
        self._add_symbol("l_forearm_com", "Distance from the elbow to the forearm's center "
                         "of mass.", unit="m")
        self._system = System.from_newtonian(self._shoulder_body)

    def _dependent_preference(self) -> tuple[list, list]:
        return [(4, self.q[0])], [(4, self.u[0])]

    def _upright_guess(self, speed: float, values: dict) -> dict:
        """A bent elbow, as when holding a handlebar (a start for the constraint solver)."""
        return {self.q[0]: 0.7}

    @property
    def upper_arm(self) -> RigidBody:
        """The upper arm."""
        return self._shoulder_body

    @property
    def forearm(self) -> RigidBody:
        """The forearm, with the hand."""
        return self._hand_body

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        s = self.symbols
        upper, fore = self._shoulder_body, self._hand_body
        upper.masscenter.set_pos(self._shoulder_interpoint, s["l_upper_arm_com"] * upper.z)
        elbow = PinJoint(
            f"{self.name}_elbow", upper, fore, self.q[0], self.u[0],
            parent_point=(s["l_upper_arm"] - s["l_upper_arm_com"]) * upper.z,
            child_point=-s["l_forearm_com"] * fore.z, joint_axis=upper.y)
        self._hand_interpoint.set_pos(fore.masscenter,
                                      (s["l_forearm"] - s["l_forearm_com"]) * fore.z)
        self.system.add_joints(elbow)
        self._elbow = elbow

    def _plot_items(self) -> list:
        return [Line([self.shoulder_interpoint, self._elbow.parent_point, self.hand_interpoint],
                     color="tab:blue")]

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> dict:
        human = human_of(bicycle_parameters, f"Arm {self.name!r}")
        upper_letter = "A" if self.side == "left" else "B"
        lower = upper_letter.lower()
        upper, fore = getattr(human, f"{upper_letter}1"), getattr(human, f"{upper_letter}2")
        meas = human.meas
        values = {**_body_values(self._shoulder_body, upper.mass, segment_inertia(upper)),
                  **_body_values(self._hand_body, fore.mass, segment_inertia(fore))}
        s = self.symbols
        values[s["l_upper_arm"]] = float(meas[f"L{lower}2L"])
        values[s["l_forearm"]] = float(meas[f"L{lower}5L"] + meas[f"L{lower}4L"]
                                       - meas[f"L{lower}2L"])
        values[s["l_upper_arm_com"]] = -float(upper.rel_center_of_mass[2, 0])
        values[s["l_forearm_com"]] = -float(fore.rel_center_of_mass[2, 0])
        return {k: v for k, v in values.items() if isinstance(k, sm.Symbol)}


class PinElbowStickLeftArm(_PinElbowStickArm, LeftArmBase):
    """A left arm of two sticks, upper arm and forearm, with a pin elbow."""


class PinElbowStickRightArm(_PinElbowStickArm, RightArmBase):
    """A right arm of two sticks, upper arm and forearm, with a pin elbow."""


# Legs --------------------------------------------------------------------------------
class LegBase(ModelBase, abstract=True):
    """Base class of legs: a hip end and a foot end, each a body and a point."""

    side = ""

    def _define_objects(self) -> None:
        super()._define_objects()
        self._hip_interpoint = Point(f"{self.name}_HP")
        self._foot_interpoint = Point(f"{self.name}_FP")

    @property
    def hip_interpoint(self) -> Point:
        """Point of the leg at the hip joint."""
        return self._hip_interpoint

    @property
    def foot_interpoint(self) -> Point:
        """Point of the foot (where it stands on the pedal)."""
        return self._foot_interpoint

    @property
    def hip(self) -> RigidBody:
        """Body of the leg at the hip."""
        return self._hip_body

    @property
    def foot(self) -> RigidBody:
        """Body of the leg at the foot."""
        return self._foot_body

    @property
    def hip_interframe(self) -> ReferenceFrame:
        """Frame of the leg at the hip joint."""
        return self._hip_body.frame

    @property
    def foot_interframe(self) -> ReferenceFrame:
        """Frame of the leg at the foot."""
        return self._foot_body.frame


class LeftLegBase(LegBase, abstract=True):
    """Base class of left legs."""

    side = "left"


class RightLegBase(LegBase, abstract=True):
    """Base class of right legs."""

    side = "right"


class _TwoPinStickLeg:
    """Thigh, shank and foot joined by pin knee and ankle (about -y of the parent)."""

    def _define_objects(self) -> None:
        super()._define_objects()
        self._hip_body = self._add_body(RigidBody(f"{self.name}_thigh"),
                                        f"thigh of {self.name}")
        self._shank = self._add_body(RigidBody(f"{self.name}_shank"), f"shank of {self.name}")
        self._foot_body = self._add_body(RigidBody(f"{self.name}_foot"),
                                         f"foot of {self.name}")
        self._add_coordinate("q_knee_flexion", "Flexion angle of the knee.")
        self._add_coordinate("q_ankle_flexion", "Flexion angle of the ankle.")
        self._add_speed("u_knee_flexion", "Flexion angular velocity of the knee.")
        self._add_speed("u_ankle_flexion", "Flexion angular velocity of the ankle.")
        for key, text in (("l_thigh", "Distance from the hip to the knee."),
                          ("l_thigh_com", "Distance from the hip to the thigh's center of "
                                          "mass."),
                          ("l_shank", "Distance from the knee to the ankle."),
                          ("l_shank_com", "Distance from the knee to the shank's center of "
                                          "mass."),
                          ("l_foot", "Distance from the ankle to the foot point (ball of "
                                     "the foot)."),
                          ("l_foot_com", "Distance from the ankle to the foot's center of "
                                         "mass.")):
            self._add_symbol(key, text, unit="m")
        self._system = System.from_newtonian(self._hip_body)

    def _dependent_preference(self) -> tuple[list, list]:
        return ([(5, self.q[0]), (3, self.q[1])], [(5, self.u[0]), (3, self.u[1])])

    def _upright_guess(self, speed: float, values: dict) -> dict:
        """A bent knee, as when pedalling (a start for the constraint solver)."""
        return {self.q[0]: 1.5}

    @property
    def thigh(self) -> RigidBody:
        """The thigh."""
        return self._hip_body

    @property
    def shank(self) -> RigidBody:
        """The shank (lower leg)."""
        return self._shank

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        s = self.symbols
        thigh, shank, foot = self._hip_body, self._shank, self._foot_body
        thigh.masscenter.set_pos(self._hip_interpoint, s["l_thigh_com"] * thigh.z)
        knee = PinJoint(
            f"{self.name}_knee", thigh, shank, self.q[0], self.u[0],
            parent_point=(s["l_thigh"] - s["l_thigh_com"]) * thigh.z,
            child_point=-s["l_shank_com"] * shank.z, joint_axis=-thigh.y)
        ankle = PinJoint(
            f"{self.name}_ankle", shank, foot, self.q[1], self.u[1],
            parent_point=(s["l_shank"] - s["l_shank_com"]) * shank.z,
            child_point=-s["l_foot_com"] * foot.x, joint_axis=-shank.y)
        self._foot_interpoint.set_pos(foot.masscenter,
                                      (s["l_foot"] - s["l_foot_com"]) * foot.x)
        self.system.add_joints(knee, ankle)
        self._joints_for_plot = (knee, ankle)

    def _plot_items(self) -> list:
        knee, ankle = self._joints_for_plot
        return [Line([self.hip_interpoint, knee.parent_point, ankle.parent_point,
                      self.foot_interpoint], color="tab:blue")]

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> dict:
        human = human_of(bicycle_parameters, f"Leg {self.name!r}")
        upper = "J" if self.side == "left" else "K"
        lower = upper.lower()
        thigh, shank_foot = getattr(human, f"{upper}1"), getattr(human, f"{upper}2")
        meas = human.meas
        shank_mass, shank_com, shank_inertia = combined(
            human, tuple(f"{lower}{i}" for i in (3, 4, 5)), shank_foot)
        foot_mass, foot_com, foot_inertia = combined(
            human, tuple(f"{lower}{i}" for i in (6, 7, 8)), shank_foot)
        values = {**_body_values(self._hip_body, thigh.mass, segment_inertia(thigh)),
                  **_body_values(self._shank, shank_mass, shank_inertia),
                  **_body_values(self._foot_body, foot_mass, foot_inertia)}
        s = self.symbols
        values[s["l_thigh"]] = float(meas[f"L{lower}3L"])
        values[s["l_shank"]] = float(meas[f"L{lower}5L"] - meas[f"L{lower}3L"]
                                     + meas[f"L{lower}6L"])
        values[s["l_foot"]] = float(meas[f"L{lower}9L"] - meas[f"L{lower}6L"])
        values[s["l_thigh_com"]] = -float(thigh.rel_center_of_mass[2, 0])
        values[s["l_shank_com"]] = distance(shank_com, shank_foot.pos)
        values[s["l_foot_com"]] = distance(foot_com, shank_foot.solids[2].pos)
        return {k: v for k, v in values.items() if isinstance(k, sm.Symbol)}


class TwoPinStickLeftLeg(_TwoPinStickLeg, LeftLegBase):
    """A left leg of three sticks (thigh, shank, foot) with pin knee and ankle."""


class TwoPinStickRightLeg(_TwoPinStickLeg, RightLegBase):
    """A right leg of three sticks (thigh, shank, foot) with pin knee and ankle."""

