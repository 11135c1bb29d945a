"""Rider joints (connections): sacrum, shoulders and hips."""

from __future__ import annotations

from typing import Any


from sympy.physics.mechanics import PinJoint, SphericalJoint, System, Vector, WeldJoint

from brim_cli.core import Attachment, ConnectionBase, ModelSlot
from brim_cli.core.checks import require_expressible
from brim_cli.core.drawing import Line
from brim_cli.parameters.rider_values import combined, distance, human_of
from brim_cli.rider.segments import (
    LeftArmBase, LeftLegBase, PelvisBase, RightArmBase, RightLegBase, TorsoBase)

__all__ = [
    "FixedSacrum", "FlexAddLeftShoulder", "FlexAddRightShoulder", "FlexRotLeftShoulder",
    "FlexRotRightShoulder", "HipBase", "LeftHipBase", "LeftShoulderBase", "PinLeftHip",
    "PinRightHip", "RightHipBase", "RightShoulderBase", "SacrumBase", "ShoulderBase",
    "SphericalLeftHip", "SphericalLeftShoulder", "SphericalRightHip",
    "SphericalRightShoulder",
]


# Sacrum -----------------------------------------------------------------------------
class SacrumBase(ConnectionBase, abstract=True):
    """Base class of the joint between pelvis and torso."""

    pelvis = ModelSlot(PelvisBase, "Pelvis of the rider.")
    torso = ModelSlot(TorsoBase, "Torso of the rider.")


class FixedSacrum(SacrumBase):
    """The torso welded to the pelvis, its mass centre ``d_p_t`` above the pelvis's."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._torso_wrt_pelvis: Vector | None = None

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("d_p_t", "Distance from the torso center of mass to the pelvis.",
                         unit="m")
        self._system = System.from_newtonian(self.pelvis.body)

    @property
    def torso_wrt_pelvis(self) -> Vector:
        """Torso mass centre from the pelvis segment's mass centre (default
        ``-d_p_t * pelvis.z``; the segment's is the pelvis's mass centre unless the
        legs are lumped into the pelvis)."""
        if self._torso_wrt_pelvis is None:
            return -self.symbols["d_p_t"] * self.pelvis.z
        return self._torso_wrt_pelvis

    @torso_wrt_pelvis.setter
    def torso_wrt_pelvis(self, vector: Vector) -> None:
        if not isinstance(vector, Vector):
            raise TypeError(f"torso_wrt_pelvis must be a Vector, not {vector!r}.")
        if "define_objects" in self._phases_done:
            require_expressible(vector, self.pelvis.frame, "torso_wrt_pelvis")
        self._torso_wrt_pelvis = vector

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        pelvis = self.pelvis
        parent_point = self.torso_wrt_pelvis
        if pelvis.segment_mass_center is not pelvis.body.masscenter:  # lumped legs
            parent_point = pelvis.segment_mass_center.pos_from(pelvis.body.masscenter) \
                + parent_point
        joint = WeldJoint(f"{self.name}_joint", pelvis.body, self.torso.body,
                          parent_point=parent_point, child_point=self.torso.body.masscenter)
        self.system.add_joints(joint)

    def _plot_items(self) -> list:
        return [Line([self.pelvis.segment_mass_center, self.torso.body.masscenter],
                     color="tab:blue")]

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> dict:
        human = human_of(bicycle_parameters, f"Sacrum {self.name!r}")
        _, torso_com, _ = combined(human, ("T", "C"), human.T)
        return {self.symbols["d_p_t"]: distance(torso_com, human.P.center_of_mass)}


# Shoulders and hips share the joint constructions ------------------------------------
def _spherical(connection: ConnectionBase, parent: Any, child: Any, parent_point: Any,
               child_point: Any, parent_frame: Any, child_frame: Any, signs: tuple[int, ...]
               ) -> SphericalJoint:
    """Flexion about y, adduction about x, rotation about z (body-fixed YXZ).

    ``signs`` multiply the angles: the left side adducts about -x and the right
    side rotates about -z, so that positive angles mean the same on both sides.
    """
    q, u = connection.q, connection.u
    amounts = [sign * qi for sign, qi in zip(signs, q)]
    joint = SphericalJoint(f"{connection.name}_joint", parent, child, list(q), list(u),
                           parent_point=parent_point, child_point=child_point,
                           parent_interframe=parent_frame, child_interframe=child_frame,
                           rot_type="BODY", amounts=amounts, rot_order="YXZ")
    joint.side_signs = signs[1:]  # used by the load groups' generalized torques
    connection._joint = joint
    return joint


class _JointAccess:
    @property
    def joint(self) -> Any:
        """The sympy joint (available after define_kinematics)."""
        return self._joint


def _two_pins(connection: ConnectionBase, parent: Any, child: Any, parent_point: Any,
              child_point: Any, parent_frame: Any, child_frame: Any, second: str,
              sign: int) -> list[PinJoint]:
    """Flexion about the parent's y, then a pin about the intermediate x or z."""
    name = connection.name
    intermediate = Attachment.from_name(f"{name}_int")
    int_body = intermediate.to_valid_joint_arg(f"{name}_int")
    q, u = connection.q, connection.u
    flexion = PinJoint(f"{name}_flexion_joint", parent, int_body, q[0], u[0],
                       parent_point=parent_point, child_point=intermediate.point,
                       parent_interframe=parent_frame, child_interframe=intermediate.frame,
                       joint_axis=parent_frame.y)
    axis = sign * (intermediate.frame.x if second == "adduction" else intermediate.frame.z)
    other = PinJoint(f"{name}_{second}_joint", int_body, child, q[1], u[1],
                     parent_point=intermediate.point, child_point=child_point,
                     parent_interframe=intermediate.frame, child_interframe=child_frame,
                     joint_axis=axis)
    return [flexion, other]


