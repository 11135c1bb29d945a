"""Writing derived equations in forms a researcher can use elsewhere.

* ``<name>_eoms.py``: a self-contained Python module (numpy only) with the
  numeric functions: state derivatives, mass matrix and forcing, constraints,
  contact forces, energies, and the names and default values of everything.
* ``symbolic.json``: the symbolic pieces as sympy ``srepr`` strings, which
  ``sympy.sympify`` reads back.
* ``equations.tex``: the kinematic equations and constraints in LaTeX.
"""

from __future__ import annotations

import inspect
import json
import pprint
import re
from typing import Any

import sympy as sm
from sympy.printing.latex import LatexPrinter

from brim_cli.dynamics import runtime
from brim_cli.dynamics.eoms import EquationsOfMotion
from brim_cli.naming import symbol_name

__all__ = ["latex_names", "python_module", "symbolic_exports"]

_LATEX_LIMIT = 400  # operations; longer expressions are only in symbolic.json


def _srepr_matrix(matrix: Any) -> list[str]:
    return [sm.srepr(sm.sympify(e)) for e in matrix]


_KEY_LETTERS = {"mass": "m"}


def _key_latex(key: str) -> str:
    """LaTeX of a component's symbol key as the field writes it: q4 -> q_{4}, Fz -> F_{z}."""
    if key in _KEY_LETTERS:
        return _KEY_LETTERS[key]
    if re.fullmatch(r"[A-Za-z]\d+", key):  # q4, u7, d1
        return f"{key[0]}_{{{key[1:]}}}"
    if re.fullmatch(r"[A-Za-z]", key):  # T, k, g
        return key
    if re.fullmatch(r"[A-Z][a-z]{1,3}|[a-z][a-z]{1,2}", key):  # Fz, ixx, izx
        return f"{key[0]}_{{{key[1:]}}}"
    if key.endswith("_mass"):  # body_mass, forearm_mass
        return f"m_{{\\text{{{key[:-5].replace('_', ' ')}}}}}"
    head, _, rest = key.partition("_")
    if rest and re.fullmatch(r"[A-Za-z]\d*", head):  # q_flexion, l_forearm_com
        sub = head[1:]
        words = rest.replace("_", " ")
        return f"{head[0]}_{{{sub + ',' if sub else ''}\\text{{{words}}}}}"
    return r"\mathrm{" + key.replace("_", r"\_") + "}"


def _infer_components(eoms: EquationsOfMotion) -> list[str]:
    """Component names guessed from the equations alone (``components`` not given):
    the prefixes of coordinates and speeds before their ``q``/``u`` key, and body names
    and their prefixes."""
    found: set[str] = set()
    for symbol in [*eoms.q, *eoms.u, *eoms.u_aux]:
        tokens = symbol_name(symbol).split("_")
        for i in range(len(tokens) - 1, 0, -1):
            if re.fullmatch(r"[qu]\d*", tokens[i]):
                found.add("_".join(tokens[:i]))
                break
    for body in eoms.bodies:
        tokens = body.name.split("_")
        found |= {"_".join(tokens[:i]) for i in range(1, len(tokens) + 1)}
    return sorted(found)


def latex_names(symbols: Any, components: Any) -> dict[str, str]:
    """LaTeX of each symbol's name: the component's key in the field's notation
    (``bicycle_q4`` -> ``q_{4}``), with the component as a superscript where two
    components have the same key (``q_{1}^{\\text{rear wheel}}``)."""
    components = sorted(set(components), key=len, reverse=True)
    split: dict[str, tuple[str | None, str]] = {}
    for name in {symbol_name(s) for s in symbols}:
        owner = next((c for c in components if name.startswith(c + "_")), None)
        if owner is None and re.fullmatch(r"\w+_[A-Za-z]{1,3}\d*", name):
            owner = name.rsplit("_", 1)[0]  # a load group's symbol: steer_T
        split[name] = (owner, name[len(owner) + 1:] if owner else name)
    base = {name: _key_latex(key) for name, (_, key) in split.items()}
    counts: dict[str, int] = {}
    for text in base.values():
        counts[text] = counts.get(text, 0) + 1
    names = {}
    for name, text in base.items():
        owner = split[name][0]
        if counts[text] > 1 and owner:
            text = f"{text}^{{\\text{{{owner.replace('_', ' ')}}}}}"
        names[name] = text
    seen: dict[str, int] = {}
    for text in names.values():
        seen[text] = seen.get(text, 0) + 1
    for name, text in names.items():  # still the same: the full name, unmistakable
        if seen[text] > 1:
            names[name] = r"\mathrm{" + name.replace("_", r"\_") + "}"
    return names


