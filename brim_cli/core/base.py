"""The three kinds of component: models, connections and load groups.

A component declares its slots (`brim_cli.core.slots`), creates its symbols,
coordinates and bodies with the ``_add_*`` helpers (which make a missing
description impossible) and implements some of five private hooks:

``_define_connections``
    A model hands its submodels to its connections.
``_define_objects``
    Symbols, coordinates, speeds, frames, points, bodies, the own ``System``.
``_define_kinematics``
    Positions and orientations (velocities follow automatically, see
    `brim_cli.core.auxiliary`).
``_define_loads``
    Forces, torques and actuators.
``_define_constraints``
    Holonomic and nonholonomic constraints.

The public ``define_<phase>()`` methods traverse the tree: submodels first,
then the component itself, then its connections, then its load groups. A user
may run the phases one by one and change ``symbols`` in between (tutorial cell
3 renames the wheel radii after ``define_objects``).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Any, ClassVar

import sympy as sm
from sympy.physics.mechanics import Particle, RigidBody, System, dynamicsymbols

from brim_cli.core.auxiliary import AuxiliaryDataHandler
from brim_cli.core.dependents import apply_dependent_split
from brim_cli.core.errors import DefinitionError
from brim_cli.core.registry import REGISTRY
from brim_cli.core.slots import ConnectionSlot, ModelSlot, Slot
from brim_cli.core.symbols import is_named, symbols_of
from brim_cli.core.units import check_unit
from brim_cli.inertia import inertia_entries, inertia_matrix  # noqa: F401

# Importable from here as they always were: the components read a body's inertia here.

__all__ = ["BrimBase", "ConnectionBase", "LoadGroupBase", "ModelBase", "ModelSystem", "PHASES",
           "SymbolInfo", "DefinitionError"]

PHASES = ("define_connections", "define_objects", "define_kinematics",
          "define_loads", "define_constraints")


@dataclass(frozen=True)
class SymbolInfo:
    """What a component says about one of its symbols.

    ``kind`` is ``"parameter"`` (a constant), ``"input"`` (a specified function
    of time) or ``"reaction"`` (a force the equations of motion determine).
    ``positive`` says that only a value above zero makes sense (a wheel radius);
    model files check it where the value is given. ``unit`` is one of
    `brim_cli.core.units.UNITS` (``"1"`` for a pure number), None when the
    component does not say.
    """

    description: str
    kind: str = "parameter"
    positive: bool = False
    unit: str | None = None


class BrimBase:
    """Common base of models, connections and load groups.

    Parameters
    ----------
    name : str
        Unique name of the component; it prefixes every symbol it creates.
    """

    kind: ClassVar[str] = ""
    abstract: ClassVar[bool] = True
    model_slots: ClassVar[dict[str, ModelSlot]] = {}
    connection_slots: ClassVar[dict[str, ConnectionSlot]] = {}
    required_models: ClassVar[tuple[ModelSlot, ...]] = ()
    """The model slots in order (SymBRiM's name; it may also declare them)."""
    required_connections: ClassVar[tuple[ConnectionSlot, ...]] = ()
    """The connection slots in order (SymBRiM's name; it may also declare them)."""

    def __init_subclass__(cls, *, abstract: bool = False, register: bool = True,
                          **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls.abstract = abstract
        # SymBRiM declares slots as ``required_models = (ModelRequirement(...), ...)``:
        # install each under its attribute name, as if written as a class attribute.
        for attr in ("required_models", "required_connections"):
            for requirement in vars(cls).get(attr, ()):
                if not isinstance(requirement, Slot):
                    raise TypeError(f"{cls.__name__}.{attr} holds {requirement!r}, which "
                                    "is not a ModelRequirement or ConnectionRequirement.")
                setattr(cls, requirement.name, requirement)
                requirement.__set_name__(cls, requirement.name)
        slots: dict[str, Slot] = {}
        for klass in reversed(cls.__mro__):
            for key, value in vars(klass).items():
                if isinstance(value, Slot):
                    slots[key] = value
        cls.model_slots = {k: s for k, s in slots.items() if isinstance(s, ModelSlot)}
        cls.connection_slots = {k: s for k, s in slots.items()
                                if isinstance(s, ConnectionSlot)}
        cls.required_models = tuple(cls.model_slots.values())
        cls.required_connections = tuple(cls.connection_slots.values())
        if not abstract and register and cls.kind:
            REGISTRY.register(cls)

    def __init__(self, name: str) -> None:
        if not isinstance(name, str) or not name.isidentifier():
            raise ValueError(f"A component name must be a valid Python identifier "
                             f"(letters, digits, underscores), not {name!r}.")
        self._name = name
        self.symbols: dict[str, Any] = {}
        self._symbol_info: dict[str, SymbolInfo] = {}
        self._state_descriptions: dict[sm.Basic, str] = {}
        self._bodies: list[tuple[RigidBody | Particle, str]] = []
        self.q = sm.Matrix()
        self.u = sm.Matrix()
        self.u_aux = sm.Matrix()
        self._system: System | None = None
        self._phases_done: set[str] = set()
        self._auxiliary_handler: AuxiliaryDataHandler | None = None
        self._load_groups: list[LoadGroupBase] = []
        self._spring_energies: list[sm.Expr] = []
        self._created: list[sm.Basic] = []  # symbols this component made (clash check)

    # Identity ---------------------------------------------------------------
    @property
    def name(self) -> str:
        """Name of the component, the prefix of its symbols."""
        return self._name

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self._name!r})"

    def __str__(self) -> str:
        return self._name

    def to_html(self, values: dict | None = None, max_rows: int | None = None) -> str:
        """HTML of the component: its tree of submodels, connections and load groups,
        and a table of its symbols with their descriptions (and values, where
        ``values`` holds them or the component fixed them); see `brim_cli.core.display`.

        Examples
        --------
        >>> import brim_cli as bc
        >>> wheel = bc.KnifeEdgeWheel("rear_wheel")
        >>> wheel.define_all()
        >>> "rear_wheel_r" in wheel.to_html({wheel.radius: 0.3})
        True
        """
        from brim_cli.core import display

        return display.component_html(self, values,
                                      display.MAX_ROWS if max_rows is None else max_rows)

    def _repr_html_(self) -> str:
        """What Jupyter shows of a component (`to_html` without values)."""
        return self.to_html()

    def _add_prefix(self, names: str) -> str:
        """Prefix sympy ``symbols`` names (ranges allowed) with the component name."""
        syms = sm.symbols(names, seq=True)
        return ", ".join(f"{self._name}_{s.name}" for s in syms)

    # Declaring symbols, coordinates and bodies ------------------------------------
    def _add_symbol(self, key: str, description: str, *, kind: str = "parameter",
                    positive: bool = False, unit: str | None = None) -> Any:
        """Create ``symbols[key]`` named ``<name>_<key>`` with its description.

        A value the user already put in ``symbols[key]`` is kept. ``positive``: only
        values above zero make sense (see `SymbolInfo`). ``unit``: one of
        `brim_cli.core.units.UNITS`, ``"1"`` for a pure number.
        """
        if kind not in ("parameter", "input", "reaction"):
            raise ValueError(f"Unknown symbol kind {kind!r}.")
        if not description:
            raise ValueError(f"Symbol {key!r} of {self!r} needs a description.")
        if unit is not None:
            try:
                check_unit(unit)
            except ValueError as exc:
                raise ValueError(f"Symbol {key!r} of {self!r}: {exc}.") from None
        if key not in self.symbols:
            name = f"{self._name}_{key}"
            self.symbols[key] = (sm.Symbol(name) if kind == "parameter"
                                 else dynamicsymbols(name))
            self._created.append(self.symbols[key])
        self._symbol_info[key] = SymbolInfo(description, kind, positive, unit)
        return self.symbols[key]

    def _describe_state(self, symbol: sm.Basic, description: str) -> sm.Basic:
        if not description:
            raise ValueError(f"{symbol} of {self!r} needs a description.")
        self._state_descriptions[symbol] = description
        return symbol

    def _add_coordinate(self, key: str, description: str) -> sm.Basic:
        """Create generalized coordinate ``<name>_<key>`` and append it to ``q``."""
        q = self._describe_state(dynamicsymbols(f"{self._name}_{key}"), description)
        self.q = self.q.col_join(sm.Matrix([q]))
        self._created.append(q)
        return q

    def _add_speed(self, key: str, description: str) -> sm.Basic:
        """Create generalized speed ``<name>_<key>`` and append it to ``u``."""
        u = self._describe_state(dynamicsymbols(f"{self._name}_{key}"), description)
        self.u = self.u.col_join(sm.Matrix([u]))
        self._created.append(u)
        return u

    def _add_auxiliary_speed(self, key: str, description: str) -> sm.Basic:
        """Create auxiliary speed ``<name>_<key>`` and append it to ``u_aux``."""
        ua = self._describe_state(dynamicsymbols(f"{self._name}_{key}"), description)
        self.u_aux = self.u_aux.col_join(sm.Matrix([ua]))
        self._created.append(ua)
        return ua

    def _add_body(self, body: RigidBody | Particle, label: str) -> RigidBody | Particle:
        """Record a body whose mass and inertia symbols this component owns."""
        self._bodies.append((body, label))
        return body

    @property
    def bodies(self) -> tuple[RigidBody | Particle, ...]:
        """Bodies owned by this component."""
        return tuple(body for body, _ in self._bodies)

    # Descriptions and symbols -------------------------------------------------------
    @property
    def symbol_info(self) -> dict[sm.Basic, SymbolInfo]:
        """Own named symbols with their description and kind."""
        return {self.symbols[key]: info for key, info in self._symbol_info.items()
                if is_named(self.symbols.get(key))}

    @property
    def descriptions(self) -> dict[sm.Basic, str]:
        """Description of every own symbol, coordinate, speed, mass and inertia."""
        result = {sym: info.description for sym, info in self.symbol_info.items()}
        result.update(self._state_descriptions)
        for body, label in self._bodies:
            result.update(_body_descriptions(body, label))
        return result

    @property
    def units(self) -> dict[sm.Basic, str]:
        """Unit of every own symbol that declares one, and of its bodies' masses
        (kg) and inertias (kg m^2)."""
        result = {sym: info.unit for sym, info in self.symbol_info.items()
                  if info.unit is not None}
        for body, _ in self._bodies:
            result.update(_body_units(body))
        return result

    def _children(self) -> list[BrimBase]:
        return list(self._load_groups)

    def _dependent_preference(self) -> tuple[list[tuple[int, sm.Basic]],
                                             list[tuple[int, sm.Basic]]]:
        """Own coordinates and speeds that should be dependent, with a rank each.

        Lower ranks are made dependent first, across the whole model: the
        bicycle's pitch (0), then shoulders (1), hip adduction and rotation
        (2), ankles (3), elbows (4), knees (5), hip flexion (6), seat lean (7).
        """
        return [], []

    def get_description(self, obj: Any) -> str | None:
        """Description of a symbol, coordinate or speed of this component or below.

        Examples
        --------
        >>> import brim_cli as bc
        >>> wheel = bc.KnifeEdgeWheel("rear_wheel")
        >>> wheel.define_all()
        >>> wheel.get_description(wheel.radius)
        'Radius of the wheel.'
        """
        description = self.descriptions.get(obj)
        if description is not None:
            return description
        for child in self._children():
            description = child.get_description(obj)
            if description is not None:
                return description
        return None

    def get_unit(self, obj: Any) -> str | None:
        """Unit of a symbol of this component or below (`brim_cli.core.units.UNITS`;
        ``"1"`` for a pure number), None when no component declares one.

        Examples
        --------
        >>> import brim_cli as bc
        >>> wheel = bc.KnifeEdgeWheel("rear_wheel")
        >>> wheel.define_all()
        >>> wheel.get_unit(wheel.radius)
        'm'
        """
        unit = self.units.get(obj)
        if unit is not None:
            return unit
        for child in self._children():
            unit = child.get_unit(obj)
            if unit is not None:
                return unit
        return None

    def _own_symbols(self) -> set[sm.Basic]:
        found: set[sm.Basic] = set()
        for key, value in self.symbols.items():
            info = self._symbol_info.get(key)
            if info is not None and info.kind == "reaction":
                continue
            found |= symbols_of(value)
        for body, _ in self._bodies:
            found |= symbols_of(body.mass)
            if isinstance(body, RigidBody):
                for value in inertia_entries(body).values():
                    found |= symbols_of(value)
        return found

    def _states(self) -> set[sm.Basic]:
        return set(self.q) | set(self.u) | set(self.u_aux)

    def _created_symbols(self) -> set[sm.Basic]:
        """The symbols this component made: its own, and its bodies' named after it."""
        found = set(self._created)
        prefix = f"{self._name}_"
        for body, _ in self._bodies:
            values = [body.mass]
            if isinstance(body, RigidBody):
                values += list(inertia_entries(body).values())
            found |= {atom for value in values for atom in symbols_of(value)
                      if str(atom).startswith(prefix)}
        return found

    def walk(self) -> Iterator[BrimBase]:
        """This component and every component below it, each once (depth first:
        submodels, connections and load groups).

        Examples
        --------
        >>> import brim_cli as bc
        >>> bike = bc.WhippleBicycle("bike")
        >>> bike.rear_wheel = bc.KnifeEdgeWheel("rear_wheel")
        >>> [type(c).__name__ for c in bike.walk()]
        ['WhippleBicycleMoore', 'KnifeEdgeWheel']
        """
        seen: set[int] = set()
        stack: list[BrimBase] = [self]
        while stack:
            comp = stack.pop()
            if id(comp) in seen:
                continue
            seen.add(id(comp))
            yield comp
            stack.extend(reversed(comp._children()))

    def get_all_symbols(self) -> set[sm.Basic]:
        """Every symbol this component and its children need a value for.

        That is all parameters (geometry, masses, inertias) and inputs, but not
        coordinates, speeds or the reaction forces the dynamics determine.
        """
        found: set[sm.Basic] = set()
        states: set[sm.Basic] = set()
        for comp in self.walk():
            found |= comp._own_symbols()
            states |= comp._states()
        return found - states

    # Parameters ---------------------------------------------------------------
    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> dict[sm.Basic, float]:
        """Values of this component's symbols from a ``bicycleparameters.Bicycle``.

        Models merge the values of their submodels and connections. The
        result is a `brim_cli.parameters.values.ParameterValues` (a dict),
        whose ``unavailable`` says why a symbol got no value, e.g. the
        measurement the data set lacks.
        """
        from brim_cli.parameters.values import ParameterValues

        return ParameterValues()

    # Energy -------------------------------------------------------------------
    def _add_spring_energy(self, energy: Any) -> None:
        """Declare the potential energy of a spring this component adds (in define_loads).

        sympy's System knows loads, not energies; a component that adds a
        conservative force (``-k x``) also declares its energy (``k x**2 / 2``)
        here, so energy outputs count it. `to_system` collects them all as
        ``ModelSystem.spring_energy``.
        """
        self._spring_energies.append(sm.sympify(energy))

    # System -------------------------------------------------------------------
    @property
    def system(self) -> System:
        """The component's own ``System`` (its children have their own)."""
        if self._system is None:
            raise RuntimeError(f"{self!r} has no system yet: run define_objects() first.")
        return self._system

    @property
    def auxiliary_handler(self) -> AuxiliaryDataHandler | None:
        """The root model's handler of velocities and noncontributing forces."""
        return self._auxiliary_handler

    @property
    def load_groups(self) -> tuple[LoadGroupBase, ...]:
        """Load groups attached to this component."""
        return tuple(self._load_groups)

    def add_load_groups(self, *load_groups: LoadGroupBase) -> None:
        """Attach load groups; each checks that this component is a valid parent."""
        if self._phases_done - {"define_connections"}:
            raise RuntimeError(f"Load groups must be added to {self!r} before define_objects().")
        for lg in load_groups:
            if not isinstance(lg, LoadGroupBase):
                raise TypeError(f"{lg!r} is not a load group.")
            if lg in self._load_groups:
                raise ValueError(f"{lg!r} is already attached to {self!r}.")
            lg.parent = self
            self._load_groups.append(lg)

    # Phases -------------------------------------------------------------------
    def _hook(self, phase: str) -> None:
        getattr(self, f"_{phase}")()

    def _define_connections(self) -> None:
        """Hand submodels to connections (models only)."""

    def _define_objects(self) -> None:
        """Create symbols, coordinates, frames, points, bodies and the own System."""

    def _define_kinematics(self) -> None:
        """Position points and orient frames."""

    def _define_loads(self) -> None:
        """Add forces, torques and actuators."""

    def _define_constraints(self) -> None:
        """Add holonomic and nonholonomic constraints."""

    def _run_phase(self, phase: str) -> None:
        raise NotImplementedError

    def _require_previous(self, phase: str) -> None:
        # define_connections only hands submodels to connections; a component whose
        # parent (or nobody) did that may go straight to define_objects, as in SymBRiM.
        index = PHASES.index(phase)
        if index > 1 and PHASES[index - 1] not in self._phases_done:
            raise RuntimeError(f"Call {PHASES[index - 1]}() on {self!r} before {phase}().")

    # Public phases of a connection or load group. A parent written the SymBRiM way
    # calls them from its own hooks (``self.tire.define_objects()`` in
    # ``_define_objects``); a phase that has run is not run again, so the automatic
    # traversal of the parent then skips it. Models override these.
    def define_connections(self) -> None:
        """Nothing to do for a connection or load group (models hand out submodels)."""
        self._phases_done.add("define_connections")

    def define_objects(self) -> None:
        """Create the symbols, coordinates, frames, points and bodies."""
        self._run_phase("define_objects")

    def define_kinematics(self) -> None:
        """Position points and orient frames."""
        self._run_phase("define_kinematics")

    def define_loads(self) -> None:
        """Add the forces, torques and actuators."""
        self._run_phase("define_loads")

    def define_constraints(self) -> None:
        """Add the holonomic and nonholonomic constraints."""
        self._run_phase("define_constraints")


