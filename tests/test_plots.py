"""The figures of ``brim simulate``: titles, order, formats, angles and the new kinds."""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from brim_cli.cli.main import main
from brim_cli.naming import symbol_name
from brim_cli.simulation.figures import PlotOptions, panel_title, reader_order

MODELS = Path(__file__).resolve().parents[1] / "models"
CAPTURED: dict[str, list[dict]] = {}


@dataclass(frozen=True)
class Capturing(PlotOptions):
    """PlotOptions that also keep what each figure shows (titles, labels, data)."""

    def save(self, figure, path):
        CAPTURED[Path(path).name] = [
            {"title": ax.get_title(), "ylabel": ax.get_ylabel(), "xlabel": ax.get_xlabel(),
             "lines": [(np.asarray(line.get_xdata(), float),
                        np.asarray(line.get_ydata(), float), line.get_label())
                       for line in ax.lines]}
            for ax in figure.axes if ax.axison]
        super().save(figure, path)


@pytest.fixture(scope="module")
def whipple_run():
    """The tutorial's Whipple bicycle, 1 s: its prepared run and trajectory table."""
    from brim_cli.model_files.derive import derive
    from brim_cli.pipeline import build_model, load_model_file
    from brim_cli.simulation.run import prepare
    from brim_cli.simulation.tables import trajectory_table

    run = prepare(derive(build_model(load_model_file(MODELS / "whipple_tutorial.yaml"))))
    result = run.solve(1.0)
    assert result.complete
    columns, table = trajectory_table(run.simulator, result)
    return run, result, columns, table


def draw(run_columns_table, folder, options):
    from brim_cli.simulation.plots import simulation_figures

    run, _, columns, table = run_columns_table
    CAPTURED.clear()
    titles: dict[str, list[str]] = {}
    files = simulation_figures(folder, columns, table, run, options, titles)
    return files, titles


# Rules ---------------------------------------------------------------------------------
def test_reader_order_sorts_by_index_not_by_solver_order():
    solver = ["my_bike_q1", "my_bike_q2", "my_bike_q3", "my_bike_q4", "my_bike_q6",
              "my_bike_q7", "my_bike_q8", "my_bike_q5"]
    assert reader_order(solver) == [f"my_bike_q{i}" for i in range(1, 9)]
    # groups keep their first appearance, numbers compare as numbers, others follow
    assert reader_order(["b_q10", "arm_q_flexion", "rider_q2", "b_q9", "rider_q1"]) == \
        ["b_q9", "b_q10", "rider_q1", "rider_q2", "arm_q_flexion"]


def test_plot_options_refuse_what_they_do_not_know():
    for bad in ({"format": "jpg"}, {"angles": "grad"}, {"dpi": 0}, {"dpi": 1.5},
                {"dpi": True}):
        with pytest.raises(ValueError, match="must be"):
            PlotOptions(**bad)


# The figures of a simulation ---------------------------------------------------------------
def test_titles_come_from_the_descriptions_in_index_order(whipple_run, tmp_path):
    run, *_ = whipple_run
    files, titles = draw(whipple_run, tmp_path, Capturing())
    assert files == ["coordinates.png", "speeds.png", "inputs.png", "energy.png",
                     "residual.png", "ground_track.png"]
    numeric, model = run.simulator.numeric, run.model
    coordinates = titles["coordinates.png"]
    # every coordinate once, by index: q1 ... q8 (the solver puts q5 last)
    assert [re.search(r"\((q\d+)\)$", t).group(1) for t in coordinates] == \
        [f"q{i}" for i in range(1, 9)]
    assert [symbol_name(s) for s in numeric.q][-1] == "my_bike_q5"
    for title in coordinates:
        name = "my_bike_" + re.search(r"\((q\d+)\)$", title).group(1)
        symbol = next(s for s in numeric.q if symbol_name(s) == name)
        first_words = " ".join(model.describe(symbol).split()[:3]).lower()
        assert " ".join(title.split()).startswith(first_words), (title, first_words)
        assert "my_bike_" not in title
    assert "roll angle of the rear frame (q4)" in coordinates
    assert "rate of the roll angle of the rear frame (u4)" in titles["speeds.png"]
    # what the PNG shows is what was returned
    assert [p["title"] for p in CAPTURED["coordinates.png"]] == coordinates
    assert {p["ylabel"] for p in CAPTURED["coordinates.png"]} == {"[m]", "[rad]"}


