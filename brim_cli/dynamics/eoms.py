"""Equations of motion with the constraints eliminated numerically.

Eliminating the dependent speeds symbolically (Kane's method with dependent
speeds, ``form_eoms(constraint_solver="CRAMER")``) is what makes the
expressions of a bicycle huge. Here only small pieces are formed
symbolically, all with every speed treated as independent:

* the kinematic differential equations solved for ``q'``;
* per body: the partial velocities ``Jv``, ``Jw`` (3 x n, in the body frame),
  the accelerations with ``u' = 0`` and the angular velocity;
* per load: partial velocities of its point or frame and the force or torque;
* the velocity constraints ``A(q) u + b = 0``, the rest of their time
  derivative ``c`` (so that ``A u' + c = 0``), the holonomic constraints and
  their Jacobian.

At evaluation the unconstrained mass matrix and forcing are assembled
numerically, ``M = sum(m Jv^T Jv + Jw^T I Jw)``, and the constrained
accelerations follow from one linear solve::

    [ M  A^T ] [ u' ]   [  F ]
    [ A   0  ] [ mu ] = [ -c ]

For ideal constraints this gives the same ``u'`` as Kane's method with any
choice of dependent speeds. The constraint forces ``lambda = -mu`` also give
the noncontributing forces of auxiliary speeds (contact normal forces):
``E_aux + G Fz + A_aux^T lambda = 0``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import sympy as sm
from sympy.physics.mechanics import (
    Force, RigidBody, System, Torque, Vector, dynamicsymbols,
    find_dynamicsymbols, msubs)

from brim_cli import forked
from brim_cli.dynamics.codegen import (
    NumericFunction, Program, count_operations, directional_derivative, linear_jacobian)
from brim_cli.dynamics.runtime import Engine
from brim_cli.dynamics.sizes import SpecSizes
from brim_cli.inertia import inertia_matrix as central_inertia

__all__ = ["EquationsOfMotion", "NumericEquationsOfMotion", "form_eoms"]

_t = dynamicsymbols._t


def _dyn(expr: Any) -> set[sm.Basic]:
    expr = sm.sympify(expr)
    return set(find_dynamicsymbols(expr)) if expr.has(_t) else set()


def _free(expr: Any) -> set[sm.Basic]:
    return {s for s in sm.sympify(expr).free_symbols if s != _t}


@dataclass
class _BodyTerms:
    name: str
    mass: sm.Expr
    inertia: sm.Matrix  # 3x3 central inertia in the body frame
    jv: sm.Matrix  # 3 x n_all, partial velocities of the mass centre, body frame
    jw: sm.Matrix  # 3 x n_all, partial angular velocities, body frame


@dataclass
class _LoadTerms:
    """A force (``kind="force"``) or torque; generalized force ``J^T vector``.

    When the force acts at a body's mass centre (or the torque on its frame)
    ``body`` is that body's index and its partial velocities are reused;
    otherwise ``jacobian`` holds them.
    """

    kind: str
    vector: sm.Matrix  # 3
    body: int | None = None
    jacobian: sm.Matrix | None = None  # 3 x n_all


@dataclass
class EquationsOfMotion:
    """The symbolic pieces of a system's equations of motion (see module doc).

    Create with `form_eoms`. ``q``, ``u`` follow the System's order
    (independent first), ``u_aux`` are the auxiliary speeds. The pieces are
    expressed in plain symbols (``plain`` maps each coordinate and speed to
    its symbol); `to_dynamic` maps an expression back. ``bias`` is a
    straight-line program whose outputs are the rates, with the speeds held
    constant, of each body's velocity and angular velocity (body-frame
    components) and of the velocity constraints.
    """

    system: System
    q: list[sm.Basic]
    u: list[sm.Basic]
    u_aux: list[sm.Basic]
    plain: dict[sm.Basic, sm.Symbol]
    q_dep: list[sm.Basic]
    u_dep: list[sm.Basic]
    qdot: sm.Matrix
    bodies: list[_BodyTerms]
    loads: list[_LoadTerms]
    reactions: list[sm.Basic]
    reaction_gains: sm.Matrix  # n_all x n_reactions
    holonomic: sm.Matrix
    holonomic_jacobian: sm.Matrix
    velocity_jacobian: sm.Matrix  # n_c x n_all
    velocity_bias: sm.Matrix
    bias: Program
    inputs: list[sm.Basic]
    parameters: list[sm.Basic]
    potential_energy: sm.Expr = sm.S.Zero  # gravity (uniform fields) and declared springs
    timings: dict[str, float] = field(default_factory=dict)

    def to_dynamic(self, expr: Any) -> Any:
        """An expression of the pieces in terms of the coordinates and speeds."""
        return sm.sympify(expr).xreplace({v: k for k, v in self.plain.items()})

    @property
    def speeds_all(self) -> list[sm.Basic]:
        """Speeds followed by auxiliary speeds."""
        return [*self.u, *self.u_aux]

    def expressions(self) -> dict[str, list[sm.Expr]]:
        """The symbolic pieces by group, flattened (the bias as its program outputs)."""
        body_exprs: list[sm.Expr] = []
        for b in self.bodies:
            body_exprs += [b.mass, *b.inertia, *b.jv, *b.jw]
        load_jacobians = [e for ld in self.loads if ld.jacobian is not None
                          for e in ld.jacobian]
        return {
            "kinematics": list(self.qdot),
            "bodies": body_exprs,
            "load_jacobians": load_jacobians,
            "load_vectors": [e for ld in self.loads for e in ld.vector],
            "reactions": list(self.reaction_gains),
            "holonomic": [*self.holonomic, *self.holonomic_jacobian],
            "velocity_constraints": [*self.velocity_jacobian, *self.velocity_bias],
        }

    def count_operations(self) -> int:
        """Operations in all the symbolic pieces (the bias counted as its program)."""
        return (count_operations([e for group in self.expressions().values() for e in group])
                + self.bias.count_operations())

    def compile(self, parameters: list[sm.Basic] | None = None,
                inputs: list[sm.Basic] | None = None) -> NumericEquationsOfMotion:
        """Numeric functions of the equations, see `NumericEquationsOfMotion`."""
        return NumericEquationsOfMotion(self, parameters, inputs)

    def to_latex(self, max_lines: int | None = None, max_operations: int | None = None
                 ) -> str:
        """The equations as LaTeX, long ones left out with a note (`brim_cli.dynamics.latex`)."""
        from brim_cli.dynamics import latex

        return latex.eoms_latex(self, latex.MAX_LINES if max_lines is None else max_lines,
                                latex.MAX_OPERATIONS if max_operations is None
                                else max_operations)

    def _repr_latex_(self) -> str:
        """What Jupyter shows of the equations (`to_latex`)."""
        return self.to_latex()

    def __repr__(self) -> str:
        # The generated dataclass repr prints every expression (tens of kilobytes for a
        # bicycle, the text a notebook keeps beside the LaTeX).
        return (f"EquationsOfMotion({len(self.q)} coordinates ({len(self.q_dep)} dependent), "
                f"{len(self.u)} speeds ({len(self.u_dep)} dependent), {len(self.u_aux)} "
                f"auxiliary speeds, {len(self.bodies)} bodies, {len(self.loads)} loads, "
                f"{len(self.holonomic)} holonomic and {self.velocity_jacobian.shape[0]} "
                "velocity constraints)")


def _kinematic_map(system: System) -> dict[sm.Basic, sm.Expr]:
    qdots = [q.diff(_t) for q in system.q]
    kdes = sm.Matrix(system.kdes)
    if len(kdes) != len(qdots):
        raise ValueError(f"The system has {len(qdots)} coordinates but {len(kdes)} "
                         "kinematic differential equations.")
    jac = kdes.jacobian(qdots)
    rest = msubs(kdes, dict.fromkeys(qdots, 0))
    if jac.is_diagonal():
        solution = [-rest[i] / jac[i, i] for i in range(len(qdots))]
    else:
        solution = list(jac.LUsolve(-rest))
    return dict(zip(qdots, solution))


def _single_frame(vector: Vector, default: Any) -> Any:
    frames = [frame for _, frame in vector.args]
    return frames[0] if frames else default


def _uniform_field_potential(load: Force, system: System, to_u: Any,
                             plain: dict) -> sm.Expr:
    """Potential energy ``-f . r`` of a force that is constant in the inertial frame.

    Gravity (``apply_uniform_gravity``) is such a force; forces that depend on
    the state or on inputs are not potential forces and give 0.
    """
    frame = system.frame
    vector = load.vector.to_matrix(frame)
    if _dyn(vector) or any(s in plain.values() for e in vector for s in _free(to_u(e))):
        return sm.S.Zero
    try:
        position = load.point.pos_from(system.fixed_point).to_matrix(frame)
    except ValueError:  # a point with a virtual velocity only (a noncontributing force)
        return sm.S.Zero
    return -to_u(vector.dot(position))


@dataclass
class _Variables:
    """A System's coordinates and speeds, and the plain symbols the pieces are formed in.

    Differentiation with respect to plain symbols is several times faster than
    with respect to functions of time, so every piece is formed in plain
    symbols: ``qs`` for the coordinates, ``ss`` for the speeds followed by the
    auxiliary speeds. ``qdot_map`` gives each coordinate's rate in the speeds
    (from the kinematic differential equations) and ``qdot`` the same in plain
    symbols; ``aux_zero`` sets the auxiliary speeds to zero.
    """

    q: list[sm.Basic]
    u: list[sm.Basic]
    u_aux: list[sm.Basic]
    speeds: list[sm.Basic]
    qdot_map: dict[sm.Basic, sm.Expr]
    plain: dict[sm.Basic, sm.Symbol]
    qs: list[sm.Symbol]
    ss: list[sm.Symbol]
    qdot: sm.Matrix
    aux_zero: dict[sm.Symbol, int]

    @classmethod
    def of(cls, system: System) -> _Variables:
        """The variables of ``system``, its kinematic differential equations solved."""
        q, u, ua = list(system.q), list(system.u), list(system.u_aux)
        speeds = [*u, *ua]
        qdot_map = _kinematic_map(system)
        plain = {x: sm.Symbol(f"_{x.func.__name__}") for x in [*q, *speeds]}
        qs = [plain[x] for x in q]
        ss = [plain[x] for x in speeds]
        qdot = sm.Matrix([qdot_map[qi.diff(_t)] for qi in q]).xreplace(plain)
        return cls(q, u, ua, speeds, qdot_map, plain, qs, ss, qdot,
                   dict.fromkeys(ss[len(u):], 0))

    def to_u(self, expr: Any) -> Any:
        """``expr`` with the coordinates' rates in the speeds, in plain symbols."""
        return msubs(expr, self.qdot_map).xreplace(self.plain)