def _body_descriptions(body: RigidBody | Particle, label: str) -> dict[sm.Basic, str]:
    result: dict[sm.Basic, str] = {}
    if isinstance(body.mass, sm.Symbol):
        result[body.mass] = f"Mass of the {label} (body '{body.name}')."
    if not isinstance(body, RigidBody):
        return result
    axes = "xyz"
    where: dict[sm.Symbol, list[tuple[int, int]]] = {}
    for (i, j), value in inertia_entries(body).items():
        if isinstance(value, sm.Symbol):
            where.setdefault(value, []).append((i, j))
    for sym, entries in where.items():
        diagonal = [axes[i] for i, j in entries if i == j]
        products = [axes[j] + axes[i] for i, j in entries if i != j]
        parts = []
        if diagonal:
            about = " and ".join(diagonal)
            same = " (equal moments)" if len(diagonal) > 1 else ""
            parts.append(f"moment of inertia about the {about} "
                         f"{'axes' if len(diagonal) > 1 else 'axis'}{same}")
        if products:
            parts.append("product of inertia " + " and ".join(products))
        result[sym] = (f"Central {' and '.join(parts)} of the {label} (body "
                       f"'{body.name}'), in its frame {body.frame}.")
    return result


def _body_units(body: RigidBody | Particle) -> dict[sm.Basic, str]:
    result: dict[sm.Basic, str] = {}
    if isinstance(body.mass, sm.Symbol):
        result[body.mass] = "kg"
    if isinstance(body, RigidBody):
        for value in inertia_entries(body).values():
            if isinstance(value, sm.Symbol):
                result[value] = "kg m^2"
    return result


