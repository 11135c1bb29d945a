"""Parameter sweeps: many eigenvalue computations or simulations of one derived model.

`plan_sweep` turns a model file's ``sweep:`` section into points, `SweepPayload`
is what workers need (numbers and generated code, no model tree), and
`run_sweep` computes the points in local worker processes or on a Dask
cluster, resumably. Derive once; fan out only numbers.
"""

from brim_cli.sweeps.points import Point, SweepPlan, plan_sweep
from brim_cli.sweeps.runner import (
    SweepError, SweepOutcome, manifest_for, read_results, run_sweep)
from brim_cli.sweeps.work import SweepPayload, payload_for, run_point

__all__ = ["Point", "SweepError", "SweepOutcome", "SweepPayload", "SweepPlan", "manifest_for",
           "payload_for", "plan_sweep", "read_results", "run_point", "run_sweep"]