def test_the_files_have_the_format_and_resolution_asked_for(whipple_run, tmp_path):
    from PIL import Image

    files, _ = draw(whipple_run, tmp_path / "png", PlotOptions(dpi=100))
    with Image.open(tmp_path / "png" / "coordinates.png") as image:
        assert image.format == "PNG" and image.size[0] == 4 * 320  # four 3.2 in panels
    files, _ = draw(whipple_run, tmp_path / "svg", PlotOptions(format="svg"))
    assert files and all(f.endswith(".svg") for f in files)
    for name in files:
        head = (tmp_path / "svg" / name).read_text(encoding="utf-8")[:400]
        assert "<svg" in head
    files, _ = draw(whipple_run, tmp_path / "pdf", PlotOptions(format="pdf"))
    assert all(f.endswith(".pdf") for f in files)
    assert all((tmp_path / "pdf" / f).read_bytes()[:5] == b"%PDF-" for f in files)


def test_angles_in_degrees_scale_angle_signals_by_180_over_pi(whipple_run, tmp_path):
    draw(whipple_run, tmp_path / "rad", Capturing())
    radians = {name: panels for name, panels in CAPTURED.items()}
    draw(whipple_run, tmp_path / "deg", Capturing(angles="deg"))
    degrees = CAPTURED
    checked = set()
    for name in ("coordinates.png", "speeds.png"):
        for rad, deg in zip(radians[name], degrees[name]):
            assert rad["title"] == deg["title"]
            y_rad, y_deg = rad["lines"][0][1], deg["lines"][0][1]
            if rad["ylabel"] in ("[rad]", "[rad/s]"):
                assert deg["ylabel"] == rad["ylabel"].replace("rad", "deg")
                np.testing.assert_allclose(y_deg, y_rad * 180 / math.pi, rtol=1e-12)
                checked.add(rad["ylabel"])
            else:  # positions and rates of translation stay in m and m/s
                assert deg["ylabel"] == rad["ylabel"]
                np.testing.assert_array_equal(y_deg, y_rad)
    assert checked == {"[rad]", "[rad/s]"}


def test_the_ground_track_follows_the_contact_points(whipple_run):
    """The rear contact point is (q1, q2) by the model's definition; the front one
    touches the ground (the holonomic constraint) one wheelbase ahead."""
    from brim_cli.simulation.plots import wheel_contacts

    run, result, _, table = whipple_run
    numeric = run.simulator.numeric
    n = len(numeric.state)
    contacts, _ = wheel_contacts(run.model, numeric, table[1:1 + n],
                                 table[1 + n:1 + n + len(numeric.inputs)])
    assert contacts.shape == (2, 3, len(result.t))
    state = {symbol_name(s): result.x[i] for i, s in enumerate(numeric.state)}
    np.testing.assert_allclose(contacts[0, 0], state["my_bike_q1"], atol=1e-9)
    np.testing.assert_allclose(contacts[0, 1], state["my_bike_q2"], atol=1e-9)
    assert np.abs(contacts[:, 2]).max() < 1e-9  # both on the ground z = 0
    wheelbase = np.linalg.norm(contacts[1, :2] - contacts[0, :2], axis=0)
    # upright and straight at the start: the Browser's measured wheelbase, 1.121 m;
    # steering moves the front contact sideways, a few centimetres at most here
    assert wheelbase[0] == pytest.approx(1.121, abs=1e-6)
    assert np.all((wheelbase > 1.05) & (wheelbase < 1.2)), wheelbase
    heading = np.array([np.cos(state["my_bike_q3"]), np.sin(state["my_bike_q3"])])
    assert np.all(np.sum((contacts[1, :2] - contacts[0, :2]) * heading, axis=0) > 0.9)


