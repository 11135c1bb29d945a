"""The SymBRiM paper's lumped legs (BMD 2023, problems 5 and 6), as rear-frame values.

Stienstra, Brockie and Moore's ``src/model.py`` (mechmotum/brim-bmd-2023-paper,
block "Include missing rider mass into the rear frame") does not lump the legs
the way ``PlanarPelvis(lumped_legs=True)`` does (both legs rigidly into the
pelvis, the mass centre moved with the mass). It takes the *left* leg
(``TwoPinStickLeftLeg``) with the rider's values, hangs it from the midpoint of
the two hip points with the hip pin about the rear wheel axis and the ankle
straight, poses it so that the foot point lies on the bottom bracket (in the
rear frame's x and z; fsolve from hip 0.6 and knee 1.5, the knee-forward branch
that brim_cli's `_pose` gives in closed form), and then, for each of the
thigh, shank and foot,

* adds ``2 * mass`` to the rear frame's mass, leaving the rear frame's mass
  centre (l1, l2) where it was, so the legs' weight acts there;
* adds ``2 * body.parallel_axis(rear_frame.masscenter)`` (the leg in the
  bicycle's mid-plane) plus ``2 * mass * (1 * |o|^2 - o o)`` with
  ``o = hip_width * saddle.frame.y``: both legs moved sideways by the *whole*
  hip width, not by the half of it at which the hips are;

and only the ``(0,0), (1,1), (2,2), (2,0)`` entries of the rear frame's
central inertia (rear-frame axes) take the increments.

This script computes those numbers with brim_cli's own leg model
(`brim_cli.brim.lumped_legs`) and prints them; ``--write OUT`` writes a copy of
the model file with ``lumped_legs`` off and a ``parameters: - values:`` entry
that sets the rear frame's mass and inertia to them; ``--check`` on such a
variant exits 1 when its values are stale.

Usage (from the repository root)::

    python benchmarks/paper_legs.py models/paper_lane_change_5.yaml \\
        --write benchmarks/paper_lane_change_5_paper_legs.yaml
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import re
import sys
from pathlib import Path

import numpy as np

from brim_cli.brim.lumped_legs import _leg_bodies, _leg_data, _numbers, _pose
from brim_cli.core.base import inertia_matrix
from brim_cli.parameters import load_bicycle
from brim_cli.pipeline import build_model, load_model_file
from brim_cli.rider.segments import TwoPinStickLeftLeg

#: The entries of the rear frame's inertia the paper updates (row, column).
UPDATED = ((0, 0), (1, 1), (2, 2), (2, 0))


def paper_legs(built, bicycle):
    """The paper's leg lumping for a built bicycle-rider model.

    Returns the rear frame's symbols (mass and the four inertia entries), each
    with (the bicycle's own value from the data, the legs' increment), and the
    legs' pose. The rear frame's values in the file are not used, so a variant
    written by this script gives the same numbers again.
    """
    model = built.root
    rear, pelvis = model.bicycle.rear_frame, model.rider.pelvis
    frame, origin = rear.wheel_hub.frame, rear.wheel_hub.point
    values = built.values
    fixed = {q: 0 for q in (model.seat.q if model.seat is not None else [])}
    geometry = _numbers([
        *pelvis.left_hip_point.pos_from(origin).to_matrix(frame),
        *pelvis.right_hip_point.pos_from(origin).to_matrix(frame),
        *rear.bottom_bracket.pos_from(origin).to_matrix(frame),
        *rear.body.masscenter.pos_from(origin).to_matrix(frame),
        *frame.dcm(rear.body.frame),
    ], values, fixed).ravel()
    left_hip, right_hip, bottom_bracket, rear_com = (geometry[3 * k:3 * k + 3]
                                                     for k in range(4))
    if not np.allclose(geometry[12:].reshape(3, 3), np.eye(3)):
        raise SystemExit("the rear frame's body axes are not the wheel hub's axes")
    hip = (left_hip + right_hip) / 2  # the paper's hip_interpoint
    hip_width = float(values[pelvis.symbols["hip_width"]])
    leg = _leg_data(TwoPinStickLeftLeg, f"{pelvis.name}_left_leg", bicycle)
    pose = _pose("left", hip, np.array([bottom_bracket[0], hip[1], bottom_bracket[2]]), leg)
    offset = np.array([0.0, hip_width, 0.0])  # the paper's hip_width * saddle.frame.y
    mass, inertia = 0.0, np.zeros((3, 3))
    for m, centre, central in _leg_bodies(hip, pose, leg):
        d = centre - rear_com
        inertia += 2 * (central + m * (d @ d * np.eye(3) - np.outer(d, d)))
        inertia += 2 * m * (offset @ offset * np.eye(3) - np.outer(offset, offset))
        mass += 2 * m
    own = rear.get_param_values(bicycle)  # the bicycle alone (the rider taken out)
    matrix = inertia_matrix(rear.body)
    out = {rear.body.mass: (float(own[rear.body.mass]), mass)}
    for i, j in UPDATED:
        out[matrix[i, j]] = (float(own[matrix[i, j]]), float(inertia[i, j]))
    return out, pose, {"hip": hip, "bottom_bracket": bottom_bracket, "rear_com": rear_com,
                       "hip_width": hip_width}


def variant_text(source: Path, text: str, values: dict[str, float], command: str) -> str:
    """The model file's text with lumped_legs off and the paper's rear-frame values."""
    lines = text.splitlines()
    body = [ln for ln in lines if not ln.startswith("#") or ln.startswith("# yaml-language")]
    header = [
        "# GENERATED; do not edit, rerun:",
        f"#   {command}",
        f"# models/{source.name} with the legs lumped as the SymBRiM paper's src/model.py does",
        "# (mechmotum/brim-bmd-2023-paper, \"Include missing rider mass into the rear frame\"):",
        "# the pelvis without lumped legs; both legs' mass added to the rear frame's, the",
        "# rear frame's mass centre left where it was; the legs' inertia about that mass",
        "# centre (the left leg twice, hanging from the hips' midpoint, posed with the foot",
        "# on the bottom bracket) plus 2 m (|o|^2 1 - o o) per leg body with o = hip_width",
        "# * rear y (the paper's lateral offset: the whole hip width); only ixx, iyy, izz",
        "# and izx change. Numbers from benchmarks/paper_legs.py with brim_cli's own leg",
        "# model; they equal those of the paper's model.py run at brim a9e0d26 (1e-9).",
    ]
    out: list[str] = []
    inserted = False
    in_parameters = False
    for ln in body:
        if ln.startswith("# yaml-language"):
            out.append(ln)
            out.extend(header)
            continue
        if re.match(r"^\S", ln):
            if in_parameters and not inserted:
                out.append("  - values:              # the paper's legs in the rear frame")
                out.extend(f"      {k}: {v!r}" for k, v in values.items())
                inserted = True
            in_parameters = ln.startswith("parameters:")
        if ln.startswith("description:"):
            ln = ln.replace("legs lumped into the pelvis",
                            "legs lumped into the rear frame as the paper's model.py does")
        out.append(ln.replace("lumped_legs: true", "lumped_legs: false"))
    if not inserted:
        raise SystemExit(f"{source}: no top-level key after 'parameters:'")
    return "\n".join(out) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model_file", type=Path)
    what = parser.add_mutually_exclusive_group()
    what.add_argument("--write", type=Path, metavar="OUT",
                      help="write the variant model file here")
    what.add_argument("--check", action="store_true",
                      help="MODEL_FILE is a variant this script wrote: exit 1 if its "
                           "values differ from the ones computed now")
    args = parser.parse_args(argv)
    text = args.model_file.read_text()
    loaded = load_model_file(args.model_file)
    built = build_model(loaded)
    entry = next(e for e in loaded.data["parameters"] if "bicycle" in e)
    with contextlib.redirect_stdout(io.StringIO()):
        bicycle = load_bicycle(entry["bicycle"], rider=entry.get("rider"))
    rows, pose, geometry = paper_legs(built, bicycle)
    print(f"hip midpoint {geometry['hip'].round(6)}, bottom bracket "
          f"{geometry['bottom_bracket'].round(6)}, rear frame mass centre "
          f"{geometry['rear_com'].round(6)} (rear frame, from the rear hub); hip width "
          f"{geometry['hip_width']:.6g}", file=sys.stderr)
    print(f"left leg posed: hip {pose.hip_angle:.9f} rad, knee {pose.knee_flexion:.9f} "
          "rad, ankle 0", file=sys.stderr)
    print(f"{'symbol':22s} {'bicycle only':>14s} {'legs':>14s} {'paper value':>18s}")
    values = {}
    for symbol, (base, extra) in rows.items():
        values[str(symbol)] = base + extra
        print(f"{str(symbol):22s} {base:14.9f} {extra:14.9f} {base + extra:18.12f}")
    if args.check:
        given = next((e["values"] for e in reversed(loaded.data["parameters"])
                      if "values" in e and set(values) <= set(e["values"])), None)
        stale = given is None or any(not math.isclose(float(given[k]), v, rel_tol=1e-12)
                                     for k, v in values.items())
        if stale:
            print(f"{args.model_file} is stale: rerun the command in its header",
                  file=sys.stderr)
            return 1
        print(f"{args.model_file}: values up to date", file=sys.stderr)
    if args.write:
        command = (f"python benchmarks/paper_legs.py models/{args.model_file.name} "
                   f"--write benchmarks/{args.write.name}")
        args.write.write_text(variant_text(args.model_file, text, values, command))
        print(f"wrote {args.write}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
