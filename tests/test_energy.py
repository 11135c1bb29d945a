"""trajectory.csv's energies: gravity and springs, so a conservative model keeps its total."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from brim_cli.cli.main import main

ROOT = Path(__file__).resolve().parents[1]


def test_undamped_suspension_bicycle_keeps_its_energy(tmp_path, capsys):
    """The fork spring's k q^2 / 2 is in the potential energy: without damping, inputs
    or friction the total stays constant (gravity alone drifted by 4e-3 here)."""
    text = (ROOT / "models" / "suspension_bicycle.yaml").read_text()
    text = text.replace("front_frame_c: 9e3", "front_frame_c: 0")
    assert "front_frame_c: 0" in text
    text += ("simulation:\n  duration: 1.0\n  initial_conditions:\n"
             "    forward_speed: 5.0\n    front_frame_q: 0.01\n    bicycle_q4: 0.02\n")
    path = tmp_path / "undamped.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    assert main(["simulate", str(path), "-o", str(out), "--no-animation", "--no-plots"]) == 0
    rows = list(csv.reader((out / "trajectory.csv").open()))
    header, table = rows[0], np.array(rows[1:], dtype=float)
    kinetic = table[:, header.index("kinetic_energy")]
    potential = table[:, header.index("potential_energy")]
    spring_part = 19.4e3 * table[:, header.index("front_frame_q")] ** 2 / 2
    assert np.ptp(spring_part) > 1e-3 * np.abs(kinetic + potential).max()  # it matters
    total = kinetic + potential
    assert np.ptp(total) < 1e-7 * abs(total[0])
    columns = {c["name"]: c for c in json.loads((out / "metadata.json").read_text())["columns"]}
    assert list(columns) == header
    assert columns["potential_energy"]["unit"] == "J"
    assert "spring" in columns["potential_energy"]["description"]
    assert columns["front_frame_q"]["unit"] == "m" and columns["t"]["unit"] == "s"
