"""A connection and a load group written the SymBRiM way, used in a bicycle.

Everything is imported from ``brim_cli.symbrim`` as a SymBRiM user would from
``symbrim``: requirements in ``required_models``, symbols put into
``self.symbols`` with ``_add_prefix`` and described by overriding
``descriptions``, phases written as ``_define_*`` hooks.
"""

from __future__ import annotations

import pytest
import sympy as sm
from sympy.physics.mechanics import Torque

from brim_cli.core.registry import REGISTRY
from brim_cli.symbrim.bicycle import (
    FlatGround, KnifeEdgeWheel, NonHolonomicTire, RigidFrontFrame, RigidRearFrame, TireBase,
    ToroidalWheel, WhippleBicycle)
from brim_cli.symbrim.core import LoadGroupBase, ModelRequirement, Registry
from brim_cli.symbrim.utilities.testing import _test_descriptions, create_model_of_connection


@pytest.fixture(scope="module")
def classes():
    """The new component classes, kept out of brim_cli's registry by name."""
    with REGISTRY.isolated():

        class FlatKnifeEdgeTire(NonHolonomicTire):
            """Rolling without slip of a knife-edge wheel on flat ground."""

            required_models = (
                ModelRequirement("ground", FlatGround, "Flat ground."),
                ModelRequirement("wheel", KnifeEdgeWheel, "Knife-edge wheel."),
            )

        class RollingResistance(LoadGroupBase):
            """A torque against the wheel's rotation, proportional to its rate."""

            required_parent_type = TireBase

            @property
            def descriptions(self):
                return {**super().descriptions,
                        self.symbols["c_rr"]: "Rolling resistance coefficient."}

            def _define_objects(self):
                super()._define_objects()
                self.symbols["c_rr"] = sm.Symbol(self._add_prefix("c_rr"))

            def _define_loads(self):
                super()._define_loads()
                wheel, ground = self.parent.wheel, self.parent.ground
                omega = wheel.frame.ang_vel_in(ground.frame).dot(wheel.rotation_axis)
                self.system.add_loads(Torque(
                    wheel.frame, -self.symbols["c_rr"] * omega * wheel.rotation_axis))

        yield FlatKnifeEdgeTire, RollingResistance


def bicycle(tire_cls=NonHolonomicTire, load_group_cls=None):
    bike = WhippleBicycle("bike")
    bike.ground = FlatGround("ground")
    bike.rear_frame = RigidRearFrame("rear_frame")
    bike.front_frame = RigidFrontFrame("front_frame")
    bike.rear_wheel = KnifeEdgeWheel("rear_wheel")
    bike.front_wheel = KnifeEdgeWheel("front_wheel")
    bike.rear_tire = tire_cls("rear_tire")
    bike.front_tire = NonHolonomicTire("front_tire")
    if load_group_cls is not None:
        bike.rear_tire.add_load_groups(load_group_cls("resistance"))
    return bike


def test_requirements_narrow_the_slots(classes):
    tire_cls, _ = classes
    assert [req.attribute_name for req in tire_cls.required_models] == ["ground", "wheel"]
    assert tire_cls.wheel.types == (KnifeEdgeWheel,) and tire_cls.wheel.hard
    tire = tire_cls("tire")
    with pytest.raises(TypeError):
        tire.wheel = ToroidalWheel("wheel")
    assert tire_cls in Registry().get_from_property(WhippleBicycle, "rear_tire")


def test_connection_alone_in_a_model_of_its_own(classes):
    tire_cls, load_group_cls = classes
    model_cls = create_model_of_connection(tire_cls)
    assert [req.attribute_name for req in model_cls.required_models] == ["ground", "wheel"]
    model = model_cls("model")
    model.conn = tire_cls("tire")
    model.ground = FlatGround("ground")
    model.wheel = KnifeEdgeWheel("wheel")
    model.define_connections()
    model.define_objects()
    assert model.conn.wheel is model.wheel and model.system.frame is model.ground.frame
    _test_descriptions(load_group_cls("lone_resistance"))  # symbols only, no parent needed


def test_in_a_bicycle(classes):
    tire_cls, load_group_cls = classes
    bike = bicycle(tire_cls, load_group_cls)
    bike.define_all()
    system = bike.to_system()
    (resistance,) = bike.rear_tire.load_groups
    c_rr = resistance.symbols["c_rr"]
    assert c_rr in bike.get_all_symbols()
    assert bike.get_description(c_rr) == "Rolling resistance coefficient."
    torques = [ld for ld in system.loads if isinstance(ld, Torque) and ld.frame ==
               bike.rear_wheel.frame]
    assert len(torques) == 1
    # The torque opposes the rear wheel's rotation relative to the ground: its power
    # is -c_rr * omega**2 for every motion.
    omega = bike.rear_wheel.frame.ang_vel_in(bike.ground.frame)
    power = torques[0].torque.dot(omega)
    rate = omega.dot(bike.rear_wheel.rotation_axis)
    assert sm.simplify(power + c_rr * rate**2) == 0
    assert len(system.q_ind) == 7 and len(system.u_ind) == 3