def _velocity_reader(system: System) -> Any:
    """A function of a point: its velocity in the inertial frame, as `form_eoms` forms it.

    A ModelSystem's points carry velocities written for sympy's Kane's method; the
    same vectors written along the position chain have smaller body-frame components.
    """
    N = system.frame
    chains = getattr(system, "chain_velocities", None) or {}

    def velocity(point: Any) -> Vector:
        v = point.vel(N)
        exported, chain = chains.get(point, (None, None))
        return chain if exported is v else v

    return velocity


def _moving_bodies(system: System, variables: _Variables, velocity: Any
                   ) -> tuple[list[tuple[Any, Any, sm.Matrix, Any, sm.Matrix, sm.Matrix]],
                              list[sm.Expr]]:
    """The bodies with mass that move, with their velocities in their frames.

    Each entry is ``(body, is_rigid, inertia, frame, v, w)``; the second list
    holds the velocities with the auxiliary speeds zero, whose rates along the
    coordinates are (with those of the velocity constraints) the bias.
    """
    N, to_u, aux_zero = system.frame, variables.to_u, variables.aux_zero
    moving: list[tuple[Any, Any, sm.Matrix, Any, sm.Matrix, sm.Matrix]] = []
    motion: list[sm.Expr] = []
    for body in system.bodies:
        is_rigid = isinstance(body, RigidBody)
        inertia_matrix = central_inertia(body) if is_rigid else sm.zeros(3, 3)
        if body.mass == 0 and inertia_matrix == sm.zeros(3, 3):
            continue
        frame = body.frame if is_rigid else N
        v = to_u(velocity(body.masscenter).to_matrix(frame))
        w = to_u(body.frame.ang_vel_in(N).to_matrix(frame)) if is_rigid else sm.zeros(3, 1)
        if v == sm.zeros(3, 1) and w == sm.zeros(3, 1):
            continue  # fixed in the inertial frame (e.g. a Newtonian body): no terms
        moving.append((body, is_rigid, inertia_matrix, frame, v, w))
        motion += [*msubs(v, aux_zero), *msubs(w, aux_zero)]
    return moving, motion