_DOF_TEXT = {"flexion": "Flexion", "adduction": "Adduction", "rotation": "Endorotation"}


class _Dofs:
    """Coordinates and speeds named ``q_<dof>``/``u_<dof>`` with descriptions."""

    dofs: tuple[str, ...] = ()
    joint_name = ""
    dependent_ranks: dict[str, int] = {}

    def _dependent_preference(self) -> tuple[list, list]:
        ranks = [self.dependent_ranks.get(dof, 8) for dof in self.dofs]
        return list(zip(ranks, self.q)), list(zip(ranks, self.u))

    def _define_objects(self) -> None:
        super()._define_objects()
        for dof in self.dofs:
            self._add_coordinate(f"q_{dof}", f"{_DOF_TEXT[dof]} angle of the {self.joint_name}.")
        for dof in self.dofs:
            self._add_speed(f"u_{dof}", f"{_DOF_TEXT[dof]} angular velocity of the "
                            f"{self.joint_name}.")


# Shoulders ---------------------------------------------------------------------------
class ShoulderBase(_Dofs, ConnectionBase, abstract=True):
    """Base class of shoulders: the joint between the torso and an arm."""

    dependent_ranks = {"flexion": 1, "adduction": 1, "rotation": 1}

    def _upright_guess(self, speed: float, values: dict) -> dict:
        """The arm raised forward towards the handlebar (a start for the solver)."""
        return {self.q[0]: 0.5}

    torso = ModelSlot(TorsoBase, "Torso of the rider.")
    side = ""

    @property
    def joint_name(self) -> str:
        return f"{self.side} shoulder"

    def _define_objects(self) -> None:
        super()._define_objects()
        self._system = System.from_newtonian(self.torso.body)

    def _attachment(self) -> tuple[Any, Any]:
        torso = self.torso
        if self.side == "left":
            return torso.left_shoulder_point, torso.left_shoulder_frame
        return torso.right_shoulder_point, torso.right_shoulder_frame


class LeftShoulderBase(ShoulderBase, abstract=True):
    """Base class of left shoulders."""

    arm = ModelSlot(LeftArmBase, "Left arm of the rider.")
    side = "left"


class RightShoulderBase(ShoulderBase, abstract=True):
    """Base class of right shoulders."""

    arm = ModelSlot(RightArmBase, "Right arm of the rider.")
    side = "right"


class _SphericalShoulder(_JointAccess):
    dofs = ("flexion", "adduction", "rotation")

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        point, frame = self._attachment()
        signs = (1, -1, 1) if self.side == "left" else (1, 1, -1)
        self.system.add_joints(_spherical(
            self, self.torso.body, self.arm.shoulder, point, self.arm.shoulder_interpoint,
            frame, self.arm.shoulder_interframe, signs))


