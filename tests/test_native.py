"""Native compilation of CasADi functions: the cache, the rule and the fallbacks."""

from __future__ import annotations

import os
import time

import casadi
import numpy as np
import pytest

from brim_cli.dynamics import native


@pytest.fixture
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv("BRIM_CACHE_DIR", str(folder))
    monkeypatch.delenv("BRIM_NATIVE", raising=False)
    monkeypatch.delenv("CC", raising=False)
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)  # nothing may be written here
    native._NOTED.clear()
    return folder


def _function(name="wobble"):
    x = casadi.SX.sym("x", 3)
    p = casadi.SX.sym("p", 2)
    return casadi.Function(name, [x, p], [casadi.sin(x) * p[0] + casadi.cos(x[::-1]) * p[1]])


needs_compiler = pytest.mark.skipif(native.compiler() is None, reason="no C compiler")


@needs_compiler
def test_a_compiled_function_agrees_is_cached_and_writes_nothing_here(cache):
    f = _function()
    g = native.compiled_function(f, build=True, progress=lambda text: None)
    assert g is not f and g.class_name() == "External"
    x, p = np.array([0.1, -0.7, 2.0]), np.array([1.5, -0.3])
    np.testing.assert_allclose(np.array(g(x, p)), np.array(f(x, p)), rtol=1e-15, atol=1e-15)
    library = native.library_path(f)
    assert library.is_file() and cache in library.parents
    assert not [p for p in library.parent.iterdir() if p.name.startswith(".")]
    assert os.listdir(".") == []
    # Cached: loaded without the compiler.
    os.environ["CC"] = "/nonexistent/cc"
    try:
        assert native.compiler() is None
    finally:
        del os.environ["CC"]
    again = native.compiled_function(_function(), progress=lambda text: None)
    assert again.class_name() == "External"


def test_off_by_environment(cache, monkeypatch):
    monkeypatch.setenv("BRIM_NATIVE", "0")
    f = _function()
    assert native.compiled_function(f, build=True) is f
    assert not native.build_in_background(f)


def test_no_compiler_falls_back_with_one_note(cache, monkeypatch):
    monkeypatch.setenv("CC", "/nonexistent/cc")
    notes = []
    f = _function()
    assert native.compiled_function(f, build=True, progress=notes.append) is f
    assert native.compiled_function(f, build=True, progress=notes.append) is f
    assert len(notes) == 1 and "no C compiler" in notes[0] and "virtual machine" in notes[0]
    with pytest.raises(native.NativeError, match="no C compiler"):
        native.compile_function(f)


def test_a_failing_compiler_falls_back(cache, monkeypatch, tmp_path):
    script = tmp_path / "badcc"
    script.write_text("#!/bin/sh\necho 'error: this compiler refuses' >&2\nexit 1\n")
    script.chmod(0o755)
    monkeypatch.setenv("CC", str(script))
    notes = []
    f = _function("refused")
    assert native.compiled_function(f, build=True, progress=notes.append) is f
    assert "failed" in notes[0] and "refuses" in notes[0]
    assert not list((cache / "native").rglob("*.so"))


def test_a_slow_compiler_times_out(cache, monkeypatch, tmp_path):
    script = tmp_path / "slowcc"
    script.write_text('#!/bin/sh\n[ "$1" = --version ] && { echo slowcc 1; exit 0; }\n'
                      "sleep 20\n")
    script.chmod(0o755)
    monkeypatch.setenv("CC", str(script))
    monkeypatch.setenv("BRIM_NATIVE_TIMEOUT", "0.5")
    start = time.perf_counter()
    with pytest.raises(native.NativeError, match="more than 0.5 s"):
        native.compile_function(_function("slow"))
    assert time.perf_counter() - start < 10


@needs_compiler
def test_the_rule_builds_only_when_it_pays(cache):
    f = _function("rule")
    assert native.compiled_function(f, evaluations=100) is f
    assert not native.library_path(f).exists()
    big = _function("big").map(20000)
    built = native.compiled_function(big, evaluations=1e7, progress=lambda text: None)
    assert built.class_name() == "External"


@needs_compiler
def test_building_in_the_background(cache):
    f = _function("later")
    assert native.build_in_background(f)
    assert not native.build_in_background(f)  # one compiler at a time per library
    path = native.library_path(f)
    for _ in range(300):
        if path.is_file():
            break
        time.sleep(0.1)
    assert path.is_file()
    assert native.compiled_function(f).class_name() == "External"
    assert os.listdir(".") == []
