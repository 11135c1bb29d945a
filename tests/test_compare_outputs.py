"""benchmarks/compare_outputs.py: what ``diff`` strips, and that it strips nothing else.

Synthetic output trees (no brim run): two records of the same step that differ only
in timings, wall-time fields and the scratch folder are equal; any other change of
a byte, a number, a key or a file is reported, and the exit code is 1.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


@pytest.fixture(scope="module")
def compare():
    spec = importlib.util.spec_from_file_location("compare_outputs",
                                                  BENCHMARKS / "compare_outputs.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["compare_outputs"] = module  # its dataclass looks its module up there
    spec.loader.exec_module(module)
    yield module
    sys.modules.pop("compare_outputs", None)


def _record(top: Path, scratch: str, seconds: float, *, value: float = 0.5,
            gif: bytes = b"GIF89a") -> Path:
    """A record like one of ``run``: a simulate, a derive and a sweep step."""
    (top / "manifest.json").parent.mkdir(parents=True, exist_ok=True)
    (top / "manifest.json").write_text(json.dumps({"scratch": scratch, "wall_s": seconds}))
    sim = top / "simulate-cold" / "m.yaml"
    (sim / "output").mkdir(parents=True)
    (sim / "exit_code").write_text("0\n")
    (sim / "stdout").write_text("")
    (sim / "stderr").write_text(
        f"equations of motion from the cache ({scratch}/cache/main/abc)\n"
        f"simulating 5 s ({seconds} s to set up)\n"
        f"complete: t = 5.000 s of 5 s, 767 evaluations in {seconds} s\n")
    metadata = {"t_end": 5.0, "value": value, "wall_time_s": {"simulation": seconds},
                "derived_from_cache": False}
    (sim / "output" / "metadata.json").write_text(json.dumps(metadata, indent=2))
    (sim / "output" / "animation.gif").write_bytes(gif)
    derive = top / "derive" / "m.yaml" / "output"
    derive.mkdir(parents=True)
    (derive / "m_summary.json").write_text(
        json.dumps({"operations": 158, "timings_s": {"form": seconds}}, indent=2))
    sweep = top / "sweep" / "m.yaml"
    (sweep / "output").mkdir(parents=True)
    (sweep / "stdout").write_text(f"15 point(s): 0 done before, 15 computed now (0 failed) "
                                  f"in {seconds} s; results in x/summary.csv\n")
    (sweep / "output" / "summary.csv").write_text(
        f"index,id,status,speed,fell,error,wall_time_s\n0,p0,done,{value},False,,{seconds}\n")
    return top


def test_two_runs_that_differ_only_in_timings_and_paths_are_equal(compare, tmp_path, capsys):
    old = _record(tmp_path / "old", "/tmp/brim-compare-aaaaaaaa", 1.2)
    new = _record(tmp_path / "new", "/tmp/brim-compare-bbbbbbbb", 13.7)
    assert compare.diff(old, new, common=False) == 0
    assert "0 differ, 0 binary" in capsys.readouterr().out


@pytest.mark.parametrize("change", ["number", "gif", "key", "text", "missing", "column"])
def test_any_other_change_is_reported(compare, tmp_path, capsys, change):
    old = _record(tmp_path / "old", "/tmp/brim-compare-aaaaaaaa", 1.2)
    new = _record(tmp_path / "new", "/tmp/brim-compare-bbbbbbbb", 1.2,
                  value=0.5000000000000001 if change in ("number", "column") else 0.5,
                  gif=b"GIF89b" if change == "gif" else b"GIF89a")
    metadata = new / "simulate-cold" / "m.yaml" / "output" / "metadata.json"
    if change == "key":
        metadata.write_text(metadata.read_text().replace("derived_from_cache", "from_cache"))
    elif change == "text":
        stderr = new / "simulate-cold" / "m.yaml" / "stderr"
        stderr.write_text(stderr.read_text().replace("767 evaluations", "768 evaluations"))
    elif change == "missing":
        (new / "derive" / "m.yaml" / "output" / "m_summary.json").unlink()
    if change == "column":  # only the CSV's value changes
        metadata.write_text(metadata.read_text().replace("0.5000000000000001", "0.5"))
    assert compare.diff(old, new, common=False) == 1
    out = capsys.readouterr().out
    expected = {"number": "differs: simulate-cold/m.yaml/output/metadata.json",
                "gif": "binary (PNG/GIF) differ",
                "key": "differs: simulate-cold/m.yaml/output/metadata.json",
                "text": "differs: simulate-cold/m.yaml/stderr",
                "missing": "only in",
                "column": "differs: sweep/m.yaml/output/summary.csv"}[change]
    assert expected in out
    if change == "gif":
        assert "differs: simulate-cold/m.yaml/output/animation.gif" in out
        assert "1 binary (PNG/GIF) differ" in out


def test_common_compares_only_the_steps_both_records_have(compare, tmp_path, capsys):
    old = _record(tmp_path / "old", "/tmp/brim-compare-aaaaaaaa", 1.2)
    new = _record(tmp_path / "new", "/tmp/brim-compare-bbbbbbbb", 1.2)
    extra = old / "eig" / "m.yaml"
    extra.mkdir(parents=True)
    (extra / "stdout").write_text("weave speed: 4.29 m/s\n")
    assert compare.diff(old, new, common=False) == 1
    assert compare.diff(old, new, common=True) == 0
    assert "only in" in capsys.readouterr().out
