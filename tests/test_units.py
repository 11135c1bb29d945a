"""Units: declared where symbols are declared, checked against physics.

The oracle is dimensional analysis. Changing the units of mass, length and
time by factors a, b and c changes the number of every quantity by the factor
its unit says (a length by b, an inertia by a b^2, gravity by b / c^2, a rate
of rotation by 1 / c, ...); an energy, whatever the model, then changes by
a b^2 / c^2. A parameter or state with a wrong unit breaks that.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sympy as sm
from sympy.physics.mechanics import dynamicsymbols

from brim_cli.core.units import UNITS, check_unit, dimension
from brim_cli.model_files.build import load_input_units
from brim_cli.naming import symbol_name
from brim_cli.sweeps.runner import set_units

MODELS = Path(__file__).resolve().parent.parent / "models"
BUNDLED = sorted(p.name for p in [*MODELS.glob("*.yaml"), *MODELS.glob("*.toml")])
A, B, C = 2.0, 3.0, 5.0  # kg, m and s become this many new units


def _factor(unit: str) -> float:
    kg, m, s, _ = dimension(unit)
    return A ** kg * B ** m * C ** s


def test_unit_table():
    assert dimension("N m/rad") == (1, 2, -2, -1)
    assert dimension("J") == dimension("N m") == (1, 2, -2, 0)
    assert dimension("1") == (0, 0, 0, 0)
    with pytest.raises(ValueError, match="unknown unit 'Nm'"):
        check_unit("Nm")


def test_a_component_cannot_declare_a_misspelt_unit():
    from brim_cli.core import ModelBase

    class Odd(ModelBase, register=False):
        def _define_objects(self):
            self._add_symbol("x", "A length.", unit="meter")

    with pytest.raises(ValueError, match="Symbol 'x' of Odd\\('odd'\\): unknown unit 'meter'"):
        Odd("odd")._define_objects()


@pytest.fixture(scope="module")
def whipple_artifact():
    from brim_cli.pipeline import open_model

    return open_model(MODELS / "benchmark_whipple.yaml", need="simulation", use_cache=True)


def _energies(numeric, x, p):
    r = np.zeros(len(numeric.inputs))
    return (numeric.kinetic_energy(0.0, x, r, p), numeric.potential_energy(0.0, x, p, r))


def _scaled(artifact, units_of_parameters):
    """Energies at a random state, and at the same state and parameters in the new units."""
    from brim_cli.dynamics import parameter_vector
    from brim_cli.simulation.units import signal_units

    numeric = artifact.numeric
    p = np.asarray(parameter_vector(numeric, artifact.values), dtype=float)
    states = signal_units(numeric, p)
    rng = np.random.default_rng(22)
    x = np.concatenate([rng.uniform(-0.4, 0.4, numeric.n_q), rng.uniform(-2, 2, numeric.n_u)])
    state_units = [states[symbol_name(s)] for s in [*numeric.q, *numeric.u]]
    assert None not in state_units, dict(zip(map(symbol_name, numeric.state), state_units))
    new_x = x * np.array([_factor(u) for u in state_units])
    new_p = p * np.array([_factor(units_of_parameters[symbol_name(s)])
                          for s in numeric.parameters])
    return _energies(numeric, x, p), _energies(numeric, new_x, new_p)


def test_the_energy_of_the_whipple_bicycle_is_in_joules(whipple_artifact):
    units = whipple_artifact.numeric.units
    assert set(units) >= {symbol_name(s) for s in whipple_artifact.numeric.parameters}
    (kinetic, potential), (new_kinetic, new_potential) = _scaled(whipple_artifact, units)
    joule = _factor("J")
    assert abs(kinetic) > 1e-3 and abs(potential) > 1e-3
    assert new_kinetic == pytest.approx(joule * kinetic, rel=1e-10)
    assert new_potential == pytest.approx(joule * potential, rel=1e-10)


@pytest.mark.parametrize("name, wrong", [("rear_frame_d1", "kg"), ("g", "m"),
                                          ("rear_wheel_iyy", "kg")])
def test_the_energy_check_sees_a_wrong_unit(whipple_artifact, name, wrong):
    units = {**whipple_artifact.numeric.units, name: wrong}
    (kinetic, potential), (new_kinetic, new_potential) = _scaled(whipple_artifact, units)
    joule = _factor("J")
    assert not (np.isclose(new_kinetic, joule * kinetic, rtol=1e-6)
                and np.isclose(new_potential, joule * potential, rtol=1e-6))


@pytest.mark.slow
def test_the_energy_of_the_suspension_bicycle_is_in_joules():
    """A spring (N/m) on a length coordinate: its energy is in joules too."""
    from brim_cli.pipeline import open_model

    model = open_model(MODELS / "suspension_bicycle.yaml", need="simulation")
    (kinetic, potential), (new_kinetic, new_potential) = _scaled(model, model.numeric.units)
    assert new_kinetic == pytest.approx(_factor("J") * kinetic, rel=1e-10)
    assert new_potential == pytest.approx(_factor("J") * potential, rel=1e-10)


@pytest.mark.slow
@pytest.mark.parametrize("name", BUNDLED)
def test_every_symbol_of_a_bundled_model_has_a_unit(name):
    from brim_cli.pipeline import build

    built = build(MODELS / name, with_parameters=False)
    symbols = set(built.symbols)
    for comp in built.root.walk():
        symbols |= set(comp.symbol_info)  # reactions too
    units = {symbol_name(s): built.unit(s) for s in symbols}
    assert not [n for n, u in units.items() if u is None], f"no unit: {sorted(units)}"
    assert all(u in UNITS for u in units.values())


def test_a_load_gives_its_input_a_unit():
    f, m, x, y = dynamicsymbols("f m x y")
    k = sm.Symbol("k")
    units = load_input_units([(f, "N"), (-2 * m, "N m"), (k * x, "N"), (y, "N"), (y, "N m")],
                             [f, m, x, y])
    assert units == {f: "N", m: "N m"}  # k x: x is no force; y: a force and a torque


def test_a_swept_name_gets_the_unit_of_what_it_shifts():
    text = {"rear_frame_d1": "cos(pi/10) * (1.02 + trail - 0.3 * tan(pi/10))",
            "front_frame_d3": "-cos(pi/10) * (trail - 0.35 * tan(pi/10))",
            "front_frame_body_mass": "mass * lam", "rear_frame_l1": "cos(lam)"}
    units = {"rear_frame_d1": "m", "front_frame_d3": "m", "front_frame_body_mass": "kg",
             "rear_frame_l1": "m"}
    assert set_units(text, units, ["trail", "lam", "mass"]) == {"trail": "m"}


def test_a_simulation_has_a_unit_for_every_column(tmp_path, ylabels):
    import json

    from brim_cli.cli.main import main

    labels = ylabels
    out = tmp_path / "run"
    assert main(["simulate", str(MODELS / "whipple_tutorial.yaml"), "-o", str(out),
                 "--no-animation", "--duration", "0.2"]) == 0
    columns = json.loads((out / "metadata.json").read_text())["columns"]
    units = {c["name"]: c["unit"] for c in columns}
    assert units["disturbance"] == "N"  # a force load of the file
    assert units["steer_torque"] == "N m"  # an actuator of the file
    assert None not in units.values(), units
    assert labels and not [text for text in labels if "not known" in text], labels


def test_a_sweep_over_a_parameter_labels_its_axis(tmp_path):
    from brim_cli.sweeps.runner import manifest_for

    from brim_cli.pipeline import open_model
    from brim_cli.sweeps.points import SweepPlan

    plan = SweepPlan("eigenvalues", [1.0], ["rear_frame_d1", "trail",
                                            "initial_conditions.forward_speed"], [], False)
    model = open_model(MODELS / "benchmark_trail_sweep.yaml", need="motion")
    units = manifest_for(model, plan)["units"]
    assert units == {"rear_frame_d1": "m", "trail": "m",
                     "initial_conditions.forward_speed": "m/s"}


def test_describe_symbols_gives_units(capsys):
    import json

    from brim_cli.cli.main import main

    assert main(["describe-symbols", str(MODELS / "whipple_tutorial.yaml"), "--json"]) == 0
    rows = {r["symbol"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["Rr"]["unit"] == "m" and rows["g"]["unit"] == "m/s^2"
    assert rows["rear_frame_izx"]["unit"] == "kg m^2"
    assert rows["disturbance(t)"]["unit"] == "N" and rows["steer_torque(t)"]["unit"] == "N m"
    constants = [r for r in rows.values() if r["kind"] in ("constant", "input")]
    assert constants and all(r["unit"] for r in constants)
    assert main(["describe-symbols", str(MODELS / "whipple_tutorial.yaml")]) == 0
    header = capsys.readouterr().out.splitlines()[0].split()
    assert header[:6] == ["symbol", "kind", "component", "value", "unit", "from"]


def test_list_components_gives_units(capsys):
    import json

    from brim_cli.cli.main import main

    assert main(["list-components", "--json"]) == 0
    entries = {e["type"]: e for e in json.loads(capsys.readouterr().out)}
    rows = {r["name"]: r for r in entries["SuspensionRigidFrontFrame"]["symbols"]}
    assert rows["suspension_rigid_front_frame_k"]["unit"] == "N/m"
    assert rows["suspension_rigid_front_frame_body_mass"]["unit"] == "kg"
    coordinate = rows["suspension_rigid_front_frame_q"]
    assert coordinate["kind"] == "coordinate" and coordinate["unit"] is None
    names = [r["name"] for r in entries["SuspensionRigidFrontFrame"]["symbols"]]
    assert names.count("suspension_rigid_front_frame_q") == 1  # not again as a parameter
    constants = [r for e in entries.values() for r in e.get("symbols", [])
                 if r["kind"] in ("parameter", "input", "reaction")]
    assert constants and all(r["unit"] for r in constants)


def test_a_notebook_shows_units():
    import brim_cli as bc

    wheel = bc.KnifeEdgeWheel("wheel")
    wheel.define_all()
    html = wheel.to_html()
    assert "<th>value</th><th>unit</th>" in html
    row = html[html.index("<td>wheel_r</td>"):].split("</tr>")[0]
    assert row.endswith("<td>m</td>")
    row = html[html.index("<td>wheel_ixx</td>"):].split("</tr>")[0]
    assert row.endswith("<td>kg m^2</td>")