class SphericalLeftShoulder(_SphericalShoulder, LeftShoulderBase):
    """A ball-and-socket left shoulder: flexion, adduction and endorotation."""


class SphericalRightShoulder(_SphericalShoulder, RightShoulderBase):
    """A ball-and-socket right shoulder: flexion, adduction and endorotation."""


class _FlexAddShoulder:
    dofs = ("flexion", "adduction")

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        point, frame = self._attachment()
        sign = -1 if self.side == "left" else 1
        self.system.add_joints(*_two_pins(
            self, self.torso.body, self.arm.shoulder, point, self.arm.shoulder_interpoint,
            frame, self.arm.shoulder_interframe, "adduction", sign))


class FlexAddLeftShoulder(_FlexAddShoulder, LeftShoulderBase):
    """A left shoulder with flexion and adduction (two pins)."""


class FlexAddRightShoulder(_FlexAddShoulder, RightShoulderBase):
    """A right shoulder with flexion and adduction (two pins)."""


class _FlexRotShoulder:
    dofs = ("flexion", "rotation")

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        point, frame = self._attachment()
        sign = 1 if self.side == "left" else -1
        self.system.add_joints(*_two_pins(
            self, self.torso.body, self.arm.shoulder, point, self.arm.shoulder_interpoint,
            frame, self.arm.shoulder_interframe, "rotation", sign))


class FlexRotLeftShoulder(_FlexRotShoulder, LeftShoulderBase):
    """A left shoulder with flexion and endorotation (two pins)."""


class FlexRotRightShoulder(_FlexRotShoulder, RightShoulderBase):
    """A right shoulder with flexion and endorotation (two pins)."""


# Hips ------------------------------------------------------------------------------------
class HipBase(_Dofs, ConnectionBase, abstract=True):
    """Base class of hips: the joint between the pelvis and a leg."""

    dependent_ranks = {"flexion": 6, "adduction": 2, "rotation": 2}

    def _upright_guess(self, speed: float, values: dict) -> dict:
        """The thigh forward, as when seated on a bicycle (a start for the solver)."""
        return {self.q[0]: 0.9}

    pelvis = ModelSlot(PelvisBase, "Pelvis of the rider.")
    side = ""

    @property
    def joint_name(self) -> str:
        return f"{self.side} hip"

    def _define_objects(self) -> None:
        super()._define_objects()
        self._system = System.from_newtonian(self.pelvis.body)

    def _hip_point(self) -> Any:
        pelvis = self.pelvis
        return pelvis.left_hip_point if self.side == "left" else pelvis.right_hip_point


class LeftHipBase(HipBase, abstract=True):
    """Base class of left hips."""

    leg = ModelSlot(LeftLegBase, "Left leg of the rider.")
    side = "left"


class RightHipBase(HipBase, abstract=True):
    """Base class of right hips."""

    leg = ModelSlot(RightLegBase, "Right leg of the rider.")
    side = "right"


class _SphericalHip(_JointAccess):
    dofs = ("flexion", "adduction", "rotation")

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        signs = (1, -1, 1) if self.side == "left" else (1, 1, -1)
        self.system.add_joints(_spherical(
            self, self.pelvis.body, self.leg.hip, self._hip_point(), self.leg.hip_interpoint,
            self.pelvis.frame, self.leg.hip_interframe, signs))


class SphericalLeftHip(_SphericalHip, LeftHipBase):
    """A ball-and-socket left hip: flexion, adduction and endorotation."""


class SphericalRightHip(_SphericalHip, RightHipBase):
    """A ball-and-socket right hip: flexion, adduction and endorotation."""


class _PinHip:
    dofs = ("flexion",)

    def _define_kinematics(self) -> None:
        super()._define_kinematics()
        joint = PinJoint(f"{self.name}_joint", self.pelvis.body, self.leg.hip, self.q[0],
                         self.u[0], parent_point=self._hip_point(),
                         child_point=self.leg.hip_interpoint, parent_interframe=self.pelvis.frame,
                         child_interframe=self.leg.hip_interframe,
                         joint_axis=self.pelvis.frame.y)
        self.system.add_joints(joint)


class PinLeftHip(_PinHip, LeftHipBase):
    """A left hip with flexion only, at the left hip point."""


class PinRightHip(_PinHip, RightHipBase):
    """A right hip with flexion only, at the right hip point."""



