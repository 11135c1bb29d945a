"""Rich display in Jupyter: a model's tree and symbols (HTML), equations (LaTeX), the
animation (an inline GIF)."""

from __future__ import annotations

import base64
import io
import subprocess
import sys

import numpy as np
import pytest
import sympy as sm

import brim_cli as bc
from brim_cli.dynamics import form_eoms
from brim_cli.dynamics.latex import latex_name, small

from conftest import G, rolling_disc, whipple, with_gravity


def test_an_undefined_model_shows_its_tree_with_empty_slots():
    bike = whipple("my_bike")
    bike.front_tire = None
    html = bike._repr_html_()
    assert "WhippleBicycleMoore &#x27;my_bike&#x27;" in html
    assert "rear_wheel: <code>KnifeEdgeWheel &#x27;rear_wheel&#x27;</code>" in html
    assert "front_tire: <i>(empty)</i>" in html and "cranks: <i>(empty)</i>" in html
    assert "phases done: none" in html and "define_objects()" in html


def test_a_defined_model_lists_every_symbol_with_description_and_value():
    bike = whipple("my_bike")
    bike.define_all()
    values = bike.get_param_values(bc.load_bicycle("Benchmark"))
    html = bike.to_html(values)
    assert "phases done: connections, objects, kinematics, loads, constraints" in html
    # a load of the tree: the tyre is a connection with the ground and wheel in it
    assert "rear_tire: <code>NonHolonomicTire" in html and "<i>connection</i>" in html
    for symbol in bike.get_all_symbols():  # every parameter, mass and inertia has a row
        assert f"<td>{symbol}</td>" in html, symbol
    radius = bike.rear_wheel.radius
    row = html[html.index(f"<td>{radius}</td>"):].split("</tr>")[0]
    assert "Radius of the wheel." in row and f"<td>{values[radius]:.6g}</td>" in row
    assert "<td>my_bike_q4</td><td>coordinate</td>" in html
    assert "<td>my_bike_u4</td><td>speed</td>" in html


def test_a_symbol_fixed_to_a_number_shows_its_value():
    wheel = bc.KnifeEdgeWheel("wheel")
    wheel.define_connections()
    wheel.define_objects()
    wheel.symbols["r"] = 0.35
    html = wheel.to_html()
    assert "<td>wheel_r</td><td>parameter (fixed)</td><td>wheel</td>" in html
    assert "<td>0.35</td>" in html


def test_the_symbol_table_is_cut_with_a_note():
    bike = whipple("my_bike")
    bike.define_all()
    html = bike.to_html(max_rows=5)
    assert html.count("<tr>") == 6  # the header and five rows
    assert "more symbols" in html and "get_all_symbols()" in html


@pytest.fixture(scope="module")
def disc_eoms():
    disc = rolling_disc()
    return disc, form_eoms(with_gravity(disc, disc.ground))


def test_equations_show_as_latex(disc_eoms):
    disc, eoms = disc_eoms
    latex = eoms._repr_latex_()
    assert latex.startswith("$$\n\\begin{aligned}") and latex.endswith("\\end{aligned}\n$$")
    assert latex.count("\\begin{aligned}") == latex.count("\\end{aligned}") == 1
    for q in eoms.q:  # a kinematic equation per coordinate, with a dot
        assert f"\\dot{{{latex_name(q)}}} &=" in latex
    assert "velocity constraints" in latex and "V &=" in latex
    assert "(t)" not in latex  # dynamic symbols without their argument
    assert latex_name(disc.wheel.radius) in latex


def test_long_equations_are_left_out_with_a_note(disc_eoms):
    _, eoms = disc_eoms
    few = eoms.to_latex(max_lines=4)
    assert few.count("&=") <= 4 and "more equations not shown" in few
    short = eoms.to_latex(max_operations=3)
    assert "long expressions not printed" in short and "more than 3 operations" in short


def test_size_check_stops_early():
    x = sm.Symbol("x")
    expr = sm.Add(*[sm.sin(i * x) for i in range(1, 2000)], evaluate=False)
    assert small(x + 1) and not small(expr, limit=50)


def test_latex_names_subscript_a_trailing_number():
    assert latex_name(sm.Symbol("bike_q4")) == r"\mathrm{bike\_q_{4}}"
    assert latex_name(sm.Symbol("g")) == r"\mathrm{g}"


def test_the_animation_shows_inline_as_a_gif(disc_eoms, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    from brim_cli.simulation import Plotter

    disc, eoms = disc_eoms
    numeric = eoms.compile()
    values = disc.get_param_values(bc.load_bicycle("Benchmark"))
    values[G] = 9.81
    parameters = list(values)
    figure, ax = plt.subplots(subplot_kw={"projection": "3d"}, figsize=(3, 3))
    plotter = Plotter(disc, ax)
    plotter.lambdify_system((numeric.state, numeric.inputs, parameters))
    times = np.linspace(0, 1, 6)
    states = np.zeros((len(numeric.state), len(times)))
    states[0] = times  # the disc moves along x
    animation = plotter.animation_html(times, states, np.zeros((0, len(times))),
                                       [values[s] for s in parameters], dpi=40)
    plt.close(figure)
    html = animation._repr_html_()
    prefix = '<img src="data:image/gif;base64,'
    assert html.startswith(prefix) and html.endswith('" alt="animation"/>')
    gif = base64.b64decode(html[len(prefix):-len('" alt="animation"/>')])
    assert gif == animation.gif and gif[:6] == b"GIF89a"
    image = Image.open(io.BytesIO(gif))
    assert image.n_frames == len(times)
    assert image.info["duration"] == 200  # 5 frames per second, from the times
    animation.save(tmp_path / "disc.gif")
    assert (tmp_path / "disc.gif").read_bytes() == gif


def test_display_modules_import_nothing_heavy():
    code = ("import sys, brim_cli.core.display, brim_cli.dynamics.latex, brim_cli.dynamics.eoms; "
            "heavy = {'matplotlib', 'IPython', 'pandas', 'xarray', 'PIL'} & set(sys.modules); "
            "print(sorted(heavy))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"


def test_the_plain_reprs_stay_short(disc_eoms):
    from brim_cli.simulation.plotter import InlineAnimation

    _, eoms = disc_eoms
    text = repr(eoms)
    assert text.startswith("EquationsOfMotion(") and len(text) < 300
    assert f"{len(eoms.q)} coordinates" in text and f"{len(eoms.bodies)} bodies" in text
    assert repr(InlineAnimation(b"GIF89a" + bytes(1000))) == "InlineAnimation(<GIF of 1006 bytes>)"


def test_compiled_equations_show_their_symbolic_ones(disc_eoms):
    _, eoms = disc_eoms
    numeric = eoms.compile()
    assert numeric._repr_latex_() == eoms.to_latex()
    restored = type(numeric).from_dict(numeric.to_dict())
    assert restored.eoms is None and restored._repr_latex_() is None
