"""brim optimize: the SymBRiM paper's lane change against its published table, the
transcriptions, the outputs, and bad input located in the file with nothing written.

The oracle is Table 1 of Stienstra, Brockie and Moore (BMD 2023), in
``../shared/spec/optimal_control.md``: costs, not numbers this code produced.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from brim_cli.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
# problem: (optimal cost, tracking cost, input cost, mean tracking error in m)
PAPER = {1: (1.579e-03, 3.267e-04, 5.011e-01, 9.526e-03),
         3: (1.276e-03, 9.468e-05, 4.726e-01, 5.128e-03),
         6: (1.656e-02, 6.864e-03, 3.883e+00, 4.367e-02)}


def _optimize(file: Path | str, out: Path, *extra: str) -> tuple[int, dict]:
    code = main(["optimize", str(file), "-o", str(out), "--no-plots", "--no-animation",
                 *extra])
    metadata = out / "metadata.json"
    return code, json.loads(metadata.read_text()) if metadata.exists() else {}


@pytest.fixture(scope="module")
def lane_change_1(tmp_path_factory):
    out = tmp_path_factory.mktemp("optimize") / "one"
    return out, *_optimize(MODELS / "paper_lane_change_1.yaml", out)


@pytest.mark.parametrize("number", [1, 3, 6])
def test_paper_lane_changes_match_the_published_table(number, lane_change_1, tmp_path):
    """Problem 6 (the bicycle-rider steered by the elbows) with the paper's own lumping
    of the legs (benchmarks/paper_legs.py); brim_cli's lumped_legs costs 7.5 % less."""
    if number == 1:
        _, code, metadata = lane_change_1
    elif number == 6:
        code, metadata = _optimize(ROOT / "benchmarks" / "paper_lane_change_6_paper_legs.yaml",
                                   tmp_path / "o")
    else:
        code, metadata = _optimize(MODELS / f"paper_lane_change_{number}.yaml", tmp_path / "o")
    assert code == 0
    assert metadata["status"] == "solved"
    cost, tracking, effort, error = PAPER[number]
    assert metadata["objective"] == pytest.approx(cost, rel=0.01)
    assert metadata["integrals"]["path"] == pytest.approx(tracking, rel=0.02)
    assert metadata["integrals"]["inputs"] == pytest.approx(effort, rel=0.02)
    assert metadata["tracking"]["path"]["rms_error"] == pytest.approx(error, rel=0.02)
    # the optimal cost is the weighted sum of the terms (the table's own check)
    assert metadata["objective"] == pytest.approx(sum(metadata["objective_terms"].values()),
                                                  rel=1e-9)
    assert metadata["max_constraint_violation"] < 1e-6
    assert metadata["max_imposed_constraint_residual"] < 1e-8
    # the pitch rate is a difference quotient: the derivative of the holonomic
    # constraint holds to O(h)
    assert metadata["max_constraint_residual"] < 0.2 * 3.6 / 179
    # the paper's free first node: node 1's pitch rate is a difference from node 0, which
    # no constraint holds (docs/optimal_control.md)
    assert metadata["start_constraint_residual"] > 1e-3


