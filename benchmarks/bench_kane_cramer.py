"""sympy's own Kane's method on the System brim_cli exports: tutorial cells 7 and 15.

The tutorial forms the equations of motion with
``system.form_eoms(constraint_solver="CRAMER")`` on the exported System of the
Whipple bicycle (cells 2-7) and of the bicycle-rider (cells 8-15). This script
builds both exactly as the tutorial does, each in a fresh interpreter, and
prints the time of that call (wall and CPU; the CPU time is steadier on this
shared machine), split into its two costly parts (CPU): solving the velocity
constraints by Cramer's rule (``KanesMethod.__init__``) and the generalized
inertia forces (``_form_frstar``), with the sizes that decide them: operations
of the velocity constraints (all, and the Jacobian with respect to the
dependent speeds that Cramer's rule works on), and the number of frames the
velocities of the bodies' mass centres have components in (summed).

Flags (any combination; all rows are measured in the same run):

* ``--old``: also brim_cli's System as it was exported before (hand-grip and
  pedal velocity constraints written as relative velocity plus the grip
  frame's spin), to show what the change is worth;
* ``--reference``: also the reference library (SymBRiM) in its own environment,
  made by ``../shared/reference/run.sh`` (``$BRIM_REFERENCE_VENV``, default
  ``~/.cache/brim-reference-venv``); it is never imported into this project;
* ``whipple`` / ``rider``: only that model (default both).

Run: ``python benchmarks/bench_kane_cramer.py [whipple|rider] [--old] [--reference]``
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _tutorial_system(sb, pin_elbow_torque, which: str):
    """The tutorial's System, written with the names both libraries share."""
    import sympy as sm
    import sympy.physics.mechanics as me

    disturbance = me.dynamicsymbols("disturbance")
    g = sm.symbols("g")
    if which == "whipple":  # cells 2-6
        b = sb.WhippleBicycle("my_bike")
        b.rear_frame = sb.RigidRearFrame.from_convention("moore", "rear_frame")
        b.rear_wheel = sb.KnifeEdgeWheel("rear_wheel")
        b.rear_tire = sb.NonHolonomicTire("rear_tire")
        b.ground = sb.FlatGround("ground")
        b.front_frame = sb.RigidFrontFrame("front_frame")
        b.front_wheel = sb.KnifeEdgeWheel("front_wheel")
        b.front_tire = sb.NonHolonomicTire("front_tire")
        b.define_connections()
        b.define_objects()
        b.rear_wheel.symbols["r"] = sm.Symbol("Rr")
        b.front_wheel.symbols["r"] = sm.Symbol("Rf")
        b.define_kinematics()
        b.define_loads()
        b.define_constraints()
        system = b.to_system()
        system.apply_uniform_gravity(-g * b.ground.get_normal(b.ground.origin))
        system.add_loads(me.Force(b.rear_frame.saddle.point,
                                  disturbance * b.rear_frame.wheel_hub.axis))
        system.add_actuators(me.TorqueActuator(
            me.dynamicsymbols("steer_torque"), b.rear_frame.steer_hub.axis,
            b.rear_frame.steer_hub.frame, b.front_frame.steer_hub.frame))
        system.q_ind = [*b.q[:4], *b.q[5:]]
        system.q_dep = [b.q[4]]
        system.u_ind = [b.u[3], *b.u[5:7]]
        system.u_dep = [*b.u[:3], b.u[4], b.u[7]]
    else:  # cells 8-14
        b = sb.WhippleBicycle("bicycle")
        b.ground = sb.FlatGround("ground")
        b.rear_wheel = sb.KnifeEdgeWheel("rear_wheel")
        b.rear_frame = sb.RigidRearFrame("rear_frame")
        b.front_frame = sb.SuspensionRigidFrontFrame("front_frame")
        b.front_wheel = sb.KnifeEdgeWheel("front_wheel")
        b.rear_tire = sb.NonHolonomicTire("rear_tire")
        b.front_tire = sb.NonHolonomicTire("front_tire")
        r = sb.Rider("rider")
        r.pelvis = sb.PlanarPelvis("pelvis")
        r.torso = sb.PlanarTorso("torso")
        r.left_arm = sb.PinElbowStickLeftArm("left_arm")
        r.right_arm = sb.PinElbowStickRightArm("right_arm")
        r.sacrum = sb.FixedSacrum("sacrum")
        r.left_shoulder = sb.FlexRotLeftShoulder("left_shoulder")
        r.right_shoulder = sb.FlexRotRightShoulder("right_shoulder")
        br = sb.BicycleRider("bicycle_rider")
        br.bicycle = b
        br.rider = r
        br.seat = sb.FixedSeat("seat")
        br.hand_grips = sb.HolonomicHandGrips("hand_grips")
        r.left_arm.add_load_groups(pin_elbow_torque("left_elbow"))
        r.right_arm.add_load_groups(pin_elbow_torque("right_elbow"))
        br.define_connections()
        br.define_objects()
        br.seat.symbols["yaw"] = 0
        br.seat.symbols["roll"] = 0
        br.define_kinematics()
        br.define_loads()
        br.define_constraints()
        system = br.to_system()
        system.apply_uniform_gravity(-g * b.ground.get_normal(b.ground.origin))
        system.add_loads(me.Force(b.rear_frame.saddle.point,
                                  disturbance * b.rear_frame.wheel_hub.axis))
        system.q_ind = [*b.q[:4], *b.q[5:], *b.front_frame.q]
        system.q_dep = [b.q[4], *r.left_shoulder.q, *r.right_shoulder.q, *r.left_arm.q,
                        *r.right_arm.q]
        system.u_ind = [b.u[3], *b.u[5:7], *b.front_frame.u]
        system.u_dep = [*b.u[:3], b.u[4], b.u[7], *r.left_shoulder.u, *r.right_shoulder.u,
                        *r.left_arm.u, *r.right_arm.u]
    system.validate_system()
    return system


