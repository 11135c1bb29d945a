"""Figures, animation and replay of an optimal control (brim_cli.optimal_control.outputs
and .replay), on a short Whipple lane change solved once for the module."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

LANE_CHANGE = """\
schema_version: 1
description: Whipple bicycle with a drive and a steer torque (the SymBRiM lane change).
model:
  type: WhippleBicycle
  name: bicycle
  ground: {type: FlatGround, name: ground}
  rear_frame: {type: RigidRearFrame, name: rear_frame, convention: moore}
  front_frame: {type: RigidFrontFrame, name: front_frame}
  rear_wheel: {type: KnifeEdgeWheel, name: rear_wheel}
  front_wheel: {type: KnifeEdgeWheel, name: front_wheel}
  rear_tire: {type: NonHolonomicTire, name: rear_tire}
  front_tire: {type: NonHolonomicTire, name: front_tire}
gravity: {symbol: g, value: 9.81}
loads:
  - type: torque
    frame: rear_wheel.frame
    axis: -rear_wheel.rotation_axis
    magnitude: drive_torque
actuators:
  - type: torque
    magnitude: steer_torque
    axis: rear_frame.steer_hub.axis
    target: front_frame.steer_hub.frame
    reaction: rear_frame.steer_hub.frame
parameters:
  - bicycle: Browser
simulation:
  duration: 1.5
  initial_conditions:
    forward_speed: 5.0
  inputs:
    drive_torque: {type: constant, value: 0}
    steer_torque: {type: constant, value: 0}