@dataclass
class _Bodies:
    """The bodies' terms, and where a load can reuse their partial velocities."""

    terms: list[_BodyTerms]
    frames: list[Any]  # the frame each body's terms are expressed in
    at_masscenter: dict[Any, int]  # mass centre -> body index
    of_frame: dict[Any, int]  # rigid body frame -> body index


def _body_terms(moving: list[tuple[Any, Any, sm.Matrix, Any, sm.Matrix, sm.Matrix]],
                ss: list[sm.Symbol]) -> _Bodies:
    """Mass, inertia and partial velocities of each moving body."""
    bodies = _Bodies([], [], {}, {})
    for body, is_rigid, inertia_matrix, frame, v, w in moving:
        bodies.at_masscenter[body.masscenter] = len(bodies.terms)
        if is_rigid:
            bodies.of_frame[body.frame] = len(bodies.terms)
        bodies.terms.append(_BodyTerms(body.name, body.mass, inertia_matrix,
                                       linear_jacobian(v, ss), linear_jacobian(w, ss)))
        bodies.frames.append(frame)
    return bodies


def _load_terms(system: System, variables: _Variables, velocity: Any, bodies: _Bodies
                ) -> tuple[list[_LoadTerms], list[_LoadTerms], sm.Expr]:
    """The loads' terms, those of the noncontributing forces apart, and the potential.

    A load at a body's mass centre (a torque on its frame) reuses the body's
    partial velocities; the others get their own, shared by the loads at the
    same point (frame). A load whose point moves with the auxiliary speeds only
    is a noncontributing force (the second list). The potential energy is the
    springs' (declared, `ModelSystem.spring_energy`) and gravity's (found here).
    """
    N, to_u, ss = system.frame, variables.to_u, variables.ss
    n_u = len(variables.u)
    all_loads = [*system.loads, *(ld for act in system.actuators for ld in act.to_loads())]
    loads: list[_LoadTerms] = []
    reaction_loads: list[_LoadTerms] = []
    jacobians: dict[tuple[Any, Any], sm.Matrix] = {}
    potential = to_u(sm.sympify(getattr(system, "spring_energy", 0)))
    for load in all_loads:
        if isinstance(load, Force):
            potential += _uniform_field_potential(load, system, to_u, variables.plain)
            index = bodies.at_masscenter.get(load.point)
            kind, where = "force", load.point
        elif isinstance(load, Torque):
            index = bodies.of_frame.get(load.frame)
            kind, where = "torque", load.frame
        else:  # pragma: no cover - sympy has only these two
            raise TypeError(f"Unknown load {load!r}.")
        if index is not None:
            vector = to_u(load.vector.to_matrix(bodies.frames[index]))
            if vector != sm.zeros(3, 1):
                loads.append(_LoadTerms(kind, vector, body=index))
            continue
        frame = _single_frame(load.vector, N)
        vector = to_u(load.vector.to_matrix(frame))
        if vector == sm.zeros(3, 1):
            continue
        key = (where, frame)
        if key not in jacobians:
            vel = (velocity(load.point) if kind == "force" else load.frame.ang_vel_in(N))
            jacobians[key] = linear_jacobian(to_u(vel.to_matrix(frame)), ss)
        jac = jacobians[key]
        terms = _LoadTerms(kind, vector, jacobian=jac)
        moves_with_aux_only = bool(variables.u_aux) and jac[:, :n_u] == sm.zeros(3, n_u)
        (reaction_loads if moves_with_aux_only else loads).append(terms)
    return loads, reaction_loads, potential