def test_registry_holds_the_bases_too():
    from brim_cli.symbrim.rider import PinElbowStickLeftArm, PinElbowTorque

    arm = PinElbowStickLeftArm("arm")
    with_bases = Registry().get_matching_load_groups(arm, drop_abstract=False)
    assert {LoadGroupBase, PinElbowTorque} <= set(with_bases)
    assert LoadGroupBase not in Registry().get_matching_load_groups(arm)


@pytest.mark.parametrize(("args", "kwargs", "expected"), [
    ((2.0,), {}, {"ixx": 2.0}),
    ((1, 2, 3), {"ixz": 4}, {"ixx": 1, "iyy": 2, "izz": 3, "izx": 4}),
    (([[1, 4, 6], [4, 2, 5], [6, 5, 3]],), {},
     {"ixx": 1, "iyy": 2, "izz": 3, "ixy": 4, "iyz": 5, "izx": 6}),
])
def test_get_inertia_vals_keys_are_the_body_inertia_symbols(args, kwargs, expected):
    from sympy.physics.mechanics import RigidBody

    from brim_cli.symbrim.utilities.parametrize import get_inertia_vals

    body = RigidBody("body")
    values = get_inertia_vals(body, *args, **kwargs)
    matrix = body.central_inertia.to_matrix(body.frame)
    assert set(values) <= set(matrix)  # the keys are the body's own inertia entries
    assert {str(k)[len("body_"):]: v for k, v in values.items()} == expected
    with pytest.raises(TypeError):
        get_inertia_vals(body, iqq=1)


def test_get_inertia_vals_from_yeadon_turns_z_up_into_z_down():
    import numpy as np
    from sympy.physics.mechanics import RigidBody

    from brim_cli.symbrim.utilities.parametrize import get_inertia_vals_from_yeadon

    body = RigidBody("body")
    # yeadon: x to the left, y backwards, z up; the rider: x forward, y right, z down.
    yeadon = np.array([[1.0, 0.1, 0.0], [0.1, 2.0, 0.0], [0.0, 0.0, 3.0]])
    values = {str(k)[len("body_"):]: v for k, v in
              get_inertia_vals_from_yeadon(body, yeadon).items()}
    assert values["ixx"] == pytest.approx(2.0) and values["iyy"] == pytest.approx(1.0)
    assert values["izz"] == pytest.approx(3.0) and values["ixy"] == pytest.approx(0.1)


def test_a_new_split_can_be_assigned_in_either_order():
    bike = bicycle()
    bike.define_all()
    system = bike.to_system()
    pitch, rear_wheel = bike.q[4], bike.q[5]
    assert list(system.q_dep) == [pitch]
    # As in SymBRiM's tests: all but one coordinate made independent first ...
    system.q_ind = [q for q in bike.q if q != rear_wheel]
    assert pitch in system.q_ind and list(system.q_dep) == []
    # ... then the dependent one named, which leaves the independent side.
    system.q_dep = [pitch]
    assert pitch not in system.q_ind and list(system.q_dep) == [pitch]
    assert rear_wheel not in [*system.q_ind, *system.q_dep]  # sympy's rule: as assigned
    system.u_dep = [bike.u[0]]
    assert bike.u[0] not in system.u_ind
    with pytest.raises(ValueError):  # one list naming a coordinate twice is still an error
        system.q_ind = [pitch, pitch]


def test_plot_objects_draw_the_components_added():
    import matplotlib

    matplotlib.use("Agg")
    from brim_cli.simulation.plotter import Circle, Line
    from brim_cli.symbrim.rider import (
        PlanarPelvis, Rider, SphericalLeftHip, TwoPinLegTorque, TwoPinStickLeftLeg)
    from brim_cli.symbrim.utilities.plotting import (
        PlotConnection, PlotLoadGroup, PlotModel, Plotter)

    rider = Rider("rider")
    rider.pelvis = PlanarPelvis("pelvis")
    rider.left_leg = TwoPinStickLeftLeg("left_leg")
    rider.left_hip = SphericalLeftHip("left_hip")
    torque = TwoPinLegTorque("left_leg")
    rider.left_leg.add_load_groups(torque)
    rider.define_all()

    whole = Plotter.from_model(rider)
    assert isinstance(whole.get_plot_object(rider.left_hip), PlotConnection)
    assert isinstance(whole.get_plot_object(torque), PlotLoadGroup)
    # The hip's plot object under the rider leaves the pelvis and leg to the rider's.
    assert whole.get_plot_object(rider.left_hip).submodels == ()
    pelvis_objects = [obj for root in whole.plot_objects for obj in root
                      if isinstance(obj, PlotModel) and obj.model is rider.pelvis]
    assert len(pelvis_objects) == 1

    leg_only = Plotter(rider.system.frame, rider.system.fixed_point)
    leg_only.add_model(rider.left_leg)
    assert leg_only.get_plot_object(rider.pelvis) is None
    assert 0 < len(leg_only.items) < len(whole.items)
    leg = leg_only.get_plot_object(rider.left_leg)
    # Its children: the leg's own lines, then the plot object of its load group.
    assert isinstance(leg.children[0], (Line, Circle))
    assert leg.children[-1] is leg.load_groups[0]
    with pytest.raises(TypeError):
        PlotModel(rider.system.frame, rider.system.fixed_point, rider.left_hip)

    # It draws as brim_cli's Plotter does: numbers for every symbol, then lines.
    symbols = sorted(rider.get_all_symbols(), key=str)
    system = rider.to_system()
    states = [*system.q, *system.u]
    whole.lambdify_system((states, [], symbols))
    whole.evaluate_system([0.1] * len(states), [], [0.3] * len(symbols))
    assert len(whole.plot()) == len(whole.items)


