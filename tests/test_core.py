"""The component framework: slots, registry, conventions, phases, export, errors."""

from __future__ import annotations

import pytest
import sympy as sm
from sympy.physics.mechanics import System

import brim_cli as bc
from brim_cli.core import (
    REGISTRY, ConnectionSlot, DefinitionError, LoadGroupBase, ModelBase, ModelSlot,
    UnknownComponentError)

from conftest import whipple


def test_wrong_slot_type_names_slot_and_allowed_types():
    bike = bc.WhippleBicycle("bike")
    with pytest.raises(TypeError, match=r"Slot 'rear_wheel' of WhippleBicycleMoore 'bike' "
                                        r"accepts an instance of WheelBase, but got "
                                        r"FlatGround\('ground'\)"):
        bike.rear_wheel = bc.FlatGround("ground")


def test_narrowed_slot_rejects_the_wider_type():
    tire = bc.InContactTire("tire")

    class Wheel(bc.WheelBase, register=False):
        center = rotation_axis = None

    with pytest.raises(TypeError, match="KnifeEdgeWheel or ToroidalWheel"):
        tire.wheel = Wheel("odd_wheel")


def test_slots_declare_order_requiredness_and_descriptions():
    slots = bc.WhippleBicycle.slots()
    assert list(slots)[:6] == ["rear_frame", "front_frame", "rear_wheel", "front_wheel",
                               "cranks", "ground"]
    assert list(bc.WhippleBicycle.connection_slots) == ["rear_tire", "front_tire"]
    assert slots["front_frame"].required and not slots["cranks"].required
    assert not bc.BicycleBase.front_frame.required  # narrowed to hard only in the subclass
    assert slots["ground"].description == "Ground the bicycle rolls on."


def test_registry_lists_candidates_and_suggests_names():
    names = {c.__name__ for c in REGISTRY.candidates(bc.WhippleBicycle.rear_tire)}
    assert names == {"InContactTire", "NonHolonomicTire"}
    assert REGISTRY.get("KnifeEdgeWheel") is bc.KnifeEdgeWheel
    with pytest.raises(UnknownComponentError, match="did you mean 'NonHolonomicTire'"):
        REGISTRY.get("NonHolonomicTyre")
    assert "WheelBase" not in REGISTRY  # abstract classes are not registered


def test_two_classes_with_one_name_are_refused():
    with REGISTRY.isolated():
        with pytest.raises(ValueError, match="Two component classes are named 'FlatGround'"):
            class FlatGround(bc.GroundBase):  # noqa: F811
                pass


def test_default_convention_and_from_convention():
    assert type(bc.WhippleBicycle("b")) is bc.WhippleBicycleMoore
    assert type(bc.RigidRearFrame("r")) is bc.RigidRearFrameMoore
    assert type(bc.SuspensionRigidFrontFrame("f")) is bc.SuspensionRigidFrontFrameMoore
    frame = bc.RigidFrontFrame.from_convention("moore", "front_frame")
    assert type(frame) is bc.RigidFrontFrameMoore and frame.name == "front_frame"
    with pytest.raises(ValueError, match="No RigidRearFrame implements the convention "
                                         "'meijaard'; known conventions: 'moore'"):
        bc.RigidRearFrame.from_convention("meijaard", "rear_frame")


def test_invalid_name():
    with pytest.raises(ValueError, match="valid Python identifier"):
        bc.KnifeEdgeWheel("rear wheel")


def test_duplicate_names_are_an_error_that_names_both_places():
    bike = whipple()
    bike.front_wheel = bc.KnifeEdgeWheel("rear_wheel")
    with pytest.raises(DefinitionError) as info:
        bike.define_connections()
    message = str(info.value)
    assert "two components are named 'rear_wheel'" in message
    assert "bike.rear_wheel" in message and "bike.front_wheel" in message


def test_a_shared_name_is_an_error_only_where_the_symbols_clash():
    # Different classes may share a name (SymBRiM's cranks and pedals connection are
    # both "pedals"); a symbol both would create is reported after define_objects.
    bike = whipple()
    bike.front_wheel = bc.ToroidalWheel("rear_wheel")
    bike.define_connections()
    with pytest.raises(DefinitionError) as info:
        bike.define_objects()
    message = str(info.value)
    assert ("KnifeEdgeWheel('rear_wheel') and ToroidalWheel('rear_wheel') both create "
            "the symbol rear_wheel_r") in message


def test_missing_required_slots_are_all_reported():
    bike = bc.WhippleBicycle("bike")
    bike.ground = bc.FlatGround("ground")
    with pytest.raises(DefinitionError) as info:
        bike.define_all()
    message = str(info.value)
    for slot in ("rear_frame", "front_frame", "rear_wheel", "front_wheel", "rear_tire",
                 "front_tire"):
        assert f"required slot '{slot}'" in message
    assert "cranks" not in message