"""

NODES, DURATION = 40, 1.5
LENGTH, WIDTH, STRAIGHT = 7.5, 0.5, 2.5  # the lane change: 0.5 m over 2.5 m after 2.5 m


def _target(q1, cos, clip):
    return WIDTH / 2 * (1 - cos(math.pi * clip((q1 - STRAIGHT) / (LENGTH - 2 * STRAIGHT))))


@dataclasses.dataclass
class LaneChange:
    built: object
    model: object  # the ModelArtifact (derive's result)
    numeric: object
    solution: object
    tracking: list


@pytest.fixture(scope="module")
def lane_change(tmp_path_factory):
    """The SymBRiM lane change shortened to 1.5 s on 40 nodes (about 5 s with derivation)."""
    import casadi as ca

    from brim_cli.model_files.derive import derive
    from brim_cli.optimal_control.problem import (Guess, InstanceConstraint,
                                                  OptimalControlProblem, Term)
    from brim_cli.pipeline import build_model, load_model_file
    from brim_cli.simulation.run import prepare

    path = tmp_path_factory.mktemp("lane_change") / "lane_change.yaml"
    path.write_text(LANE_CHANGE, encoding="utf-8")
    built = build_model(load_model_file(path))
    derived = derive(built)
    numeric = derived.numeric
    states = {s.func.__name__: s for s in numeric.state}
    radius = next(v for k, v in built.values.items() if str(k) == "rear_wheel_r")
    speed, heading = math.hypot(LENGTH, WIDTH) / DURATION, math.atan2(WIDTH, LENGTH)
    # the guess: the straight line from start to end at constant speed, simulated
    simulator = prepare(derived).simulator
    guess = {s: 0.0 for s in numeric.state}
    guess.update({states["bicycle_q3"]: heading, states["bicycle_q5"]: 0.314,
                  states["bicycle_u6"]: -speed / radius, states["bicycle_u8"]: -speed / radius,
                  states["bicycle_u1"]: speed * math.cos(heading),
                  states["bicycle_u2"]: speed * math.sin(heading)})
    simulator.initial_conditions = guess
    simulator.initialize()
    times = np.linspace(0.0, DURATION, NODES)
    start = simulator.solve(times[[0, -1]], t_eval=times, solver="cvodes")
    assert start.complete

    def target(s):
        return _target(s["bicycle_q1"], ca.cos, lambda v: ca.fmin(ca.fmax(v, 0), 1))

    bounds = {"bicycle_q1": (-0.1, LENGTH + 0.1), "bicycle_q2": (-0.1, WIDTH + 0.1),
              "bicycle_u1": (0, 10), "drive_torque": (-20, 20), "steer_torque": (-20, 20)}
    bounds.update({f"bicycle_q{i}": (-1.5, 1.5) for i in (3, 4, 5, 7)})
    bounds.update({f"bicycle_u{i}": (-10, 10) for i in (2, 3, 4, 5, 7)})
    bounds.update({f"bicycle_u{i}": (-20, 0) for i in (6, 8)})
    problem = OptimalControlProblem(
        numeric, built.values,
        [Term.tracking("path", "bicycle_q2", target, 1 - 2.5e-3),
         Term.effort("inputs", ["drive_torque", "steer_torque"], 2.5e-3)],
        NODES, DURATION, bounds=bounds, constraints=[
            InstanceConstraint({f"bicycle_q{i}": 0.0 for i in (1, 2, 3, 4, 6, 7, 8)},
                               at="start"),
            InstanceConstraint({"bicycle_q1": LENGTH, "bicycle_q2": WIDTH, "bicycle_q3": 0.0,
                                "bicycle_q4": 0.0, "bicycle_q7": 0.0}, at="end")])
    solution = problem.solve(Guess(start.x, np.zeros((2, NODES)), DURATION))
    assert solution.success, solution.message
    q1 = solution.trajectory("bicycle_q1")
    tracking = [{"name": "path", "signal": "bicycle_q2",
                 "target": _target(q1, np.cos, lambda v: np.clip(v, 0, 1)),
                 "against": "bicycle_q1"}]
    return LaneChange(built, derived, numeric, solution, tracking)


# Replay -----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def replayed(lane_change):
    from brim_cli.optimal_control.replay import replay

    return replay(lane_change.numeric, lane_change.built.values, lane_change.solution)


def test_the_replay_starts_on_the_optimal_state_and_departs_gradually(lane_change, replayed):
    solution = lane_change.solution
    assert replayed.status == "complete", replayed.message
    assert replayed.start_node == 0  # the first node satisfies the constraints
    assert replayed.path == "compiled"
    np.testing.assert_array_equal(replayed.t, solution.t)
    deviation = replayed.coordinate_deviation
    assert deviation[0] < 1e-9  # a consistent start is not moved
    # backward Euler's error, amplified by the unstable bicycle: small at first, then more
    assert deviation[:4].max() < 0.2 * replayed.final_deviation
    assert replayed.max_deviation == pytest.approx(deviation.max())
    assert replayed.max_deviation == max(replayed.deviation[n] for n in
                                         solution.state_names[:lane_change.numeric.n_q])
    assert replayed.max_deviation_state in solution.state_names
    summary = replayed.summary()
    assert summary["status"] == "complete" and summary["start_node"] == 0
    assert replayed.max_deviation_state in replayed.message


def test_the_replay_holds_each_input_over_the_interval_ending_at_its_node(lane_change,
                                                                         replayed):
    """An independent integration: DOP853 over each interval with r_k held on (t_{k-1}, t_k]."""
    from scipy.integrate import solve_ivp

    from brim_cli.dynamics import parameter_vector
    from brim_cli.optimal_control.replay import held_input, replay

    numeric, solution = lane_change.numeric, lane_change.solution
    p = parameter_vector(numeric, lane_change.built.values)
    t, x = solution.t, replayed.x[:, 0]
    states = [x]
    for k in range(1, len(t)):
        step = solve_ivp(lambda _, y, r=solution.r[:, k]: numeric.compiled.rhs(_, y, r, p),
                         (t[k - 1], t[k]), states[-1], method="DOP853", rtol=1e-12,
                         atol=1e-12)
        states.append(step.y[:, -1])
    reference = np.array(states).T
    assert np.abs(replayed.x - reference).max() < 1e-5
    # the hold one interval late (r_{k-1} over (t_{k-1}, t_k]) is far from it
    late = {name: held_input(t, np.concatenate([solution.r[j, :1], solution.r[j, :-1]]))
            for j, name in enumerate(solution.input_names)}
    shifted = replay(numeric, lane_change.built.values, solution, inputs=late)
    assert np.abs(shifted.x - reference).max() > 1e-3


def test_python_inputs_give_the_same_replay(lane_change, replayed):
    from brim_cli.optimal_control.replay import held_input, replay

    solution = lane_change.solution
    plain = {name: (lambda f: (lambda t, x: f(t, x)))(held_input(solution.t, solution.r[j]))
             for j, name in enumerate(solution.input_names)}
    called_back = replay(lane_change.numeric, lane_change.built.values, solution, inputs=plain)
    assert called_back.path == "python inputs"
    # two CVODES runs at 1e-10 that step across the holds' jumps differently; the
    # open-loop unstable bicycle amplifies that to about 1e-6 over the 1.5 s
    assert np.abs(called_back.x - replayed.x).max() < 5e-6


def test_held_input_is_the_backward_euler_hold():
    from brim_cli.optimal_control.replay import held_input

    f = held_input(np.array([0.0, 0.5, 1.0, 1.5]), np.array([9.0, 1.0, 2.0, 3.0]))
    assert [f(t, None) for t in (0.0, 0.2, 0.5, 0.51, 1.0, 1.2, 1.5, 2.0)] == \
        [1.0, 1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 3.0]


def test_an_inconsistent_first_node_is_skipped(lane_change):
    from brim_cli.optimal_control.replay import replay

    residuals = lane_change.solution.residuals.copy()
    residuals[:2] = 1.5  # as with consistent_start=False
    solution = dataclasses.replace(lane_change.solution, residuals=residuals)
    result = replay(lane_change.numeric, lane_change.built.values, solution)
    assert result.start_node == 2 and result.nodes[0] == 2
    assert result.t[0] == solution.t[2] and len(result.t) == NODES - 2
    assert "node 2" in result.notes[0]


def test_a_fall_and_a_failure_are_a_status(lane_change):
    from brim_cli.optimal_control.replay import replay

    numeric, solution = lane_change.numeric, lane_change.solution
    roll = np.abs(solution.trajectory("bicycle_q4")).max()
    fell = replay(numeric, lane_change.built.values, solution, fall=("bicycle_q4", roll / 4))
    assert fell.status == "fell" and "fell" in fell.message
    assert 1 < len(fell.t) < NODES and fell.end_time < DURATION
    assert fell.t[-1] <= fell.end_time and np.isfinite(fell.max_deviation)
    values = dict(lane_change.built.values)
    values[numeric.parameters[0]] = math.nan
    failed = replay(numeric, values, solution)
    assert failed.status == "failed" and "could not be simulated" in failed.message
    assert len(failed.t) == 0 and math.isnan(failed.max_deviation)


# Figures ----------------------------------------------------------------------------------
def test_the_figures_and_the_animation_are_written(lane_change, replayed, tmp_path):
    from PIL import Image

    import matplotlib.pyplot as plt

    from brim_cli.optimal_control.outputs import write_figures

    before = set(plt.get_fignums())  # other tests of this process may leave theirs open
    files, notes = write_figures(tmp_path, lane_change.solution, lane_change.model,
                                 lane_change.numeric, lane_change.tracking, replay=replayed,
                                 fps=10.0)
    assert notes == []
    assert files == ["states.png", "inputs.png", "path.png", "convergence.png",
                     "animation.gif"]
    for name in files:
        assert (tmp_path / name).stat().st_size > 5000
    with Image.open(tmp_path / "states.png") as image:
        assert image.size[0] > 1000  # four columns of panels
    with Image.open(tmp_path / "animation.gif") as gif:
        assert gif.n_frames == len(np.arange(0.0, DURATION + 1e-9, 0.1))
    assert set(plt.get_fignums()) == before  # every figure closed


def test_a_tracking_term_without_against_or_target_draws_what_it_can(lane_change, tmp_path):
    from brim_cli.optimal_control.outputs import write_figures

    solution = lane_change.solution
    tracking = [{"name": "roll", "signal": "bicycle_q4", "target": np.zeros(NODES),
                 "against": None},
                {"name": "bad", "signal": "bicycle_q2", "target": np.zeros(3),
                 "against": None}]
    files, notes = write_figures(tmp_path, solution, lane_change.model, lane_change.numeric,
                                 tracking, animation=False)
    assert files == ["states.png", "inputs.png", "path.png", "convergence.png"]
    assert len(notes) == 1 and "'bad'" in notes[0] and "not drawn" in notes[0]
    files, notes = write_figures(tmp_path / "none", solution, lane_change.model,
                                 lane_change.numeric, [], animation=False)
    assert files == ["states.png", "inputs.png", "convergence.png"] and notes == []


def test_inputs_are_drawn_as_backward_euler_holds_them(lane_change):
    from brim_cli.optimal_control.outputs import _held

    solution = lane_change.solution
    t, r, style = _held(solution)
    assert style == "steps-pre"
    # steps-pre draws r[:, k] over (t[k-1], t[k]]: the solution's r_k, k >= 1
    np.testing.assert_array_equal(r[:, 1:], solution.r[:, 1:])
    np.testing.assert_array_equal(r[:, 0], solution.r[:, 1])
    trapezoid = dataclasses.replace(solution, collocation="trapezoidal")
    assert _held(trapezoid)[2] is None


def test_the_convergence_figure_draws_ipopts_own_log(lane_change, tmp_path):
    from dataclasses import dataclass

    from brim_cli.optimal_control.outputs import write_figures
    from brim_cli.simulation.figures import PlotOptions

    solution = lane_change.solution
    log = solution.convergence
    # IPOPT's log has iteration 0 and one entry per iteration; its last objective is
    # the solution's, its last primal infeasibility below the tolerance
    assert len(log["obj"]) == len(log["inf_pr"]) == solution.iterations + 1
    assert log["obj"][-1] == pytest.approx(solution.objective, rel=1e-9)
    assert log["inf_pr"][-1] < 1e-8 and log["inf_pr"][0] > log["inf_pr"][-1]
    seen = {}

    @dataclass(frozen=True)
    class Capturing(PlotOptions):
        def save(self, figure, path):
            seen[path.name] = [(ax.get_yscale(), [line.get_ydata() for line in ax.lines])
                               for ax in figure.axes]
            super().save(figure, path)

    files, notes = write_figures(tmp_path, solution, lane_change.model, lane_change.numeric,
                                 [], animation=False, options=Capturing(format="svg"))
    assert files == ["states.svg", "inputs.svg", "convergence.svg"] and notes == []
    (objective_scale, objective), (scale, lines) = seen["convergence.svg"]
    assert objective_scale in ("log", "symlog") and scale == "log"
    np.testing.assert_allclose(objective[0], log["obj"])
    np.testing.assert_allclose(lines[0], np.maximum(log["inf_pr"], 1e-20))
    np.testing.assert_allclose(lines[1], np.maximum(log["inf_du"], 1e-20))