def test_ground_track_energy_and_residual_figures_show_their_data(whipple_run, tmp_path):
    from brim_cli.simulation.plots import constraint_residuals

    run, result, columns, table = whipple_run
    draw(whipple_run, tmp_path, Capturing())
    track = CAPTURED["ground_track.png"][0]
    labels = [label for *_, label in track["lines"] if not label.startswith("_")]
    assert labels == ["rear wheel contact", "front wheel contact"]
    np.testing.assert_allclose(track["lines"][0][0], table[columns.index("my_bike_q1")],
                               atol=1e-9)
    top, bottom = CAPTURED["energy.png"]
    kinetic = table[columns.index("kinetic_energy")]
    potential = table[columns.index("potential_energy")]
    np.testing.assert_allclose(top["lines"][2][1], kinetic + potential)
    np.testing.assert_allclose(bottom["lines"][0][1],
                               kinetic + potential - (kinetic[0] + potential[0]))
    residuals = constraint_residuals(run.simulator, result.t, result.x)
    assert set(residuals) == {"holonomic", "velocity"}
    largest = max(v.max() for v in residuals.values())
    # the same constraints as metadata.json's max_constraint_residual, evaluated apart
    assert largest < 1e-12 and result.max_residual < 1e-12
    assert CAPTURED["residual.png"][0]["title"].startswith("largest constraint residual")


# The command -----------------------------------------------------------------------------------
def test_simulate_writes_pdf_with_contact_forces_and_conserved_energy(tmp_path):
    """The rolling disc has a computed normal force, and no input or damping: the
    change of its total energy stays at rounding."""
    out = tmp_path / "disc"
    assert main(["simulate", str(MODELS / "rolling_disc.yaml"), "-o", str(out),
                 "--no-animation", "--plot-format", "pdf", "--dpi", "72",
                 "--angles", "deg", "--duration", "0.5"]) == 0
    names = {p.name for p in out.iterdir()}
    assert {"coordinates.pdf", "speeds.pdf", "contact_forces.pdf", "energy.pdf",
            "residual.pdf", "ground_track.pdf"} <= names
    assert not any(n.endswith(".png") for n in names)
    metadata = json.loads((out / "metadata.json").read_text())
    assert "contact_forces.pdf" in metadata["files"]
    rows = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    energy = rows[:, -2] + rows[:, -1]
    assert np.max(np.abs(energy - energy[0])) < 1e-6 * abs(energy[0])


@pytest.mark.parametrize("option, value, message", [
    ("--plot-format", "jpg", "--plot-format must be one of png, svg, pdf"),
    ("--angles", "grad", "--angles must be one of rad, deg"),
    ("--dpi", "5", "--dpi must be a whole number from 10 to 1200")])
def test_bad_plot_options_exit_2_before_any_work(tmp_path, capsys, option, value, message):
    out = tmp_path / "out"
    assert main(["simulate", str(MODELS / "rolling_disc.yaml"), "-o", str(out), option,
                 value]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_panel_titles_without_a_description_are_the_name():
    assert panel_title("steer_torque", "", "my_bike") == "steer_torque"
    assert panel_title("my_bike_q1", "", "my_bike") == "q1"


def test_the_ground_track_is_drawn_from_the_record_too(tmp_path, monkeypatch):
    """A run without the animation keeps the drawing in the model's record, so the next
    run, served by that record, draws the ground track as the first did."""
    monkeypatch.setenv("BRIM_CACHE_DIR", str(tmp_path / "cache"))
    for run in ("first", "second"):
        out = tmp_path / run
        assert main(["simulate", str(MODELS / "rolling_disc.yaml"), "-o", str(out),
                     "--no-animation", "--duration", "0.2"]) == 0
        assert (out / "ground_track.png").is_file(), run
