"""The numeric engine of the equations of motion: plain Python and numpy only.

This module imports nothing from brim_cli or sympy, so that ``brim derive
--output`` can copy it verbatim into a self-contained module, and so that a
derived model can be restored from the cache without any symbolic work.

An engine is made from a *spec*: the generated source of four functions
(``dynamics``, ``holonomic``, ``velocity_constraints``, ``potential_energy``)
and the sizes that say how to read their flat outputs. Per evaluation the
unconstrained mass matrix ``M`` and forcing ``F`` are assembled from the
bodies' partial velocities, and the constrained accelerations solve

    [ M  A^T ] [ u' ]   [  F ]
    [ A   0  ] [ mu ] = [ -c ]
"""

from __future__ import annotations

import cmath
import math
from typing import Any

import numpy as np

__all__ = ["COMPLEX_NAMESPACE", "REAL_NAMESPACE", "CompiledFunction", "Engine",
           "compile_function"]


def _complex_atan2(y: complex, x: complex) -> complex:
    """atan2 continued analytically around the real point (for complex steps)."""
    y, x = complex(y), complex(x)
    base = math.atan2(y.real, x.real)
    denominator = x.real ** 2 + y.real ** 2
    if denominator == 0:
        return complex(base)
    return complex(base, (x.real * y.imag - y.real * x.imag) / denominator)


def _real_sign(x: float) -> float:
    return math.copysign(1.0, x) if x else 0.0


def _complex_sign(x: complex) -> float:
    return _real_sign(complex(x).real)


FUNCTIONS = ("sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh",
             "exp", "log", "sqrt")
REAL_NAMESPACE: dict[str, Any] = {name: getattr(math, name) for name in FUNCTIONS}
REAL_NAMESPACE.update(atan2=math.atan2, pi=math.pi, E=math.e, sign=_real_sign)
COMPLEX_NAMESPACE: dict[str, Any] = {name: getattr(cmath, name) for name in FUNCTIONS}
COMPLEX_NAMESPACE.update(atan2=_complex_atan2, pi=math.pi, E=math.e, sign=_complex_sign)


def compile_function(source: str, name: str, complex_values: bool = False) -> Any:
    """Compile generated source (``def name(...)``) with the math or cmath functions."""
    scope = dict(COMPLEX_NAMESPACE if complex_values else REAL_NAMESPACE)
    exec(compile(source, f"<brim_cli {name}>", "exec"), scope)  # noqa: S102 - our own code
    return scope[name]


class CompiledFunction:
    """A generated function, evaluated on floats or (for complex steps) complex numbers."""

    def __init__(self, source: str, name: str, n_outputs: int) -> None:
        self.source, self.name, self.n_outputs = source, name, n_outputs
        self._real = compile_function(source, name)
        self._complex: Any = None

    def __call__(self, *args: Any, complex_step: bool = False) -> np.ndarray:
        if complex_step:
            if self._complex is None:
                self._complex = compile_function(self.source, self.name, True)
            values = self._complex(*[np.asarray(a, dtype=complex).tolist() for a in args])
            return np.array(values, dtype=complex).reshape(self.n_outputs)
        values = self._real(*[np.asarray(a, dtype=float).tolist() for a in args])
        return np.array(values, dtype=float).reshape(self.n_outputs)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross products of (k, 3) arrays."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape), dtype=np.result_type(a, b))
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


