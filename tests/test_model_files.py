"""Model files: the bundled models, equivalence with the Python route, the schema."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import sympy as sm

from brim_cli.dynamics import form_eoms, parameter_vector, steady_state
from brim_cli.model_files.check import model_files
from brim_cli.model_files.derive import derive
from brim_cli.pipeline import build_model, json_schema_text, load_model_file

from conftest import defined_tutorial_bicycle_rider, tutorial_whipple

ROOT = Path(__file__).resolve().parents[1]
MODELS = model_files([ROOT / "models"])  # the golden *.check.json files beside them are not
SCHEMA = ROOT / "schemas" / "brim-model.schema.json"


def test_the_bundled_models():
    names = {p.name for p in MODELS}
    assert {"whipple_tutorial.yaml", "suspension_bicycle.yaml", "bicycle_rider_tutorial.yaml",
            "benchmark_whipple.yaml", "benchmark_whipple.toml", "full_rider.yaml",
            "rolling_disc.yaml"} <= names


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.name)
def test_model_files_start_with_the_schema_comment(path):
    first = path.read_text().splitlines()[0]
    assert first == "# yaml-language-server: $schema=../schemas/brim-model.schema.json"


def test_schema_file_is_current():
    assert SCHEMA.read_text() == json_schema_text(), (
        "schemas/brim-model.schema.json is stale; regenerate it with: "
        "brim schema --output schemas/brim-model.schema.json")


def test_schema_is_json_schema():
    schema = json.loads(SCHEMA.read_text())
    assert schema["$schema"].startswith("https://json-schema.org/")
    assert "model" in schema["properties"] and "schema_version" in schema["required"]


@pytest.mark.slow
@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.name)
def test_every_model_file_validates_and_derives(path):
    built = build_model(load_model_file(path))
    derived = derive(built)
    numeric = derived.numeric
    assert numeric.n_q == len(built.system.q) and numeric.operations > 0
    if not built.missing_values():
        p = derived.parameter_vector()
        guess = built.root.steady_state_guess(4.0, built.values)
        x = steady_state(numeric, guess, built.values)
        assert np.all(np.isfinite(numeric.rhs(0.0, x, np.zeros(len(numeric.inputs)), p)))
    # The second derivation comes from the cache and gives the same numbers.
    again = derive(build_model(load_model_file(path)))
    assert again.from_cache and again.numeric.spec == numeric.spec


def _by_name(symbols):
    return {str(s) for s in symbols}


def _compare_rhs(file_built, python_system, python_numeric, python_values, guess_of, inputs):
    file_derived = derive(file_built)
    fnum = file_derived.numeric
    # A consistent state of the Python model, mapped by name onto the file's model.
    x = steady_state(python_numeric, guess_of, python_values)
    by_name = dict(zip(map(str, python_numeric.state), x))
    xf = np.array([by_name[str(s)] for s in fnum.state])
    r_py = [inputs.get(str(s), 0.0) for s in python_numeric.inputs]
    r_file = [inputs.get(str(s), 0.0) for s in fnum.inputs]
    ours = dict(zip(map(str, fnum.state), fnum.rhs(0.0, xf, r_file,
                                                   parameter_vector(fnum, file_built.values))))
    theirs = dict(zip(map(str, python_numeric.state), python_numeric.rhs(
        0.0, x, r_py, parameter_vector(python_numeric, python_values))))
    assert ours.keys() == theirs.keys()
    for key in ours:
        assert ours[key] == pytest.approx(theirs[key], rel=1e-12, abs=1e-12), key


def test_tutorial_whipple_file_equals_the_python_route(browser_jason):
    import sympy.physics.mechanics as me

    built = build_model(load_model_file(ROOT / "models" / "whipple_tutorial.yaml"))
    bike = tutorial_whipple("my_bike")
    system = bike.to_system()
    g = sm.Symbol("g")
    disturbance, steer = me.dynamicsymbols("disturbance steer_torque")
    system.apply_uniform_gravity(-g * bike.ground.get_normal())
    system.add_loads(me.Force(bike.rear_frame.saddle.point,
                              disturbance * bike.rear_frame.wheel_hub.axis))
    system.add_actuators(me.TorqueActuator(steer, bike.rear_frame.steer_hub.axis,
                                           bike.rear_frame.steer_hub.frame,
                                           bike.front_frame.steer_hub.frame))
    values = bike.get_param_values(browser_jason)
    values[g] = 9.81
    assert _by_name(built.root.get_all_symbols()) == _by_name(bike.get_all_symbols())
    assert built.values == values
    guess = {bike.q[4]: 0.314, bike.u[5]: -3.0 / values[sm.Symbol("Rr")], bike.u[3]: 0.4,
             bike.u[6]: -0.3}
    _compare_rhs(built, system, form_eoms(system).compile(), values, guess,
                 {"disturbance(t)": 12.0, "steer_torque(t)": -3.0})


@pytest.mark.slow
def test_tutorial_bicycle_rider_file_equals_the_python_route(browser_jason):
    built = build_model(load_model_file(ROOT / "models" / "bicycle_rider_tutorial.yaml"))
    parts = defined_tutorial_bicycle_rider(browser_jason)
    model, bicycle, rider = parts["model"], parts["bicycle"], parts["rider"]
    system, values = parts["system"], parts["values"]
    assert _by_name(built.root.get_all_symbols()) == _by_name(model.get_all_symbols())
    assert {str(k): v for k, v in built.values.items()} == \
        {str(k): v for k, v in values.items()}
    guess = {bicycle.q[4]: 0.314, bicycle.u[5]: -3.0 / values[bicycle.rear_wheel.radius],
             rider.left_arm.q[0]: 0.7, rider.right_arm.q[0]: 0.7,
             rider.left_shoulder.q[0]: 0.5, rider.right_shoulder.q[0]: 0.5,
             rider.left_shoulder.q[1]: -0.6, bicycle.u[3]: 0.3}
    _compare_rhs(built, system, form_eoms(system).compile(), values, guess,
                 {"disturbance(t)": 20.0, "left_elbow_T(t)": -10.0, "right_elbow_T(t)": 10.0})


def test_yaml_and_toml_give_the_same_model():
    yaml_built = build_model(load_model_file(ROOT / "models" / "benchmark_whipple.yaml"))
    toml_built = build_model(load_model_file(ROOT / "models" / "benchmark_whipple.toml"))
    assert yaml_built.file.data == toml_built.file.data
    assert yaml_built.values == toml_built.values
    assert derive(yaml_built).key == derive(toml_built).key


def test_include_reuses_the_bicycle_file():
    rider = load_model_file(ROOT / "models" / "bicycle_rider_tutorial.yaml")
    bicycle = load_model_file(ROOT / "models" / "suspension_bicycle.yaml")
    assert rider.data["model"]["bicycle"] == bicycle.data["model"]
    assert rider.included == [(ROOT / "models" / "suspension_bicycle.yaml").resolve()]
    # Problems inside the included part are located in the included file.
    where = rider.locate(("model", "bicycle", "front_frame", "type"))
    assert where.file.endswith("suspension_bicycle.yaml")


def test_parameter_values_use_expressions_and_later_entries_override():
    built = build_model(load_model_file(ROOT / "models" / "rolling_disc.yaml"))
    by_name = {str(k): v for k, v in built.values.items()}
    assert by_name["wheel_ixx"] == pytest.approx(1.23 * 0.45 ** 2 / 4, rel=1e-15)
    assert by_name["g"] == 9.81
    assert built.missing_values() == []


def test_parameter_set_file(tmp_path):
    (tmp_path / "bench.yml").write_text(
        "parameterization: Benchmark\nvalues:\n  w: 1.02\n  c: 0.08\n  lam: 0.3141592653589793\n"
        "  g: 9.81\n  rR: 0.3\n  mR: 2.0\n  IRxx: 0.0603\n  IRyy: 0.12\n  xB: 0.3\n"
        "  zB: -0.9\n  mB: 85.0\n  IBxx: 9.2\n  IByy: 11.0\n  IBzz: 2.8\n  IBxz: 2.4\n"
        "  xH: 0.9\n  zH: -0.7\n  mH: 4.0\n  IHxx: 0.05892\n  IHyy: 0.06\n  IHzz: 0.00708\n"
        "  IHxz: -0.00756\n  rF: 0.35\n  mF: 3.0\n  IFxx: 0.1405\n  IFyy: 0.28\n")
    text = (ROOT / "models" / "benchmark_whipple.yaml").read_text().replace(
        "  - bicycle: Benchmark", "  - parameter_set: bench.yml")
    (tmp_path / "model.yaml").write_text(text)
    from_set = build_model(load_model_file(tmp_path / "model.yaml"))
    bundled = build_model(load_model_file(ROOT / "models" / "benchmark_whipple.yaml"))
    for symbol, value in bundled.values.items():
        assert from_set.values[symbol] == pytest.approx(value, rel=1e-12), symbol


def test_bundled_parameter_values_are_kept_in_the_cache(monkeypatch):
    # The second build of a file reads the values its bicycleparameters entry gave from
    # the cache: bicycleparameters (seconds of imports) is not even loaded.
    import brim_cli.model_files.build as build

    path = ROOT / "models" / "benchmark_whipple.yaml"
    first = build_model(load_model_file(path))

    def refuse(*args, **kwargs):
        raise AssertionError("the data set was loaded again")

    monkeypatch.setattr(build, "load_bicycle", refuse)
    second = build_model(load_model_file(path))
    assert {str(k): v for k, v in second.values.items()} == \
        {str(k): v for k, v in first.values.items()}
    assert second.sources == first.sources
