"""SymBRiM's ``symbrim.utilities.testing`` on brim_cli (see `brim_cli.core.testing`)."""

from __future__ import annotations

from brim_cli.core.testing import ON_CI, ignore_point_warnings
from brim_cli.core.testing import assert_described as _test_descriptions
from brim_cli.core.testing import model_of_connection as create_model_of_connection

__all__ = ["ON_CI", "_test_descriptions", "create_model_of_connection",
           "ignore_point_warnings"]