class ModelBase(BrimBase, abstract=True):
    """A (sub)system with its own boundary: a tree of submodels and connections.

    Conventions: a subclass that implements a modelling convention sets the
    class attribute ``convention`` (e.g. ``"moore"``); see `from_convention`.
    """

    kind = "model"
    convention: ClassVar[str] = ""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._is_root: bool | None = None

    # Structure ----------------------------------------------------------------
    @property
    def submodels(self) -> tuple[ModelBase, ...]:
        """The assigned submodels, in slot order."""
        return tuple(v for k in self.model_slots if (v := getattr(self, k)) is not None)

    @property
    def connections(self) -> tuple[ConnectionBase, ...]:
        """The assigned connections, in slot order."""
        return tuple(v for k in self.connection_slots
                     if (v := getattr(self, k)) is not None)

    def _children(self) -> list[BrimBase]:
        return [*self.submodels, *self.connections, *self._load_groups]

    @property
    def is_root(self) -> bool | None:
        """Whether this model is the root; ``None`` until define_objects."""
        return self._is_root

    @classmethod
    def slots(cls) -> dict[str, Slot]:
        """All slots, models first, in declaration order."""
        return {**cls.model_slots, **cls.connection_slots}

    def get_unspecified_components(self, optional: bool = False,
                                   detailed: bool = False) -> list[Any]:
        """Names (or slots, if ``detailed``) of empty required (or all) slots."""
        empty = [slot for key, slot in self.slots().items()
                 if getattr(self, key) is None and (optional or slot.required)]
        return empty if detailed else [slot.name for slot in empty]

    @classmethod
    def from_convention(cls, convention: str, name: str, *args: Any, **kwargs: Any) -> ModelBase:
        """Instantiate the registered subclass of ``cls`` that implements ``convention``.

        Examples
        --------
        >>> import brim_cli as bc
        >>> type(bc.RigidRearFrame.from_convention("moore", "rear_frame")).__name__
        'RigidRearFrameMoore'
        """
        matches = [c for c in REGISTRY.models
                   if issubclass(c, cls) and c.convention == convention]
        if not matches:
            known = sorted({c.convention for c in REGISTRY.models
                            if issubclass(c, cls) and c.convention})
            raise ValueError(
                f"No {cls.__name__} implements the convention {convention!r}; "
                f"known conventions: {', '.join(map(repr, known)) or 'none'}.")
        if len(matches) > 1:
            raise ValueError(f"Several classes implement {cls.__name__} in convention "
                             f"{convention!r}: {', '.join(c.__name__ for c in matches)}.")
        return matches[0](name, *args, **kwargs)

    # Parameters ----------------------------------------------------------------
    def _child_param_options(self, child: BrimBase) -> dict[str, Any]:
        """Extra options a model passes to a child's get_param_values."""
        return {}

    def get_param_values(self, bicycle_parameters: Any, **options: Any) -> dict[sm.Basic, float]:
        from brim_cli.parameters.values import ParameterValues

        values = ParameterValues()
        for child in (*self.submodels, *self.connections):
            values.update(child.get_param_values(
                bicycle_parameters, **{**options, **self._child_param_options(child)}))
        return values

    # Steady motion --------------------------------------------------------------
    def steady_state_guess(self, speed: Any, values: dict[sm.Basic, float] | None
                           ) -> dict[sm.Basic, Any]:
        """Guess of upright, straight-ahead motion at forward ``speed`` (m/s).

        Every component may contribute (the bicycle sets the wheel rates and
        a pitch guess); the dependent coordinates and speeds are then solved
        by `brim_cli.dynamics.steady_state`. ``values`` are parameter values;
        with ``values=None`` the guess is made of expressions of ``speed`` (a
        symbol) and the parameters, for generated code
        (`brim_cli.dynamics.stability.UprightMotion`).
        """
        guess: dict[sm.Basic, float] = {}
        for comp in reversed(list(self.walk())):
            hook = getattr(comp, "_upright_guess", None)
            if hook is not None:
                guess.update(hook(speed, values))
        return guess


    # Phases ---------------------------------------------------------------------
    def _tree_problems(self, connection_slots: bool = True) -> list[str]:
        """Empty required slots and duplicate names in the whole tree.

        The model slots of connections are filled by their parents in
        define_connections, so they are only checked when ``connection_slots``.
        """
        problems: list[str] = []
        names: dict[tuple[str, type], tuple[BrimBase, str]] = {}
        stack: list[tuple[BrimBase, str]] = [(self, self.name)]
        seen: set[int] = set()
        while stack:
            comp, path = stack.pop(0)
            if id(comp) in seen:
                continue
            seen.add(id(comp))
            # Two components of one class under one name make the same symbols; other
            # shared names (SymBRiM's cranks and pedals connection are both "pedals")
            # are fine unless their symbols clash, checked after define_objects.
            key = (comp.name, type(comp))
            if key in names and names[key][0] is not comp:
                other = names[key]
                problems.append(
                    f"two components are named {comp.name!r}: {other[1]} "
                    f"({type(other[0]).__name__}) and {path} ({type(comp).__name__}); "
                    "names prefix the symbols, so they must be unique")
            else:
                names[key] = (comp, path)
            if isinstance(comp, ModelBase) or (connection_slots and
                                                isinstance(comp, ConnectionBase)):
                slots = comp.slots()
            else:
                slots = {}
            for key, slot in slots.items():
                value = getattr(comp, key)
                if value is None:
                    if slot.required:
                        problems.append(
                            f"{path}: required slot '{key}' ({slot.type_names}: "
                            f"{slot.description}) of {type(comp).__name__} "
                            f"{comp.name!r} is empty")
                    continue
                if isinstance(comp, ModelBase):
                    stack.append((value, f"{path}.{key}"))
            for i, lg in enumerate(comp.load_groups):
                stack.append((lg, f"{path}.load_groups[{i}]"))
        return problems

    def _public_phase(self, phase: str) -> None:
        if phase == "define_connections" and phase in self._phases_done:
            return  # handing out the submodels again changes nothing
        if phase in self._phases_done:
            raise RuntimeError(f"{phase}() has already run for {self!r}.")
        if phase != "define_connections" and "define_connections" not in self._phases_done:
            # Implied, as in SymBRiM (a lone wheel goes straight to define_objects). The
            # public method is called: a model may override it (SymBRiM's test models do).
            self.define_connections()
            if "define_connections" not in self._phases_done:
                self._run_phase("define_connections")
        self._require_previous(phase)
        if phase in ("define_connections", "define_objects"):
            if self._is_root is False:
                raise RuntimeError(f"{self!r} is a submodel; define the root model instead.")
            problems = self._tree_problems(connection_slots=phase == "define_objects")
            if problems:
                raise DefinitionError(
                    f"{type(self).__name__} {self.name!r} cannot be defined:\n  - "
                    + "\n  - ".join(problems))
        if phase == "define_objects":
            self._is_root = True
            for comp in self.walk():
                if comp is not self and isinstance(comp, ModelBase):
                    comp._is_root = False
        self._run_phase(phase)
        if phase == "define_objects":
            clashes = self._symbol_clashes()
            if clashes:
                raise DefinitionError(
                    f"{type(self).__name__} {self.name!r} cannot be defined:\n  - "
                    + "\n  - ".join(clashes))

    def _symbol_clashes(self) -> list[str]:
        """Symbols that two components both created (equal names are equal symbols)."""
        owner: dict[sm.Basic, BrimBase] = {}
        clashes: list[str] = []
        for comp in self.walk():
            for sym in sorted(comp._created_symbols(), key=str):
                first = owner.setdefault(sym, comp)
                if first is not comp:
                    clashes.append(f"{first!r} and {comp!r} both create the symbol {sym}; "
                                   "names prefix the symbols, so rename one of them")
        return clashes

    def _run_phase(self, phase: str) -> None:
        if phase in self._phases_done:
            return
        self._require_previous(phase)
        if phase == "define_connections":
            self._hook(phase)
            for sub in self.submodels:
                sub._run_phase(phase)
            for comp in (*self.connections, *self._load_groups):
                comp._phases_done.add(phase)
        else:
            for sub in self.submodels:
                sub._run_phase(phase)
            self._hook(phase)
            for comp in (*self.connections, *self._load_groups):
                comp._run_phase(phase)
        self._phases_done.add(phase)
        if self._is_root:
            self._root_phase_end(phase)

    def _root_phase_end(self, phase: str) -> None:
        if phase == "define_objects":
            handler = AuxiliaryDataHandler.from_system(self.system)
            for comp in self.walk():
                comp._auxiliary_handler = handler
        elif phase == "define_kinematics":
            handler = self._auxiliary_handler
            handler.apply_speeds()
            if handler.auxiliary_speeds:
                self.system.add_auxiliary_speeds(
                    *[u for u in handler.auxiliary_speeds if u not in self.system.u_aux])
        elif phase == "define_loads":
            self.system.add_loads(*self._auxiliary_handler.create_loads())

    def define_connections(self) -> None:
        """Hand submodels to the connections that join them (top-down)."""
        self._public_phase("define_connections")

    def define_objects(self) -> None:
        """Create the symbols, coordinates, frames, points and bodies (bottom-up)."""
        self._public_phase("define_objects")

    def define_kinematics(self) -> None:
        """Position and orient everything; then every velocity is computed."""
        self._public_phase("define_kinematics")

    def define_loads(self) -> None:
        """Add the forces, torques and actuators."""
        self._public_phase("define_loads")

    def define_constraints(self) -> None:
        """Add the holonomic and nonholonomic constraints."""
        self._public_phase("define_constraints")

    def define_all(self) -> None:
        """Run the phases that have not run yet, in order."""
        for phase in PHASES:
            if phase not in self._phases_done:
                self._public_phase(phase)

    # Export ----------------------------------------------------------------------
    def _systems(self) -> Iterator[System]:
        yield self.system
        for conn in self.connections:
            yield conn.system
        for sub in self.submodels:
            yield from sub._systems()

    def to_system(self) -> System:
        """One ``sympy.physics.mechanics.System`` with the whole model.

        Coordinates and speeds are split into independent and dependent ones by
        the preferences the components declare (a Whipple bicycle: pitch and
        five speeds dependent), checked for a nonsingular constraint Jacobian
        (`brim_cli.core.dependents`).
        The split can be changed on the returned System as usual.
        """
        missing = [p for p in PHASES if p not in self._phases_done]
        if missing:
            raise RuntimeError(f"to_system() needs a defined model; {missing[0]}() "
                               f"has not run for {self!r} (call define_all()).")
        if not self._is_root:
            raise RuntimeError(f"{self!r} is a submodel; export the root model.")
        merged = ModelSystem(self.system.frame, self.system.fixed_point)
        velocity_constraints: list[sm.Expr] = []
        for system in self._systems():
            _merge_into(merged, system)
            velocity_constraints.extend(system.velocity_constraints)
        merged.velocity_constraints = velocity_constraints
        merged.spring_energy = sm.Add(*(e for comp in self.walk()
                                        for e in comp._spring_energies))
        apply_dependent_split(merged, *self._dependent_preferences())
        handler = self._auxiliary_handler
        if handler is not None and handler.applied:
            merged.chain_velocities = handler.export_velocities()
        return merged

    def _dependent_preferences(self) -> tuple[list[sm.Basic], list[sm.Basic]]:
        q_pref: list[tuple[int, sm.Basic]] = []
        u_pref: list[tuple[int, sm.Basic]] = []
        for comp in self.walk():
            q, u = comp._dependent_preference()
            q_pref.extend(q)
            u_pref.extend(u)
        order = lambda pairs: [s for _, s in sorted(pairs, key=lambda p: p[0])]  # noqa: E731
        return order(q_pref), order(u_pref)