class Engine:
    """State derivatives, constraints, energies and contact forces from a spec.

    Arguments of every method: ``t`` time, ``x = [q, u]`` the state, ``r`` the
    inputs and ``p`` the parameters, as sequences in the spec's orders.
    """

    def __init__(self, spec: dict[str, Any]) -> None:
        self._sizes(spec)
        sources, sizes = spec["sources"], spec["outputs"]
        self._dynamics = CompiledFunction(sources["dynamics"], "dynamics", sizes["dynamics"])
        self._holonomic = CompiledFunction(sources["holonomic"], "holonomic", sizes["holonomic"])
        self._velocity = CompiledFunction(sources["velocity_constraints"], "velocity_constraints",
                                   sizes["velocity_constraints"])
        self._potential = CompiledFunction(sources["potential_energy"], "potential_energy", 1)

    def _sizes(self, spec: dict[str, Any]) -> None:
        self.spec = spec
        self.n_q, self.n_u, self.n_aux = spec["n_q"], spec["n_u"], spec["n_aux"]
        self.n_all = self.n_u + self.n_aux
        self.n_bodies, self.n_loads = spec["n_bodies"], spec["n_loads"]
        self.n_constraints, self.n_holonomic = spec["n_constraints"], spec["n_holonomic"]
        self.n_reactions = spec["n_reactions"]
        self.n_inputs = spec["n_inputs"]
        self.force_bodies = np.array(spec["force_bodies"], dtype=int)
        self.force_rows = np.array(spec["force_rows"], dtype=int)
        self.torque_bodies = np.array(spec["torque_bodies"], dtype=int)
        self.torque_rows = np.array(spec["torque_rows"], dtype=int)
        self.other_rows = np.array(spec["other_rows"], dtype=int)

    # Reading the flat outputs -------------------------------------------------------
    def _unpack(self, values: np.ndarray) -> dict[str, np.ndarray]:
        na, nb, nl, nc = self.n_all, self.n_bodies, self.n_loads, self.n_constraints
        out: dict[str, np.ndarray] = {}
        pos = 0

        def take(key: str, size: int, shape: tuple[int, ...]) -> None:
            nonlocal pos
            out[key] = values[pos:pos + size].reshape(shape)
            pos += size

        take("qdot", self.n_q, (self.n_q,))
        per_body = 10 + 6 * na
        take("bodies", per_body * nb, (nb, per_body))
        body = out.pop("bodies")
        out["mass"] = body[:, 0]
        out["inertia"] = body[:, 1:10].reshape(nb, 3, 3)
        out["jv"] = body[:, 10:10 + 3 * na].reshape(nb, 3, na)
        out["jw"] = body[:, 10 + 3 * na:].reshape(nb, 3, na)
        take("load_f", 3 * nl, (nl, 3))
        take("load_j", 3 * na * len(self.other_rows), (len(self.other_rows), 3, na))
        take("gains", na * self.n_reactions, (na, self.n_reactions))
        take("A", nc * na, (nc, na))
        take("bias", 6 * nb, (nb, 6))
        take("c", nc, (nc,))
        return out

    def evaluate(self, t: float, x: Any, r: Any, p: Any, complex_step: bool = False
                 ) -> dict[str, np.ndarray]:
        """All pieces at a state, with the unconstrained ``M`` and ``F`` of all speeds."""
        x = np.asarray(x)
        q, u = x[:self.n_q], x[self.n_q:self.n_q + self.n_u]
        return self.assemble(self._dynamics([t], q, u, r, p, complex_step=complex_step), u)

    def assemble(self, values: np.ndarray, u: Any) -> dict[str, np.ndarray]:
        """The pieces from the flat outputs of ``dynamics`` at speeds ``u``.

        Plain numpy operations, so that the same assembly also runs on object
        arrays of symbolic scalars (how `brim_cli.dynamics.compiled` builds its
        compiled graph from this very code).
        """
        n, na, nb = self.n_u, self.n_all, self.n_bodies
        parts = self._unpack(values)
        m, inertia, jv, jw = parts["mass"], parts["inertia"], parts["jv"], parts["jw"]
        jv_rows = jv.reshape(3 * nb, na)
        jw_rows = jw.reshape(3 * nb, na)
        i_jw = np.matmul(inertia, jw)
        mass_matrix = (jv_rows.T * np.repeat(m, 3)) @ jv_rows + \
            jw_rows.T @ i_jw.reshape(3 * nb, na)
        v0 = jv[:, :, :n] @ u
        w0 = jw[:, :, :n] @ u
        spin = np.matmul(inertia, w0[:, :, None])[:, :, 0]
        bias = parts["bias"]
        a0 = bias[:, :3] + _cross(w0, v0)
        euler = np.matmul(inertia, bias[:, 3:, None])[:, :, 0] + _cross(w0, spin)
        inertial = jv_rows.T @ (a0 * m[:, None]).reshape(-1) + jw_rows.T @ euler.reshape(-1)
        f = parts["load_f"]
        active = jv[self.force_bodies].reshape(-1, na).T @ f[self.force_rows].reshape(-1)
        if len(self.torque_rows):
            active = active + jw[self.torque_bodies].reshape(-1, na).T @ \
                f[self.torque_rows].reshape(-1)
        if len(self.other_rows):
            active = active + parts["load_j"].reshape(-1, na).T @ \
                f[self.other_rows].reshape(-1)
        parts["M"] = mass_matrix
        parts["F"] = active - inertial
        return parts

    def solve(self, parts: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """Accelerations of all speeds and the constraint multipliers."""
        n, nc = self.n_u, self.n_constraints
        mass_matrix, forcing = parts["M"][:n, :n], parts["F"][:n]
        if nc == 0:
            return np.linalg.solve(mass_matrix, forcing), np.zeros(0, dtype=forcing.dtype)
        a = parts["A"][:, :n]
        kkt = np.zeros((n + nc, n + nc), dtype=forcing.dtype)
        kkt[:n, :n] = mass_matrix
        kkt[:n, n:] = a.T
        kkt[n:, :n] = a
        rhs = np.empty(n + nc, dtype=forcing.dtype)
        rhs[:n] = forcing
        rhs[n:] = -parts["c"]
        try:
            solution = np.linalg.solve(kkt, rhs)
        except np.linalg.LinAlgError:
            raise ValueError("the constraint Jacobian is singular at this state: the state "
                             "must satisfy the constraints (make it consistent with "
                             "project()) and not be a singular configuration") from None
        return solution[:n], -solution[n:]

    # Public evaluations ----------------------------------------------------------
    def rhs(self, t: float, x: Any, r: Any, p: Any, complex_step: bool = False) -> np.ndarray:
        """State derivative ``[q', u']``; ``x`` should satisfy the constraints."""
        parts = self.evaluate(t, x, r, p, complex_step)
        udot, _ = self.solve(parts)
        return np.concatenate([parts["qdot"], udot])

    def mass_matrix_and_forcing(self, t: float, x: Any, r: Any, p: Any
                                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Unconstrained ``M``, ``F`` of the speeds and the constraints ``A u' = -c``."""
        parts = self.evaluate(t, x, r, p)
        n = self.n_u
        return parts["M"][:n, :n], parts["F"][:n], parts["A"][:, :n], -parts["c"]

    def reaction_forces(self, t: float, x: Any, r: Any, p: Any) -> np.ndarray:
        """Noncontributing forces (contact normal forces) at a consistent state."""
        if not self.n_reactions:
            return np.zeros(0)
        parts = self.evaluate(t, x, r, p)
        udot, lam = self.solve(parts)
        n = self.n_u
        e_aux = parts["F"][n:] - parts["M"][n:, :n] @ udot
        if self.n_constraints:
            e_aux = e_aux + parts["A"][:, n:].T @ lam
        return np.linalg.lstsq(parts["gains"][n:, :], -e_aux, rcond=None)[0]

    def holonomic(self, t: float, q: Any, p: Any, complex_step: bool = False
                  ) -> tuple[np.ndarray, np.ndarray]:
        """Holonomic constraint residuals and their Jacobian with respect to ``q``."""
        values = self._holonomic([t], q, p, complex_step=complex_step)
        nh = self.n_holonomic
        return values[:nh], values[nh:].reshape(nh, self.n_q)

    def velocity_constraints(self, t: float, q: Any, u: Any, p: Any,
                             complex_step: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """Velocity constraint residuals ``A u + b`` and ``A`` (speeds only)."""
        nc, na = self.n_constraints, self.n_all
        values = self._velocity([t], q, u, np.zeros(self.n_aux), p, complex_step=complex_step)
        a = values[:nc * na].reshape(nc, na)[:, :self.n_u]
        return a @ np.asarray(u) + values[nc * na:], a

    def project(self, t: float, x: Any, p: Any, tolerance: float = 1e-13,
                iterations: int = 30) -> np.ndarray:
        """The consistent state nearest ``x`` that keeps its independent coordinates and
        speeds: Newton's method on the holonomic constraints for the dependent
        coordinates, then the velocity constraints for the dependent speeds."""
        x = np.array(x, dtype=float)
        nq = self.n_q
        dep_q = list(self.spec.get("dependent_coordinates", []))
        for _ in range(iterations):
            if not dep_q:
                break
            residual, jacobian = self.holonomic(t, x[:nq], p)
            if np.max(np.abs(residual)) < tolerance:
                break
            step = np.linalg.lstsq(jacobian[:, dep_q], residual, rcond=None)[0]
            x[dep_q] -= step
        dep_u = list(self.spec.get("dependent_speeds", []))
        if self.n_constraints and dep_u:
            residual, a = self.velocity_constraints(t, x[:nq], x[nq:], p)
            x[[nq + i for i in dep_u]] -= np.linalg.solve(a[:, dep_u], residual)
        return x

    def kinetic_energy(self, t: float, x: Any, r: Any, p: Any) -> float:
        """Kinetic energy ``u^T M u / 2``."""
        parts = self.evaluate(t, x, r, p)
        u = np.asarray(x)[self.n_q:self.n_q + self.n_u]
        return float(u @ parts["M"][:self.n_u, :self.n_u] @ u / 2)

    def potential_energy(self, t: float, x: Any, p: Any, r: Any = None) -> float:
        """Potential energy of gravity (zero at the origin) and of the springs.

        ``r`` are the input values (a spring's stiffness may be an input); default 0.
        """
        if r is None:
            r = np.zeros(self.n_inputs)
        return float(self._potential([t], np.asarray(x)[:self.n_q], r, p)[0])
