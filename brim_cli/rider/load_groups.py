"""Load groups of the rider's joints: torques and spring-dampers.

All magnitudes are inputs (functions of time), stiffnesses and dampings
included, so that a controller or an experiment can drive them. A
spring-damper ``T = -k (q - q_ref) - c u`` always acts against the motion of
its coordinate: its power ``T u`` is negative for any damping ``c > 0``.
"""

from __future__ import annotations

from sympy.physics.mechanics import TorqueActuator

from brim_cli.core import LoadGroupBase
from brim_cli.rider.joints import (
    SphericalLeftHip, SphericalLeftShoulder, SphericalRightHip, SphericalRightShoulder)
from brim_cli.rider.segments import (
    PinElbowStickLeftArm, PinElbowStickRightArm, TwoPinStickLeftLeg, TwoPinStickRightLeg)

__all__ = [
    "PinElbowSpringDamper", "PinElbowTorque", "SphericalHipSpringDamper", "SphericalHipTorque",
    "SphericalShoulderSpringDamper", "SphericalShoulderTorque", "TwoPinLegSpringDamper",
    "TwoPinLegTorque",
]


def _spring_damper(group: LoadGroupBase, suffix: str, what: str) -> None:
    group._add_symbol(f"k{suffix}", f"Stiffness of the {what} of {group.parent_name}.",
                      kind="input", unit="N m/rad")
    group._add_symbol(f"c{suffix}", f"Damping coefficient of the {what} of "
                      f"{group.parent_name}.", kind="input", unit="N m s/rad")
    group._add_symbol(f"q_ref{suffix}", f"Reference angle of the {what} of "
                      f"{group.parent_name}.", kind="input", unit="rad")


def _spring_damper_torque(group: LoadGroupBase, suffix: str, q, u):
    """``-k (q - q_ref) - c u`` on the angle ``q``; declares the spring's energy too."""
    s = group.symbols
    group._add_spring_energy(s[f"k{suffix}"] * (q - s[f"q_ref{suffix}"]) ** 2 / 2)
    return -s[f"k{suffix}"] * (q - s[f"q_ref{suffix}"]) - s[f"c{suffix}"] * u


class PinElbowTorque(LoadGroupBase):
    """A torque at each elbow, flexing positive, between upper arm and forearm."""

    required_parent_type = (PinElbowStickLeftArm, PinElbowStickRightArm)

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("T", f"Elbow torque of {self.parent_name}", kind="input", unit="N m")

    def _define_loads(self) -> None:
        super()._define_loads()
        arm = self.parent
        self.system.add_actuators(TorqueActuator(
            self.symbols["T"], arm.upper_arm.y, arm.forearm.frame, arm.upper_arm.frame))


class PinElbowSpringDamper(LoadGroupBase):
    """A torsional spring-damper at the elbow."""

    required_parent_type = (PinElbowStickLeftArm, PinElbowStickRightArm)

    def _define_objects(self) -> None:
        super()._define_objects()
        _spring_damper(self, "", "elbow")

    def _define_loads(self) -> None:
        super()._define_loads()
        arm = self.parent
        torque = _spring_damper_torque(self, "", arm.q[0], arm.u[0])
        self.system.add_actuators(TorqueActuator(
            torque, arm.upper_arm.y, arm.forearm.frame, arm.upper_arm.frame))


class TwoPinLegTorque(LoadGroupBase):
    """Torques at the knee and the ankle, flexing positive."""

    required_parent_type = (TwoPinStickLeftLeg, TwoPinStickRightLeg)

    def _define_objects(self) -> None:
        super()._define_objects()
        self._add_symbol("T_knee", f"Knee torque of {self.parent_name}", kind="input", unit="N m")
        self._add_symbol("T_ankle", f"Ankle torque of {self.parent_name}", kind="input",
                         unit="N m")

    def _define_loads(self) -> None:
        super()._define_loads()
        leg = self.parent
        # The knee and ankle pins turn about -y of thigh and shank: a positive torque
        # about -y flexes (SymBRiM's acts about +y, against the flexion coordinate).
        self.system.add_actuators(
            TorqueActuator(self.symbols["T_knee"], -leg.thigh.y, leg.shank.frame,
                           leg.thigh.frame),
            TorqueActuator(self.symbols["T_ankle"], -leg.shank.y, leg.foot.frame,
                           leg.shank.frame))


