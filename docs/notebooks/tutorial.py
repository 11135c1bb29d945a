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
# # Building bicycle-rider models: the SymBRiM tutorial with brim_cli
#
# The SymBRiM tutorial, cell by cell, with `brim_cli`: the Carvallo-Whipple bicycle in
# Moore's convention, a bicycle with fork suspension extended by an upper-body rider with
# elbow torques, both parametrized from the bundled measurements of the Batavus Browser
# and rider Jason, simulated with the tutorial's roll-rate steering controller and
# animated. At the end, the same bicycle from its model file.
#
# A model, its equations and its animation show themselves in the notebook: the last
# expression of a cell is displayed as HTML (a model's tree and symbol table), LaTeX
# (the equations of motion) or an inline animation.

# %%
import time

import matplotlib.pyplot as plt
import numpy as np
import sympy as sm
import sympy.physics.mechanics as me

import brim_cli as bc
from brim_cli.dynamics import form_eoms

started = time.perf_counter()

# %% [markdown]
# ## The default bicycle
#
# `WhippleBicycle` gives Moore's convention by default. Every component has a unique
# name: the names prefix the symbols.

# %%
bicycle_def = bc.WhippleBicycle("my_bike")
assert type(bicycle_def) is bc.WhippleBicycleMoore
bicycle_def.rear_frame = bc.RigidRearFrame.from_convention("moore", "rear_frame")
assert type(bicycle_def.rear_frame) is bc.RigidRearFrameMoore
bicycle_def.rear_wheel = bc.KnifeEdgeWheel("rear_wheel")
bicycle_def.rear_tire = bc.NonHolonomicTire("rear_tire")
bicycle_def.ground = bc.FlatGround("ground")
bicycle_def.front_frame = bc.RigidFrontFrame("front_frame")
bicycle_def.front_wheel = bc.KnifeEdgeWheel("front_wheel")
bicycle_def.front_tire = bc.NonHolonomicTire("front_tire")
assert len(bicycle_def.submodels) == 5
assert len(bicycle_def.connections) == 2
bicycle_def

# %% [markdown]
# `define_all()` runs five phases in order: connections, objects, kinematics, loads and
# constraints. Running them one by one lets us intervene, here to rename the wheel radii
# after the symbols exist and before the kinematics use them.

# %%
bicycle_def.define_connections()
bicycle_def.define_objects()
print(bicycle_def.rear_wheel.radius, bicycle_def.front_wheel.radius)
bicycle_def.rear_wheel.symbols["r"] = sm.Symbol("Rr")
bicycle_def.front_wheel.symbols["r"] = sm.Symbol("Rf")
print(bicycle_def.rear_wheel.radius, bicycle_def.front_wheel.radius)
bicycle_def.define_kinematics()
bicycle_def.define_loads()
bicycle_def.define_constraints()

# %% [markdown]
# The model exports a `sympy.physics.mechanics.System`; gravity, a lateral disturbance
# at the saddle and a steer torque are added to it.

# %%
system_def = bicycle_def.to_system()
normal = bicycle_def.ground.get_normal(bicycle_def.ground.origin)
g = sm.symbols("g")
disturbance, steer_torque = me.dynamicsymbols("disturbance steer_torque")
system_def.apply_uniform_gravity(-g * normal)
system_def.add_loads(me.Force(bicycle_def.rear_frame.saddle.point,
                              disturbance * bicycle_def.rear_frame.wheel_hub.axis))
system_def.add_actuators(me.TorqueActuator(
    steer_torque, bicycle_def.rear_frame.steer_hub.axis,
    bicycle_def.rear_frame.steer_hub.frame, bicycle_def.front_frame.steer_hub.frame))
system_def.validate_system()
print("independent coordinates:", system_def.q_ind.T)
print("dependent coordinates:", system_def.q_dep.T)
print("independent speeds:", system_def.u_ind.T)

# %% [markdown]
# ## Equations of motion
#
# `form_eoms` forms the kinematic equations, the constraints and, per body and load, the
# small pieces the mass matrix and forcing are assembled from numerically (the
# constraints are eliminated in generated code, not symbolically). Displayed, they show
# as LaTeX; long expressions are left out with a note.

# %%
eoms_def = form_eoms(system_def)
eoms_def

# %%
numeric_def = eoms_def.compile()
print(len(numeric_def.state), "states:", [str(s) for s in numeric_def.state])