class ModelSystem(System):
    """The ``System`` that `ModelBase.to_system` returns: a sympy System, plus energy.

    ``spring_energy`` is the potential energy of the springs the components
    added (their loads are in the System as usual); gravity's is found from
    the loads by `brim_cli.dynamics.form_eoms`, which adds both.

    The points' velocities are written for sympy's vector algebra, with the
    spin terms in the frames of the angular velocities (few frames per vector,
    which is what sympy's Kane's method pays for). ``chain_velocities`` maps
    each point to ``(that velocity, the same vector written along the position
    chain)``; `brim_cli.dynamics.form_eoms` uses the second, whose body-frame
    components are smaller, as long as the point still has the first.
    """

    spring_energy: sm.Expr = sm.S.Zero

    # Assigning one side of a split moves the named coordinates (speeds) out of the
    # other side, so a new split can be given in either order, as in SymBRiM, whose
    # System starts with every coordinate independent. sympy's setters keep the
    # other side and raise on a coordinate named on both.
    def _moving_setter(side: str, other: str) -> property:  # noqa: N805 - class body
        inherited = getattr(System, side)

        def setter(self: ModelSystem, value: Any) -> None:
            new = self._objects_to_list(value)
            kept = [v for v in getattr(self, f"_{other}") if v not in new]
            setattr(self, f"_{other}", sm.ImmutableMatrix(kept))
            inherited.fset(self, new)

        return inherited.setter(setter)

    q_ind = _moving_setter("q_ind", "q_dep")
    q_dep = _moving_setter("q_dep", "q_ind")
    u_ind = _moving_setter("u_ind", "u_dep")
    u_dep = _moving_setter("u_dep", "u_ind")
    del _moving_setter