def _reaction_gains(reaction_loads: list[_LoadTerms], reactions: list[sm.Basic] | None,
                    variables: _Variables
                    ) -> tuple[list[sm.Basic], sm.Matrix, list[_LoadTerms]]:
    """The noncontributing forces, their gains in the generalized forces, and the rest.

    Default reactions: every dynamic symbol of the noncontributing loads. The
    third list holds those loads whose generalized force has more than the
    reactions (they are loads as well).
    """
    if reactions is None:
        found: set[sm.Basic] = set()
        for terms in reaction_loads:
            found |= _dyn(terms.vector)
        reactions = sorted(found, key=str)
    reactions = list(reactions)
    n_u = len(variables.u)
    gains = sm.zeros(len(variables.speeds), len(reactions))
    also_loads: list[_LoadTerms] = []
    for terms in reaction_loads:
        generalized = terms.jacobian.T * terms.vector
        if reactions:
            gains += linear_jacobian(generalized, reactions)
        leftover = msubs(generalized, dict.fromkeys(reactions, 0))
        if leftover != sm.zeros(*leftover.shape):
            also_loads.append(terms)
    if reactions and gains[:n_u, :] != sm.zeros(n_u, len(reactions)):
        raise ValueError("A noncontributing force does work in the motion: its point "
                         "moves with the generalized speeds, not only the auxiliary ones.")
    return reactions, gains, also_loads


