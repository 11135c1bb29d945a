"""Hostile model files that cannot be committed as text: made here, each refused cleanly.

Every case asserts the exit code (1 for a finding, 2 for a file that cannot be read at
all), the location and message of the first diagnostic, that no traceback is printed and
that ``derive --output`` writes nothing. The cases that used to hang (FIFOs, devices, a
50 MB file, alias bombs) run in a subprocess with a timeout.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from brim_cli.cli.main import main
from brim_cli import limits
from brim_cli.model_files.expressions import ExpressionError, evaluate, parse_expression

ROOT = Path(__file__).resolve().parents[1]
DISC = (ROOT / "models" / "rolling_disc.yaml").read_text()
DISC_MODEL = """schema_version: 1
model:
  type: RollingDisc
  name: disc
  ground: {type: FlatGround, name: ground}
  wheel: {type: KnifeEdgeWheel, name: wheel}
  tire: {type: InContactTire, name: tire}
"""


def run(*args: str, timeout: float = 60, env: dict | None = None) -> subprocess.CompletedProcess:
    """``python -m brim_cli ARGS`` from this checkout, within ``timeout`` seconds."""
    return subprocess.run([sys.executable, "-m", "brim_cli", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=timeout,
                          env={**os.environ, **(env or {})})


def refused(path: Path, tmp_path: Path, capsys, where: str, message: str, code: int = 1
            ) -> str:
    """Validate and derive ``path`` in this process: refused, located, nothing written."""
    start = time.perf_counter()
    assert main(["validate", str(path)]) == code
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err and "internal error" not in err
    if code == 1:
        first = out.splitlines()[0]
        assert first.startswith(f"{path}:{where}") and ": error: " in first, first
        assert message in first, first
    else:
        assert message in err, err
    target = tmp_path / "derived"
    assert main(["derive", str(path), "--output", str(target)]) == code
    capsys.readouterr()
    assert not target.exists()
    assert time.perf_counter() - start < 30
    return out


def refused_in_subprocess(path: Path, tmp_path: Path, where: str | None, message: str,
                          code: int = 1, env: dict | None = None) -> str:
    result = run("validate", str(path), env=env)
    assert result.returncode == code, result.stdout + result.stderr
    assert "Traceback" not in result.stdout + result.stderr
    if where is not None:
        first = result.stdout.splitlines()[0]
        assert first.startswith(f"{path}:{where}") and ": error: " in first, first
        assert message in first, first
    else:
        assert message in result.stdout + result.stderr
    target = tmp_path / "derived"
    result = run("derive", str(path), "--output", str(target), env=env)
    assert result.returncode == code and not target.exists()
    return result.stdout


# --- files that could block or exhaust memory --------------------------------------------

def test_a_50_mb_file_is_refused_unread(tmp_path):
    path = tmp_path / "huge.yaml"
    with path.open("w") as stream:
        stream.write(DISC)
        stream.write(("# " + "x" * 1000 + "\n") * 50_000)
    start = time.perf_counter()
    refused_in_subprocess(path, tmp_path, "1:1", "more than the limit of 1048576")
    assert time.perf_counter() - start < 60


def test_the_file_size_limit_can_be_raised(tmp_path, monkeypatch, capsys):
    path = tmp_path / "padded.yaml"
    path.write_text(DISC + ("# " + "x" * 1000 + "\n") * 1500)
    assert main(["validate", str(path)]) == 1
    assert "BRIM_MAX_FILE_SIZE" in capsys.readouterr().out
    monkeypatch.setenv("BRIM_MAX_FILE_SIZE", str(4 << 20))
    assert main(["validate", str(path)]) == 0


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_as_model_file_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "model.yaml"
    os.mkfifo(fifo)
    refused_in_subprocess(fifo, tmp_path, None, "not a regular file", code=2)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_as_include_or_parameter_set_is_located(tmp_path):
    os.mkfifo(tmp_path / "wheel.yaml")
    os.mkfifo(tmp_path / "set.yml")
    include = tmp_path / "include.yaml"
    include.write_text(DISC_MODEL.replace("wheel: {type: KnifeEdgeWheel, name: wheel}",
                                          "wheel: {file: wheel.yaml}"))
    refused_in_subprocess(include, tmp_path, "6:11", "not a regular file")
    uses = tmp_path / "uses.yaml"
    uses.write_text(DISC_MODEL + "parameters:\n  - parameter_set: set.yml\n")
    refused_in_subprocess(uses, tmp_path, "9:5", "not a regular file")


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "/dev/null"])
def test_a_device_is_refused(device, tmp_path):
    if not os.path.exists(device):
        pytest.skip(f"no {device}")
    refused_in_subprocess(Path(device), tmp_path, None, "not a regular file", code=2)


@pytest.mark.skipif(not hasattr(socket, "AF_UNIX"), reason="no unix sockets")
def test_a_socket_is_refused(tmp_path):
    path = tmp_path / "s.yaml"
    server = socket.socket(socket.AF_UNIX)
    try:
        server.bind(str(path))
        refused_in_subprocess(path, tmp_path, None, "not a regular file", code=2)
    finally:
        server.close()


def test_a_folder_is_refused(tmp_path, capsys):
    folder = tmp_path / "folder.yaml"
    folder.mkdir()
    refused(folder, tmp_path, capsys, "", "folder", code=2)


def _bomb(levels: int = 9) -> str:
    lines = ["a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for i in range(1, levels + 1):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]")
    return DISC + "\n".join(lines).replace("a", "bomb_") + "\n"


def test_a_billion_laughs_alias_bomb_is_refused_at_an_alias(tmp_path):
    path = tmp_path / "bomb.yaml"
    path.write_text(_bomb())
    start = time.perf_counter()
    out = refused_in_subprocess(path, tmp_path, None, "alias bomb")
    assert time.perf_counter() - start < 60
    line = int(out.split(":")[1])
    assert line > DISC.count("\n")  # at one of the bomb's aliases


def test_too_many_aliases_are_refused(tmp_path, capsys):
    path = tmp_path / "aliases.yaml"
    path.write_text(DISC + "x: &x 1\ny: [" + ", ".join(["*x"] * 1500) + "]\n")
    refused(path, tmp_path, capsys, f"{DISC.count(chr(10)) + 2}:", "more than 1000 YAML aliases")


def test_deep_nesting_is_refused_with_its_location(tmp_path, capsys):
    path = tmp_path / "deep.yaml"
    path.write_text("a: " + "[" * 100_000 + "\n")
    refused(path, tmp_path, capsys, "1:", "nested more than 64 levels")
    toml = tmp_path / "deep.toml"
    toml.write_text("a = " + "[" * 100_000 + "\n")
    refused(toml, tmp_path, capsys, "1:", "nested more than 64 levels")
    mapping = tmp_path / "deep_mapping.yaml"
    mapping.write_text("".join(f"{' ' * i}k{i}:\n" for i in range(200)))
    refused(mapping, tmp_path, capsys, "64:64", "nested more than 64 levels")


def test_a_self_referencing_alias_is_located(tmp_path, capsys):
    path = tmp_path / "self.yaml"
    path.write_text(DISC + "loop: &loop [1, *loop]\n")
    refused(path, tmp_path, capsys, f"{DISC.count(chr(10)) + 1}:", "recursive alias")


def test_a_huge_list_is_refused(tmp_path, capsys):
    path = tmp_path / "list.yaml"
    path.write_text(DISC + "description: [" + ",".join(["0"] * 300_000) + "]\n")
    refused(path, tmp_path, capsys, f"{DISC.count(chr(10)) + 1}:", "more than 200000 values")


# --- binary and badly encoded files ------------------------------------------------------

def test_a_nul_byte_is_located(tmp_path, capsys):
    path = tmp_path / "nul.yaml"
    path.write_bytes(b"schema_version: 1\nmodel: \x00\n")
    refused(path, tmp_path, capsys, "2:8", "NUL byte")
    toml = tmp_path / "nul.toml"
    toml.write_bytes(b"schema_version = 1\ndescription = \"\x00\"\n")
    refused(toml, tmp_path, capsys, "2:16", "NUL byte")


def test_binary_garbage_is_refused(tmp_path, capsys):
    import random

    path = tmp_path / "garbage.yaml"
    path.write_bytes(bytes(random.Random(11).randrange(256) for _ in range(4096)))
    refused(path, tmp_path, capsys, "", "", code=1)


def test_invalid_utf8_is_located(tmp_path, capsys):
    path = tmp_path / "latin1.yaml"
    path.write_bytes("schema_version: 1\ndescription: caf\xe9\n".encode("latin-1"))
    refused(path, tmp_path, capsys, "2:17", "not a UTF-8 text file")


def test_utf16_files_are_refused_clearly(tmp_path, capsys):
    path = tmp_path / "utf16.yaml"
    path.write_text(DISC, encoding="utf-16")  # with a byte-order mark
    refused(path, tmp_path, capsys, "1:1", "UTF-16")
    bare = tmp_path / "utf16le.yaml"
    bare.write_bytes(DISC.encode("utf-16-le"))
    refused(bare, tmp_path, capsys, "1:2", "UTF-16")


def test_a_utf8_byte_order_mark_is_accepted(tmp_path, capsys):
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + DISC.encode())
    assert main(["validate", str(path)]) == 0
    toml = tmp_path / "bom.toml"
    toml.write_bytes(b"\xef\xbb\xbf" + (ROOT / "models" / "benchmark_whipple.toml").read_bytes())
    assert main(["validate", str(toml)]) == 0, capsys.readouterr().out


def test_huge_integers_are_refused_quickly(tmp_path, capsys):
    path = tmp_path / "int.yaml"
    path.write_text(DISC_MODEL + "simulation:\n  duration: 1" + "0" * 1_000_000 + "\n")
    refused(path, tmp_path, capsys, "9:13", "number too large")
    toml = tmp_path / "int.toml"
    toml.write_text("schema_version = 1\n[simulation]\nduration = 1" + "0" * 1_000_000 + "\n")
    refused(toml, tmp_path, capsys, "1:1", "TOML value cannot be read")


def test_a_very_long_string_is_fine(tmp_path, capsys):
    path = tmp_path / "long.yaml"
    path.write_text(DISC.replace("description: Rolling disc with its contact normal force.",
                                 "description: " + "x" * 500_000))
    assert main(["validate", str(path)]) == 0


# --- includes ----------------------------------------------------------------------------

def _including(tmp_path: Path, target: str, name: str = "top.yaml") -> Path:
    path = tmp_path / name
    path.write_text(DISC_MODEL.replace("wheel: {type: KnifeEdgeWheel, name: wheel}",
                                       f"wheel: {{file: {target}}}"))
    return path


def test_a_symlink_loop_is_reported_at_the_include(tmp_path, capsys):
    os.symlink(tmp_path / "b.yaml", tmp_path / "a.yaml")
    os.symlink(tmp_path / "a.yaml", tmp_path / "b.yaml")
    refused(_including(tmp_path, "a.yaml"), tmp_path, capsys, "6:11", "model.wheel.file")


def test_an_include_cycle_is_reported_at_the_including_key(tmp_path, capsys):
    (tmp_path / "wheel.yaml").write_text("schema_version: 1\nmodel: {file: top.yaml}\n")
    top = _including(tmp_path, "wheel.yaml")
    # the cycle closes in wheel.yaml, at its own file: key; it is reported at the include
    # of the file the user gave, naming that place
    assert main(["validate", str(top)]) == 1
    out = capsys.readouterr().out
    line = next(n for n, text in enumerate(top.read_text().splitlines(), 1)
                if "wheel.yaml" in text)
    assert out.startswith(f"{top}:{line}:"), out
    assert "model.wheel.file: include cycle: top.yaml -> wheel.yaml -> top.yaml (at " \
        f"{tmp_path / 'wheel.yaml'}:2:9, in an included file)" in out, out


def test_a_deep_include_chain_is_refused(tmp_path, capsys):
    for i in range(30):
        (tmp_path / f"w{i}.yaml").write_text(f"schema_version: 1\nmodel: {{file: w{i + 1}.yaml}}\n")
    top = _including(tmp_path, "w0.yaml")
    assert main(["validate", str(top)]) == 1
    out = capsys.readouterr().out
    assert f"includes nested more than {limits.MAX_INCLUDE_DEPTH} deep" in out
    assert "Traceback" not in out


def test_an_include_of_a_folder_is_located(tmp_path, capsys):
    (tmp_path / "wheel.yaml").mkdir()
    refused(_including(tmp_path, "wheel.yaml"), tmp_path, capsys, "6:11", "is a folder")


def test_a_huge_included_file_is_located_at_the_include(tmp_path, capsys):
    (tmp_path / "wheel.yaml").write_text("# " + "x" * (2 << 20) + "\n")
    refused(_including(tmp_path, "wheel.yaml"), tmp_path, capsys, "6:11", "more than the limit")


def test_a_parameter_set_folder_is_located(tmp_path, capsys):
    (tmp_path / "set.yml").mkdir()
    path = tmp_path / "uses.yaml"
    path.write_text(DISC_MODEL + "parameters:\n  - parameter_set: set.yml\n")
    refused(path, tmp_path, capsys, "9:5", "is a folder")


# --- limits that can be raised -----------------------------------------------------------

def test_output_rows_limit_and_its_override(tmp_path, monkeypatch, capsys):
    path = tmp_path / "rows.yaml"
    path.write_text(DISC.replace("duration: 3.0", "duration: 3.0\n  output_step: 1e-6"))
    refused(path, tmp_path, capsys, "", "3e+06 output rows, more than the limit of 1000000")
    monkeypatch.setenv("BRIM_MAX_OUTPUT_ROWS", "10000000")
    assert main(["validate", str(path)]) == 0


def test_a_command_option_raises_the_same_limit_the_file_checks_read(tmp_path):
    """--max-rows and $BRIM_MAX_OUTPUT_ROWS are one limit (brim_cli.limits), so the
    option gets a file past validation too, and only for that command."""
    from brim_cli import limits
    from brim_cli.model_files import FileError
    from brim_cli.pipeline import build_model, load_model_file

    path = tmp_path / "rows.yaml"
    path.write_text(DISC.replace("duration: 3.0", "duration: 3.0\n  output_step: 1e-6"))
    with pytest.raises(FileError):
        build_model(load_model_file(path), with_parameters=False)
    with limits.raised(output_rows=4_000_000):
        limits.set_limits(speeds=7)
        build_model(load_model_file(path), with_parameters=False)
        assert limits.max_speeds() == 7
    assert limits.max_output_rows() == 1_000_000 and limits.max_speeds() == 100_000


def test_sweep_points_limit_and_its_override(tmp_path, monkeypatch, capsys):
    path = tmp_path / "sweep.yaml"
    path.write_text(DISC + "sweep:\n  compute: eigenvalues\n  speeds: 0:1:1\n  grid:\n"
                    "    wheel_mass: {start: 1, stop: 2, count: 1000}\n"
                    "    wheel_r: {start: 0.3, stop: 0.5, count: 1000}\n")
    refused(path, tmp_path, capsys, "", "the sweep has 1e+06 points, more than the limit of 100000")
    monkeypatch.setenv("BRIM_MAX_SWEEP_POINTS", "2000000")
    assert main(["validate", str(path)]) == 0


# --- expressions -------------------------------------------------------------------------

@pytest.mark.parametrize("text, message", [
    ("9**9**9**9", "constant power"),
    ("10**100000", "constant power"),
    ("2**-100000", "constant power"),
    ("(x + 1)**10**6", "exponent 1000000 is larger than 1000"),
    ("1/0", "division by zero"),
    ("x/(1 - 1)", "division by zero"),
    ("0**-1", "division by zero"),
    ("log(0)", "not finite"),
    ("1e400", "not a finite number"),
    ("1" + "0" * 400, "more than 300 digits"),
    ("x.__class__", "attribute access"),
    ("(lambda: 1)()", "lambda"),
    ("[x for x in y]", "ListComp"),
    ("{x: 1}", "dict"),
    ("'text'", "only numbers"),
    ("b'bytes'", "only numbers"),
    ("f'{x}'", "f-string"),
    ("open('/etc/passwd')", "function 'open' is not allowed"),
    ("__import__('os')", "function '__import__' is not allowed"),
    ("\uff58 + 1", "ASCII"),
    ("x if y else z", "if-expression"),
    ("x < y", "comparison"),
    ("x @ y", "operator MatMult"),
    ("-" * 1500 + "1", "nested too deeply"),
    ("(" * 900 + "1" + ")" * 900, "nested parentheses"),
    ("x" * 2001, "longer than 2000"),
    ("sin(x, key=1)", "positional"),
], ids=lambda value: value[:24])
def test_hostile_expressions_are_refused_quickly(text, message):
    start = time.perf_counter()
    with pytest.raises(ExpressionError, match=None) as error:
        parse_expression(text)
    assert message in str(error.value)
    assert time.perf_counter() - start < 1


@pytest.mark.parametrize("text, message", [
    ("exp(1000)", "overflows"),
    ("exp(exp(exp(100)))", "overflows"),
    ("sqrt(-1)", "not a real number"),
    ("log(-1)", "not a real number"),
    ("asin(2)", "domain"),
    ("cosh(1000)", "overflows"),
], ids=lambda value: value[:24])
def test_constant_values_are_finite_floats(text, message):
    start = time.perf_counter()
    with pytest.raises(ExpressionError) as error:
        evaluate(parse_expression(text))
    assert message in str(error.value)
    assert time.perf_counter() - start < 1


def test_ordinary_values_evaluate():
    assert evaluate(parse_expression("2**0.5 * sqrt(2)")) == pytest.approx(2)
    assert evaluate(parse_expression("atan2(1, 1) * 4")) == pytest.approx(3.141592653589793)
    assert evaluate(parse_expression("max(1, 2, -3) + abs(-1) + sign(-2)")) == 2
    assert evaluate(parse_expression("10**-300")) == pytest.approx(1e-300)


@pytest.mark.parametrize("kind, accepted", [("Benchmark", True), ("benchmark", True),
                                            ("principal", False), ("Moore2012", False)])
def test_a_parameter_set_must_be_a_benchmark_set(kind, accepted, tmp_path, capsys):
    """bicycleparameters' YAML sets name their parameterization; only the benchmark one
    (Meijaard 2007) means what brim_cli reads from it."""
    import yaml

    from brim_cli.parameters import data_path

    values = {}
    for line in (data_path() / "bicycles" / "Benchmark" / "Parameters" /
                 "BenchmarkBenchmark.txt").read_text().splitlines():
        name, _, number = line.partition("=")
        values[name.strip()] = float(number.split("+/-")[0])
    (tmp_path / "set.yml").write_text(yaml.safe_dump({"parameterization": kind,
                                                      "values": values}))
    path = tmp_path / "uses.yaml"
    path.write_text(DISC_MODEL + "parameters:\n  - parameter_set: set.yml\n")
    if accepted:
        assert main(["validate", str(path)]) == 0
        capsys.readouterr()
    else:
        out = refused(path, tmp_path, capsys, "9:5", f"its parameterization is {kind!r}")
        assert "set.yml:1:" in out
