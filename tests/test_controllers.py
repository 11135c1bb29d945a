"""Named controllers: each one on the benchmark bicycle, bound from model-file data."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from brim_cli.dynamics import linearize
from brim_cli.model_files import FileError
from brim_cli.model_files.derive import derive
from brim_cli.pipeline import build_model, load_model_file
from brim_cli.simulation.controllers import (
    CONTROLLERS, Controller, ControllerError, SignalContext, StatefulInput, bind_inputs,
    controller_from_dict)
from brim_cli.simulation.run import prepare

MODELS = Path(__file__).resolve().parents[1] / "models"


def _run(tmp_path, inputs: str, speed: float = 5.0, duration: float = 5.0,
         roll_rate: float = 0.5, extra: str = ""):
    """The benchmark model file with other inputs, prepared for simulation."""
    text = (MODELS / "benchmark_whipple.yaml").read_text()
    text = text.replace("    steer_T: {type: constant, value: 0}\n", inputs)
    text = text.replace("forward_speed: 5.0", f"forward_speed: {speed}")
    text = text.replace("bicycle_u4: 0.5", f"bicycle_u4: {roll_rate}")
    text = text.replace("duration: 5.0", f"duration: {duration}\n  fall: null{extra}")
    path = tmp_path / "model.yaml"
    path.write_text(text)
    return prepare(derive(build_model(load_model_file(path))))


def _names(run) -> list[str]:
    return [s.func.__name__ for s in run.simulator.numeric.state]


def _states(run, result, *names):
    """Rows of the trajectory for states given by name."""
    index = [_names(run).index(n) for n in names]
    return [result.x[i] for i in index]


def test_every_controller_kind_is_in_the_schema():
    from brim_cli.pipeline import json_schema_text

    schema = json_schema_text()
    for kind in CONTROLLERS:
        assert f'"const": "{kind}"' in schema


def test_a_controller_names_its_type_once_in_its_class_statement(monkeypatch):
    from pydantic import ValidationError

    monkeypatch.setitem(CONTROLLERS, "ramp", None)  # taken out of the registry afterwards

    class Ramp(Controller, kind="ramp"):
        """``slope * t + offset``."""

        class Parameters:
            slope: float
            offset: float = 0.0

    assert CONTROLLERS["ramp"] is Ramp and Ramp.kind == "ramp"
    # the type that selects it comes first, then the declared settings in their order
    assert list(Ramp.Parameters.model_fields) == ["type", "slope", "offset"]
    assert Ramp.Parameters.__qualname__.endswith("Ramp.Parameters")
    ramp = controller_from_dict({"type": "ramp", "slope": 2.0})
    assert isinstance(ramp, Ramp) and ramp.parameters.offset == 0.0
    with pytest.raises(ValidationError):
        Ramp.Parameters(type="sine", slope=1.0)


def test_every_registered_controller_is_chosen_by_its_type():
    for kind, cls in CONTROLLERS.items():
        assert cls.kind == kind and next(iter(cls.Parameters.model_fields)) == "type"
        assert cls.Parameters.model_fields["type"].default == kind


def test_lqr_holds_the_bicycle_up_below_the_stable_speed_range(tmp_path):
    # At 3 m/s the benchmark bicycle is unstable (weave, Meijaard et al. 2007, table 2).
    free = _run(tmp_path, "    steer_T: {type: constant, value: 0}\n", speed=3.0,
                duration=4.0, roll_rate=0.3)
    free_result = free.simulator.solve([0, 4.0])
    (free_roll,) = _states(free, free_result, "bicycle_q4")
    assert np.max(np.abs(free_roll[free_result.t > 3.0])) > 0.1  # falls without control
    run = _run(tmp_path, "    steer_T: {type: lqr, speed: 3.0, q: 10, r: 1}\n", speed=3.0,
               duration=8.0, roll_rate=0.3)
    result = run.simulator.solve([0, 8.0])
    roll, steer = _states(run, result, "bicycle_q4", "bicycle_q7")
    assert result.complete
    assert np.max(np.abs(roll[result.t > 6.0])) < 1e-3
    assert np.max(np.abs(steer[result.t > 6.0])) < 1e-3


def test_lqr_gains_make_the_linear_closed_loop_stable(tmp_path):
    run = _run(tmp_path, "    steer_T: {type: lqr, speed: 2.0}\n", speed=2.0, roll_rate=0.0)
    numeric = run.simulator.numeric
    context = SignalContext(numeric, run.simulator.constants,
                            steady_state=lambda v: run.simulator.x0)
    lqr = controller_from_dict({"type": "lqr", "speed": 2.0})
    bind_inputs({"steer_T": lqr}, context)
    lin = linearize(numeric, run.simulator.x0, run.simulator.constants)
    a, kept = lin.reduced()
    keep = [lin.states.index(s) for s in kept]
    b = lin.B[keep, :1]
    gains = np.array([lqr.gains[str(s)] for s in kept])
    assert np.max(np.linalg.eigvals(a).real) > 0  # open loop unstable at 2 m/s
    assert np.max(np.linalg.eigvals(a - b @ gains[None, :]).real) < 0


def test_lqr_weights_must_match_the_states(tmp_path):
    with pytest.raises(FileError, match=r"q needs 1 or \d+ weights"):
        _run(tmp_path, "    steer_T: {type: lqr, speed: 3.0, q: [1, 2]}\n")


def test_proportional_roll_rate_feedback_is_the_tutorial_controller(tmp_path):
    run = _run(tmp_path, "    steer_T: {type: proportional, signal: bicycle_u4, gain: -50, "
               "saturation: 10}\n")
    steer = run.simulator.inputs[next(iter(run.simulator.inputs))]
    index = _names(run).index("bicycle_u4")
    for rate in (-0.5, -0.1, 0.0, 0.05, 0.3):
        x = np.array(run.simulator.x0)
        x[index] = rate
        assert steer(0.0, x) == pytest.approx(-10 * max(-1, min(rate / 0.2, 1)))


def test_pid_integral_is_an_extra_state(tmp_path):
    # Integral action only: the output is ki times the integral of the error, whose rate
    # (reference - signal) the simulator integrates with the model.
    run = _run(tmp_path, "    steer_T: {type: pid, signal: bicycle_q7, kp: 0, ki: 2.0}\n")
    function = run.simulator.inputs[next(iter(run.simulator.inputs))]
    assert isinstance(function, StatefulInput) and function.n_states == 1
    x = np.array(run.simulator.x0)
    index = _names(run).index("bicycle_q7")
    x[index] = 0.1
    assert function.derivative(0.0, x) == pytest.approx([-0.1])
    function.z[:] = [0.25]
    assert function(0.0, x) == pytest.approx(2.0 * 0.25)
    function.z[:] = 0.0


def test_pid_on_the_roll_angle_holds_the_bicycle_up(tmp_path):
    # Steer into the fall (SteerTorque: positive turns the front frame positively); the
    # error is reference - roll, hence negative gains.
    run = _run(tmp_path, "    steer_T: {type: pid, signal: bicycle_q4, rate: bicycle_u4, "
               "kp: -2, ki: -1, kd: -40, saturation: 20}\n", speed=3.0, duration=6.0,
               roll_rate=0.3)
    result = run.simulator.solve([0, 6.0])
    (roll,) = _states(run, result, "bicycle_q4")
    assert result.complete
    assert np.max(np.abs(roll[result.t > 5.0])) < 0.1 * np.max(np.abs(roll))


def test_pid_with_kd_needs_a_rate(tmp_path):
    with pytest.raises(FileError, match="needs 'rate'"):
        _run(tmp_path, "    steer_T: {type: pid, signal: bicycle_q4, kd: 1}\n")


def test_time_series_interpolates_a_csv_column(tmp_path):
    (tmp_path / "torque.csv").write_text("t,torque\n0,0\n1,2\n3,-2\n")
    run = _run(tmp_path, "    steer_T: {type: time_series, file: torque.csv, column: torque}\n")
    f = run.simulator.inputs[next(iter(run.simulator.inputs))]
    x = run.simulator.x0
    assert [f(t, x) for t in (0.0, 0.5, 1.0, 2.0, 3.0, 10.0)] == pytest.approx(
        [0, 1, 2, 0, -2, -2])


@pytest.mark.parametrize("csv, message", [
    ("t,other\n0,1\n", "needs the columns 't' and 'torque'"),
    ("t,torque\n0,1\n0,2\n", "the times must increase"),
    ("t,torque\n0,abc\n", "not a number"),
])
def test_time_series_errors_name_the_problem(tmp_path, csv, message):
    (tmp_path / "torque.csv").write_text(csv)
    with pytest.raises(FileError, match=message) as info:
        _run(tmp_path, "    steer_T: {type: time_series, file: torque.csv, column: torque}\n")
    assert "simulation.inputs.steer_T" in str(info.value)


def test_signals_of_time(tmp_path):
    cases = {
        "{type: sine, amplitude: 2, frequency: 0.5, phase: 0.1, offset: 1}":
            lambda t: 2 * math.sin(math.pi * t + 0.1) + 1,
        "{type: chirp, amplitude: 1, f0: 0.1, f1: 2.1, duration: 4}":
            lambda t: math.sin(2 * math.pi * (0.1 * t + 0.25 * t * t)),
        "{type: step, time: 1.5, value: 3, initial: -1}": lambda t: 3 if t >= 1.5 else -1,
        "{type: expression, expression: '2 * t**2 - sin(t)'}":
            lambda t: 2 * t * t - math.sin(t),
    }
    for entry, expected in cases.items():
        run = _run(tmp_path, f"    steer_T: {entry}\n")
        f = run.simulator.inputs[next(iter(run.simulator.inputs))]
        for t in (0.0, 0.7, 1.5, 2.9):
            assert f(t, run.simulator.x0) == pytest.approx(expected(t), abs=1e-12), entry


def test_expression_reads_states_and_parameters(tmp_path):
    run = _run(tmp_path, "    steer_T: {type: expression, expression: "
               "'-3 * bicycle_u4 + rear_wheel_r * t'}\n")
    f = run.simulator.inputs[next(iter(run.simulator.inputs))]
    index = _names(run).index("bicycle_u4")
    x = np.array(run.simulator.x0)
    x[index] = 0.4
    assert f(2.0, x) == pytest.approx(-1.2 + 0.3 * 2.0)  # benchmark rear wheel radius 0.3


def test_unknown_signal_suggests_a_name(tmp_path):
    with pytest.raises(FileError, match="unknown signal 'bicycle_u44'; did you mean "
                                        "'bicycle_u4'"):
        _run(tmp_path, "    steer_T: {type: proportional, signal: bicycle_u44, gain: 1}\n")


def test_expressions_are_parsed_not_executed(tmp_path):
    with pytest.raises(FileError) as info:
        _run(tmp_path, "    steer_T: {type: expression, expression: "
                       "\"__import__('os').system('true')\"}\n")
    assert "simulation.inputs.steer_T" in str(info.value)


def test_inputs_that_read_each_other_in_a_loop_are_an_error(benchmark_whipple):
    numeric = benchmark_whipple.numeric
    # This model has no inputs; give the context two made-up ones that read each other.
    context = SignalContext(numeric, benchmark_whipple.values)
    context.input_names = ["a", "b"]
    functions = bind_inputs({
        "a": controller_from_dict({"type": "proportional", "signal": "b", "gain": 1}),
        "b": controller_from_dict({"type": "proportional", "signal": "a", "gain": 1}),
    }, context)
    with pytest.raises(ControllerError, match="in a loop: b -> a -> b"):
        functions["a"](0.0, np.zeros(len(numeric.state)))


def test_unknown_controller_type_lists_the_types():
    with pytest.raises(ControllerError, match="unknown controller type 'bang_bang'.*lqr"):
        controller_from_dict({"type": "bang_bang"})


def test_controllers_read_other_inputs_by_name(benchmark_whipple):
    context = SignalContext(benchmark_whipple.numeric, benchmark_whipple.values)
    context.input_names = ["push", "steer"]  # made-up inputs (this model has none)
    functions = bind_inputs({
        "push": controller_from_dict({"type": "step", "time": 1.0, "value": 2.0}),
        "steer": controller_from_dict({"type": "expression", "expression": "-3 * push"}),
    }, context)
    x = np.zeros(len(benchmark_whipple.numeric.state))
    assert functions["steer"](0.5, x) == 0.0 and functions["steer"](1.5, x) == -6.0
