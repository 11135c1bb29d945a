"""The brim command: results, errors and exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from brim_cli.cli.main import main, parse_speeds


def run(*args):
    return subprocess.run([sys.executable, "-m", "brim_cli", *args], capture_output=True,
                          text=True, timeout=300)


@pytest.mark.slow
def test_eig_of_the_benchmark_bicycle():
    result = run("eig", "--bicycle", "Benchmark", "--speeds", "0:10:0.5", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)  # only JSON on stdout
    assert data["weave_speed"] == pytest.approx(4.29238253634111, abs=1e-8)
    assert data["capsize_speed"] == pytest.approx(6.02426201538837, abs=1e-8)
    at_five = data["eigenvalues"][data["speeds"].index(5.0)]
    assert at_five[0] == pytest.approx([-14.07838969279820, 0.0], abs=1e-8)
    assert "formed and compiled" in result.stderr  # progress on stderr


@pytest.mark.slow
def test_eig_table_with_a_lumped_rider():
    result = run("eig", "--bicycle", "Browser", "--rider", "Jason", "--speeds", "4:8:1")
    assert result.returncode == 0, result.stderr
    assert "Browser with rider Jason" in result.stdout
    assert "weave speed: 5.14" in result.stdout and "capsize speed: 7.72" in result.stdout


def test_unknown_bicycle_is_a_usage_error(capsys):
    assert main(["eig", "--bicycle", "Browsr"]) == 2
    err = capsys.readouterr().err
    assert "unknown bicycle 'Browsr'; did you mean 'Browser'" in err
    assert "Traceback" not in err


def test_bad_speeds(capsys):
    assert main(["eig", "--speeds", "5:1:1"]) == 2
    assert "need start <= stop" in capsys.readouterr().err
    assert main(["eig", "--speeds", "fast"]) == 2


def test_unknown_option_exit_code(capsys):
    assert main(["eig", "--bogus"]) == 2
    assert "No such option" in capsys.readouterr().err


def test_parse_speeds():
    assert parse_speeds("0:1:0.25") == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert parse_speeds("1, 2.5") == [1.0, 2.5]


def test_list_components_json(capsys):
    assert main(["list-components", "--json"]) == 0
    entries = {e["type"]: e for e in json.loads(capsys.readouterr().out)}
    slots = {s["name"]: s for s in entries["WhippleBicycle"]["slots"]}
    assert slots["rear_tire"]["types"] == ["TireBase"] and slots["rear_tire"]["required"]
    assert slots["cranks"]["required"] is False
    assert entries["NonHolonomicTire"]["kind"] == "connection"


# brim validate: every problem of every phase that can still run -------------------------
MODELS = Path(__file__).resolve().parents[1] / "models"
BAD = Path(__file__).resolve().parents[1] / "tests" / "bad_models"


def _validate(path, capsys) -> tuple[int, list[str]]:
    code = main(["validate", str(path)])
    return code, capsys.readouterr().out.splitlines()


def _located(lines: list[str], path, line: int, column: int, key: str) -> str:
    found = [x for x in lines if x.startswith(f"{path}:{line}:{column}: error: {key}: ")]
    assert len(found) == 1, lines
    return found[0]


def test_validate_reports_a_type_typo_and_a_misspelt_initial_condition(tmp_path, capsys):
    """A schema problem (the type) and a problem found on the built model (the initial
    condition, which needs the model's coordinates) in one run, both located."""
    text = (BAD / "unknown_initial_condition.yaml").read_text().replace(
        "type: NonHolonomicTire, name: rear_tire", "type: NonHolonomicTyre, name: rear_tire")
    path = tmp_path / "two_phases.yaml"
    path.write_text(text)
    code, lines = _validate(path, capsys)
    assert code == 1 and len(lines) == 2, lines
    typo = _located(lines, path, 12, 15, "model.rear_tire.type")
    assert "did you mean 'NonHolonomicTire'" in typo and "read it as 'NonHolonomicTire'" in typo
    later = _located(lines, path, 20, 5, "simulation.initial_conditions.bicycle_u44")
    assert "did you mean 'bicycle_u4'" in later
    # the commands still stop at the first phase: nothing is built from a guess
    assert main(["derive", str(path)]) == 1
    assert len(capsys.readouterr().out.splitlines()) == 1


def test_validate_reports_a_section_schema_problem_and_a_model_problem(tmp_path, capsys):
    text = (MODELS / "benchmark_whipple.yaml").read_text()
    assert "name: rear_wheel}" in text
    text = text.replace("name: rear_wheel}", "name: rear_wheel, symbols: {radius: 0.3}}")
    assert "duration: 5.0" in text
    text = text.replace("duration: 5.0", "duration: long")
    path = tmp_path / "two_phases.yaml"
    path.write_text(text)
    code, lines = _validate(path, capsys)
    assert code == 1 and len(lines) == 2, lines
    assert any(": error: simulation.duration: expected a number" in x for x in lines), lines
    override = [x for x in lines if "model.rear_wheel.symbols.radius" in x]
    assert len(override) == 1 and "has no symbol 'radius'" in override[0], lines
    assert override[0].startswith(f"{path}:") and override[0].split(":")[1].isdigit()


def test_validate_does_not_report_consequences_of_a_dropped_section(tmp_path, capsys):
    """A sweep reads the simulation section: with that section broken, the sweep is not
    checked (it would report the missing section); a misspelt type that has no single
    close match stops at the schema, as before."""
    text = (MODELS / "benchmark_speed_sweep.yaml").read_text()
    assert "duration: 8.0" in text and "compute: simulation" in text
    path = tmp_path / "sweep.yaml"
    path.write_text(text.replace("duration: 8.0", "duration: [8.0]"))
    code, lines = _validate(path, capsys)
    assert code == 1 and len(lines) == 1 and "simulation.duration" in lines[0], lines
    unknown = tmp_path / "unknown.yaml"
    unknown.write_text((BAD / "unknown_initial_condition.yaml").read_text().replace(
        "type: NonHolonomicTire, name: rear_tire", "type: Banana, name: rear_tire"))
    code, lines = _validate(unknown, capsys)
    assert code == 1 and len(lines) == 1 and "unknown type 'Banana'" in lines[0], lines


def test_validate_json_holds_every_phase(tmp_path, capsys):
    text = (BAD / "unknown_initial_condition.yaml").read_text().replace(
        "type: NonHolonomicTire, name: rear_tire", "type: NonHolonomicTyre, name: rear_tire")
    path = tmp_path / "two_phases.yaml"
    path.write_text(text)
    assert main(["validate", "--json", str(path)]) == 1
    report = json.loads(capsys.readouterr().out)
    assert [(d["line"], d["column"]) for d in report[0]["diagnostics"]] == [(12, 15), (20, 5)]


def test_validate_checks_the_parameter_sets_after_a_section_problem(tmp_path, capsys):
    """The build checks the parameter sets after the sections; validate still reports
    an unknown bicycle when the simulation section names an unknown speed."""
    text = (BAD / "unknown_initial_condition.yaml").read_text()
    assert "parameters:" not in text
    path = tmp_path / "params.yaml"
    path.write_text(text.replace("simulation:", "parameters:\n  - bicycle: Benchmrk\n"
                                 "simulation:"))
    code, lines = _validate(path, capsys)
    assert code == 1 and len(lines) == 2, lines
    _located(lines, path, 22, 5, "simulation.initial_conditions.bicycle_u44")
    bicycle = _located(lines, path, 17, 5, "parameters[0].bicycle")
    assert "unknown bicycle 'Benchmrk'; did you mean 'Benchmark'" in bicycle
