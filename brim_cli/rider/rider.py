"""The rider: pelvis, torso, arms and legs joined by sacrum, shoulders and hips."""

from __future__ import annotations

from sympy.physics.mechanics import System

from brim_cli.core import ConnectionSlot, DefinitionError, ModelBase, ModelSlot
from brim_cli.rider.joints import LeftHipBase, LeftShoulderBase, RightHipBase, \
    RightShoulderBase, SacrumBase
from brim_cli.rider.segments import (
    LeftArmBase, LeftLegBase, PelvisBase, RightArmBase, RightLegBase, TorsoBase)

__all__ = ["Rider"]


class Rider(ModelBase):
    """A rider: a pelvis and optionally torso, arms and legs with their joints.

    As a root model the pelvis is fixed in space; in a `BicycleRider` the seat
    joins the pelvis to the rear frame.
    """

    pelvis = ModelSlot(PelvisBase, "Pelvis of the rider.")
    torso = ModelSlot(TorsoBase, "Torso of the rider.", required=False)
    left_arm = ModelSlot(LeftArmBase, "Left arm of the rider.", required=False)
    right_arm = ModelSlot(RightArmBase, "Right arm of the rider.", required=False)
    left_leg = ModelSlot(LeftLegBase, "Left leg of the rider.", required=False)
    right_leg = ModelSlot(RightLegBase, "Right leg of the rider.", required=False)
    sacrum = ConnectionSlot(SacrumBase, "Joint between pelvis and torso.", required=False)
    left_shoulder = ConnectionSlot(LeftShoulderBase, "Joint between torso and left arm.",
                                   required=False)
    right_shoulder = ConnectionSlot(RightShoulderBase, "Joint between torso and right arm.",
                                    required=False)
    left_hip = ConnectionSlot(LeftHipBase, "Joint between pelvis and left leg.",
                              required=False)
    right_hip = ConnectionSlot(RightHipBase, "Joint between pelvis and right leg.",
                               required=False)

    def _define_connections(self) -> None:
        super()._define_connections()
        if self.pelvis is not None and self.pelvis.lumped_legs:
            modelled = [key for key in ("left_leg", "right_leg", "left_hip", "right_hip")
                        if getattr(self, key) is not None]
            if modelled:
                raise DefinitionError(
                    f"{type(self.pelvis).__name__} {self.pelvis.name!r} has the legs lumped "
                    f"in (lumped_legs), so rider {self.name!r} cannot also model them: remove "
                    f"{', '.join(modelled)}, or give the pelvis lumped_legs: false",
                    component=self.pelvis, option="lumped_legs")
        if self.sacrum is not None:
            self.sacrum.pelvis = self.pelvis
            self.sacrum.torso = self.torso
        for side in ("left", "right"):
            shoulder = getattr(self, f"{side}_shoulder")
            if shoulder is not None:
                shoulder.torso = self.torso
                shoulder.arm = getattr(self, f"{side}_arm")
            hip = getattr(self, f"{side}_hip")
            if hip is not None:
                hip.pelvis = self.pelvis
                hip.leg = getattr(self, f"{side}_leg")

    def _define_objects(self) -> None:
        super()._define_objects()
        self._system = System.from_newtonian(self.pelvis.body)