class _FieldPrinter(LatexPrinter):
    """Dynamic symbols without ``(t)``, time derivatives as dots, names of the field."""

    def __init__(self, names: dict[str, str]) -> None:
        super().__init__({"mul_symbol": None})
        self._names = names

    def _print_Symbol(self, expr: Any, style: str = "plain") -> str:
        return self._names.get(expr.name) or super()._print_Symbol(expr, style)

    def _print_Function(self, expr: Any, exp: Any = None) -> str:
        if isinstance(expr, sm.core.function.AppliedUndef) and \
                expr.func.__name__ in self._names:
            text = self._names[expr.func.__name__]
            return f"\\left({text}\\right)^{{{exp}}}" if exp else text
        return super()._print_Function(expr, exp)

    def _print_Derivative(self, expr: Any) -> str:
        function = expr.expr
        variables = expr.variable_count
        if isinstance(function, sm.core.function.AppliedUndef) and len(variables) == 1 and \
                variables[0][0] == sm.Symbol("t") and variables[0][1] <= 3:
            dots = {1: r"\dot", 2: r"\ddot", 3: r"\dddot"}[variables[0][1]]
            inner = self._print(function)
            head, sep, tail = inner.partition("_")
            # Dot the letter, not its subscript: \dot{q}_{4}.
            return f"{dots}{{{head}}}{sep}{tail}" if sep and "{" not in head else \
                f"{dots}{{{inner}}}"
        return super()._print_Derivative(expr)


def symbolic_exports(eoms: EquationsOfMotion, components: Any = None) -> dict[str, str]:
    """``symbolic.json`` and ``equations.tex`` of symbolic equations.

    ``components`` are the model's component names, which name the symbols
    (``bicycle_q4`` is the bicycle's ``q4``); without them they are guessed from
    the coordinates, speeds and bodies. The LaTeX writes each symbol as the
    field does (``q_{4}``, ``\\dot{q}_{4}``, ``F_{z}``), not ``bicycle_q4(t)``.
    """
    plain = {str(v): str(k) for k, v in eoms.plain.items()}
    data = {
        "format": "brim_cli symbolic equations of motion; every expression is a sympy "
                  "srepr string (load with sympy.sympify); coordinates and speeds appear as "
                  "the plain symbols of 'plain_symbols'. See docs/architecture.md for how "
                  "the pieces make the equations.",
        "plain_symbols": plain,
        "q": [str(q) for q in eoms.q], "u": [str(u) for u in eoms.u],
        "u_aux": [str(u) for u in eoms.u_aux],
        "q_dependent": [str(q) for q in eoms.q_dep],
        "u_dependent": [str(u) for u in eoms.u_dep],
        "parameters": [str(p) for p in eoms.parameters],
        "inputs": [str(r) for r in eoms.inputs],
        "reactions": [str(r) for r in eoms.reactions],
        "qdot": _srepr_matrix(eoms.qdot),
        "bodies": [{"name": b.name, "mass": sm.srepr(b.mass),
                    "inertia": _srepr_matrix(b.inertia), "jv": _srepr_matrix(b.jv),
                    "jw": _srepr_matrix(b.jw)} for b in eoms.bodies],
        "loads": [{"kind": ld.kind, "body": ld.body, "vector": _srepr_matrix(ld.vector),
                   "jacobian": _srepr_matrix(ld.jacobian) if ld.jacobian is not None
                   else None} for ld in eoms.loads],
        "reaction_gains": _srepr_matrix(eoms.reaction_gains),
        "holonomic": _srepr_matrix(eoms.holonomic),
        "holonomic_jacobian": _srepr_matrix(eoms.holonomic_jacobian),
        "velocity_jacobian": _srepr_matrix(eoms.velocity_jacobian),
        "velocity_bias": _srepr_matrix(eoms.velocity_bias),
        "bias_program": {"assignments": [[str(s), sm.srepr(v)] for s, v in
                                         eoms.bias.assignments],
                         "outputs": [sm.srepr(sm.sympify(o)) for o in eoms.bias.outputs]},
        "potential_energy": sm.srepr(eoms.potential_energy),
    }
    symbols = [*eoms.q, *eoms.u, *eoms.u_aux, *eoms.parameters, *eoms.inputs,
               *eoms.reactions]
    names = latex_names(symbols, _infer_components(eoms) if components is None
                        else components)
    printer = _FieldPrinter(names)
    legend = ", ".join(f"${names[symbol_name(s)]}$: \\verb|{symbol_name(s)}|"
                       for s in symbols)
    lines = [r"% Equations of motion derived by brim_cli.",
             r"% Symbols as the model file names them: " + legend.replace("\n", " "),
             r"\section*{Kinematics}"]

    def latex(expr: Any) -> str:
        expr = eoms.to_dynamic(expr)
        if sm.count_ops(expr) > _LATEX_LIMIT:
            return r"\text{(long: see the _symbolic.json file)}"
        return printer.doprint(expr)

    t = sm.Symbol("t")
    for q, rate in zip(eoms.q, eoms.qdot):
        lines.append(rf"\[ {printer.doprint(sm.Derivative(q, t))} = {latex(rate)} \]")
    if len(eoms.holonomic):
        lines.append(r"\section*{Holonomic constraints}")
        lines += [rf"\[ 0 = {latex(c)} \]" for c in eoms.holonomic]
    if eoms.velocity_jacobian.shape[0]:
        lines.append(r"\section*{Velocity constraints}")
        speeds = [eoms.plain[s] for s in eoms.speeds_all]
        for i in range(eoms.velocity_jacobian.shape[0]):
            row = sum((eoms.velocity_jacobian[i, j] * speeds[j]
                       for j in range(len(speeds))), eoms.velocity_bias[i])
            lines.append(rf"\[ 0 = {latex(row)} \]")
    lines.append(r"\section*{Potential energy}")
    lines.append(rf"\[ V = {latex(eoms.potential_energy)} \]")
    return {"symbolic.json": json.dumps(data, indent=1), "equations.tex": "\n".join(lines) + "\n"}