def _constraint_terms(system: System, variables: _Variables, velocity_constraints: sm.Matrix
                      ) -> tuple[sm.Matrix, sm.Matrix, sm.Matrix, sm.Matrix]:
    """Holonomic constraints and their Jacobian; ``A`` and ``b`` of ``A u + b = 0``."""
    ss = variables.ss
    holonomic = sm.Matrix(system.holonomic_constraints).xreplace(variables.plain)
    hol_jac = holonomic.jacobian(variables.qs) if len(holonomic) else sm.zeros(
        0, len(variables.q))
    if len(velocity_constraints):
        vel_jac = linear_jacobian(velocity_constraints, ss)
        vel_bias = msubs(velocity_constraints, dict.fromkeys(ss, 0))
    else:
        vel_jac = sm.zeros(0, len(variables.speeds))
        vel_bias = sm.zeros(0, 1)
    return holonomic, hol_jac, vel_jac, vel_bias


def _inputs_and_parameters(pieces: list[sm.Matrix], reactions: list[sm.Basic],
                           motion: list[sm.Expr], plain: dict[sm.Basic, sm.Symbol]
                           ) -> tuple[list[sm.Basic], list[sm.Basic]]:
    """The inputs (dynamic symbols but the reactions) and parameters of the pieces.

    Raises when a piece has a time derivative that is not a coordinate's rate,
    or when a velocity depends on an input (prescribed motion).
    """
    dynamic: set[sm.Basic] = set()
    free: set[sm.Basic] = set()
    for piece in pieces:
        for expr in piece:
            dynamic |= _dyn(expr)
            free |= _free(expr)
    derivatives = {d for piece in pieces for e in piece for d in sm.sympify(e).atoms(
        sm.Derivative)}
    if derivatives:
        raise ValueError("The equations contain time derivatives that are not coordinates' "
                         f"rates: {', '.join(sorted(map(str, derivatives))[:5])}.")
    inputs = sorted(dynamic - set(reactions), key=str)
    if any(sm.sympify(e).has(*inputs) for e in motion) if inputs else False:
        raise NotImplementedError("Velocities or constraints that depend on inputs "
                                  "(prescribed motion) are not supported yet.")
    return inputs, sorted(free - set(plain.values()), key=str)