def _old_attachment_constraints(connection, pairs, frame) -> None:
    """brim_cli's hand-grip and pedal constraints as they were written before."""
    from brim_cli.core import check_zero

    inertial = connection.auxiliary_handler.inertial_frame
    holonomic, velocity = [], []
    for _, body_point, attachment in pairs:
        offset = body_point.pos_from(attachment)
        relative = body_point.vel(inertial) - attachment.vel(inertial)
        spin = frame.ang_vel_in(inertial)
        for axis in (frame.x, frame.y, frame.z):
            constraint = offset.dot(axis)
            if check_zero(constraint):
                continue
            holonomic.append(constraint)
            velocity.append(relative.dot(axis) + offset.dot(spin.cross(axis)))
    connection.system.add_holonomic_constraints(*holonomic)
    connection.system.velocity_constraints = velocity


def child(library: str, which: str) -> None:
    import sympy as sm
    import sympy.physics.mechanics as me

    if library == "reference":
        import symbrim as sb
        from symbrim.rider import PinElbowTorque
    else:
        sys.path.insert(0, str(ROOT))
        import brim_cli as sb
        from brim_cli.brim import connections

        PinElbowTorque = sb.PinElbowTorque
        if library == "old":
            connections._attachment_constraints = _old_attachment_constraints
    start = time.perf_counter()
    system = _tutorial_system(sb, PinElbowTorque, which)
    t_build = time.perf_counter() - start
    t = me.dynamicsymbols._t
    qdot_u = sm.solve(list(system.kdes), [q.diff(t) for q in system.q], dict=True)[0]
    constraints = sm.Matrix([me.msubs(c, qdot_u) for c in system.velocity_constraints])
    jacobian = constraints.jacobian(list(system.u_dep))
    phases = {"__init__": 0.0, "_form_frstar": 0.0}
    for name in phases:  # CPU time of the two costly parts of Kane's method
        def timed(*args, _original=getattr(me.KanesMethod, name), _name=name, **kwargs):
            begin = time.process_time()
            try:
                return _original(*args, **kwargs)
            finally:
                phases[_name] += time.process_time() - begin
        setattr(me.KanesMethod, name, timed)
    frames = sum(len(body.masscenter.vel(system.frame).args) for body in system.bodies)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        wall, cpu = time.perf_counter(), time.process_time()
        system.form_eoms(constraint_solver="CRAMER")
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    print(json.dumps({
        "build_s": t_build, "form_eoms_s": wall, "form_eoms_cpu_s": cpu,
        "velocity_constraint_ops": int(sum(sm.count_ops(c) for c in constraints)),
        "dependent_jacobian_ops": int(sum(sm.count_ops(c) for c in jacobian)),
        "dependent_jacobian_nonzeros": sum(1 for c in jacobian if c != 0),
        "cramer_cpu_s": phases["__init__"], "inertia_forces_cpu_s": phases["_form_frstar"],
        "velocity_frames": frames,
    }))


