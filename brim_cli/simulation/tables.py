"""The table of a simulation's outputs: the columns of trajectory.csv and its text.

`trajectory_table` evaluates every column at the output times of a
`brim_cli.simulation.simulator.SimulationResult`; `csv_text` writes it.
``brim simulate`` (`brim_cli.simulation.run.write_results`) and the simulation
points of a sweep (`brim_cli.sweeps.work`) write the same table the same way.
"""

from __future__ import annotations

import csv
import io

import numpy as np

from brim_cli.naming import symbol_name
from brim_cli.simulation.simulator import SimulationResult, Simulator

__all__ = ["csv_text", "trajectory_table"]


def trajectory_table(simulator: Simulator, result: SimulationResult
                     ) -> tuple[list[str], np.ndarray]:
    """The columns of trajectory.csv and their values, one row per column.

    The columns are the time, the states, the inputs, the reaction forces (when
    the model has any) and the kinetic and potential energy, each evaluated at
    every output time of ``result``.

    Returns
    -------
    columns : list of str
        The column names (`brim_cli.naming.symbol_name` of each symbol).
    table : numpy.ndarray
        ``(len(columns), len(result.t))``.
    """
    numeric = simulator.numeric
    inputs = simulator.input_history(result.t, result.x)
    p = simulator._p
    columns = ["t", *[symbol_name(s) for s in numeric.state],
               *[symbol_name(r) for r in numeric.inputs]]
    blocks = [result.t[None, :], result.x, inputs]
    if numeric.reactions:
        forces = np.array([numeric.engine.reaction_forces(t, x, r, p)
                           for t, x, r in zip(result.t, result.x.T, inputs.T)]).T
        columns += [symbol_name(r) for r in numeric.reactions]
        blocks.append(forces)
    kinetic = [numeric.kinetic_energy(t, x, r, p) for t, x, r in
               zip(result.t, result.x.T, inputs.T)]
    potential = [numeric.potential_energy(t, x, p, r) for t, x, r in
                 zip(result.t, result.x.T, inputs.T)]
    columns += ["kinetic_energy", "potential_energy"]
    blocks += [np.array([kinetic]), np.array([potential])]
    return columns, np.vstack(blocks)


def csv_text(columns: list[str], table: np.ndarray) -> str:
    """The text of trajectory.csv: a header row, then one row per output time, each
    number as ``repr(float)`` (the shortest text that reads back to the same float).

    Examples
    --------
    >>> import numpy as np
    >>> print(csv_text(["t", "x"], np.array([[0.0, 0.1], [1.0, 1 / 3]])), end="")
    t,x
    0.0,1.0
    0.1,0.3333333333333333
    """
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for row in table.T:
        writer.writerow([repr(float(v)) for v in row])
    return buffer.getvalue()