def form_eoms(system: System, *, reactions: list[sm.Basic] | None = None) -> EquationsOfMotion:
    """Form the pieces of the equations of motion of ``system``.

    Parameters
    ----------
    system : sympy.physics.mechanics.System
        The model, e.g. from ``model.to_system()`` with gravity and extra
        loads added. Its split into dependent and independent coordinates and
        speeds is only used to know which ones to solve in projections.
    reactions : list, optional
        Noncontributing force symbols. Default: every dynamic symbol in the
        loads that act at points moving only with auxiliary speeds.

    Examples
    --------
    >>> import sympy as sm
    >>> from sympy.physics.mechanics import (
    ...     Particle, PrismaticJoint, RigidBody, System, dynamicsymbols)
    >>> q, u = dynamicsymbols("q u")
    >>> m, k = sm.symbols("m k")
    >>> wall = RigidBody("wall")
    >>> system = System.from_newtonian(wall)
    >>> bob = Particle("bob", mass=m)
    >>> system.add_joints(PrismaticJoint("slider", wall, bob, q, u))
    >>> system.add_loads((bob.masscenter, -k * q * wall.x))
    >>> numeric = form_eoms(system).compile([m, k])
    >>> numeric.rhs(0.0, [0.1, 0.0], [], [2.0, 8.0]).tolist()
    [0.0, -0.4]
    """
    times: dict[str, float] = {}
    start = time.perf_counter()
    variables = _Variables.of(system)
    qs, qdot = variables.qs, variables.qdot
    times["kinematics"] = time.perf_counter() - start

    start = time.perf_counter()
    velocity = _velocity_reader(system)
    moving, motion = _moving_bodies(system, variables, velocity)
    velocity_constraints = variables.to_u(sm.Matrix(system.velocity_constraints))
    if len(velocity_constraints):
        motion += list(msubs(velocity_constraints, variables.aux_zero))
    # The bias (the rates of the motion along the coordinates) is the one piece that
    # needs none of the others: a forked copy forms it while this process forms the
    # partial velocities (brim_cli.forked; in turn where there is no fork).
    bias_job = forked.start(lambda: directional_derivative(motion, qs, list(qdot)))
    times["bodies"] = time.perf_counter() - start
    try:
        start = time.perf_counter()
        bodies = _body_terms(moving, variables.ss)
        times["bodies"] += time.perf_counter() - start

        start = time.perf_counter()
        loads, reaction_loads, potential = _load_terms(system, variables, velocity, bodies)
        reactions, gains, also_loads = _reaction_gains(reaction_loads, reactions, variables)
        loads += also_loads
        times["loads"] = time.perf_counter() - start

        start = time.perf_counter()
        holonomic, hol_jac, vel_jac, vel_bias = _constraint_terms(
            system, variables, velocity_constraints)
        times["constraints"] = time.perf_counter() - start

        start = time.perf_counter()
        bias = forked.result(bias_job)
    finally:
        if bias_job is not None:
            bias_job.stop()
    if bias is None:
        bias = directional_derivative(motion, qs, list(qdot))
    times["bias"] = time.perf_counter() - start

    terms = bodies.terms
    pieces = [qdot, sm.Matrix([potential]), *(m for b in terms for m in (b.inertia, b.jv, b.jw)),
              *(ld.vector for ld in loads), *(ld.jacobian for ld in loads
                                               if ld.jacobian is not None),
              gains, holonomic, hol_jac, vel_jac, vel_bias,
              sm.Matrix([b.mass for b in terms]), sm.Matrix(motion)]
    inputs, parameters = _inputs_and_parameters(pieces, reactions, motion, variables.plain)
    return EquationsOfMotion(
        system=system, q=variables.q, u=variables.u, u_aux=variables.u_aux,
        plain=variables.plain, q_dep=list(system.q_dep), u_dep=list(system.u_dep), qdot=qdot,
        bodies=terms, loads=loads, reactions=reactions, reaction_gains=gains,
        holonomic=holonomic, holonomic_jacobian=hol_jac, velocity_jacobian=vel_jac,
        velocity_bias=vel_bias, bias=bias, inputs=inputs, parameters=parameters,
        potential_energy=potential, timings=times)


def _symbol_record(symbol: sm.Basic) -> list[str]:
    dynamic = isinstance(symbol, sm.core.function.AppliedUndef)
    return [symbol.func.__name__ if dynamic else str(symbol), "f" if dynamic else "s"]


def _symbol_from(record: list[str]) -> sm.Basic:
    name, kind = record
    return dynamicsymbols(name) if kind == "f" else sm.Symbol(name)