def test_a_connection_needs_the_symbols_of_the_models_it_joins(classes):
    tire_cls, load_group_cls = classes
    bike = bicycle(tire_cls, load_group_cls)
    bike.define_all()
    tire_symbols = bike.rear_tire.get_all_symbols()
    assert bike.rear_wheel.radius in tire_symbols
    assert bike.rear_wheel.get_all_symbols() <= tire_symbols
    assert bike.front_wheel.radius not in tire_symbols
    assert not set(bike.q) & tire_symbols  # coordinates are still left out


def test_noncontributing_force_acts_at_an_unpositioned_point():
    from sympy.physics.mechanics import Point, ReferenceFrame, dynamicsymbols

    from brim_cli.symbrim.core.auxiliary import AuxiliaryDataHandler

    frame, origin = ReferenceFrame("N"), Point("O")
    x, u_aux, f_aux = dynamicsymbols("x u_aux f_aux")
    cart = origin.locatenew("cart", x * frame.x)
    handler = AuxiliaryDataHandler(frame, origin)
    handler.add_noncontributing_force(cart, frame.y, u_aux, f_aux)
    with pytest.raises(ValueError):  # SymBRiM's type; also a RuntimeError (order)
        handler.get_auxiliary_velocity(cart)
    handler.apply_speeds()
    with pytest.raises(RuntimeError):
        handler.apply_speeds()
    (load,) = handler.create_loads()
    assert load.point.vel(frame) == u_aux * frame.y and load.force == f_aux * frame.y
    with pytest.raises(ValueError):
        load.point.pos_from(origin)
    assert cart.vel(frame) == x.diff() * frame.x + u_aux * frame.y


def test_a_contact_point_not_positioned_from_the_ground_is_not_on_it():
    ground, wheel, tire = FlatGround("ground"), KnifeEdgeWheel("wheel"), NonHolonomicTire("tire")
    tire.ground, tire.wheel = ground, wheel
    for model in (ground, wheel):
        model.define_objects()
        model.define_kinematics()
    tire.define_objects()
    tire.contact_point.set_pos(wheel.center, wheel.radius * ground.frame.z)
    assert not tire.on_ground  # positioned from the wheel only: no path to the ground
    tire.contact_point.set_pos(ground.origin, 0)
    assert tire.on_ground


@pytest.mark.parametrize(("parts", "in_system"), [
    ({}, ()),
    ({"front_frame": RigidFrontFrame}, (1,)),
    ({"rear_wheel": KnifeEdgeWheel}, (0,)),
])
def test_stationary_bicycle_keeps_every_coordinate_and_uses_those_of_its_parts(
        parts, in_system):
    from brim_cli.symbrim.bicycle import RigidRearFrame, StationaryBicycle

    bike = StationaryBicycle("trainer")
    bike.rear_frame = RigidRearFrame("rear_frame")
    for name, cls in parts.items():
        setattr(bike, name, cls(name))
    bike.define_all()
    assert len(bike.q) == len(bike.u) == 3
    assert set(bike.system.q) == {bike.q[i] for i in in_system}
    assert len(bike.system.kdes) == len(in_system)


def _harness():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "symbrim_tests.py"
    spec = importlib.util.spec_from_file_location("symbrim_tests", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_exclusion_names_a_heading_of_the_guide():
    listed = _harness().load_exclusions()  # raises on an unknown category or anchor
    assert listed and all(why for _, why in listed.values())
    assert {c.partition(":")[0] for c, _ in listed.values()} == {"private", "difference"}


def test_the_accounting_drops_listed_tests_and_reports_stale_and_unknown_ones():
    harness = _harness()
    results = {"t.py::a": {"outcome": "passed"}, "t.py::b": {"outcome": "failed"},
               "t.py::c": {"outcome": "passed"}, "t.py::d": {"outcome": "failed"},
               "u.py": {"outcome": "error", "collection": True}}
    listed = {"t.py::b": ("private", "r"), "t.py::c": ("private", "r"),
              "u.py::x": ("difference:x", "r"), "v.py::gone": ("private", "r")}
    lines = "\n".join(harness.account(results, 10, listed))
    # 10 collected upstream; 4 reported here, so 6 count as failing; b, c and u.py::x
    # are out of both counts (c although it passes: it is stale).
    assert "Raw: 2 passed of the 10" in lines
    assert "Target: 1 passed of 7 countable" in lines
    assert "1 excluded tests PASS" in lines and "t.py::c" in lines
    assert "1 listed ids NOT FOUND" in lines and "v.py::gone" in lines