# %% [markdown]
# ## Fork suspension and an upper-body rider
#
# A bicycle with a `SuspensionRigidFrontFrame`, and a rider with a planar pelvis and
# torso, flexion-rotation shoulders and pin elbows with a torque each, on a fixed seat
# with the hands on the grips.

# %%
bicycle = bc.WhippleBicycle("bicycle")
bicycle.ground = bc.FlatGround("ground")
bicycle.rear_wheel = bc.KnifeEdgeWheel("rear_wheel")
bicycle.rear_frame = bc.RigidRearFrame("rear_frame")
bicycle.front_frame = bc.SuspensionRigidFrontFrame("front_frame")
bicycle.front_wheel = bc.KnifeEdgeWheel("front_wheel")
bicycle.rear_tire = bc.NonHolonomicTire("rear_tire")
bicycle.front_tire = bc.NonHolonomicTire("front_tire")

rider = bc.Rider("rider")
rider.pelvis = bc.PlanarPelvis("pelvis")
rider.torso = bc.PlanarTorso("torso")
rider.left_arm = bc.PinElbowStickLeftArm("left_arm")
rider.right_arm = bc.PinElbowStickRightArm("right_arm")
rider.sacrum = bc.FixedSacrum("sacrum")
rider.left_shoulder = bc.FlexRotLeftShoulder("left_shoulder")
rider.right_shoulder = bc.FlexRotRightShoulder("right_shoulder")

bicycle_rider = bc.BicycleRider("bicycle_rider")
bicycle_rider.bicycle = bicycle
bicycle_rider.rider = rider
bicycle_rider.seat = bc.FixedSeat("seat")
bicycle_rider.hand_grips = bc.HolonomicHandGrips("hand_grips")

left_arm_lg = bc.PinElbowTorque("left_elbow")
rider.left_arm.add_load_groups(left_arm_lg)
right_arm_lg = bc.PinElbowTorque("right_elbow")
rider.right_arm.add_load_groups(right_arm_lg)

bicycle_rider.define_connections()
bicycle_rider.define_objects()
bicycle_rider.seat.symbols["yaw"] = 0
bicycle_rider.seat.symbols["roll"] = 0
bicycle_rider.define_kinematics()
bicycle_rider.define_loads()
bicycle_rider.define_constraints()

system_br = bicycle_rider.to_system()
system_br.apply_uniform_gravity(-g * bicycle.ground.get_normal(bicycle.ground.origin))
system_br.add_loads(me.Force(bicycle.rear_frame.saddle.point,
                             disturbance * bicycle.rear_frame.wheel_hub.axis))
system_br.validate_system()
print(len(system_br.q), "coordinates,", len(system_br.u), "speeds,",
      len(system_br.holonomic_constraints), "holonomic and",
      len(system_br.nonholonomic_constraints), "nonholonomic constraints")

# %% [markdown]
# ## Parameters
#
# The Browser and Jason are bundled (no download); the rider's body comes from yeadon.
# `get_param_values` maps the measurements to the symbols; `get_all_symbols` says which
# symbols need a value, and `get_description` what each one is.

# %%
bike_params = bc.load_bicycle("Browser", rider="Jason")
constants_def = bicycle_def.get_param_values(bike_params)
constants_def[g] = 9.81
assert bicycle_def.get_all_symbols().difference(constants_def) == set()

constants_br = bicycle_rider.get_param_values(bike_params)
missing_symbols = bicycle_rider.get_all_symbols().difference(constants_br)
for sym in sorted(missing_symbols, key=str):
    print(f"{sym} - {bicycle_rider.get_description(sym)}")

# %% [markdown]
# The six symbols the tutorial lists: the suspension's stiffness, damping and offset, the
# seat pitch and the two elbow torques (inputs). Give the constants a value:

# %%
front = bicycle.front_frame
constants_br.update({front.symbols["d9"]: constants_br[front.symbols["d3"]],
                     front.symbols["k"]: 19.4e3, front.symbols["c"]: 9e3,
                     bicycle_rider.seat.symbols["pitch"]: -0.7, g: 9.81})

# %% [markdown]
# The model's display is its tree and every symbol with its description; `to_html`
# adds the values (here the bicycle-rider's, first rows only).

# %%
from IPython.display import HTML

HTML(bicycle_rider.to_html(constants_br, max_rows=25))