def _unique_add(existing: Iterable[Any], new: Iterable[Any]) -> list[Any]:
    existing = list(existing)
    return [item for item in new if item not in existing]


def _merge_into(merged: System, system: System) -> None:
    merged.add_coordinates(*_unique_add(merged.q, system.q))
    merged.add_speeds(*_unique_add(merged.u, system.u))
    merged.add_auxiliary_speeds(*_unique_add(merged.u_aux, system.u_aux))
    merged.add_kdes(*_unique_add([*merged.kdes, *(-merged.kdes)], system.kdes))
    merged.add_bodies(*_unique_add(merged.bodies, system.bodies))
    # add_joints only adds the coordinates, speeds, kdes and bodies not yet known.
    merged.add_joints(*_unique_add(merged.joints, system.joints))
    merged.add_loads(*_unique_add(merged.loads, system.loads))
    merged.add_actuators(*_unique_add(merged.actuators, system.actuators))
    merged.add_holonomic_constraints(
        *_unique_add(merged.holonomic_constraints, system.holonomic_constraints))
    merged.add_nonholonomic_constraints(
        *_unique_add(merged.nonholonomic_constraints, system.nonholonomic_constraints))


class ConnectionBase(BrimBase, abstract=True):
    """The interaction between submodels of the parent model (a tyre, a joint).

    The parent model assigns the connection's model slots in its
    ``_define_connections``.
    """

    kind = "connection"

    @property
    def submodels(self) -> tuple[ModelBase, ...]:
        """The assigned models the connection joins."""
        return tuple(v for k in self.model_slots if (v := getattr(self, k)) is not None)

    def get_all_symbols(self) -> set[sm.Basic]:
        """Every symbol the connection, its load groups and the models it joins need.

        The joined models are part of what a connection needs values for (as
        in SymBRiM): a tyre's equations contain the wheel's radius.
        """
        found = super().get_all_symbols()
        for model in self.submodels:
            found |= model.get_all_symbols()
        return found

    @classmethod
    def slots(cls) -> dict[str, Slot]:
        """The model slots."""
        return dict(cls.model_slots)

    def _run_phase(self, phase: str) -> None:
        if phase in self._phases_done:
            return
        self._require_previous(phase)
        if phase != "define_connections":
            self._hook(phase)
            for lg in self._load_groups:
                lg._run_phase(phase)
        self._phases_done.add(phase)


