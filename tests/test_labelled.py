"""Labelled results and exports: NetCDF, xarray, pandas, MATLAB, state-space objects.

The files are read back by other programs' readers (xarray with scipy's and with
netCDF4's engine, scipy's loadmat, python-control), and their numbers compared with
trajectory.csv, the wide eigenvalue table and Meijaard et al.'s benchmark (oracles §1).
"""

from __future__ import annotations

import csv
import io
import json
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from brim_cli.cli.main import main
from brim_cli.simulation.labelled import LabelledTable, netcdf_bytes
from brim_cli.simulation.results import SimulationResult

from oracles import MEIJAARD, WEAVE_SPEED

xr = pytest.importorskip("xarray")
scipy_io = pytest.importorskip("scipy.io")

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"


def _sorted(values):
    values = np.asarray(values, dtype=complex)
    return values[np.lexsort((values.imag, values.real))]


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    """``brim simulate models/whipple_tutorial.yaml -o out`` in a fresh interpreter,
    which must not import xarray or pandas to write trajectory.nc."""
    out = tmp_path_factory.mktemp("labelled") / "out"
    code = ("import sys\nfrom brim_cli.cli.main import main\n"
            f"code = main(['simulate', {str(MODELS / 'whipple_tutorial.yaml')!r}, '-o', "
            f"{str(out)!r}, '--no-animation', '--no-plots'])\n"
            "print(sorted(m for m in ('xarray', 'pandas') if m in sys.modules))\n"
            "sys.exit(code)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=900, cwd=ROOT, check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "[]"
    return out


def _csv(path):
    rows = list(csv.reader(path.open()))
    return rows[0], np.array(rows[1:], dtype=float).T


def test_trajectory_nc_is_the_csv_with_units_and_long_names(simulated):
    header, table = _csv(simulated / "trajectory.csv")
    metadata = json.loads((simulated / "metadata.json").read_text())
    assert {"trajectory.nc", "trajectory.mat"} <= set(metadata["files"])
    columns = {c["name"]: c for c in metadata["columns"]}
    for engine in ("scipy", "netcdf4"):
        if engine == "netcdf4":
            pytest.importorskip("netCDF4")
        with xr.open_dataset(simulated / "trajectory.nc", engine=engine) as ds:
            assert ds.sizes == {"time": table.shape[1]}
            assert ds["time"].attrs["units"] == "s"
            np.testing.assert_array_equal(ds["time"].values, table[0])
            assert list(ds.data_vars) == header[1:]
            for name, values in zip(header[1:], table[1:]):
                variable = ds[name]
                assert variable.dims == ("time",)
                np.testing.assert_array_equal(variable.values, values)  # the same doubles
                # units exactly where metadata.json knows them, never a guess
                assert variable.attrs.get("units") == columns[name]["unit"], name
                assert variable.attrs["long_name"]
            assert ds["my_bike_q4"].attrs["units"] == "rad"  # the roll angle
            assert ds["my_bike_u4"].attrs["units"] == "rad/s"  # the roll rate
            assert ds["my_bike_q1"].attrs["units"] == "m"  # the contact point
            assert ds["kinetic_energy"].attrs["units"] == "J"
            assert ds["my_bike_q4"].attrs["kind"] == "coordinate"
            assert ds.attrs["Conventions"] == "CF-1.10"
            assert ds.attrs["model"] == metadata["model"] == "my_bike"
            assert ds.attrs["status"] == metadata["status"]
            assert ds.attrs["brim_cli_version"] == metadata["versions"]["brim_cli"]


def test_trajectory_mat_holds_every_column_and_its_unit(simulated):
    header, table = _csv(simulated / "trajectory.csv")
    mat = scipy_io.loadmat(simulated / "trajectory.mat", squeeze_me=True)
    for name, values in zip(header, table):
        np.testing.assert_array_equal(mat[name], values)
    units = mat["units"]
    assert str(units["t"]) == "s" and str(units["my_bike_q4"]) == "rad"
    assert list(mat["columns"]) == header


@pytest.fixture(scope="module")
def tutorial_run():
    from brim_cli.pipeline import open_model
    from brim_cli.simulation.run import prepare

    run = prepare(open_model(MODELS / "whipple_tutorial.yaml", need="simulation"))
    return run, run.solve(duration=0.5)


def test_result_to_xarray_and_to_dataframe(tutorial_run):
    from brim_cli.simulation.tables import trajectory_table

    run, result = tutorial_run
    columns, table = trajectory_table(run.simulator, result)
    ds = result.to_xarray()
    assert ds.sizes == {"time": len(result.t)}
    np.testing.assert_array_equal(ds["time"].values, result.t)
    for name, values in zip(columns[1:], table[1:]):
        np.testing.assert_array_equal(ds[name].values, values)
    # descriptions from the model file's components, units from the equations
    described = run.model.describe(run.simulator.numeric.state[columns.index("my_bike_q4") - 1])
    assert described.startswith("Roll angle")
    assert ds["my_bike_q4"].attrs["long_name"] == described.rstrip(".")  # CF: a name
    assert ds["my_bike_q4"].attrs["long_name"] != "my_bike_q4"
    assert ds.attrs["model"] == "my_bike" and ds.attrs["status"] == result.status
    frame = result.to_dataframe()
    assert frame.index.name == "time" and list(frame.columns) == columns[1:]
    np.testing.assert_array_equal(frame["my_bike_q4"].to_numpy(), ds["my_bike_q4"].values)
    assert frame.attrs["units"]["my_bike_q4"] == "rad"
    # descriptions given from Python win
    named = result.to_xarray(descriptions={"my_bike_q4": "Roll angle of the rear frame."})
    assert named["my_bike_q4"].attrs["long_name"] == "Roll angle of the rear frame"


def test_labels_are_those_of_the_solve(tutorial_run):
    run, result = tutorial_run
    before = result.to_xarray()["kinetic_energy"].values
    simulator = run.simulator
    saved = dict(simulator.constants)
    try:  # a changed simulator (heavier bicycle) does not change the result's labels
        simulator.constants = {k: 2 * v for k, v in saved.items()}
        simulator.initialize()
        np.testing.assert_array_equal(result.to_xarray()["kinetic_energy"].values, before)
    finally:
        simulator.constants = saved
        simulator.initialize()
    again = pickle.loads(pickle.dumps(result))  # the numbers pickle, the labels do not
    np.testing.assert_array_equal(again.x, result.x)
    assert again.labels is None
    with pytest.raises(ValueError, match="no labels"):
        again.to_xarray()


def test_result_html_summary(tutorial_run):
    _, result = tutorial_run
    text = result._repr_html_()
    assert text.startswith("<table>") and result.status in text
    assert f"<td style='text-align:left'>{result.x.shape[0]}</td>" in text
    bare = SimulationResult(np.array([0.0, 1.0]), np.zeros((2, 2)), status="a<b")
    assert "a&lt;b" in bare._repr_html_()


def test_netcdf_writer_types_are_read_back_by_xarray():
    data = netcdf_bytes(
        {"point": 3},
        {"x": (("point",), np.array([1.5, np.nan, -2.0]), {"units": "m", "long_name": "x"}),
         "n": (("point",), np.array([1, 2, 3]), {}),
         "status": (("point",), np.array(["done", "failed", "pending"], dtype=object), {})},
        {"title": "roll φ of the bicycle", "count": 3, "ok": True, "empty": "", "none": None})
    ds = xr.open_dataset(io.BytesIO(data), engine="scipy")
    assert list(ds["status"].values) == ["done", "failed", "pending"]
    assert ds["n"].values.tolist() == [1, 2, 3]
    assert np.isnan(ds["x"].values[1]) and ds["x"].attrs["units"] == "m"
    assert ds.attrs["title"] == "roll φ of the bicycle" and ds.attrs["count"] == 3
    assert "empty" not in ds.attrs and "none" not in ds.attrs


def test_a_table_without_a_unit_has_no_units_attribute():
    table = LabelledTable(["t", "k"], np.array([[0.0, 1.0], [2.0, 3.0]]), ["s", None],
                          ["Time.", "A gain."], ["time", "input"])
    ds = table.to_xarray()
    assert "units" not in ds["k"].attrs and ds["k"].attrs["long_name"] == "A gain"
    back = xr.open_dataset(io.BytesIO(table.netcdf_bytes()), engine="scipy")
    assert "units" not in back["k"].attrs and back["time"].attrs["units"] == "s"


def test_eig_tidy_table_and_mat(tmp_path, capsys):
    out = tmp_path / "eig"
    assert main(["eig", str(MODELS / "benchmark_whipple.yaml"), "--speeds", "0:10:1",
                 "-o", str(out)]) == 0
    capsys.readouterr()
    wide = list(csv.DictReader((out / "benchmark_whipple_eigenvalues.csv").open()))
    tidy = list(csv.DictReader((out / "benchmark_whipple_eigenvalues_tidy.csv").open()))
    assert list(tidy[0]) == ["speed", "mode", "real", "imaginary", "kind"]
    assert len(tidy) == 4 * 11
    for row in tidy:  # the same numbers as the wide table, one per row
        line = wide[int(float(row["speed"]))]
        i = row["mode"]
        assert (row["real"], row["imaginary"], row["kind"]) == (
            line[f"re_{i}"], line[f"im_{i}"], line[f"mode_{i}"])
    at_five = [float(r["real"]) + 1j * float(r["imaginary"]) for r in tidy
               if float(r["speed"]) == 5.0]
    np.testing.assert_allclose(_sorted(at_five), _sorted(MEIJAARD[5]), atol=1e-8, rtol=0)
    assert {r["kind"] for r in tidy if float(r["speed"]) == 5.0} == {
        "weave", "capsize", "castor"}
    mat = scipy_io.loadmat(out / "benchmark_whipple_eigenvalues.mat", squeeze_me=True)
    np.testing.assert_array_equal(mat["speeds"], np.arange(11.0))
    np.testing.assert_allclose(_sorted(mat["eigenvalues"][5]), _sorted(MEIJAARD[5]),
                               atol=1e-8, rtol=0)
    assert mat["weave_speed"] == pytest.approx(WEAVE_SPEED, abs=1e-8)


def test_linearize_mat_and_state_space_objects(tmp_path, capsys):
    from brim_cli.dynamics.stability import upright_linearization
    from brim_cli.pipeline import open_model

    out = tmp_path / "lin"
    path = str(MODELS / "benchmark_whipple.yaml")
    assert main(["linearize", path, "--speed", "5", "-o", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    mat = scipy_io.loadmat(out / "benchmark_whipple_linearized.mat", squeeze_me=True)
    np.testing.assert_array_equal(mat["A"], np.array(report["A"]))
    assert list(mat["states"]) == report["states"] and str(mat["inputs"]) == "steer_T"
    np.testing.assert_allclose(mat["K0"], report["canonical"]["K0"], rtol=0, atol=0)

    model = open_model(path, need="motion")
    lin = upright_linearization(model.numeric, model.motion, model.values, {})(5.0)
    ss = lin.to_state_space()
    np.testing.assert_array_equal(ss.A, lin.A)
    np.testing.assert_array_equal(ss.B, lin.B)
    # without the ignorable states' zeros, A's eigenvalues are the benchmark's at 5 m/s
    eigenvalues = np.linalg.eigvals(ss.A)
    kept = eigenvalues[np.abs(eigenvalues) > 1e-9]
    np.testing.assert_allclose(_sorted(kept), _sorted(MEIJAARD[5]), atol=1e-8, rtol=0)
    control = pytest.importorskip("control")
    system = lin.to_control()
    assert isinstance(system, control.StateSpace)
    np.testing.assert_array_equal(system.A, lin.A)
    assert system.input_labels == ["steer_T"]
    assert system.state_labels == lin.state_names == report["states"]


def _small_sweep(tmp_path, name, edit):
    text = (MODELS / name).read_text()
    for old, new in edit:
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / name
    path.write_text(text)
    return path


def test_eigenvalue_sweep_writes_one_dataset(tmp_path, capsys):
    path = _small_sweep(tmp_path, "benchmark_trail_sweep.yaml",
                        [("count: 9", "count: 3"), ("speeds: 0:10:0.25", "speeds: 0:10:2")])
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out), "--workers", "0", "--no-plots"]) == 0
    capsys.readouterr()
    with xr.open_dataset(out / "sweep.nc") as ds:
        assert dict(ds.sizes) == {"point": 3, "speed": 6, "mode": 4}
        assert "trail" in ds.coords and ds["trail"].values.tolist() == [0.0, 0.08, 0.16]
        assert ds["speed"].attrs["units"] == "m/s"
        for i, point in enumerate(ds["id"].values):
            record = json.loads((out / "points" / f"{point}.json").read_text())
            expected = np.array(record["details"]["eigenvalues"])
            np.testing.assert_array_equal(ds["eigenvalue_real"].values[i], expected[..., 0])
            np.testing.assert_array_equal(ds["eigenvalue_imag"].values[i], expected[..., 1])
            assert ds["weave_speed"].values[i] == pytest.approx(
                record["metrics"]["weave_speed"], abs=0)
        # the benchmark's own trail (0.08 m) is the middle point
        middle = ds.sel(point=1, speed=4.0)
        got = middle["eigenvalue_real"].values + 1j * middle["eigenvalue_imag"].values
        np.testing.assert_allclose(_sorted(got), _sorted(MEIJAARD[4]), atol=1e-6)