# %% [markdown]
# ## Simulating the Whipple bicycle
#
# The `Simulator` takes the system, the constants, initial conditions (a guess for the
# dependent pitch) and the inputs as functions of `(t, x)`. The tutorial's controller
# steers against the roll rate, saturated at 10 N m, while a growing sinusoidal force
# pushes the saddle sideways.

# %%
from brim_cli import Simulator

sim_def = Simulator(system_def)
sim_def.constants = constants_def
sim_def.initial_conditions = {
    **{xi: 0.0 for xi in system_def.q.col_join(system_def.u)},
    bicycle_def.q[4]: 0.314,  # guess of the pitch
    bicycle_def.u[5]: -3.0 / constants_def[bicycle_def.rear_wheel.radius],
}
roll_rate_idx = len(system_def.q) + system_def.u[:].index(bicycle_def.u[3])
max_roll_rate, max_torque = 0.2, 10
sim_def.inputs = {
    disturbance: lambda t, x: (30 + 30 * t) * np.sin(t * 2 * np.pi),
    steer_torque: lambda t, x: -max_torque * max(-1, min(x[roll_rate_idx] / max_roll_rate, 1)),
}
sim_def.initialize()
sim_def.solve(np.arange(0, 2.5, 0.01))
print(sim_def.t[-1], sim_def.x.shape)


# %%
def state_row(sim, system, symbol):
    """A coordinate or speed of a simulation, by its symbol."""
    return sim.x[list(system.q[:] + system.u[:]).index(symbol)]


fig, axes = plt.subplots(1, 3, figsize=(12, 3), sharex=True)
for ax, symbol in zip(axes[:2], (bicycle_def.q[3], bicycle_def.q[6])):
    ax.plot(sim_def.t, state_row(sim_def, system_def, symbol))
    ax.set_title(bicycle_def.get_description(symbol), fontsize=9)
    ax.set_ylabel(f"{symbol.func.__name__} [rad]")
torque = [sim_def.inputs[steer_torque](t, x) for t, x in zip(sim_def.t, sim_def.x.T)]
axes[2].plot(sim_def.t, torque)
axes[2].set_title("steer torque", fontsize=9)
axes[2].set_ylabel("steer_torque [N m]")
for ax in axes:
    ax.set_xlabel("time [s]")
fig.tight_layout()

# %% [markdown]
# ## Simulating the bicycle-rider
#
# The same disturbance; the rider steers through the elbow torques with the same
# roll-rate feedback.

# %%
sim_br = Simulator(system_br)
sim_br.constants = constants_br
sim_br.initial_conditions = {
    **{xi: 0.0 for xi in system_br.q.col_join(system_br.u)},
    bicycle.q[4]: 0.314,
    bicycle.u[5]: -3.0 / constants_br[bicycle.rear_wheel.radius],
    rider.left_arm.q[0]: 0.7, rider.right_arm.q[0]: 0.7,
    rider.left_shoulder.q[0]: 0.5, rider.right_shoulder.q[0]: 0.5,
    rider.left_shoulder.q[1]: -0.6,
    bicycle.u[3]: 0.3,
}
roll_rate_idx_br = len(system_br.q) + system_br.u[:].index(bicycle.u[3])


def excitation(x):
    return max(-1, min(x[roll_rate_idx_br] / max_roll_rate, 1))


sim_br.inputs = {
    disturbance: lambda t, x: (30 + 30 * t) * np.sin(t * 2 * np.pi),
    left_arm_lg.symbols["T"]: lambda t, x: -max_torque * excitation(x),
    right_arm_lg.symbols["T"]: lambda t, x: max_torque * excitation(x),
}
sim_br.initialize()
sim_br.solve(np.arange(0, 2.5, 0.01))

fig, ax = plt.subplots(figsize=(6, 3))
for symbol in (bicycle.q[3], bicycle.q[6], rider.left_arm.q[0]):
    ax.plot(sim_br.t, state_row(sim_br, system_br, symbol), label=symbol.func.__name__)
ax.set_xlabel("time [s]")
ax.set_ylabel("angle [rad]")
ax.legend()
fig.tight_layout()

# %% [markdown]
# ## Animation
#
# The `Plotter` draws what each component says it looks like (frames as sticks, wheels
# as circles, rider segments). `animation_html` draws every frame once and returns an
# inline GIF, which needs no JavaScript (it also shows on GitHub and in the docs site);
# `.save("bicycle_rider.gif")` writes it.

