"""The brim command: results, errors and exit codes."""

from __future__ import annotations

import json
import subprocess
import sys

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