def test_simulation_sweep_dataset_holds_the_kept_trajectories(tmp_path, capsys):
    path = _small_sweep(tmp_path, "benchmark_speed_sweep.yaml",
                        [("count: 15", "count: 3"), ("duration: 8.0", "duration: 1.0"),
                         ("sweep:\n", "sweep:\n  save_trajectories: true\n")])
    out = tmp_path / "out"
    assert main(["sweep", str(path), "-o", str(out), "--workers", "0", "--no-plots"]) == 0
    capsys.readouterr()
    with xr.open_dataset(out / "sweep.nc") as ds:
        assert ds.sizes["point"] == 3 and "initial_conditions.forward_speed" in ds.coords
        assert ds["t_end"].attrs["units"] == "s" and ds["bicycle_q4"].attrs["units"] == "rad"
        for i, point in enumerate(ds["id"].values):
            header, table = _csv(out / "trajectories" / f"{point}.csv")
            on_grid = np.isin(table[0], ds["time"].values)
            row = ds["bicycle_q4"].values[i]
            np.testing.assert_array_equal(row[:on_grid.sum()],
                                          table[header.index("bicycle_q4")][on_grid])
            assert np.all(np.isnan(row[on_grid.sum():]))
        assert list(ds["status"].values) == ["done"] * 3
