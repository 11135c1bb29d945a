"""The compiled numeric core: the equations of motion as CasADi functions.

Every number brim_cli computes from a model's equations (state derivatives,
constraints, Jacobians, energies) comes from one `CompiledModel`, made from the
same engine *spec* that `brim_cli.dynamics.runtime` evaluates in plain Python:

* the generated straight-line programs are run once on CasADi ``SX`` symbols
  (the source is the one the Python engine runs; only the function names
  ``sin``, ``cos``, ... are bound to CasADi's);
* the mass matrix, forcing and constraint pieces are assembled by the very
  code of `runtime.Engine.assemble`, here on object arrays of symbols;
* the constrained accelerations solve the KKT system symbolically.

The result is one expression graph of ``(t, x, r, p)``, evaluated by CasADi's
virtual machine (or compiled C, see `CompiledModel.jit`), with exact first and
second derivatives by automatic differentiation, and usable inside CasADi's
integrators (CVODES, IDAS) and IPOPT without Python in the loop.

Arguments of every function: ``t`` time (1), ``x = [q, u]`` the state, ``r``
the inputs and ``p`` the parameters, as column vectors in the spec's orders.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from brim_cli.dynamics.runtime import FUNCTIONS, Engine
from brim_cli.dynamics.sizes import SpecSizes

__all__ = ["CompiledModel", "available", "casadi", "run_program"]

try:  # CasADi is a dependency; the import is guarded for a clear message only.
    import casadi
except ImportError:  # pragma: no cover - a broken install
    casadi = None


def available() -> bool:
    """Whether CasADi can be imported."""
    return casadi is not None


def _namespace() -> dict[str, Any]:
    scope: dict[str, Any] = {name: getattr(casadi, name) for name in FUNCTIONS}
    scope.update(atan2=casadi.atan2, sign=casadi.sign, pi=float(np.pi), E=float(np.e),
                 fabs=casadi.fabs, min=_fold(casadi.fmin), max=_fold(casadi.fmax))
    return scope


def _fold(pairwise: Any) -> Any:
    """``min``/``max`` of any number of CasADi values (sympy prints ``Min`` as ``min``)."""
    def folded(first: Any, *rest: Any) -> Any:
        for value in rest:
            first = pairwise(first, value)
        return first
    return folded


def run_program(source: str, name: str, *args: Any) -> list[Any]:
    """Run a generated function (`brim_cli.dynamics.codegen`) on CasADi symbols (SX or
    MX scalars, in lists as the numeric version takes them); its outputs as a list."""
    scope = _namespace()
    exec(compile(source, f"<brim_cli {name}>", "exec"), scope)  # noqa: S102 - our own code
    return list(scope[name](*args))


def _run_symbolic(source: str, name: str, *args: Any) -> np.ndarray:
    """Run a generated function on lists of SX scalars; an object array of SX."""
    values = run_program(source, name, *args)
    out = np.empty(len(values), dtype=object)
    for i, value in enumerate(values):
        out[i] = value if isinstance(value, casadi.SX) else casadi.SX(float(value))
    return out


def _scalars(vector: Any) -> list[Any]:
    return casadi.vertsplit(vector) if vector.numel() else []


def _matrix(array: np.ndarray) -> Any:
    """An SX matrix from a 1-D or 2-D object array (numbers allowed)."""
    array = np.asarray(array, dtype=object)
    if array.ndim == 1:
        array = array.reshape(-1, 1)
    rows, columns = array.shape
    if rows == 0 or columns == 0:
        return casadi.SX(rows, columns)
    return casadi.vertcat(*[casadi.horzcat(*[casadi.SX(v) if not isinstance(v, casadi.SX)
                                             else v for v in row]) for row in array])


class CompiledModel(SpecSizes):
    """The equations of a spec as CasADi functions (see the module docstring).

    Attributes
    ----------
    t, x, r, p : casadi.SX
        The symbols of the graph (time, state, inputs, parameters).
    xdot : casadi.SX
        The state derivative ``[q', u']`` with the KKT-solved accelerations.
    holonomic, velocity : casadi.SX
        Holonomic constraint residuals ``h(q)`` and velocity constraint
        residuals ``A u + b`` (speeds only, auxiliary speeds zero).
    mass_matrix, forcing, qdot : casadi.SX
        ``M(q)``, ``F(t, x, r)`` and the coordinates' rates ``q'(q, u)``.
    velocity_jacobian, acceleration_bias : casadi.SX
        ``A`` and ``c`` of the differentiated velocity constraints ``A u' + c = 0``;
        with the multipliers, ``M u' + A^T z - F = 0`` is the implicit form of the
        dynamics that `brim_cli.optimal_control` collocates (no solve in the graph).
    """

    def __init__(self, spec: dict[str, Any], n_parameters: int) -> None:
        if casadi is None:  # pragma: no cover
            raise ImportError("brim_cli's numeric core needs CasADi: pip install casadi")
        start = time.perf_counter()
        self.spec = spec
        engine = Engine.__new__(Engine)  # the sizes and the assembly only
        engine._sizes(spec)
        self._engine = engine
        nq, nu, na = spec["n_q"], spec["n_u"], spec["n_aux"]
        sx = casadi.SX
        self.t = sx.sym("t")
        self.x = sx.sym("x", nq + nu)
        self.r = sx.sym("r", spec["n_inputs"])
        self.p = sx.sym("p", n_parameters)
        q, u = self.x[:nq], self.x[nq:]
        t_, q_, u_ = [self.t], _scalars(q), _scalars(u)
        r_, p_ = _scalars(self.r), _scalars(self.p)
        sources = spec["sources"]
        values = _run_symbolic(sources["dynamics"], "dynamics", t_, q_, u_, r_, p_)
        parts = engine.assemble(values, np.array(u_, dtype=object))
        n, nc = nu, spec["n_constraints"]
        mass = _matrix(parts["M"][:n, :n])
        forcing = _matrix(parts["F"][:n])
        self.qdot = _matrix(parts["qdot"])
        # A u' + c = 0: the velocity constraints differentiated once (implicit forms).
        self.velocity_jacobian = _matrix(parts["A"][:, :n]) if nc else sx(0, n)
        self.acceleration_bias = _matrix(parts["c"]) if nc else sx(0, 1)
        if nc:
            a = self.velocity_jacobian
            kkt = casadi.blockcat([[mass, a.T], [a, sx(nc, nc)]])
            kkt_rhs = casadi.vertcat(forcing, -_matrix(parts["c"]))
            solution = casadi.solve(kkt, kkt_rhs)
            self.udot, self.multipliers = solution[:n], -solution[n:]
        else:
            kkt, kkt_rhs = mass, forcing
            self.udot, self.multipliers = casadi.solve(mass, forcing), sx(0, 1)
        # K [u'; -multipliers] = k: kept for implicit (solve-free) derivatives.
        self.kkt, self.kkt_rhs = kkt, kkt_rhs
        self.mass_matrix, self.forcing = mass, forcing
        self.xdot = casadi.vertcat(self.qdot, self.udot)
        holonomic = _run_symbolic(sources["holonomic"], "holonomic", t_, q_, p_)
        self.holonomic = _matrix(holonomic[:spec["n_holonomic"]])
        aux_zero = [sx(0.0)] * na
        velocity = _run_symbolic(sources["velocity_constraints"], "velocity_constraints",
                                 t_, q_, u_, aux_zero, p_)
        a_all = _matrix(velocity[:nc * (nu + na)].reshape(nc, nu + na)[:, :nu]) if nc \
            else sx(0, nu)
        self.velocity = casadi.mtimes(a_all, u) + _matrix(velocity[nc * (nu + na):]) if nc \
            else sx(0, 1)
        self.potential = _matrix(_run_symbolic(sources["potential_energy"], "potential_energy",
                                               t_, q_, r_, p_))
        self.kinetic = 0.5 * casadi.mtimes([u.T, mass, u])
        self._functions: dict[str, Any] = {}
        self.build_time = time.perf_counter() - start

    # Sizes (SpecSizes) ----------------------------------------------------------------
    @property
    def dependent(self) -> list[int]:
        """Indices in ``x`` of the dependent coordinates and speeds."""
        nq = self.n_q
        return [*self.spec.get("dependent_coordinates", []),
                *[nq + i for i in self.spec.get("dependent_speeds", [])]]

    @property
    def constraints(self) -> Any:
        """All constraint residuals ``[h(q), A u + b]``."""
        return casadi.vertcat(self.holonomic, self.velocity)

    # Functions ------------------------------------------------------------------------
    def function(self, name: str) -> Any:
        """A CasADi function by name, made on first use.

        ``rhs(t, x, r, p) -> xdot``; ``rhs_jacobian(t, x, r, p) -> (xdot, dxdot/dx,
        dxdot/dr)``; ``constraints(t, x, p) -> (residuals, d residuals/dx)``;
        ``energy(t, x, r, p) -> (kinetic, potential)``; ``multipliers(t, x, r, p)``;
        ``linearization(t, x, r, p)``, the pieces of `brim_cli.dynamics.jacobians`.
        """
        if name not in self._functions:
            self._functions[name] = self._make(name)
        return self._functions[name]

    def _make(self, name: str) -> Any:
        t, x, r, p = self.t, self.x, self.r, self.p
        f = casadi.Function
        if name == "rhs":
            return f("rhs", [t, x, r, p], [self.xdot], ["t", "x", "r", "p"], ["xdot"])
        if name == "rhs_jacobian":
            return f("rhs_jacobian", [t, x, r, p],
                     [self.xdot, casadi.jacobian(self.xdot, x), casadi.jacobian(self.xdot, r)],
                     ["t", "x", "r", "p"], ["xdot", "dxdot_dx", "dxdot_dr"])
        if name == "constraints":
            c = self.constraints
            return f("constraints", [t, x, p], [c, casadi.jacobian(c, x)],
                     ["t", "x", "p"], ["residual", "jacobian"])
        if name == "energy":
            return f("energy", [t, x, r, p], [self.kinetic, self.potential],
                     ["t", "x", "r", "p"], ["kinetic", "potential"])
        if name == "multipliers":
            return f("multipliers", [t, x, r, p], [self.multipliers])
        if name == "linearization":
            return self._linearization()
        raise KeyError(name)

    def _linearization(self) -> Any:
        """``(t, x, r, p) -> (xdot, K, dR/dx, dR/dr, dq'/dx, dq'/dr, c, dc/dx)``.

        ``R(x, r, z) = K z - k`` is the KKT residual at fixed ``z = [u'; -multipliers]``,
        so ``dz/dx = -K^-1 dR/dx`` (`brim_cli.dynamics.jacobians`): AD through the
        symbolic solve instead (``rhs_jacobian``) makes a graph ten times as large.
        """
        t, x, r, p = self.t, self.x, self.r, self.p
        z = casadi.SX.sym("z", self.kkt.size1())
        residual = casadi.mtimes(self.kkt, z) - self.kkt_rhs
        d_x, d_r = casadi.jacobian(residual, x), casadi.jacobian(residual, r)
        d_x, d_r = casadi.substitute([d_x, d_r], [z],
                                     [casadi.vertcat(self.udot, -self.multipliers)])
        c = self.constraints
        return casadi.Function(
            "linearization", [t, x, r, p],
            [self.xdot, self.kkt, d_x, d_r, casadi.jacobian(self.qdot, x),
             casadi.jacobian(self.qdot, r), c, casadi.jacobian(c, x)],
            ["t", "x", "r", "p"], ["xdot", "kkt", "dres_dx", "dres_dr", "dqdot_dx",
                                   "dqdot_dr", "constraints", "dconstraints_dx"])

    # Evaluations on numbers ---------------------------------------------------------------
    def rhs(self, t: float, x: Any, r: Any, p: Any) -> np.ndarray:
        """State derivative ``[q', u']``."""
        return np.asarray(self.function("rhs")(t, x, r, p)).reshape(-1)

    def rhs_jacobian(self, t: float, x: Any, r: Any, p: Any
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``xdot`` and its exact Jacobians with respect to ``x`` and ``r``."""
        xdot, fx, fr = self.function("rhs_jacobian")(t, x, r, p)
        return (np.asarray(xdot).reshape(-1), np.asarray(fx),
                np.asarray(fr).reshape(self.n_states, -1))

    def constraint_jacobian(self, t: float, x: Any, p: Any) -> tuple[np.ndarray, np.ndarray]:
        """Constraint residuals ``[h, A u + b]`` and their exact Jacobian in ``x``."""
        c, cx = self.function("constraints")(t, x, p)
        return np.asarray(c).reshape(-1), np.asarray(cx).reshape(-1, self.n_states)
