"""The 3D plotter: tutorial cell 26 with brim_cli, checked against the geometry."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import sympy.physics.mechanics as me  # noqa: E402

from brim_cli.simulation import Plotter, Simulator  # noqa: E402
from brim_cli.simulation.plotter import Circle, Line  # noqa: E402

from conftest import G, tutorial_whipple  # noqa: E402


@pytest.fixture(scope="module")
def rolled_bicycle(browser_jason):
    """The tutorial bicycle, rolled 0.2 rad, steered 0.1 rad, with a disturbance force."""
    bike = tutorial_whipple()
    system = bike.to_system()
    disturbance = me.dynamicsymbols("disturbance")
    system.apply_uniform_gravity(-G * bike.ground.get_normal(bike.ground.origin))
    system.add_loads(me.Force(bike.rear_frame.saddle.point,
                              disturbance * bike.rear_frame.wheel_hub.axis))
    constants = bike.get_param_values(browser_jason)
    constants[G] = 9.81
    sim = Simulator(system)
    sim.constants = constants
    sim.initial_conditions = {bike.q[3]: 0.2, bike.q[4]: 0.314, bike.q[6]: 0.1}
    sim.inputs = {disturbance: lambda t, x: 50.0}
    sim.initialize()
    return bike, system, sim, disturbance


def _plotter(rolled_bicycle):
    bike, system, sim, disturbance = rolled_bicycle
    fig, ax = plt.subplots(subplot_kw={"projection": "3d"}, figsize=(4, 4))
    plotter = Plotter.from_model(bike, ax=ax)
    plotter.add_vector(disturbance * bike.rear_frame.wheel_hub.axis / 50.0,
                       bike.rear_frame.saddle.point, name="disturbance", color="r")
    p, p_vals = zip(*sim.constants.items())
    plotter.lambdify_system((system.q[:] + system.u[:], sim.inputs.keys(), p))
    plotter.evaluate_system(sim.x0, [50.0], p_vals)
    return plotter, p_vals


def test_cell_26_draws_frames_wheels_and_the_vector(rolled_bicycle):
    bike, _, sim, _ = rolled_bicycle
    plotter, _ = _plotter(rolled_bicycle)
    artists = plotter.plot()
    kinds = [type(item) for item in plotter.items]
    assert kinds.count(Circle) == 2 and kinds.count(Line) >= 2
    lines = [a for a in artists if isinstance(a, matplotlib.lines.Line2D)]
    assert len(lines) == len(plotter.items)
    assert any(getattr(a, "get_text", lambda: "")() == "disturbance" for a in artists)
    plt.close(plotter.ax.figure)


def test_drawn_wheels_and_vector_are_where_the_geometry_puts_them(rolled_bicycle):
    bike, _, sim, _ = rolled_bicycle
    plotter, _ = _plotter(rolled_bicycle)
    polylines, arrows = plotter._geometry()
    rear = polylines[[i for i, item in enumerate(plotter.items)
                      if isinstance(item, Circle)][0]]
    centre = rear[:-1].mean(axis=0)  # evenly spaced points on a circle average to its centre
    radius = sim.constants[bike.rear_wheel.radius]
    roll = sim.x0[sim.numeric.state.index(bike.q[3])]
    # A knife-edge wheel rolled by phi on flat ground: centre r cos(phi) above the ground
    # (z points down), every drawn point r from the centre.
    assert centre[2] == pytest.approx(-radius * np.cos(roll), abs=1e-12)
    assert np.linalg.norm(rear - centre, axis=1) == pytest.approx(radius, abs=1e-12)
    assert np.max(rear[:, 2]) == pytest.approx(0.0, abs=radius * (1 - np.cos(np.pi / 36)))
    (start, vector), = arrows
    assert np.linalg.norm(vector) == pytest.approx(1.0, abs=1e-12)  # 50 N / 50
    assert start[2] < -0.5  # the saddle is above the ground
    plt.close(plotter.ax.figure)


def test_animation_saves_one_frame_per_time(rolled_bicycle, tmp_path):
    from matplotlib.animation import PillowWriter
    from PIL import Image

    _, _, sim, _ = rolled_bicycle
    plotter, p_vals = _plotter(rolled_bicycle)
    plotter.ground_grid((-1, 2), (-1, 1))
    result = sim.solve(np.linspace(0, 0.2, 21))
    times = [0.0, 0.1, 0.2]
    animation = plotter.animate(
        lambda t: (result.x[:, int(round(t / 0.01))], [50.0], p_vals), frames=times,
        follow=1.5)
    path = tmp_path / "bike.gif"
    animation.save(path, writer=PillowWriter(fps=10), dpi=40)
    with Image.open(path) as image:
        assert image.n_frames == len(times)
    assert plotter._label.get_text() == "t =  0.20 s"
    plt.close(plotter.ax.figure)


def test_evaluate_before_lambdify_says_what_to_do(rolled_bicycle):
    bike = rolled_bicycle[0]
    plotter = Plotter(bike)
    with pytest.raises(RuntimeError, match="lambdify_system"):
        plotter.evaluate_system([], [], [])
    plt.close(plotter.ax.figure)


def test_all_frames_at_once_agree_with_one_state_at_a_time(rolled_bicycle):
    _, _, sim, _ = rolled_bicycle
    plotter, p_vals = _plotter(rolled_bicycle)
    result = sim.solve(np.linspace(0, 0.2, 5))
    inputs = np.full((1, result.x.shape[1]), 50.0)
    batched = plotter.evaluate_frames(result.x, inputs, p_vals)
    for k, x in enumerate(result.x.T):
        plotter.evaluate_system(x, [50.0], p_vals)
        assert batched[:, k] == pytest.approx(plotter._values, abs=1e-12)
    plt.close(plotter.ax.figure)


def test_frames_move_the_same_lines_and_make_a_gif(rolled_bicycle, tmp_path):
    from PIL import Image

    from brim_cli.simulation.plotter import write_gif

    _, _, sim, _ = rolled_bicycle
    plotter, p_vals = _plotter(rolled_bicycle)
    first = plotter.plot()
    result = sim.solve(np.linspace(0, 0.2, 3))
    frames = list(plotter.render_frames([0.0, 0.1, 0.2], result.x, np.full((1, 3), 50.0),
                                        p_vals, follow=1.5, dpi=40))
    lines = [a for a in plotter._artists if isinstance(a, matplotlib.lines.Line2D)]
    assert lines == [a for a in first if isinstance(a, matplotlib.lines.Line2D)]
    assert len(frames) == 3 and frames[0].shape == (160, 160, 3)
    assert plotter._label.get_text() == "t =  0.20 s"
    write_gif(tmp_path / "bike.gif", frames, fps=10)
    with Image.open(tmp_path / "bike.gif") as image:
        assert image.n_frames == 3
        image.seek(2)
        drawn = np.asarray(image.convert("RGB"), dtype=int)
    error = np.abs(drawn - frames[2]).max(axis=-1)  # one palette for all frames
    assert error.mean() < 5
    plt.close(plotter.ax.figure)