def test_solution_files_satisfy_the_instance_constraints(lane_change_1):
    out, _, metadata = lane_change_1
    with open(out / "solution.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == 180 == metadata["nodes"]
    second, last = rows[1], rows[-1]
    assert float(last["t"]) == pytest.approx(3.6)
    for name in ("bicycle_q1", "bicycle_q2", "bicycle_q3", "bicycle_q4", "bicycle_q7"):
        assert abs(float(second[name])) < 1e-9
    assert float(last["bicycle_q1"]) == pytest.approx(18.0, abs=1e-9)
    assert float(last["bicycle_q2"]) == pytest.approx(1.0, abs=1e-9)
    torque = np.array([float(r["steer_torque"]) for r in rows])
    assert np.all(np.abs(torque) <= 20 + 1e-8) and np.abs(torque).max() > 0.1
    with open(out / "inputs.csv", newline="") as stream:
        header = next(csv.reader(stream))
    assert header == ["t", "drive_torque", "steer_torque"]


def _variant(tmp_path: Path, replace: list[tuple[str, str]], name: str = "variant.yaml"
             ) -> Path:
    text = (MODELS / "paper_lane_change_1.yaml").read_text()
    for old, new in replace:
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / name
    path.write_text(text.replace("bicycle: Browser", f"bicycle: Browser\n    data: "
                                 f"{ROOT / 'brim_cli' / 'parameters' / 'data' / 'bicycleparameters'}"))
    return path


@pytest.mark.parametrize(("consistent", "cost"), [(True, 1.26), (False, 0.77)])
def test_a_coarser_problem_costs_what_the_docs_say(consistent, cost, tmp_path):
    """docs/optimal_control.md: on 60 nodes the paper's start (q1 >= -0.1 one node
    before q1 = 0) limits the starting speed to 0.1 m / h = 1.6 m/s, so problem 1 costs
    0.77, and 1.26 with a consistent start (the costs as the docs round them, to two
    decimals), nearly all of it drive torque to accelerate: not the table's 1.579e-3."""
    path = _variant(tmp_path, [("nodes: 180", "nodes: 60"),
                               ("consistent_start: false",
                                f"consistent_start: {str(consistent).lower()}")])
    code, metadata = _optimize(path, tmp_path / "o")
    assert code == 0, metadata.get("ipopt_message")
    assert metadata["consistent_start"] is consistent
    if consistent:  # every node meets the constraints when the start is consistent
        assert metadata["start_constraint_residual"] < 1e-6
    assert metadata["max_imposed_constraint_residual"] < 1e-8
    assert metadata["objective"] == pytest.approx(cost, abs=0.005)
    # the effort of accelerating from below 1.6 m/s dominates the tracking
    assert metadata["objective_terms"]["inputs"] > 0.9 * metadata["objective"]


def test_a_limited_memory_hessian_reaches_the_same_optimum(lane_change_1, tmp_path):
    path = _variant(tmp_path, [("  constraints:\n", "  solver: {hessian: limited-memory}\n"
                                                     "  constraints:\n")])
    code, metadata = _optimize(path, tmp_path / "o")
    assert code == 0
    assert metadata["objective"] == pytest.approx(lane_change_1[2]["objective"], rel=1e-3)


def test_a_solution_folder_is_a_warm_start(lane_change_1, tmp_path):
    out = lane_change_1[0]
    path = _variant(tmp_path, [("  constraints:\n", f"  initial_guess: {{type: solution, "
                                                     f"folder: {out}}}\n  constraints:\n")])
    code, metadata = _optimize(path, tmp_path / "o")
    assert code == 0
    # IPOPT's barrier starts afresh (no multipliers are stored), so a warm start saves
    # little; it must not cost more than the cold start
    assert metadata["iterations"] <= lane_change_1[2]["iterations"]
    assert metadata["objective"] == pytest.approx(lane_change_1[2]["objective"], rel=1e-6)


def test_too_few_iterations_write_what_was_reached_marked(tmp_path):
    path = _variant(tmp_path, [("  constraints:\n", "  solver: {max_iterations: 2}\n"
                                                     "  constraints:\n")])
    code, metadata = _optimize(path, tmp_path / "o")
    assert code == 1
    assert metadata["status"] == "not_converged"
    assert "Maximum_Iterations" in metadata["ipopt_message"]


@pytest.mark.parametrize("replace, key, message", [
    (("signal: bicycle_q2", "signal: bicycle_qq2"), "optimization.objective[0].signal",
     "did you mean 'bicycle_q2'"),
    (("bicycle_q1: [-0.1, 18.1]", "bicycle_q1: [18.1, -0.1]"), "optimization.bounds.bicycle_q1",
     "above the upper bound"),
    (("nodes: 180", "nodes: 1"), "optimization.nodes", "greater than or equal to 2"),
    (("  duration: 3.6\n  nodes", "  duration: -1\n  nodes"), "optimization.duration",
     "greater than 0"),
    (('target: "lane_change(bicycle_q1, 7, 11, 1)"', 'target: "__import__(1)"'),
     "optimization.objective[0].target", "not allowed"),
    (("- node: 1", "- node: 180"), "optimization.constraints[0].node", "outside the 180"),
    (("collocation: backward_euler", "collocation: trapezoidal"),
     "optimization.consistent_start", "a free first node is a backward_euler option"),
])
def test_bad_sections_are_located_and_nothing_is_written(replace, key, message, tmp_path,
                                                         capsys):
    path = _variant(tmp_path, [replace])
    assert main(["validate", str(path)]) == 1
    out = capsys.readouterr().out
    assert f"error: {key}: " in out and message in out, out
    code, _ = _optimize(path, tmp_path / "o")
    assert code == 1
    assert not (tmp_path / "o").exists()


def test_a_guess_csv_without_the_states_is_refused(tmp_path, capsys):
    guess = tmp_path / "guess.csv"
    guess.write_text("t,bicycle_q1\n0,0\n3.6,18\n")
    path = _variant(tmp_path, [("  constraints:\n", "  initial_guess: {type: csv, file: "
                                                     "guess.csv}\n  constraints:\n")])
    code, _ = _optimize(path, tmp_path / "o")
    out = capsys.readouterr().out
    assert code == 1
    assert "optimization.initial_guess.file" in out and "no column(s) bicycle_q2" in out
    assert not (tmp_path / "o").exists()


def test_a_dependent_coordinate_fighting_the_constraints_is_refused(tmp_path, capsys):
    path = _variant(tmp_path, [("bicycle_q7: 0, bicycle_q8: 0}",
                                "bicycle_q7: 0, bicycle_q8: 0, bicycle_q5: 1.2}")])
    code, _ = _optimize(path, tmp_path / "o")
    out = capsys.readouterr().out
    assert code == 2
    assert "optimization.constraints[0].values" in out and "holonomic" in out
    assert not (tmp_path / "o").exists()


def _implicit(tmp_path: Path, collocation: str, nodes: int) -> Path:
    """Problem 1 under another collocation: the start constrained at node 0 (the
    implicit collocations impose the equations and constraints at every node)."""
    return _variant(tmp_path, [("collocation: backward_euler", f"collocation: {collocation}"),
                               ("nodes: 180", f"nodes: {nodes}"),
                               ("  consistent_start: false", "  # consistent_start: false"),
                               ("- node: 1 ", "- at: start ")], f"{collocation}_{nodes}.yaml")


def test_the_implicit_collocations_converge_at_their_order(tmp_path):
    """Trapezoidal on 90 and 180 nodes against Hermite-Simpson on 90 (fourth order, its
    own error below 1e-7 here): halving the step divides the trapezoid's error in the
    optimal cost by about 4. Each converges in few iterations (the MUMPS pivot
    tolerance: with IPOPT's default they crawled for hundreds), with every constraint
    met at every node."""
    results = {}
    for collocation, nodes in (("trapezoidal", 90), ("trapezoidal", 180),
                               ("hermite_simpson", 90)):
        code, metadata = _optimize(_implicit(tmp_path, collocation, nodes),
                                   tmp_path / f"{collocation}_{nodes}")
        assert code == 0, metadata.get("ipopt_message")
        assert metadata["collocation"] == collocation
        assert metadata["iterations"] < 60
        assert metadata["max_constraint_residual"] < 1e-8
        assert metadata["start_constraint_residual"] < 1e-8
        results[collocation, nodes] = metadata["objective"]
    best = results["hermite_simpson", 90]
    coarse, fine = (results["trapezoidal", n] - best for n in (90, 180))
    assert 3.0 < coarse / fine < 5.5, (coarse, fine)
    assert abs(fine) < 0.01 * best


def test_a_trapezoidal_replay_interpolates_the_inputs(tmp_path):
    """The replay feeds the trapezoid's inputs linearly between nodes, as collocated: it
    follows the optimum more closely than with backward Euler's hold."""
    from brim_cli.cli.common import load_and_build
    from brim_cli.model_files.derive import derive
    from brim_cli.optimal_control.model_file import problem_from_file
    from brim_cli.optimal_control.replay import held_input, replay

    derived = derive(load_and_build(str(_implicit(tmp_path, "trapezoidal", 180))))
    fp = problem_from_file(derived)
    solution = fp.problem.solve(fp.make_guess())
    assert solution.status == "solved"
    linear = replay(derived.numeric, derived.built.values, solution)
    held = replay(derived.numeric, derived.built.values, solution, inputs={
        name: held_input(solution.t, solution.r[j])
        for j, name in enumerate(solution.input_names)})
    assert linear.start_node == 0 and linear.complete
    # departure after one second, before the open-loop instability dominates
    early = solution.t[linear.nodes] <= 1.0
    assert linear.coordinate_deviation[early].max() < \
        0.5 * held.coordinate_deviation[early].max()


def test_python_api_builds_the_same_problem():
    """The Python API: a problem from a model file, solved from its own guess."""
    from brim_cli.cli.common import load_and_build
    from brim_cli.model_files.derive import derive
    from brim_cli.optimal_control.model_file import problem_from_file

    derived = derive(load_and_build(str(MODELS / "paper_lane_change_1.yaml")))
    fp = problem_from_file(derived)
    problem = fp.problem
    problem.nodes = 40
    problem.constraints[0].node = 1
    solution = problem.solve(_resampled(fp.make_guess(), 40))
    assert solution.status == "solved"
    assert math.isfinite(solution.objective) and solution.objective > 0
    assert solution.trajectory("bicycle_q1")[-1] == pytest.approx(18.0, abs=1e-8)


def _resampled(guess, nodes):
    from brim_cli.optimal_control.problem import Guess

    old = np.linspace(0, guess.duration, guess.x.shape[1])
    new = np.linspace(0, guess.duration, nodes)
    x = np.array([np.interp(new, old, row) for row in guess.x])
    r = np.array([np.interp(new, old, row) for row in guess.r]).reshape(len(guess.r), nodes)
    return Guess(x, r, guess.duration, guess.source)


def test_a_free_duration_never_costs_more_than_a_fixed_one(tmp_path):
    """Free within [3.5, 3.7] s, the fixed 3.6 s is feasible: the optimum is no worse;
    free within [3.6, 3.6] s it is the fixed problem."""
    results = {}
    for name, duration in (("fixed", "3.6"), ("pinned", "{min: 3.6, max: 3.6}"),
                           ("free", "{min: 3.5, max: 3.7, guess: 3.6}")):
        path = _variant(tmp_path, [("nodes: 180", "nodes: 60"),
                                   ("  duration: 3.6\n  nodes", f"  duration: {duration}\n  nodes")],
                        f"{name}.yaml")
        code, metadata = _optimize(path, tmp_path / name)
        assert code == 0, metadata.get("ipopt_message")
        results[name] = metadata
    assert results["pinned"]["objective"] == pytest.approx(results["fixed"]["objective"],
                                                           rel=1e-6)
    assert results["free"]["objective"] <= results["fixed"]["objective"] * (1 + 1e-6)
    assert 3.5 - 1e-6 <= results["free"]["duration"] <= 3.7 + 1e-6
