"""Direct collocation of a model's equations: the nonlinear program IPOPT solves.

The dynamics are collocated in their implicit form, with the constraint
multipliers as unknowns: at each collocation point

    q' = qdot(q, u)                       (kinematics)
    M(q) u' + A(q)^T z - F(t, q, u, r) = 0   (dynamics, z the multipliers)

and the constraints at each node: the holonomic ones ``h(q) = 0`` and those
velocity constraints ``A u + b = 0`` that are not time derivatives of them
(the rows are picked by rank, `independent_velocity_rows`). No linear system is
solved inside the graph, so the exact Hessian stays small: the probe in
``optimal_control.md`` spent nearly all of its time differentiating through
the KKT elimination.

Collocations (``h`` the interval, ``N`` nodes):

* ``backward_euler`` (the SymBRiM paper's, as opty writes it): for
  ``k = 1..N-1``, ``q_k - q_{k-1} = h qdot(x_k)`` and the dynamics at node ``k``
  with ``u' = (u_k - u_{k-1}) / h``; the constraints hold at nodes ``1..N-1``
  and the integrals are ``h`` times the sum over all ``N`` nodes.
* ``trapezoidal``: ``x_k - x_{k-1} = h/2 (f_{k-1} + f_k)`` with the
  accelerations as unknowns at every node; the differentiated velocity
  constraints ``A u' + c = 0`` hold at every node and the constraints
  themselves at the first (index 1: the trapezoid on the position- or
  velocity-level forms has a near-null zig-zag mode in the multipliers, and
  took over 1100 iterations on the Whipple lane change); trapezoidal integrals.
* ``hermite_simpson`` (compressed): the trapezoid's unknowns plus accelerations
  and multipliers at each interval's midpoint, where the state is the cubic
  Hermite interpolant and the inputs are linear; the differentiated velocity
  constraints ``A u' + c = 0`` hold at the midpoints; Simpson integrals.

Variables are stored node by node (the columns of one matrix), so that the
Jacobian is banded for the sparse solver inside IPOPT.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["COLLOCATIONS", "Layout", "NodeFunctions", "Transcription",
           "independent_velocity_rows"]

COLLOCATIONS = ("backward_euler", "trapezoidal", "hermite_simpson")


def _casadi() -> Any:
    import casadi

    return casadi


def independent_velocity_rows(model: Any, p: np.ndarray, seed: int = 0) -> list[int]:
    """Rows of the velocity constraints that, with the time derivatives of the
    holonomic constraints, span all of them: the ones to impose beside ``h(q) = 0``.

    Picked greedily by rank at a random state (generic: a rank that holds at a
    random state holds almost everywhere).

    Raises
    ------
    ValueError
        When the holonomic constraints' derivatives are not among the velocity
        constraints (then the constraint set is not the one the equations use).
    """
    ca = _casadi()
    nq, nc, nh = model.n_q, model.velocity_jacobian.size1(), model.holonomic.size1()
    q, u = model.x[:nq], model.x[nq:]
    rates = ca.mtimes(ca.jacobian(model.holonomic, q), ca.jacobian(model.qdot, u))
    pieces = ca.Function("rows", [model.t, model.x, model.p],
                         [rates, model.velocity_jacobian])
    x = np.random.default_rng(seed).uniform(-0.5, 0.5, model.n_states)
    g, a = (np.asarray(v, dtype=float) for v in pieces(0.3, x, p))
    g = g.reshape(nh, -1)
    chosen: list[int] = []
    basis = g
    tol = 1e-9 * max(1.0, float(np.abs(a).max(initial=0.0)))
    rank = np.linalg.matrix_rank(basis, tol) if nh else 0
    for row in range(nc):
        trial = np.vstack([basis, a[row]]) if basis.size else a[row:row + 1]
        if np.linalg.matrix_rank(trial, tol) > rank:
            chosen.append(row)
            basis, rank = trial, rank + 1
    if rank != nc or len(chosen) != nc - nh:
        raise ValueError(f"the {nh} holonomic constraint(s) and the {nc} velocity constraints "
                         "do not fit: the velocity constraints must contain the holonomic "
                         "ones' time derivatives (sympy's System does this unless "
                         "velocity_constraints is set by hand)")
    return chosen


@dataclass
class NodeFunctions:
    """The model's equations at one point, as CasADi functions (SX inside).

    ``kinematics(x, p) -> q'``; ``dynamics(t, x, ud, z, r, p) -> M ud + A^T z - F``;
    ``constraints(t, x, p) -> [h; A_S u + b_S]`` at a node; ``all_constraints(t, x, p)
    -> [h; A u + b]``; ``velocity(t, x, p) -> A u + b``; ``accelerations(t, x, ud, p)
    -> A ud + c``; ``corrections(x, [g; m], p) -> [dh/dq^T g; A^T m]``, the projections
    that stabilize the implicit collocations.
    """

    kinematics: Any
    dynamics: Any
    constraints: Any
    all_constraints: Any
    velocity: Any
    accelerations: Any
    corrections: Any
    n_q: int
    n_u: int
    n_c: int
    n_h: int
    n_inputs: int

    @classmethod
    def of(cls, model: Any, p: np.ndarray) -> NodeFunctions:
        ca = _casadi()
        t, x, r, pp = model.t, model.x, model.r, model.p
        nu, nc = model.n_u, model.velocity_jacobian.size1()
        ud, z = ca.SX.sym("ud", nu), ca.SX.sym("z", nc)
        corr = ca.SX.sym("corr", model.holonomic.size1() + nc)
        a = model.velocity_jacobian
        residual = ca.mtimes(model.mass_matrix, ud) - model.forcing
        if nc:
            residual = residual + ca.mtimes(a.T, z)
        rows = independent_velocity_rows(model, p)
        chosen = model.velocity[rows] if rows else ca.SX(0, 1)
        f = ca.Function
        return cls(
            kinematics=f("kinematics", [x, pp], [model.qdot]),
            dynamics=f("dynamics", [t, x, ud, z, r, pp], [residual]),
            constraints=f("constraints", [t, x, pp], [ca.vertcat(model.holonomic, chosen)]),
            all_constraints=f("all_constraints", [t, x, pp],
                              [ca.vertcat(model.holonomic, model.velocity)]),
            velocity=f("velocity", [t, x, pp], [model.velocity]),
            accelerations=f("accelerations", [t, x, ud, pp],
                            [ca.mtimes(a, ud) + model.acceleration_bias]),
            corrections=f("corrections", [x, corr, pp], [ca.vertcat(
                ca.mtimes(ca.jacobian(model.holonomic, model.x[:model.n_q]).T,
                          corr[:model.holonomic.size1()]),
                ca.mtimes(a.T, corr[model.holonomic.size1():]))]),
            n_q=model.n_q, n_u=nu, n_c=nc, n_h=model.holonomic.size1(),
            n_inputs=model.r.size1())


@dataclass
class Layout:
    """Where each unknown sits in the column of a node.

    A column holds ``[x (n_x), r (n_free), ud (n_u or 0), z (n_c),
    midpoint ud (n_u or 0), midpoint z (n_c or 0), corrections (n_h + n_c or 0)]``; the duration, when free,
    is the last variable after the ``N`` columns.
    """

    n_x: int
    n_free: int
    n_ud: int
    n_z: int
    n_mid: int
    nodes: int
    free_duration: bool
    n_corr: int = 0

    @property
    def per_node(self) -> int:
        return self.n_x + self.n_free + self.n_ud + self.n_z + self.n_mid + self.n_corr

    @property
    def size(self) -> int:
        return self.per_node * self.nodes + int(self.free_duration)

    def slices(self) -> dict[str, slice]:
        out, start = {}, 0
        for name, n in (("x", self.n_x), ("r", self.n_free), ("ud", self.n_ud),
                        ("z", self.n_z), ("mid", self.n_mid), ("corr", self.n_corr)):
            out[name] = slice(start, start + n)
            start += n
        return out

    def pack(self, parts: dict[str, np.ndarray], duration: float | None = None) -> np.ndarray:
        """The flat vector from per-node blocks ``(n, N)`` by name (missing: zeros)."""
        columns = np.zeros((self.per_node, self.nodes))
        for name, where in self.slices().items():
            if name in parts and where.stop > where.start:
                columns[where] = parts[name]
        flat = columns.reshape(-1, order="F")
        return np.append(flat, duration) if self.free_duration else flat

    def unpack(self, w: np.ndarray) -> dict[str, np.ndarray]:
        w = np.asarray(w, dtype=float).reshape(-1)
        columns = w[:self.per_node * self.nodes].reshape(self.per_node, self.nodes, order="F")
        parts = {name: columns[where] for name, where in self.slices().items()}
        if self.free_duration:
            parts["duration"] = np.array(w[-1])
        return parts


@dataclass
class Block:
    """Equations (or objective contributions) repeated over instances.

    ``function(v, d)`` gives the block's rows at one instance (a scalar for an
    objective block), where ``v`` gathers unknowns by ``index[instance]`` and
    ``d`` is the instance's column of constant ``data`` (node number, quadrature
    weight). All of the NLP is made of blocks, so its Jacobian and Hessian are
    the blocks' small SX derivatives scattered into place: no AD through the
    whole graph (which made the exact Hessian the slowest part).
    """

    name: str
    function: Any
    index: np.ndarray
    data: np.ndarray

    def __post_init__(self) -> None:
        self.index = np.asarray(self.index, dtype=np.int64).reshape(-1, self.function.size1_in(0))
        self.data = np.asarray(self.data, dtype=float).reshape(self.function.size1_in(1),
                                                               self.index.shape[0])
        if self.index.shape[1] > 1 and not np.all(np.diff(self.index, axis=1) > 0):
            raise ValueError(f"block {self.name}: the unknowns must be gathered in increasing "
                             "order")

    @property
    def instances(self) -> int:
        return self.index.shape[0]

    @property
    def rows(self) -> int:
        return self.function.size1_out(0)


def _scatter(values: Any, rows: np.ndarray, cols: np.ndarray, shape: tuple[int, int]
             ) -> Any:
    """A sparse MX of ``shape`` whose entry (rows[i], cols[i]) sums ``values[i]``."""
    import scipy.sparse as sps

    ca = _casadi()
    keys = cols.astype(np.int64) * shape[0] + rows.astype(np.int64)
    unique, inverse = np.unique(keys, return_inverse=True)
    sparsity = ca.Sparsity.triplet(shape[0], shape[1], (unique % shape[0]).tolist(),
                                   (unique // shape[0]).tolist())
    if len(unique) == len(keys) and np.all(np.diff(inverse) > 0):
        nonzeros = values
    else:
        select = sps.csc_matrix((np.ones(len(keys)), (inverse, np.arange(len(keys)))),
                                shape=(len(unique), len(keys)))
        select.sort_indices()
        nonzeros = ca.mtimes(ca.DM(ca.Sparsity(len(unique), len(keys), select.indptr.tolist(),
                                               select.indices.tolist()), select.data), values)
    return ca.MX(sparsity, nonzeros)


class BlockNLP:
    """An NLP of constraint and objective `Block` s, with hand-assembled derivatives.

    `nlpsol_input` gives IPOPT's problem; `options` its ``jac_g``, ``grad_f``
    and ``hess_lag`` functions.
    """

    def __init__(self, n_w: int, constraints: list[Block], objective: list[Block],
                 native_code: bool = False) -> None:
        ca = _casadi()
        self.n_w = n_w
        self.native_code = native_code
        self.native: list[str] = []
        """Names of the derivative functions that run as native code."""
        self.to_build: list[Any] = []
        """Derivative functions not in the native cache (`build_native` compiles them)."""
        self.constraints, self.objective = constraints, objective
        self.w = ca.MX.sym("w", n_w)
        self.lam_f = ca.MX.sym("lam_f")
        self.n_g = sum(b.rows * b.instances for b in constraints)
        self.lam_g = ca.MX.sym("lam_g", self.n_g)
        self._offsets = np.cumsum([0] + [b.rows * b.instances for b in constraints])

    def _gather(self, block: Block) -> Any:
        ca = _casadi()
        flat = self.w[block.index.reshape(-1).tolist()]
        return ca.reshape(flat, block.index.shape[1], block.instances)

    def _call(self, block: Block, function: Any, *extra: Any, derivative: bool = False
              ) -> Any:
        mapped = function.map(block.instances)
        if derivative and self.native_code:
            mapped = self._native(mapped)
        return mapped(self._gather(block), _casadi().DM(block.data), *extra)

    def _native(self, mapped: Any) -> Any:
        """A block's mapped derivative as native code when it is in the cache; else
        it is listed for `build_native` (`brim_cli.dynamics.native`)."""
        from brim_cli.dynamics import native

        compiled = native.compiled_function(mapped, build=False)
        if compiled is not mapped:
            self.native.append(mapped.name())
            return compiled
        self.to_build.append(mapped)
        return mapped

    def build_native(self) -> int:
        """Start compiling the derivatives that had no native code, in the background
        (after the solve, so that the compiler does not slow it); how many started."""
        import os

        from brim_cli.dynamics import native

        if os.environ.get("BRIM_NATIVE_BACKGROUND", "1").strip() == "0":
            return 0
        return sum(bool(native.build_in_background(f)) for f in self.to_build)

    def g(self) -> Any:
        ca = _casadi()
        pieces = [ca.vec(self._call(b, b.function)) for b in self.constraints]
        return ca.vertcat(*pieces) if pieces else ca.MX(0, 1)

    def f(self) -> Any:
        ca = _casadi()
        return sum(ca.sum2(self._call(b, b.function)) for b in self.objective)

    def jacobian(self) -> Any:
        ca = _casadi()
        values, rows, cols = [], [], []
        for offset, b in zip(self._offsets, self.constraints):
            v, d = _symbols(b)
            jac = ca.jacobian(b.function(v, d), v)
            sp = jac.sparsity()
            fn = ca.Function(f"{b.name}_jac", [v, d], [jac.nz[:] if sp.nnz() else ca.SX(0, 1)])
            r_local, c_local = np.array(sp.get_triplet())
            if not len(r_local):
                continue
            inst = np.arange(b.instances)[:, None]
            rows.append((offset + inst * b.rows + r_local[None, :]).reshape(-1))
            cols.append(b.index[:, c_local].reshape(-1))
            values.append(ca.vec(self._call(b, fn, derivative=True)))
        if not values:
            return ca.MX(self.n_g, self.n_w)
        return _scatter(ca.vertcat(*values), np.concatenate(rows), np.concatenate(cols),
                        (self.n_g, self.n_w))

    def gradient(self) -> Any:
        ca = _casadi()
        values, rows = [], []
        for b in self.objective:
            v, d = _symbols(b)
            grad = ca.gradient(b.function(v, d), v)
            fn = ca.Function(f"{b.name}_grad", [v, d], [ca.densify(grad)])
            values.append(ca.vec(self._call(b, fn, derivative=True)))
            rows.append(b.index.reshape(-1))
        rows_ = np.concatenate(rows)
        return ca.densify(_scatter(ca.vertcat(*values), rows_, np.zeros_like(rows_),
                                   (self.n_w, 1)))

    def hessian(self) -> Any:
        ca = _casadi()
        values, rows, cols = [], [], []
        parts = [(b, self.lam_g[int(o):int(o) + b.rows * b.instances], True)
                 for o, b in zip(self._offsets, self.constraints)]
        parts += [(b, self.lam_f, False) for b in self.objective]
        for b, lam, is_constraint in parts:
            v, d = _symbols(b)
            weight = ca.SX.sym("lam", b.rows if is_constraint else 1)
            value = ca.dot(weight, b.function(v, d)) if is_constraint else \
                weight * b.function(v, d)
            hess = ca.hessian(value, v)[0]
            sp = hess.sparsity()
            if not sp.nnz():
                continue
            r_local, c_local = np.array(sp.get_triplet())
            # the index of an instance increases along v (checked in Block), so the
            # upper triangle of the block's Hessian lands in the upper triangle
            keep = r_local <= c_local
            gr, gc = b.index[:, r_local], b.index[:, c_local]
            nz = ca.vertcat(*[hess.nz[int(j)] for j in np.flatnonzero(keep)])
            fn = ca.Function(f"{b.name}_hess", [v, d, weight], [nz])
            lam_matrix = ca.reshape(lam, weight.size1(), b.instances) if is_constraint else \
                ca.repmat(lam, 1, b.instances)
            values.append(ca.vec(self._call(b, fn, lam_matrix, derivative=True)))
            rows.append(gr[:, keep].reshape(-1))
            cols.append(gc[:, keep].reshape(-1))
        return _scatter(ca.vertcat(*values), np.concatenate(rows), np.concatenate(cols),
                        (self.n_w, self.n_w))

    def options(self) -> dict[str, Any]:
        """``jac_g``, ``grad_f`` and ``hess_lag`` for `casadi.nlpsol`."""
        ca = _casadi()
        p = ca.MX.sym("p", 0)
        w, g, f = self.w, self.g(), self.f()
        return {
            "jac_g": ca.Function("nlp_jac_g", [w, p], [g, self.jacobian()],
                                 ["x", "p"], ["g", "jac_g_x"]),
            "grad_f": ca.Function("nlp_grad_f", [w, p], [f, self.gradient()],
                                  ["x", "p"], ["f", "grad_f_x"]),
            "hess_lag": ca.Function("nlp_hess_l", [w, p, self.lam_f, self.lam_g],
                                    [self.hessian()],
                                    ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]),
        }


def _symbols(block: Block) -> tuple[Any, Any]:
    ca = _casadi()
    return (ca.SX.sym("v", block.function.size1_in(0)),
            ca.SX.sym("d", block.function.size1_in(1)))


@dataclass
class Transcription:
    """A collocated problem as `Block` s (see the module docstring).

    Parameters
    ----------
    functions : NodeFunctions
    p : array
        Parameter values.
    inputs : casadi.Function
        ``(t, x, r_free) -> r``: all of the model's inputs from the optimized
        ones (the fixed ones are functions of the time and state).
    n_free : int
        Number of optimized inputs.
    integrands : list of casadi.Function
        ``(t, x, r) -> value``, one per objective term.
    weights : list of float
        The terms' weights.
    nodes : int
    duration : float or (low, high)
        Fixed, or free within bounds (then the last unknown).
    collocation : str
        One of `COLLOCATIONS`.
    consistent_start : bool
        Backward Euler only: whether the first node satisfies all constraints.
        opty (and so the SymBRiM paper) imposes the constraints only at the
        collocation points, nodes 1 to N-1, which leaves the first node free:
        the state at node 1 then need not be reachable (see
        docs/optimal_control.md).
    """

    functions: NodeFunctions
    p: np.ndarray
    inputs: Any
    n_free: int
    integrands: list[Any]
    weights: list[float]
    nodes: int
    duration: float | tuple[float, float]
    collocation: str
    consistent_start: bool = True
    layout: Layout = field(init=False)

    def __post_init__(self) -> None:
        if self.collocation not in COLLOCATIONS:
            raise ValueError(f"unknown collocation {self.collocation!r}; one of "
                             f"{', '.join(COLLOCATIONS)}")
        fn = self.functions
        implicit = self.collocation != "backward_euler"
        mid = self.collocation == "hermite_simpson"
        self.layout = Layout(fn.n_q + fn.n_u, self.n_free, fn.n_u if implicit else 0, fn.n_c,
                             (fn.n_u + fn.n_c) if mid else 0, self.nodes,
                             isinstance(self.duration, tuple),
                             (fn.n_h + fn.n_c) if implicit else 0)

    # Indices ---------------------------------------------------------------------------
    def _at(self, k: int, *parts: str) -> list[int]:
        lay, s = self.layout, self.layout.slices()
        base = k * lay.per_node
        return [base + i for part in parts for i in range(s[part].start, s[part].stop)]

    def _index(self, instances: range, make: Any) -> np.ndarray:
        lay = self.layout
        tail = [lay.size - 1] if lay.free_duration else []
        return np.array([make(k) + tail for k in instances], dtype=np.int64).reshape(
            len(instances), -1)

    def _interval(self, free: Any) -> Any:
        return free / (self.nodes - 1) if self.layout.free_duration else \
            float(self.duration) / (self.nodes - 1)

    # Pieces of instance functions --------------------------------------------------------
    def _split(self, v: Any, sizes: list[int]) -> list[Any]:
        out, start = [], 0
        for n in sizes:
            out.append(v[start:start + n])
            start += n
        out.append(v[start] if self.layout.free_duration else None)
        return out

    def _f(self, x: Any, ud: Any) -> Any:
        ca = _casadi()
        return ca.vertcat(self.functions.kinematics(x, self.p), ud)

    def _integrand(self, t: Any, x: Any, r: Any, weights: list[float]) -> Any:
        return sum(w * term(t, x, r) for w, term in zip(weights, self.integrands))

    # Blocks -------------------------------------------------------------------------------
    def blocks(self, weights: list[float] | None = None) -> tuple[list[Block], list[Block]]:
        """``(constraint blocks, objective blocks)``; ``weights`` replaces the terms'
        weights (e.g. one term alone, to report its integral)."""
        ca = _casadi()
        fn, lay, n, p = self.functions, self.layout, self.nodes, self.p
        weights = self.weights if weights is None else weights
        nx, nf, nu, nc, nq = lay.n_x, lay.n_free, fn.n_u, fn.n_c, fn.n_q
        tail = 1 if lay.free_duration else 0
        sx = ca.SX.sym
        cons: list[Block] = []
        objective: list[Block] = []

        def function(name: str, size: int, n_data: int, body: Any) -> Any:
            v, d = sx("v", size), sx("d", n_data)
            return ca.Function(name, [v, d], [body(v, d)])

        def node_objective(v: Any, d: Any) -> Any:
            x, rf, ud, free = self._split(v, [nx, nf, lay.n_ud])
            h = self._interval(free)
            t = d[0] * h
            return d[1] * h * self._integrand(t, x, self.inputs(t, x, rf), weights)

        # objective at the nodes: quadrature coefficients per collocation
        if self.collocation == "backward_euler":
            coefficients = np.ones(n)
        elif self.collocation == "trapezoidal":
            coefficients = np.ones(n)
            coefficients[[0, -1]] = 0.5
        else:
            coefficients = np.full(n, 2 / 6)
            coefficients[[0, -1]] = 1 / 6
        objective.append(Block(
            "objective", function("objective", nx + nf + lay.n_ud + tail, 2, node_objective),
            self._index(range(n), lambda k: self._at(k, "x", "r", "ud")),
            np.vstack([np.arange(n), coefficients])))

        if self.collocation == "backward_euler":
            def interval(v: Any, d: Any) -> Any:
                x0, x1, rf, z, free = self._split(v, [nx, nx, nf, nc])
                h = self._interval(free)
                t = d[0] * h
                u0, u1 = x0[nq:], x1[nq:]
                r = self.inputs(t, x1, rf)
                return ca.vertcat(x1[:nq] - x0[:nq] - h * fn.kinematics(x1, p),
                                  h * fn.dynamics(t, x1, (u1 - u0) / h, z, r, p),
                                  fn.constraints(t, x1, p))

            cons.append(Block("backward_euler", function("be", 2 * nx + nf + nc + tail, 1,
                                                         interval),
                              self._index(range(1, n), lambda k: self._at(k - 1, "x")
                                          + self._at(k, "x", "r", "z")),
                              np.arange(1, n)[None, :]))
            if self.consistent_start:
                cons.append(Block("start", function(
                    "start", nx, 1, lambda v, d: fn.all_constraints(0.0, v, p)),
                    self._index(range(1), lambda k: self._at(0, "x"))[:, :nx],
                    np.zeros((1, 1))))
            return cons, objective

        nk = fn.n_h + nc  # the corrections of an interval's end

        def node(v: Any, d: Any) -> Any:
            x, rf, ud, z, free = self._split(v, [nx, nf, nu, nc])
            t = d[0] * self._interval(free)
            # the dynamics, the differentiated velocity constraints (which fix the
            # multipliers) and the constraints themselves, at every node
            return ca.vertcat(fn.dynamics(t, x, ud, z, self.inputs(t, x, rf), p),
                              fn.accelerations(t, x, ud, p), fn.all_constraints(t, x, p))

        columns = lambda k: self._at(k, "x", "r", "ud", "z")  # noqa: E731
        cons.append(Block("nodes", function("nodes", nx + nf + nu + nc + tail, 1, node),
                          self._index(range(n), columns), np.arange(n)[None, :]))
        if self.collocation == "trapezoidal":
            def defect(v: Any, d: Any) -> Any:
                x0, ud0, x1, ud1, corr, free = self._split(v, [nx, nu, nx, nu, nk])
                h = self._interval(free)
                return x1 - x0 - h / 2 * (self._f(x0, ud0) + self._f(x1, ud1)) \
                    - fn.corrections(x1, corr, p)

            cons.append(Block("trapezoidal", function(
                "trapezoidal", 2 * (nx + nu) + nk + tail, 1, defect),
                self._index(range(1, n), lambda k: self._at(k - 1, "x", "ud")
                            + self._at(k, "x", "ud", "corr")),
                np.arange(1, n)[None, :]))
            return cons, objective

        def midpoint(v: Any, d: Any) -> tuple[Any, ...]:
            x0, rf0, ud0, mid, x1, rf1, ud1, free = self._split(
                v, [nx, nf, nu, nu + nc, nx, nf, nu])
            h = self._interval(free)
            t = (d[0] + 0.5) * h
            f0, f1 = self._f(x0, ud0), self._f(x1, ud1)
            xm = (x0 + x1) / 2 + h / 8 * (f0 - f1)
            udm, zm = mid[:nu], mid[nu:]
            rm = self.inputs(t, xm, (rf0 + rf1) / 2)
            return h, t, x0, x1, f0, f1, xm, udm, zm, rm

        def simpson(v: Any, d: Any) -> Any:
            corr = v[2 * (nx + nf + nu) + nu + nc:][:nk]
            h, t, x0, x1, f0, f1, xm, udm, zm, rm = midpoint(_without(v, corr), d)
            return ca.vertcat(x1 - x0 - h / 6 * (f0 + 4 * self._f(xm, udm) + f1)
                              - fn.corrections(x1, corr, p),
                              fn.dynamics(t, xm, udm, zm, rm, p),
                              fn.accelerations(t, xm, udm, p))

        def _without(v: Any, corr: Any) -> Any:
            head = v[:2 * (nx + nf + nu) + nu + nc]
            return ca.vertcat(head, v[-1]) if tail else head

        def midpoint_objective(v: Any, d: Any) -> Any:
            h, t, _, _, _, _, xm, _, _, rm = midpoint(v, d)
            return 4 / 6 * h * self._integrand(t, xm, rm, weights)

        size = 2 * (nx + nf + nu) + nu + nc + tail
        index = self._index(range(n - 1), lambda k: self._at(k, "x", "r", "ud", "mid")
                            + self._at(k + 1, "x", "r", "ud"))
        cons.append(Block("hermite_simpson", function("hermite_simpson", size + nk, 1, simpson),
                          self._index(range(n - 1), lambda k: self._at(k, "x", "r", "ud", "mid")
                                      + self._at(k + 1, "x", "r", "ud", "corr")),
                          np.arange(n - 1)[None, :]))
        objective.append(Block("midpoint_objective", function("midpoint_objective", size, 1,
                                                              midpoint_objective),
                               index, np.arange(n - 1)[None, :]))
        return cons, objective

    def nlp(self, extra: list[Block] = (), native_code: bool = False) -> BlockNLP:
        """The NLP: the collocation's blocks and ``extra`` constraint blocks;
        ``native_code``: the derivatives as cached native code where available."""
        cons, objective = self.blocks()
        return BlockNLP(self.layout.size, [*cons, *extra], objective, native_code)

    def values(self) -> Any:
        """``w -> (x (n_x, N), r (n_r, N), duration, [each term's integral])`` (MX)."""
        ca = _casadi()
        lay, n = self.layout, self.nodes
        probe = BlockNLP(lay.size, [], [])
        w = probe.w
        columns = ca.reshape(w[:lay.per_node * n], lay.per_node, n)
        s = lay.slices()
        x, rf = columns[s["x"], :], columns[s["r"], :]
        duration = w[-1] if lay.free_duration else ca.MX(float(self.duration))
        times = ca.repmat(duration / (n - 1), 1, n) * ca.DM(np.arange(n)).T
        r = self.inputs.map(n)(times, x, rf)
        integrals = []
        for j in range(len(self.integrands)):
            only = [1.0 if i == j else 0.0 for i in range(len(self.integrands))]
            _, objective = self.blocks(only)
            integrals.append(sum(ca.sum2(probe._call(b, b.function)) for b in objective))
        return ca.Function("values", [w], [x, r, duration, *integrals])

    def unused(self) -> np.ndarray:
        """A mask of the unknowns that no equation uses (fixed at zero): node 0's
        multipliers under backward Euler, the last column's midpoint unknowns."""
        lay = self.layout
        mask = np.zeros((lay.per_node, lay.nodes), dtype=bool)
        s = lay.slices()
        if self.collocation == "backward_euler":
            mask[s["z"], 0] = True
        if lay.n_mid:
            mask[s["mid"], -1] = True
        if lay.n_corr:
            mask[s["corr"], 0] = True
        flat = mask.reshape(-1, order="F")
        return np.append(flat, False) if lay.free_duration else flat
