"""Public names (the tutorial's imports work from brim_cli and from the subpackages) and
packaging (every import declared, every dependency bounded and pinned for CI)."""

from __future__ import annotations

import importlib

import brim_cli

SUBPACKAGES = ["brim_cli.core", "brim_cli.bicycle", "brim_cli.rider", "brim_cli.brim",
               "brim_cli.other", "brim_cli.parameters",
               "brim_cli.dynamics", "brim_cli.simulation"]


def test_every_public_class_is_also_in_a_subpackage():
    homes = {name: pkg for pkg in SUBPACKAGES
             for name in importlib.import_module(pkg).__all__}
    for name in brim_cli.__all__:
        if name.startswith("__"):
            continue
        assert name in homes, f"{name} is not exported by a subpackage"
        assert getattr(importlib.import_module(homes[name]), name) is getattr(brim_cli, name)


def test_tutorial_bicycle_names():
    from brim_cli.bicycle import RigidRearFrameMoore, WhippleBicycleMoore  # noqa: F401

    for name in ("WhippleBicycle", "RigidRearFrame", "RigidFrontFrame", "KnifeEdgeWheel",
                 "NonHolonomicTire", "FlatGround", "SuspensionRigidFrontFrame",
                 "RigidRearFrameMoore", "WhippleBicycleMoore"):
        assert hasattr(brim_cli, name)


def test_all_lists_only_existing_names():
    for pkg in ["brim_cli", *SUBPACKAGES]:
        module = importlib.import_module(pkg)
        for name in module.__all__:
            assert hasattr(module, name), (pkg, name)


# Packaging: every import is declared, every dependency bounded ----------------------------
def _project() -> dict:
    import tomllib
    from pathlib import Path

    with open(Path(__file__).resolve().parents[1] / "pyproject.toml", "rb") as file:
        return tomllib.load(file)["project"]


def _name(requirement: str) -> str:
    import re

    name = re.match(r"[A-Za-z0-9][A-Za-z0-9._-]*", requirement).group(0)
    return re.sub(r"[-_.]+", "-", name).lower()


def _third_party_imports() -> dict[str, list[str]]:
    """Top-level module -> the files of brim_cli that import it (in functions too)."""
    import ast
    import sys
    from pathlib import Path

    root = Path(brim_cli.__file__).parent
    found: dict[str, list[str]] = {}
    for path in sorted(root.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.partition(".")[0]
                if top not in sys.stdlib_module_names and top not in ("brim_cli",
                                                                       "__future__"):
                    found.setdefault(top, []).append(str(path.relative_to(root.parent)))
    return found


def test_every_third_party_import_is_declared():
    from importlib.metadata import packages_distributions

    project = _project()
    declared = {_name(r) for r in project["dependencies"]}
    extras = {_name(r) for group in project["optional-dependencies"].values() for r in group}
    providers = packages_distributions()
    imports = _third_party_imports()
    assert {"sympy", "rich", "PIL", "yeadon", "typer"} <= set(imports)  # the walk works
    undeclared = {}
    for module, files in imports.items():
        distributions = {_name(d) for d in providers.get(module, [module])}
        if not distributions & (declared | extras):
            undeclared[module] = (sorted(distributions), files[:3])
    assert not undeclared, f"imported but not in pyproject.toml: {undeclared}"


def test_every_dependency_has_lower_and_upper_bounds():
    for requirement in _project()["dependencies"]:
        assert ">=" in requirement and "<" in requirement.replace("<=", ""), requirement


def test_constraints_pin_every_declared_dependency():
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "constraints.txt").read_text()
    pins = {_name(line.split("==")[0]): line.split("==")[1] for line in text.splitlines()
            if line.strip() and not line.startswith("#")}
    project = _project()
    for requirement in [*project["dependencies"],
                        *(r for group in project["optional-dependencies"].values()
                          for r in group)]:
        assert _name(requirement) in pins, requirement
        # packaging comes with pytest
        from packaging.requirements import Requirement

        pinned = pins[_name(requirement)]
        assert Requirement(requirement).specifier.contains(pinned, prereleases=True), \
            f"constraints.txt pins {pinned}, outside {requirement}"