class TwoPinLegSpringDamper(LoadGroupBase):
    """Torsional spring-dampers at the knee and the ankle."""

    required_parent_type = (TwoPinStickLeftLeg, TwoPinStickRightLeg)

    def _define_objects(self) -> None:
        super()._define_objects()
        _spring_damper(self, "_knee", "knee")
        _spring_damper(self, "_ankle", "ankle")

    def _define_loads(self) -> None:
        super()._define_loads()
        leg = self.parent
        knee = _spring_damper_torque(self, "_knee", leg.q[0], leg.u[0])
        ankle = _spring_damper_torque(self, "_ankle", leg.q[1], leg.u[1])
        self.system.add_actuators(
            TorqueActuator(knee, -leg.thigh.y, leg.shank.frame, leg.thigh.frame),
            TorqueActuator(ankle, -leg.shank.y, leg.foot.frame, leg.shank.frame))


def _generalized_torque(joint, torques):
    """The torque whose power is ``sum(T_i u_i)`` on a spherical joint's angles.

    The joint turns body-fixed Y-X-Z by ``(q_flex, a q_add, s q_rot)`` (``a``, ``s``
    are the side's signs), so its angular velocity is
    ``u_flex y' + a u_add x' + s u_rot z''`` with ``x', y', z'`` the axes after
    flexion and ``z''`` the child's z. The torque along the dual basis of those
    axes, ``T_flex (y' + tan(a q_add) z') + a T_add x' + s T_rot z' / cos(a q_add)``,
    does work on each angle only: a spring-damper on an angle always
    dissipates (SymBRiM applies the torques along the axes themselves, which
    couples flexion and rotation once the joint is adducted).
    """
    import sympy as sm

    parent = joint.parent_interframe
    q_flex, q_add, _ = joint.coordinates
    a, s = joint.side_signs
    x1 = sm.cos(q_flex) * parent.x - sm.sin(q_flex) * parent.z
    z1 = sm.sin(q_flex) * parent.x + sm.cos(q_flex) * parent.z
    t_flex, t_add, t_rot = torques
    return (t_flex * (parent.y + sm.tan(a * q_add) * z1) + a * t_add * x1
            + s * t_rot / sm.cos(a * q_add) * z1)


class _SphericalLoads(LoadGroupBase, abstract=True):
    def _torques(self):
        raise NotImplementedError

    def _define_loads(self) -> None:
        super()._define_loads()
        from sympy.physics.mechanics import Torque

        joint = self.parent.joint
        torque = _generalized_torque(joint, self._torques())
        self.system.add_loads(Torque(joint.child_interframe, torque),
                              Torque(joint.parent_interframe, -torque))


class _SphericalTorque(_SphericalLoads, abstract=True):
    def _define_objects(self) -> None:
        super()._define_objects()
        for dof in ("flexion", "adduction", "rotation"):
            self._add_symbol(f"T_{dof}", f"{dof.capitalize()} torque of {self.parent_name}",
                             kind="input", unit="N m")

    def _torques(self):
        return [self.symbols[f"T_{dof}"] for dof in ("flexion", "adduction", "rotation")]


class _SphericalSpringDamper(_SphericalLoads, abstract=True):
    def _define_objects(self) -> None:
        super()._define_objects()
        for dof in ("flexion", "adduction", "rotation"):
            _spring_damper(self, f"_{dof}", f"{dof} of the joint")

    def _torques(self):
        joint = self.parent
        return [_spring_damper_torque(self, f"_{dof}", joint.q[i], joint.u[i])
                for i, dof in enumerate(("flexion", "adduction", "rotation"))]


class SphericalShoulderTorque(_SphericalTorque):
    """Flexion, adduction and rotation torques at a spherical shoulder."""

    required_parent_type = (SphericalLeftShoulder, SphericalRightShoulder)


class SphericalShoulderSpringDamper(_SphericalSpringDamper):
    """Spring-dampers on the three angles of a spherical shoulder."""

    required_parent_type = (SphericalLeftShoulder, SphericalRightShoulder)


class SphericalHipTorque(_SphericalTorque):
    """Flexion, adduction and rotation torques at a spherical hip."""

    required_parent_type = (SphericalLeftHip, SphericalRightHip)


class SphericalHipSpringDamper(_SphericalSpringDamper):
    """Spring-dampers on the three angles of a spherical hip."""

    required_parent_type = (SphericalLeftHip, SphericalRightHip)
