"""brim check: golden fingerprints of model files catch changes of the physics, only those."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from brim_cli.cli.main import main
from brim_cli.model_files.check import golden_path, model_files

MODELS = Path(__file__).resolve().parents[1] / "models"


@pytest.fixture
def models(tmp_path):
    """A copy of models/ with the golden files (includes resolve inside the copy)."""
    copy = tmp_path / "models"
    shutil.copytree(MODELS, copy)
    return copy


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))


def _check(capsys, *args) -> tuple[int, str]:
    code = main(["check", *map(str, args)])
    return code, capsys.readouterr().out


def test_every_bundled_model_has_a_golden_file_and_passes(capsys):
    files = model_files([MODELS])
    assert len(files) >= 7
    for path in files:
        assert golden_path(path).is_file(), f"{path.name} has no golden file"
    code, out = _check(capsys, MODELS)
    assert code == 0, out
    assert out.count(": ok (") == len(files)


def test_a_changed_parameter_value_is_named(models, capsys):
    path = models / "bicycle_rider_tutorial.yaml"
    _edit(path, "front_frame_k: 19.4e3", "front_frame_k: 19.5e3")
    code, out = _check(capsys, path)
    assert code == 1
    assert "parameter_values.front_frame_k: expected 19400, got 19500" in out
    assert "eigenvalues at 1 m/s" in out  # the physics changed too
    assert "samples[" not in out  # the stored samples carry their own parameter values


def test_a_changed_component_type_is_named(models, capsys):
    path = models / "benchmark_whipple.yaml"
    _edit(path, "front_frame: {type: RigidFrontFrame, name: front_frame}",
          "front_frame: {type: SuspensionRigidFrontFrame, name: front_frame}")
    code, out = _check(capsys, path)
    assert code == 1
    assert ("structure.components.front_frame: expected RigidFrontFrameMoore, got "
            "SuspensionRigidFrontFrameMoore") in out
    assert "structure.coordinates.independent" in out and "added front_frame_q" in out


def test_a_flipped_sign_shows_in_the_state_derivatives(models, capsys):
    path = models / "whipple_tutorial.yaml"
    _edit(path, "    direction: rear_frame.wheel_hub.axis\n",
          "    direction: -rear_frame.wheel_hub.axis\n")
    code, out = _check(capsys, path)
    assert code == 1
    assert "samples[0].xdot.my_bike_u4: expected" in out
    assert "structure" not in out and "parameter_values" not in out


def test_a_changed_controller_gain_is_named(models, capsys):
    path = models / "whipple_tutorial.yaml"
    _edit(path, "gain: -50", "gain: 50")
    code, out = _check(capsys, path)
    assert code == 1
    assert "simulation.inputs.steer_torque.gain: expected -50, got 50" in out


def test_reordered_keys_and_cosmetic_edits_pass(models, capsys):
    path = models / "benchmark_whipple.yaml"
    text = path.read_text()
    model_start, parameters_start = text.index("model:\n"), text.index("parameters:\n")
    simulation_start = text.index("simulation:")
    model_block = text[model_start:parameters_start]
    lines = model_block.splitlines(keepends=True)
    # Swap two slots, move the parameters before the model, add comments and spaces.
    ground = next(i for i, line in enumerate(lines) if "ground:" in line)
    tire = next(i for i, line in enumerate(lines) if "front_tire:" in line)
    lines[ground], lines[tire] = lines[tire], lines[ground]
    reordered = (text[:model_start] + text[parameters_start:simulation_start]
                 + "# a comment\n" + "".join(lines) + "\n" + text[simulation_start:])
    path.write_text(reordered.replace("{type: KnifeEdgeWheel, name: rear_wheel}",
                                      "{ name: rear_wheel,   type: KnifeEdgeWheel }"))
    assert path.read_text() != text
    code, out = _check(capsys, path)
    assert code == 0, out


def test_a_missing_golden_file_says_how_to_make_it(models, capsys):
    path = models / "rolling_disc.yaml"
    golden_path(path).unlink()
    code, out = _check(capsys, path)
    assert code == 1
    assert f"no golden file {golden_path(path)}; create it with: brim check --update {path}" \
        in out
    assert main(["check", "--update", str(path)]) == 0
    assert golden_path(path).is_file()
    capsys.readouterr()
    assert _check(capsys, path)[0] == 0


def test_json_report_and_usage_errors(models, capsys, tmp_path):
    path = models / "whipple_tutorial.yaml"
    _edit(path, "gain: -50", "gain: -40")
    assert main(["check", "--json", str(path)]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report[0]["status"] == "differs"
    assert report[0]["differences"][0]["quantity"] == "simulation.inputs.steer_torque.gain"
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["check", str(empty)]) == 2
    assert "no model files" in capsys.readouterr().err


def test_an_invalid_model_file_fails_the_check(models, capsys):
    path = models / "rolling_disc.yaml"
    _edit(path, "type: KnifeEdgeWheel", "type: KnifeEdgeWheal")
    code, out = _check(capsys, path)
    assert code == 1
    assert "did you mean 'KnifeEdgeWheel'" in out and "invalid model file" in out


def _golden(path: Path) -> dict:
    return json.loads(golden_path(path).read_text())


def test_a_golden_file_of_error_samples_checks_nothing_and_fails(models, capsys):
    """Samples that hold an error are checked too (the same sample must fail again), and
    a golden file with no consistent sample left would check no dynamics at all."""
    path = models / "whipple_tutorial.yaml"
    golden = _golden(path)
    golden["samples"] = [{"error": "no consistent state: made up"}] * len(golden["samples"])
    golden_path(path).write_text(json.dumps(golden))
    code, out = _check(capsys, path)
    assert code == 1
    assert "samples: expected at least one consistent state, got none of 3 (all errors)" in out
    # the whipple bicycle's samples have consistent states: each stored error is wrong
    for k in range(3):
        assert f"samples[{k}]: expected an error (no consistent state: made up), got a " \
               "consistent state" in out
    golden["samples"] = []
    golden_path(path).write_text(json.dumps(golden))
    code, out = _check(capsys, path)
    assert code == 1 and "samples: expected at least one consistent state, got none" in out


def test_an_error_sample_must_fail_the_same_way(models, capsys, monkeypatch):
    """A sample stored as an error is made again: the same failure passes (its numbers
    aside), another failure or a consistent state is a difference. Here sample 0 of the
    whipple bicycle is made to fail as a rider's closed loops can."""
    from brim_cli.dynamics import SteadyStateError
    from brim_cli.model_files import check

    def failing(residual: str):
        def steady_state(*args):
            raise SteadyStateError("The holonomic constraints could not be solved for "
                                   f"my_bike_q5(t) (residual {residual}); give a better guess.")
        return steady_state

    path = models / "whipple_tutorial.yaml"
    golden = _golden(path)
    stored = "no consistent state: The holonomic constraints could not be solved for " \
        "my_bike_q5(t) (residual 1.97e-02); give a better guess."
    golden["samples"][0] = {"error": stored}
    golden_path(path).write_text(json.dumps(golden))
    # as stored: a consistent state found now is a difference
    code, out = _check(capsys, path)
    assert code == 1 and "samples[0]: expected an error (no consistent state: " in out
    assert out.count("samples[") == 1  # the consistent samples still match
    monkeypatch.setattr(check, "steady_state", failing("2.03e-02"))
    code, out = _check(capsys, path)
    assert code == 0, out
    golden["samples"][0]["error"] = stored.replace("my_bike_q5(t)", "my_bike_q4(t)")
    golden_path(path).write_text(json.dumps(golden))
    code, out = _check(capsys, path)
    assert code == 1
    assert "samples[0] error: expected no consistent state: " in out
    assert "(tolerance: the same error, its numbers aside)" in out


def test_an_error_sample_must_be_text(models, capsys):
    path = models / "rolling_disc.yaml"
    golden = _golden(path)
    golden["samples"][0] = {"error": 3}
    golden_path(path).write_text(json.dumps(golden))
    code, out = _check(capsys, path)
    assert code == 1 and "samples[0].error is not a text" in out