def _runtime_source() -> str:
    source = inspect.getsource(runtime)
    body = source.split('"""', 2)[2]  # drop the module docstring
    return body.replace("from __future__ import annotations\n", "")


def python_module(derived: Any) -> str:
    """A self-contained module with the numeric equations of a derived model."""
    from brim_cli import __version__

    numeric, built = derived.numeric, derived.require_built()
    names = {"STATE_NAMES": [str(s) for s in numeric.state],
             "INPUT_NAMES": [str(s) for s in numeric.inputs],
             "PARAMETER_NAMES": [str(s) for s in numeric.parameters],
             "REACTION_NAMES": [str(s) for s in numeric.reactions],
             "DEPENDENT_COORDINATES": [str(s) for s in numeric.q_dep],
             "DEPENDENT_SPEEDS": [str(s) for s in numeric.u_dep]}
    defaults = [built.values.get(s) for s in numeric.parameters]
    header = (f'"""Numeric equations of motion of {built.root.name} ({built.file.path.name}),\n'
              f"generated by brim_cli {__version__}; needs numpy only.\n\n"
              "State x = [q, u] in STATE_NAMES order; inputs r in INPUT_NAMES order;\n"
              "parameters p in PARAMETER_NAMES order (PARAMETER_VALUES are the model file's;\n"
              "None where the file gives none). rhs(t, x, r, p) is the state derivative at a\n"
              "constraint-consistent state.\n\"\"\"\n")
    parts = [header, _runtime_source(), "\n# Model data " + "-" * 64 + "\n"]
    parts.append(f"SPEC = {pprint.pformat(numeric.spec, width=99)}\n")
    for key, value in names.items():
        parts.append(f"{key} = {value!r}\n")
    parts.append(f"PARAMETER_VALUES = {defaults!r}\n")
    parts.append('''
ENGINE = Engine(SPEC)


def _p(p):
    p = PARAMETER_VALUES if p is None else p
    if any(v is None for v in p):
        missing = [n for n, v in zip(PARAMETER_NAMES, p) if v is None]
        raise ValueError("no value for: " + ", ".join(missing))
    return p


def _r(r):
    return [0.0] * len(INPUT_NAMES) if r is None else r


def consistent_state(x, t=0.0, p=None):
    """The state nearest x that satisfies the constraints (independent states kept).

    Start from a guess of the dependent coordinates near the intended configuration;
    e.g. the bicycle's pitch near the steer-axis tilt."""
    return ENGINE.project(t, x, _p(p))


def rhs(t, x, r=None, p=None):
    """State derivative [q', u'] at a constraint-consistent state x (see consistent_state)."""
    return ENGINE.rhs(t, x, _r(r), _p(p))


def mass_matrix_and_forcing(t, x, r=None, p=None):
    """Unconstrained mass matrix M and forcing F of the speeds, and A, b with A u' = b."""
    return ENGINE.mass_matrix_and_forcing(t, x, _r(r), _p(p))


def holonomic_constraints(t, q, p=None):
    """Holonomic constraint residuals and their Jacobian with respect to q."""
    return ENGINE.holonomic(t, q, _p(p))


def velocity_constraints(t, q, u, p=None):
    """Velocity constraint residuals A u + b and A."""
    return ENGINE.velocity_constraints(t, q, u, _p(p))


def reaction_forces(t, x, r=None, p=None):
    """Contact normal forces (REACTION_NAMES order)."""
    return ENGINE.reaction_forces(t, x, _r(r), _p(p))


def kinetic_energy(t, x, r=None, p=None):
    """Kinetic energy."""
    return ENGINE.kinetic_energy(t, x, _r(r), _p(p))


def potential_energy(t, x, p=None, r=None):
    """Potential energy of gravity and of the springs (r: inputs, default 0)."""
    return ENGINE.potential_energy(t, x, _p(p), _r(r))
''')
    return "".join(parts)