def _reference_python() -> Path | None:
    venv = Path(os.environ.get("BRIM_REFERENCE_VENV", Path(os.environ.get(
        "XDG_CACHE_HOME", Path.home() / ".cache")) / "brim-reference-venv"))
    python = venv / "bin" / "python"
    if not python.exists():
        return None
    check = subprocess.run([str(python), "-c", "import symbrim"], capture_output=True)
    return python if check.returncode == 0 else None


def main(argv: list[str]) -> int:
    models = [m for m in ("whipple", "rider") if m in argv] or ["whipple", "rider"]
    libraries = ["brim_cli"] + (["old"] if "--old" in argv else [])
    pythons = {"brim_cli": Path(sys.executable), "old": Path(sys.executable)}
    if "--reference" in argv:
        python = _reference_python()
        if python is None:
            print("the reference environment is missing: run ../shared/reference/run.sh "
                  "once (it builds it), or set BRIM_REFERENCE_VENV", file=sys.stderr)
            return 2
        libraries.append("reference")
        pythons["reference"] = python
    labels = {"brim_cli": "brim_cli", "old": "brim_cli before", "reference": "SymBRiM"}
    print(f"{'model':<8} {'System of':<19} {'form_eoms':>9} {'cpu':>6} {'Cramer':>6} "
          f"{'Fr*':>5}   {'vel.constr.ops':>14} {'dA/du_dep ops':>13} {'nonzeros':>8} "
          f"{'frames':>6}")
    results: dict[tuple[str, str], dict] = {}
    for which in models:
        for library in libraries:
            run = subprocess.run([str(pythons[library]), __file__, "--child", library, which],
                                 capture_output=True, text=True, cwd=ROOT,
                                 env={**os.environ, "MPLBACKEND": "Agg"})
            if run.returncode:
                print(run.stderr[-2000:], file=sys.stderr)
                return 1
            r = results[which, library] = json.loads(run.stdout.strip().splitlines()[-1])
            print(f"{which:<8} {labels[library]:<19} {r['form_eoms_s']:8.1f}s "
                  f"{r['form_eoms_cpu_s']:5.1f}s {r['cramer_cpu_s']:5.1f}s "
                  f"{r['inertia_forces_cpu_s']:4.1f}s   {r['velocity_constraint_ops']:14d} "
                  f"{r['dependent_jacobian_ops']:13d} {r['dependent_jacobian_nonzeros']:8d} "
                  f"{r['velocity_frames']:6d}")
        for other in libraries[1:]:
            ratio = (results[which, other]["form_eoms_cpu_s"]
                     / results[which, "brim_cli"]["form_eoms_cpu_s"])
            print(f"{'':<8} {labels[other]} / brim_cli (form_eoms cpu): {ratio:.2f}x")
    return 0


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        child(sys.argv[2], sys.argv[3])
    else:
        sys.exit(main(sys.argv[1:]))
