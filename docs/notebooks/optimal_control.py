# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Optimal control: a lane change by direct collocation
#
# Problem 1 of the SymBRiM paper (Stienstra, Brockie and Moore, BMD 2023): the Whipple
# bicycle with the Browser's parameters changes lane by 1 m over 18 m in 3.6 s, driven by
# a rear-wheel torque and steered by a steer torque. The objective weighs the tracking of
# the path against the effort of the inputs. `models/paper_lane_change_1.yaml` holds the
# model and the problem (its `optimization:` section, see the
# [optimal-control guide](../optimal_control.md)); IPOPT solves it inside CasADi.
#
# From the command line this is `brim optimize models/paper_lane_change_1.yaml -o out`;
# here the same steps from Python, with the solution plotted.

# %%
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import brim_cli as bc
from brim_cli.optimal_control.model_file import problem_from_file
from brim_cli.pipeline import open_model

started = time.perf_counter()


def models_folder():
    """The repository's models/ folder, from here or from the installed package."""
    for folder in [Path.cwd(), *Path.cwd().parents, Path(bc.__file__).resolve().parents[1]]:
        if (folder / "models" / "paper_lane_change_1.yaml").is_file():
            return folder / "models"
    raise FileNotFoundError("models/paper_lane_change_1.yaml: run from the repository")


# %% [markdown]
# ## The model and the problem
#
# `open_model` reads, validates and builds the file and derives its equations (cached:
# the second run reads them back). Its model shows as its tree and symbol table.

# %%
model = open_model(models_folder() / "paper_lane_change_1.yaml")
model.built.root

# %% [markdown]
# `problem_from_file` turns the `optimization:` section into an `OptimalControlProblem`
# (180 nodes, backward Euler, the paper's free start) and the initial guess: the file's
# simulation of a coast along the diagonal.

# %%
file_problem = problem_from_file(model)
problem = file_problem.problem
guess = file_problem.make_guess()
print(problem.nodes, "nodes,", problem.collocation, "; free inputs:", problem.free_inputs)
print("guess:", guess.source)

# %% [markdown]
# ## Solving
#
# The progress callback receives each IPOPT iteration: its objective and the largest
# constraint violation.

# %%
solution = problem.solve(guess, progress=lambda k, objective, violation: None)
print(f"{solution.status} ({solution.message}) after {solution.iterations} iterations")
print(f"objective {solution.objective:.4e} (the paper's table: 1.579e-3)")
print("terms:", {name: f"{value:.3e}" for name, value in solution.objective_terms.items()})
print(f"largest violation of the NLP's equations: {solution.max_violation:.1e}")

# %% [markdown]
# ## The solution
#
# The path of the rear contact point against the lane change it tracks
# (`lane_change(bicycle_q1, 7, 11, 1)`: a half cosine from 7 m to 11 m), the roll and
# steer angles, and the two optimal torques.

# %%
x, y = solution.trajectory("bicycle_q1"), solution.trajectory("bicycle_q2")
target = 0.5 * (1 - np.cos(np.pi * np.clip((x - 7) / 4, 0, 1)))

fig, axes = plt.subplots(1, 3, figsize=(13, 3.2))
axes[0].plot(x, target, "k--", label="target")
axes[0].plot(x, y, label="rear contact")
axes[0].set_xlabel("bicycle_q1 [m]")
axes[0].set_ylabel("bicycle_q2 [m]")
axes[0].set_title("path")
axes[0].legend()
for name, label in (("bicycle_q4", "roll"), ("bicycle_q7", "steer")):
    axes[1].plot(solution.t, solution.trajectory(name), label=f"{label} ({name})")
axes[1].set_xlabel("time [s]")
axes[1].set_ylabel("angle [rad]")
axes[1].set_title("roll and steer")
axes[1].legend()
for name in solution.free_inputs:
    axes[2].step(solution.t, solution.trajectory(name), where="pre", label=name)
axes[2].set_xlabel("time [s]")
axes[2].set_ylabel("torque [N m]")
axes[2].set_title("optimal inputs (held over each interval)")
axes[2].legend()
fig.tight_layout()

# %% [markdown]
# IPOPT's convergence: the objective and the largest constraint violation per iteration.

# %%
iterations, objectives, violations = np.array(solution.history).T
fig, ax = plt.subplots(figsize=(6, 3))
ax.semilogy(iterations, objectives, "o-", label="objective")
ax.semilogy(iterations, np.maximum(violations, 1e-16), "s-", label="largest violation")
ax.set_xlabel("IPOPT iteration")
ax.legend()
fig.tight_layout()
assert solution.status == "solved"
print(f"notebook ran in {time.perf_counter() - started:.0f} s")