def test_phases_run_in_order_once():
    bike = whipple()
    with pytest.raises(RuntimeError, match=r"Call define_objects\(\) .* before "
                                           r"define_kinematics\(\)"):
        bike.define_kinematics()
    bike.define_connections()
    bike.define_connections()  # handing out the submodels again changes nothing (SymBRiM)
    with pytest.raises(RuntimeError, match=r"to_system\(\) needs a defined model; "
                                           r"define_objects\(\) has not run"):
        bike.to_system()
    bike.define_objects()
    with pytest.raises(RuntimeError, match="already run"):
        bike.define_objects()
    bike.define_all()
    assert isinstance(bike.to_system(), System)
    assert bike.is_root and bike.rear_wheel.is_root is False
    with pytest.raises(RuntimeError, match="submodel"):
        bike.rear_wheel.to_system()


def test_define_connections_is_implied_as_in_symbrim():
    bike = whipple()
    bike.define_objects()  # runs define_connections first
    assert bike.rear_tire.wheel is bike.rear_wheel


def test_slots_cannot_change_after_definition_started():
    bike = whipple()
    bike.define_all()
    with pytest.raises(RuntimeError, match="cannot change after"):
        bike.rear_wheel = bc.KnifeEdgeWheel("other_wheel")


def test_symbols_can_be_replaced_between_objects_and_kinematics():
    bike = whipple()
    bike.define_connections()
    bike.define_objects()
    assert bike.rear_wheel.radius == sm.Symbol("rear_wheel_r")
    bike.rear_wheel.symbols["r"] = sm.Symbol("Rr")
    bike.rear_frame.symbols["d4"] = 0
    bike.define_kinematics()
    bike.define_loads()
    bike.define_constraints()
    names = {str(s) for s in bike.get_all_symbols()}
    assert "Rr" in names and "rear_wheel_r" not in names and "rear_frame_d4" not in names
    assert bike.get_description(sm.Symbol("Rr")) == "Radius of the wheel."
    system = bike.to_system()
    assert system.holonomic_constraints[0].has(sm.Symbol("Rr"))


def test_to_system_collects_everything_with_the_usual_split():
    bike = whipple()
    bike.define_all()
    system = bike.to_system()
    q, u = bike.q, bike.u
    assert list(system.q_ind) == [q[0], q[1], q[2], q[3], q[5], q[6], q[7]]
    assert list(system.q_dep) == [q[4]]
    assert list(system.u_ind) == [u[3], u[5], u[6]]
    assert list(system.u_dep) == [u[0], u[1], u[2], u[4], u[7]]
    assert (len(system.holonomic_constraints), len(system.nonholonomic_constraints),
            len(system.velocity_constraints)) == (1, 4, 5)
    assert len(system.kdes) == 8 and len(system.joints) == 3
    massive = [b for b in system.bodies if b.mass != 0]
    assert {b.name for b in massive} == {"rear_frame_body", "front_frame_body", "rear_wheel",
                                         "front_wheel"}
    system.validate_system()
    # The split can still be set by hand (tutorial cell 6).
    system.q_ind = [*q[:4], *q[5:]]
    system.q_dep = [q[4]]
    system.u_ind = [u[3], *u[5:7]]
    system.u_dep = [*u[:3], u[4], u[7]]
    system.validate_system()


def test_load_groups_check_their_parent():
    class WheelTorque(LoadGroupBase, register=False):
        required_parent_type = bc.WheelBase

        def _define_objects(self):
            self._add_symbol("T", "Torque about the wheel axis.", kind="input")

        def _define_loads(self):
            from sympy.physics.mechanics import Torque

            wheel = self.parent
            self.system.add_loads(Torque(wheel.frame, self.symbols["T"] * wheel.rotation_axis))

    with pytest.raises(TypeError, match="can only be attached to WheelBase"):
        bc.FlatGround("ground").add_load_groups(WheelTorque("torque"))
    bike = whipple()
    torque = WheelTorque("drive")
    bike.rear_wheel.add_load_groups(torque)
    with pytest.raises(ValueError, match="already attached"):
        bike.front_wheel.add_load_groups(torque)
    bike.define_all()
    assert torque.symbols["T"] in bike.get_all_symbols()
    assert bike.get_description(torque.symbols["T"]) == "Torque about the wheel axis."
    assert any(load.frame == bike.rear_wheel.frame for load in bike.to_system().loads
               if hasattr(load, "frame"))


def test_get_unspecified_components():
    bike = bc.WhippleBicycle("bike")
    bike.ground = bc.FlatGround("ground")
    assert bike.get_unspecified_components() == [
        "rear_frame", "front_frame", "rear_wheel", "front_wheel", "rear_tire", "front_tire"]
    assert "cranks" in bike.get_unspecified_components(optional=True)
    assert all(isinstance(s, (ModelSlot, ConnectionSlot))
               for s in bike.get_unspecified_components(detailed=True))