class LoadGroupBase(BrimBase, abstract=True):
    """A predefined set of loads and actuators attached to one model or connection.

    Its loads go into the parent's System. ``required_parent_type`` says which
    components it can be attached to.
    """

    kind = "load_group"
    required_parent_type: ClassVar[type | tuple[type, ...]] = (ModelBase, ConnectionBase)

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._parent: ModelBase | ConnectionBase | None = None

    @classmethod
    def accepts_parent(cls, parent: Any) -> bool:
        """Whether ``parent`` (an instance or a class) can carry this load group."""
        types = cls.required_parent_type
        if isinstance(parent, type):
            return issubclass(parent, types)
        return isinstance(parent, types)

    @property
    def parent(self) -> ModelBase | ConnectionBase | None:
        """The component the load group is attached to."""
        return self._parent

    @parent.setter
    def parent(self, parent: ModelBase | ConnectionBase) -> None:
        if self._parent is not None:
            raise ValueError(f"{self!r} is already attached to {self._parent!r}.")
        if not self.accepts_parent(parent):
            types = self.required_parent_type
            names = " or ".join(t.__name__ for t in (types if isinstance(types, tuple)
                                                     else (types,)))
            raise TypeError(f"{type(self).__name__} {self.name!r} can only be attached "
                            f"to {names}, not to {parent!r}.")
        self._parent = parent

    @property
    def parent_name(self) -> str:
        """The parent's name for symbol descriptions; a detached group names itself.

        SymBRiM lets a load group define its symbols before it is attached (its tests
        check the descriptions that way), so descriptions cannot require a parent.
        """
        if self._parent is None:
            return f"the parent of load group {self.name}"
        return self._parent.name

    @property
    def system(self) -> System | None:
        """The parent's System, which receives the loads (``None`` while detached)."""
        return None if self._parent is None else self._parent.system

    def _run_phase(self, phase: str) -> None:
        if phase in self._phases_done:
            return
        if phase in ("define_kinematics", "define_loads", "define_constraints") \
                and self._parent is None:
            raise RuntimeError(f"{self!r} is not attached to a component; {phase}() "
                               "needs the parent's System.")
        if phase == "define_loads":
            before = (list(self.system.loads), list(self.system.actuators))
            self._hook(phase)
            self._own_loads = tuple(ld for ld in self.system.loads if ld not in before[0])
            self._own_actuators = tuple(a for a in self.system.actuators if a not in before[1])
        elif phase != "define_connections":
            self._hook(phase)
        self._phases_done.add(phase)

    @property
    def loads(self) -> tuple[Any, ...]:
        """The forces and torques this load group added (actuators as their loads)."""
        if "define_loads" not in self._phases_done:
            raise RuntimeError(f"{self!r} has no loads before define_loads().")
        return (*self._own_loads, *(ld for act in self._own_actuators for ld in act.to_loads()))
