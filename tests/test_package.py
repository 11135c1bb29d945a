"""Public names: the tutorial's imports work from brim_cli and from the subpackages."""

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
