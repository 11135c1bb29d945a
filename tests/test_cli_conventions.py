"""The conventions every ``brim`` command shares: --version, --quiet and --verbose,
--no-cache, completion, and --help without reST markup."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

import pytest

from brim_cli.cli.common import STATE, app, detail, progress
from brim_cli.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
BENCHMARK = str(ROOT / "models" / "benchmark_whipple.yaml")


def brim(*args: str, cache: Path | None = None, **env: str) -> subprocess.CompletedProcess:
    environment = {**os.environ, "COLUMNS": "200", **env}
    if cache is not None:
        environment["BRIM_CACHE_DIR"] = str(cache)
    return subprocess.run([sys.executable, "-m", "brim_cli", *args], capture_output=True,
                          text=True, timeout=600, env=environment, check=False)


@pytest.fixture(autouse=True)
def _default_state():
    saved = dict(STATE)
    yield
    STATE.update(saved)


@pytest.mark.parametrize("flag", ["--version", "-V"])
def test_version_is_the_installed_one(flag, capsys):
    assert main([flag]) == 0
    assert capsys.readouterr().out == f"brim {version('brim_cli')}\n"


def test_version_needs_no_command_and_ignores_the_rest(capsys):
    assert main(["--version", "eig", "--bogus"]) == 0
    assert capsys.readouterr().out.startswith("brim ")


def test_completion_is_offered(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert "--install-completion" in out and "--show-completion" in out
    for command in ("validate", "simulate", "eig", "linearize", "sweep", "cache"):
        assert command in out


def test_the_shell_completes_commands_and_options():
    # what the script that --install-completion installs asks the brim command
    def complete(words: str) -> list[str]:
        result = brim(_BRIM_COMPLETE="complete_bash", COMP_WORDS=words,
                      COMP_CWORD=str(len(words.split()) - 1))
        assert result.returncode == 0, result.stderr
        return result.stdout.split()

    assert complete("brim si") == ["simulate"]
    assert "--no-cache" in complete("brim eig --no-")
    script = brim("--show-completion", "bash")
    assert script.returncode == 0 and "_BRIM_COMPLETE" in script.stdout


def _commands(group=None, prefix=()):
    import typer.main

    group = group or typer.main.get_command(app)
    for name, command in group.commands.items():
        yield (*prefix, name)
        if hasattr(command, "commands"):
            yield from _commands(command, (*prefix, name))


def test_no_help_shows_rest_markup(capsys):
    """The docstrings are also help texts: no ``literal``, :func:, :class: roles."""
    commands = list(_commands())
    assert ("simulate",) in commands and ("cache", "clear") in commands
    for command in [(), *commands]:
        assert main([*command, "--help"]) == 0
        out = capsys.readouterr().out
        for markup in ("``", ":func:", ":class:", ":mod:", ":meth:"):
            assert markup not in out, (command, markup)


def test_progress_quiet_and_verbose(capsys):
    STATE.update(quiet=False, verbose=False)
    progress("a step")
    detail("a detail")
    assert capsys.readouterr().err == "a step\n"
    STATE.update(verbose=True)
    detail("a detail")
    assert capsys.readouterr().err == "a detail\n"
    STATE.update(quiet=True, verbose=False)
    progress("a step")
    detail("a detail")
    assert capsys.readouterr().err == ""


def test_quiet_and_verbose_together_is_a_usage_error(capsys):
    assert main(["--quiet", "--verbose", "list-components"]) == 2
    assert "--quiet or --verbose" in capsys.readouterr().err


def test_quiet_keeps_errors(capsys):
    assert main(["-q", "eig", "--bicycle", "Browsr"]) == 2
    err = capsys.readouterr().err
    assert "unknown bicycle 'Browsr'" in err


def test_quiet_silences_the_summary_of_validate(capsys):
    assert main(["validate", BENCHMARK]) == 0
    assert "1 of 1 model file(s) valid" in capsys.readouterr().err
    assert main(["-q", "validate", BENCHMARK]) == 0
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("command", [("eig", "--speeds", "5"), ("linearize", "--speed", "5"),
                                     ("sweep",), ("derive",), ("simulate",), ("optimize",),
                                     ("check",), ("validate",), ("describe-symbols",)])
def test_every_command_that_reads_the_cache_has_no_cache(command, capsys):
    assert main([command[0], "--help"]) == 0
    assert "--no-cache" in capsys.readouterr().out


@pytest.mark.slow
def test_a_no_cache_run_writes_nothing_into_the_cache(tmp_path):
    cache = tmp_path / "cache"
    result = brim("-v", "eig", BENCHMARK, "--speeds", "5", "--json", "--no-cache",
                  cache=cache)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["speeds"] == [5.0]
    assert "derivations: miss" in result.stderr  # --verbose says what the cache did
    assert not cache.exists() or not any(cache.rglob("*")), list(cache.rglob("*"))
    throwaway = re.search(r"a throwaway cache in (\S+)", result.stderr).group(1)
    assert not Path(throwaway).exists()  # removed after the run
    # the same run with the cache writes it, and a second run reads it
    assert brim("eig", BENCHMARK, "--speeds", "5", cache=cache).returncode == 0
    assert any(cache.rglob("numeric.json"))
    again = brim("-v", "linearize", BENCHMARK, "--speed", "5", cache=cache)
    assert again.returncode == 0, again.stderr
    assert "derivations: hit" in again.stderr
    loud = brim("eig", BENCHMARK, "--speeds", "5", cache=cache)
    quiet = brim("-q", "eig", BENCHMARK, "--speeds", "5", cache=cache)
    assert "inputs held at 0" in loud.stderr and quiet.stderr == ""
    assert quiet.stdout == loud.stdout and quiet.returncode == 0
    before = sorted(cache.rglob("*"))
    assert brim("linearize", BENCHMARK, "--speed", "4", "--no-cache",
                cache=cache).returncode == 0
    assert sorted(cache.rglob("*")) == before


def test_list_components_lists_each_symbol_once(capsys):
    assert main(["list-components", "--json"]) == 0
    entries = {e["type"]: e for e in json.loads(capsys.readouterr().out)}
    for entry in entries.values():
        names = [s["name"].removesuffix("(t)") for s in entry["symbols"]]
        assert len(names) == len(set(names)), entry["type"]
        keys = [s["key"] for s in entry["symbols"]]
        assert len(keys) == len(set(keys)), entry["type"]
    arm = {s["key"]: s["kind"] for s in entries["PinElbowStickLeftArm"]["symbols"]}
    assert arm["q_elbow_flexion"] == "coordinate" and arm["u_elbow_flexion"] == "speed"
    assert "(t) (parameter)" not in _text_listing(capsys)


def _text_listing(capsys) -> str:
    assert main(["list-components"]) == 0
    return capsys.readouterr().out