class NumericEquationsOfMotion(SpecSizes):
    """Numeric state derivatives, constraints, energies and contact forces.

    The state is ``x = [q, u]`` in the order of the System (independent
    first). ``r`` are the inputs and ``p`` the parameters, in the orders of
    `inputs` and `parameters`. The numbers come from a `runtime.Engine`, which
    can be saved (`to_dict`) and restored (`from_dict`) without sympy work.

    Parameters
    ----------
    eoms : EquationsOfMotion
        The symbolic pieces.
    parameters : list of symbols, optional
        Order of the parameter values; default ``eoms.parameters``. Must
        contain every symbol the equations need.
    inputs : list of dynamic symbols, optional
        Order of the input values; default ``eoms.inputs``.

    Attributes
    ----------
    units : dict of str to str
        Units that the model declares for its symbols, by name (parameters,
        inputs, reactions); empty unless whoever made the equations filled it
        (a model file's derivation does). Saved and restored with the rest.
    """

    def __init__(self, eoms: EquationsOfMotion | None, parameters: list[sm.Basic] | None = None,
                 inputs: list[sm.Basic] | None = None, *, _restore: dict | None = None) -> None:
        start = time.perf_counter()
        self.eoms = eoms
        self.units: dict[str, str] = {}
        if _restore is not None:
            self._from_record(_restore)
            self.compile_time = time.perf_counter() - start
            return
        self.parameters = list(parameters) if parameters is not None else list(eoms.parameters)
        self.inputs = list(inputs) if inputs is not None else list(eoms.inputs)
        missing = set(eoms.parameters) - set(self.parameters)
        if missing:
            raise ValueError("Values are needed for: "
                             f"{', '.join(sorted(map(str, missing)))}.")
        missing_inputs = set(eoms.inputs) - set(self.inputs)
        if missing_inputs:
            raise ValueError("The equations have inputs without a value: "
                             f"{', '.join(sorted(map(str, missing_inputs)))}.")
        self.q, self.u, self.u_aux = list(eoms.q), list(eoms.u), list(eoms.u_aux)
        self.q_dep, self.u_dep = list(eoms.q_dep), list(eoms.u_dep)
        self.reactions = list(eoms.reactions)
        loads = eoms.loads
        groups = eoms.expressions()
        plain = eoms.plain
        t_arg = ("t", [_t])
        qa, ua_ = ("q", [plain[x] for x in eoms.q]), ("u", [plain[x] for x in eoms.u])
        ra, pa = ("r", self.inputs), ("p", self.parameters)
        aux = ("ua", [plain[x] for x in eoms.u_aux])
        aux_zero = {plain[x]: 0 for x in eoms.u_aux}
        dyn_exprs = (groups["kinematics"] + groups["bodies"] + groups["load_vectors"]
                     + groups["load_jacobians"] + groups["reactions"]
                     + list(eoms.velocity_jacobian))
        dyn_exprs = [sm.sympify(e).xreplace(aux_zero) for e in dyn_exprs]
        dyn_exprs += eoms.bias.outputs
        functions = {
            "dynamics": NumericFunction("dynamics", [t_arg, qa, ua_, ra, pa], dyn_exprs,
                                        preamble=eoms.bias.assignments),
            "holonomic": NumericFunction("holonomic", [t_arg, qa, pa], groups["holonomic"]),
            "velocity_constraints": NumericFunction(
                "velocity_constraints", [t_arg, qa, ua_, aux, pa],
                groups["velocity_constraints"]),
            "potential_energy": NumericFunction("potential_energy", [t_arg, qa, ra, pa],
                                                [eoms.potential_energy]),
        }
        self._functions = functions
        body_loads = [(i, ld) for i, ld in enumerate(loads) if ld.body is not None]
        self.spec = {
            "n_q": len(self.q), "n_u": len(self.u), "n_aux": len(self.u_aux),
            "n_bodies": len(eoms.bodies), "n_loads": len(loads), "n_inputs": len(self.inputs),
            "n_constraints": eoms.velocity_jacobian.shape[0],
            "n_holonomic": eoms.holonomic.shape[0], "n_reactions": len(self.reactions),
            "force_bodies": [ld.body for _, ld in body_loads if ld.kind == "force"],
            "force_rows": [i for i, ld in body_loads if ld.kind == "force"],
            "torque_bodies": [ld.body for _, ld in body_loads if ld.kind == "torque"],
            "torque_rows": [i for i, ld in body_loads if ld.kind == "torque"],
            "other_rows": [i for i, ld in enumerate(loads) if ld.jacobian is not None],
            "dependent_coordinates": [self.q.index(s) for s in self.q_dep],
            "dependent_speeds": [self.u.index(s) for s in self.u_dep],
            "sources": {name: f.source for name, f in functions.items()},
            "outputs": {name: f.n_outputs for name, f in functions.items()},
        }
        self._operations: int | None = None
        self.engine = Engine(self.spec)
        self.compile_time = time.perf_counter() - start

    # Saving and restoring ----------------------------------------------------------------
    def _repr_latex_(self) -> str | None:
        """The symbolic equations' LaTeX (none when restored from the cache without them)."""
        return None if self.eoms is None else self.eoms.to_latex()

    def to_dict(self) -> dict[str, Any]:
        """Everything needed to restore the numeric equations, as JSON-able data."""
        names = {key: [_symbol_record(s) for s in getattr(self, key)] for key in (
            "q", "u", "u_aux", "q_dep", "u_dep", "parameters", "inputs", "reactions")}
        return {"spec": self.spec, "symbols": names, "operations": self.operations,
                "units": dict(self.units)}

    @classmethod
    def from_dict(cls, record: dict[str, Any]) -> NumericEquationsOfMotion:
        """Restore from `to_dict` (no symbolic work; ``eoms`` is then None)."""
        return cls(None, _restore=record)

    def _from_record(self, record: dict[str, Any]) -> None:
        for key, values in record["symbols"].items():
            setattr(self, key, [_symbol_from(v) for v in values])
        self.spec = record["spec"]
        self._operations = record.get("operations")
        self.units = {str(k): str(v) for k, v in (record.get("units") or {}).items()}
        self._functions = {}
        self.engine = Engine(self.spec)

    @property
    def compiled(self) -> Any:
        """The same equations as CasADi functions (`brim_cli.dynamics.compiled`), made on
        first use: what simulation, linearization and optimization evaluate."""
        if getattr(self, "_compiled", None) is None:
            from brim_cli.dynamics.compiled import CompiledModel

            self._compiled = CompiledModel(self.spec, len(self.parameters))
        return self._compiled

    # Sizes (SpecSizes) and names -------------------------------------------------------------
    @property
    def operations(self) -> int:
        """Operations of the generated numeric code (after common subexpressions)."""
        if self._operations is None:
            self._operations = sum(f.operations for f in self._functions.values())
        return self._operations

    @property
    def state(self) -> list[sm.Basic]:
        """The state symbols, ``[q, u]``."""
        return [*self.q, *self.u]

    # Evaluations -----------------------------------------------------------------------------
    def rhs(self, t: float, x: Any, r: Any, p: Any, *, complex_step: bool = False
            ) -> np.ndarray:
        """State derivative ``[q', u']`` at time ``t`` and state ``x``.

        ``x`` must satisfy the constraints for ``u'`` to be physical; the
        accelerations always satisfy the differentiated velocity constraints.
        """
        return self.engine.rhs(t, x, r, p, complex_step)

    def mass_matrix_and_forcing(self, t: float, x: Any, r: Any, p: Any) -> tuple:
        """Unconstrained mass matrix and forcing of the speeds, and ``A u' = -c``."""
        return self.engine.mass_matrix_and_forcing(t, x, r, p)

    def reaction_forces(self, t: float, x: Any, r: Any, p: Any) -> dict[sm.Basic, float]:
        """Noncontributing forces (e.g. contact normal forces) at a consistent state."""
        return dict(zip(self.reactions, self.engine.reaction_forces(t, x, r, p).tolist()))

    def holonomic(self, t: float, q: Any, p: Any, complex_step: bool = False
                  ) -> tuple[np.ndarray, np.ndarray]:
        """Holonomic constraint residuals and their Jacobian with respect to ``q``."""
        return self.engine.holonomic(t, q, p, complex_step)

    def velocity_constraints(self, t: float, q: Any, u: Any, p: Any,
                             complex_step: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """Velocity constraint residuals ``A u + b`` and ``A`` (speeds only)."""
        return self.engine.velocity_constraints(t, q, u, p, complex_step)

    def kinetic_energy(self, t: float, x: Any, r: Any, p: Any) -> float:
        """Kinetic energy ``u^T M u / 2`` at state ``x``."""
        return self.engine.kinetic_energy(t, x, r, p)

    def potential_energy(self, t: float, x: Any, p: Any, r: Any = None) -> float:
        """Potential energy of gravity (zero at the origin) and of the springs.

        ``r`` are the input values (a spring's stiffness may be an input); default 0.
        """
        return self.engine.potential_energy(t, x, p, r)