# %%
from brim_cli import Plotter

p, p_vals = zip(*sim_br.constants.items())
fps = 15
frames = np.arange(0, sim_br.t[-1], 1 / fps)
states = np.array([np.interp(frames, sim_br.t, row) for row in sim_br.x])
inputs = np.array([[f(t, x) for t, x in zip(frames, states.T)]
                   for f in sim_br.inputs.values()])

fig = plt.figure(figsize=(5, 5))
ax = fig.add_subplot(projection="3d")
plotter = Plotter.from_model(bicycle_rider, ax=ax)
max_disturbance = np.abs(inputs[tuple(sim_br.inputs).index(disturbance)]).max()
plotter.add_vector(disturbance * bicycle.rear_frame.wheel_hub.axis / max_disturbance,
                   bicycle.rear_frame.saddle.point, name="disturbance", color="r")
plotter.lambdify_system((system_br.q[:] + system_br.u[:], sim_br.inputs.keys(), p))
half = 1.5  # the camera follows the bicycle, 1.5 m to each side
plotter.ground_grid((-2, 10), (-3, 3))
ax.set_zlim(0.05, -2 * half + 0.05)  # z points down: the ground at the bottom
ax.set_box_aspect((1, 1, 1), zoom=1.3)
ax.view_init(19, 14)
ax.set_axis_off()
fig.subplots_adjust(left=0, right=1, bottom=0, top=1)
animation = plotter.animation_html(frames, states, inputs, p_vals, follow=half, dpi=60)
plt.close(fig)
animation

# %% [markdown]
# ## The same bicycle from its model file
#
# `models/whipple_tutorial.yaml` holds the default bicycle, its loads, the Browser with
# Jason and the simulation (duration, initial speed, the controllers) as data. From
# Python, `brim_cli.pipeline.open_model` reads, validates, builds and derives it (the
# equations are cached), and `brim_cli.simulation.run.prepare` sets up its simulation:
# what `brim simulate models/whipple_tutorial.yaml -o out` does, without the files.

# %%
from pathlib import Path

from brim_cli.pipeline import open_model
from brim_cli.simulation.run import prepare


def models_folder():
    """The repository's models/ folder, from here or from the installed package."""
    for folder in [Path.cwd(), *Path.cwd().parents, Path(bc.__file__).resolve().parents[1]]:
        if (folder / "models" / "whipple_tutorial.yaml").is_file():
            return folder / "models"
    raise FileNotFoundError("models/whipple_tutorial.yaml: run from the repository")


model = open_model(models_folder() / "whipple_tutorial.yaml")
run = prepare(model)
result = run.solve()
print(result.status, f"{result.t[-1]:.2f} s,", result.x.shape[0], "states")
model.built.root

# %% [markdown]
# The file's controller is the tutorial's (a proportional roll-rate feedback of gain -50
# saturated at 10 N m), so the two routes give the same roll angle:

# %%
names = [str(s) for s in model.numeric.state]
roll_file = result.x[names.index(str(bicycle_def.q[3]))]
roll_python = state_row(sim_def, system_def, bicycle_def.q[3])
n = min(len(roll_file), len(roll_python))
print(f"largest difference of the roll angle: {np.abs(roll_file[:n] - roll_python[:n]).max():.2e} rad")
fig, ax = plt.subplots(figsize=(6, 3))
ax.plot(sim_def.t, roll_python, label="Python")
ax.plot(result.t, roll_file, "--", label="model file")
ax.set_xlabel("time [s]")
ax.set_ylabel("my_bike_q4 [rad]")
ax.legend()
fig.tight_layout()

# %% [markdown]
# ## Labelled results
#
# A result knows its signals' names, units and descriptions: `to_xarray()` gives a dataset
# along `time` with CF attributes (`units`, `long_name`), `to_dataframe()` a table; a
# notebook shows the result itself as a summary. `brim simulate` writes the same dataset as
# `trajectory.nc` (and `trajectory.mat` for MATLAB).

# %%
result

# %%
ds = result.to_xarray()
print(ds["my_bike_q4"].attrs)
ds

# %%
fig, ax = plt.subplots(figsize=(6, 3))
ds["my_bike_q4"].plot(ax=ax)  # xarray labels the axes from long_name and units
fig.tight_layout()
result.to_dataframe().head()

# %%
print(f"notebook ran in {time.perf_counter() - started:.0f} s")