def test_user_defined_model_works_with_the_framework():
    """A new component is one class with hooks (tests the extension point)."""
    from sympy.physics.mechanics import PinJoint, RigidBody, dynamicsymbols

    class Pendulum(ModelBase, register=False):
        """A pendulum on a pin, hanging from the ground."""

        ground = ModelSlot(bc.GroundBase, "Where the pendulum hangs.")

        def _define_objects(self):
            self._add_coordinate("q", "Angle of the pendulum.")
            self._add_speed("u", "Angular rate of the pendulum.")
            self._add_symbol("l", "Length of the pendulum.")
            self.bob = self._add_body(RigidBody(f"{self.name}_bob"), "bob")
            self._system = System(self.ground.frame, self.ground.origin)

        def _define_kinematics(self):
            joint = PinJoint(f"{self.name}_pin", self.ground.body, self.bob, self.q[0],
                             self.u[0], child_point=-self.symbols["l"] * self.bob.frame.z,
                             joint_axis=self.ground.frame.y)
            self.system.add_joints(joint)

    pendulum = Pendulum("pendulum")
    pendulum.ground = bc.FlatGround("ground")
    pendulum.define_all()
    system = pendulum.to_system()
    assert list(system.q) == [dynamicsymbols("pendulum_q")]
    symbols = {str(s) for s in pendulum.get_all_symbols()}
    assert symbols == {"pendulum_l", "pendulum_bob_mass", "pendulum_bob_ixx",
                       "pendulum_bob_iyy", "pendulum_bob_izz", "pendulum_bob_ixy",
                       "pendulum_bob_iyz", "pendulum_bob_izx"}
    assert pendulum.get_description(sm.Symbol("pendulum_bob_ixy")).startswith(
        "Central product of inertia yx of the bob")


def test_exported_velocities_are_the_chain_velocities_in_fewer_frames():
    # to_system() writes the spin terms in the frames of the angular velocities (what
    # sympy's Kane's method pays for) and keeps the chain form for brim_cli's form_eoms.
    import random

    from sympy.physics.mechanics import find_dynamicsymbols

    from brim_cli.dynamics import form_eoms

    bike = whipple(cranks=True)
    bike.define_all()
    system = bike.to_system()
    chains = system.chain_velocities
    N = system.frame
    rng = random.Random(1)
    exported_frames = chain_frames = 0
    for body in system.bodies:
        exported, chain = chains[body.masscenter]
        assert body.masscenter.vel(N) is exported
        exported_frames += len(exported.args)
        chain_frames += len(chain.args)
        difference = (exported - chain).to_matrix(N)
        values = {d: rng.uniform(-1, 1) for d in difference.atoms(sm.Derivative)}
        difference = difference.xreplace(values)
        values = {f: rng.uniform(-1, 1) for f in find_dynamicsymbols(difference)}
        values.update({s: rng.uniform(0.1, 1) for s in difference.free_symbols})
        assert max(abs(float(v)) for v in difference.xreplace(values)) < 1e-12
    assert exported_frames < chain_frames
    assert bike.to_system().chain_velocities.keys() == chains.keys()  # idempotent
    # A velocity set again by the user is taken as it is.
    point = system.bodies[0].masscenter
    point.set_vel(N, chains[point][1] * 1)
    assert form_eoms(system).bodies


def test_components_draw_with_the_framework_primitives_without_the_plotter():
    """The drawing hooks use `brim_cli.core.drawing`, which the plotter re-exports: drawing
    a component needs nothing from the floors above the components."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "import brim_cli as bc\n"
        "from brim_cli.core.drawing import Circle, Line\n"
        "bike = bc.WhippleBicycle('bike')\n"
        "bike.ground = bc.FlatGround('ground')\n"
        "bike.rear_frame = bc.RigidRearFrameMoore('rear_frame')\n"
        "bike.front_frame = bc.RigidFrontFrameMoore('front_frame')\n"
        "bike.rear_wheel = bc.KnifeEdgeWheel('rear_wheel')\n"
        "bike.front_wheel = bc.ToroidalWheel('front_wheel')\n"
        "bike.rear_tire = bc.NonHolonomicTire('rear_tire')\n"
        "bike.front_tire = bc.NonHolonomicTire('front_tire')\n"
        "bike.cranks = bc.MasslessCranks('cranks')\n"
        "bike.define_objects()\n"
        "items = [item for comp in bike.walk() for item in getattr(\n"
        "    comp, '_plot_items', list)()]\n"
        "print(sorted({type(item).__name__ for item in items}), len(items))\n"
        "assert all(type(item) in (Circle, Line) for item in items)\n"
        "assert not [m for m in sys.modules if m.startswith('brim_cli.simulation')]\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split("]")[0] == "['Circle', 'Line'"

    from brim_cli.core import drawing
    from brim_cli.simulation import plotter

    assert plotter.Line is drawing.Line and plotter.Circle is drawing.Circle
