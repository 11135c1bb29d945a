"""The floors of docs/architecture.md hold: no package imports a floor above it.

import-linter reads every import, those inside functions too, against the layers
contract in pyproject.toml; an import by name (``importlib.import_module``) is
invisible to it, so the lazy tables of the packages' ``__init__.py`` are read here:
each may only point into its own package.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import brim_cli

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = Path(brim_cli.__file__).resolve().parent


def test_the_floors_contract_holds(capsys):
    lint = pytest.importorskip("importlinter.cli")
    code = lint.lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True,
                             no_logo=True)
    report = capsys.readouterr().out
    assert code == 0, f"an import runs up a floor (docs/architecture.md):\n{report}"


def _string_values(node: ast.AST) -> list[str]:
    return [v.value for v in getattr(node, "values", []) if isinstance(v, ast.Constant)
            and isinstance(v.value, str)]


def _lazy_tables() -> list[tuple[Path, str, list[str]]]:
    tables = []
    for init in sorted(PACKAGE.rglob("__init__.py")):
        tree = ast.parse(init.read_text(encoding="utf-8"))
        for node in tree.body:
            if isinstance(node, ast.Assign) and isinstance(node.value, ast.Dict) \
                    and any(isinstance(t, ast.Name) and t.id in ("_LAZY", "_WHERE")
                            for t in node.targets):
                package = ".".join(init.parent.relative_to(PACKAGE.parent).parts)
                tables.append((init, package, _string_values(node.value)))
    return tables


def test_lazy_tables_point_into_their_own_package():
    tables = _lazy_tables()
    assert tables, "no lazy table found: update this test to where they are now"
    for init, package, targets in tables:
        for target in targets:
            # _WHERE holds submodule names relative to the package, _LAZY whole names
            whole = target if target.startswith("brim_cli") else f"{package}.{target}"
            assert whole == package or whole.startswith(package + "."), (
                f"{init.relative_to(PACKAGE.parent)}: the lazy name {target!r} points outside "
                f"{package}")


def test_imports_by_name_are_only_the_lazy_tables():
    tabled = {init for init, _, _ in _lazy_tables()}
    for path in sorted(PACKAGE.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Call):
                name = getattr(node.func, "attr", getattr(node.func, "id", None))
                if name in ("import_module", "__import__"):
                    assert path in tabled, (
                        f"{path.relative_to(PACKAGE.parent)}:{node.lineno}: an import by name; "
                        "import the module (the floors contract then sees it)")
