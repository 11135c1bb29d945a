"""brim_cli.store: the cache folder's stores, ``brim cache info`` and ``clear``, atomic writes."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from brim_cli import store
from brim_cli.cli.main import main

KEY = "0123456789abcdef0123456789abcdef"
OTHER = "fedcba9876543210fedcba9876543210"

# store -> files (relative to the cache folder) and their sizes; nested two and three
# levels deep, so that a size summed one level deep is wrong
FILES = {
    "derivations": {f"{KEY}/numeric.json": 300, f"{KEY}/symbolic.json": 50,
                    f"{OTHER}/numeric.json": 7, f"{OTHER}/deep/er/file.txt": 11},
    "prepared": {f"prepared/{KEY}/prepared-{OTHER}.json": 120,
                 f"prepared/{KEY}/prepared-{KEY}.json": 5,
                 f"prepared/{OTHER}/prepared-{KEY}.json": 9},
    "parameters": {f"parameters/{KEY}.json": 40},
    "casadi": {f"casadi/{KEY}/rhs.casadi": 1000, f"casadi/{KEY}/linearization.casadi": 2000,
               f"casadi/{OTHER}/rhs.casadi": 3},
    "native": {f"native/{KEY}/rhs.so": 4000, f"native/{KEY}/.build-x1/brim_native.c": 77},
}
ENTRIES = {"derivations": 2, "prepared": 3, "parameters": 1, "casadi": 3, "native": 1}


@pytest.fixture()
def cache(tmp_path, monkeypatch) -> Path:
    """A cache folder with entries in every store (and a scratch file in one)."""
    folder = tmp_path / "cache"
    monkeypatch.setenv("BRIM_CACHE_DIR", str(folder))
    for files in FILES.values():
        for name, size in files.items():
            path = folder / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(b"x" * size)
    (folder / ".scratch-of-a-write").mkdir()  # an unfinished write: no store's entry
    return folder


def _info(capsys) -> dict:
    capsys.readouterr()
    assert main(["cache", "info", "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def _tree(folder: Path) -> set[str]:
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()}


def test_the_stores_are_the_five_kinds_of_cached_thing():
    assert list(store.STORES) == ["derivations", "prepared", "parameters", "casadi", "native"]


def test_cache_info_counts_each_store_and_sizes_the_whole_tree(cache, capsys):
    info = _info(capsys)
    assert info["folder"] == str(cache)
    by_name = {s["name"]: s for s in info["stores"]}
    assert list(by_name) == list(store.STORES)
    for name, files in FILES.items():
        assert by_name[name]["entries"] == ENTRIES[name], name
        assert by_name[name]["bytes"] == sum(files.values()), name
    assert by_name["derivations"]["folder"] == str(cache)
    assert by_name["casadi"]["folder"] == str(cache / "casadi")
    every_file = sum(f.stat().st_size for f in cache.rglob("*") if f.is_file())
    assert info["total"] == {"entries": sum(ENTRIES.values()), "bytes": every_file}


def test_cache_info_text_has_a_row_per_store_and_a_total(cache, capsys):
    assert main(["cache", "info"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == f"cache folder {cache}"
    rows = {line.split()[0]: line.split()[1:] for line in lines[1:]}
    assert list(rows) == ["store", *store.STORES, "total"]
    assert rows["casadi"][:3] == ["3", "3.0", "kB"]
    assert rows["parameters"][:3] == ["1", "40", "B"]
    assert rows["total"][0] == str(sum(ENTRIES.values()))


def test_an_empty_or_missing_cache_has_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("BRIM_CACHE_DIR", str(tmp_path / "none"))
    info = _info(capsys)
    assert info["total"] == {"entries": 0, "bytes": 0}
    assert main(["cache", "clear"]) == 0
    assert not (tmp_path / "none").exists()


@pytest.mark.parametrize("name", list(store.STORES))
def test_clear_one_store_clears_only_it(cache, capsys, name):
    before = _tree(cache)
    capsys.readouterr()
    assert main(["cache", "clear", "--store", name]) == 0
    out = capsys.readouterr().out
    assert out == (f"removed {ENTRIES[name]} {'entry' if ENTRIES[name] == 1 else 'entries'} "
                   f"of {name} from {store.STORES[name].folder()}\n")
    assert _tree(cache) == before - set(FILES[name])
    by_name = {s["name"]: s for s in _info(capsys)["stores"]}
    for other, files in FILES.items():
        expected = 0 if other == name else ENTRIES[other]
        assert by_name[other]["entries"] == expected, other


def test_clear_without_a_store_clears_every_store(cache, capsys):
    assert main(["cache", "clear"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [line.split(" of ")[1].split()[0] for line in out] == list(store.STORES)
    assert _info(capsys)["total"] == {"entries": 0, "bytes": 0}
    assert (cache / ".scratch-of-a-write").is_dir()  # another process's write: left alone


def test_an_unknown_store_is_a_usage_error_that_lists_the_stores(cache, capsys):
    before = _tree(cache)
    assert main(["cache", "clear", "--store", "derivation"]) == 2
    err = capsys.readouterr().err
    assert "unknown store 'derivation'" in err
    for name in store.STORES:
        assert name in err
    assert _tree(cache) == before


def test_store_paths_follow_the_layout(cache):
    assert store.DERIVATIONS.path(key=KEY) == cache / KEY
    assert store.PREPARED.path(derivation=KEY, key=OTHER) == (
        cache / "prepared" / KEY / f"prepared-{OTHER}.json")
    assert store.PARAMETERS.path(key=KEY) == cache / "parameters" / f"{KEY}.json"
    assert store.CASADI.path(key=KEY, name="rhs") == cache / "casadi" / KEY / "rhs.casadi"
    assert store.NATIVE.path(key=KEY, name="rhs") == cache / "native" / KEY / "rhs.so"


def test_the_cache_root_rule(monkeypatch, tmp_path):
    monkeypatch.setenv("BRIM_CACHE_DIR", str(tmp_path / "a"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert store.cache_root() == tmp_path / "a"
    monkeypatch.setenv("BRIM_CACHE_DIR", "")
    assert store.cache_root() == tmp_path / "xdg" / "brim_cli"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert store.cache_root() == tmp_path / "home" / ".cache" / "brim_cli"


def test_an_atomic_write_leaves_no_scratch_file(tmp_path):
    target = tmp_path / "sub" / "file.json"
    store.write_text(target, "one")
    store.write_bytes(target, b"two")
    assert target.read_bytes() == b"two"
    assert sorted(p.name for p in target.parent.iterdir()) == ["file.json"]
    assert target.stat().st_mode & 0o777 == 0o600  # mkstemp's, as the caches had it
    store.write_text(target, "three", mode=store.default_file_mode())
    assert target.stat().st_mode & 0o777 == store.default_file_mode()


def test_a_failed_atomic_write_leaves_the_target_as_it_was(tmp_path):
    target = tmp_path / "file.txt"
    target.write_text("old")

    def broken(name: str) -> None:
        Path(name).write_text("half")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        store.write_with(target, broken)
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["file.txt"]
    with pytest.raises(FileNotFoundError):  # parents=False: the folder must be there
        store.write_text(tmp_path / "missing" / "file.txt", "x", parents=False)
    assert [p.name for p in tmp_path.iterdir()] == ["file.txt"]


def test_a_folder_is_replaced_whole_or_not_at_all(tmp_path):
    folder = tmp_path / "entry"
    store.write_folder(folder, {"a.txt": "a", "b.bin": b"b"})
    store.write_folder(folder, {"c.txt": "c"})
    assert sorted(p.name for p in folder.iterdir()) == ["c.txt"]
    with pytest.raises(TypeError):
        store.write_folder(folder, {"d.txt": "d", "e.txt": 5})  # type: ignore[dict-item]
    assert sorted(p.name for p in folder.iterdir()) == ["c.txt"]
    assert [p.name for p in tmp_path.iterdir()] == ["entry"]


def test_a_scratch_folder_is_removed_on_failure(tmp_path):
    with pytest.raises(RuntimeError):
        with store.scratch_folder(tmp_path / "native", ".build-") as scratch:
            (scratch / "partial.so").write_text("x")
            raise RuntimeError("the compiler failed")
    assert list((tmp_path / "native").iterdir()) == []


def test_version_keys_are_stable_within_a_process():
    assert store.source_hash() == store.source_hash()
    assert store.versions()["source"] == store.source_hash()
    assert store.versions()["cache_format"] == str(store.CACHE_FORMAT)
    assert store.installed("json").startswith("json ")
    assert store.installed("no_such_package_anywhere") == "no_such_package_anywhere none\0"


def test_the_parameter_store_round_trips_its_record(tmp_path, monkeypatch):
    import sympy as sm

    from brim_cli.parameters.stored import StoredValues
    from brim_cli.parameters.values import ParameterValues, gravity_given

    monkeypatch.setenv("BRIM_CACHE_DIR", str(tmp_path))
    a, b = sm.symbols("a b")
    values = ParameterValues({a: 2.5})
    values.unavailable = {b: "not measured"}
    stored = StoredValues(store.PARAMETERS.path(key=KEY))
    assert stored.read({"a": a, "b": b}) is None
    stored.write(values, 9.8)
    read, data_set = stored.read({"a": a, "b": b})
    assert dict(read) == {a: 2.5} and read.unavailable == {b: "not measured"}
    assert gravity_given(data_set) == 9.8
    assert len(store.PARAMETERS.entries()) == 1
    assert os.listdir(tmp_path / "parameters") == [f"{KEY}.json"]


def test_staged_outputs_across_file_systems_copy_in_atomically(tmp_path, monkeypatch):
    """StagedOutputs' fallback when its scratch folder is on another file system
    (``os.replace`` fails with EXDEV): a copy beside the target, renamed into place."""
    import errno

    from brim_cli.cli.common import write_outputs

    real, refused = os.replace, []

    def across(source, target):
        if ".partial-" in str(source):  # out of StagedOutputs' scratch folder
            refused.append(target)
            raise OSError(errno.EXDEV, "Invalid cross-device link")
        return real(source, target)

    out = tmp_path / "out"
    out.mkdir()
    (out / "a.txt").write_text("old")
    monkeypatch.setattr(os, "replace", across)
    written = write_outputs(str(out), {"a.txt": "new", "b.txt": b"bytes"})
    assert sorted(written) == [str(out / "a.txt"), str(out / "b.txt")] and len(refused) == 2
    assert (out / "a.txt").read_text() == "new" and (out / "b.txt").read_bytes() == b"bytes"
    assert sorted(p.name for p in out.iterdir()) == ["a.txt", "b.txt"]
    assert (out / "b.txt").stat().st_mode & 0o777 == store.default_file_mode()
