"""Helpers for testing components: a model around a connection, descriptions, warnings.

`model_of_connection` builds the smallest model that uses a connection, so a
new tyre or joint can be tested alone; `assert_described` checks the promise
that every symbol has a description; `ignore_point_warnings` silences sympy's
warnings about point velocities it cannot find (forming equations of motion
of a model whose points are positioned in a loop-free tree asks for many).
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterator
from contextlib import contextmanager

from sympy.physics.mechanics import System

from brim_cli.core.base import BrimBase, ConnectionBase, LoadGroupBase, ModelBase
from brim_cli.core.slots import ConnectionRequirement

__all__ = ["ON_CI", "assert_described", "ignore_point_warnings", "model_of_connection"]

ON_CI = os.getenv("CI") == "true"
"""Whether the tests run on continuous integration (``CI=true``)."""


def assert_described(component: BrimBase) -> None:
    """Define the objects of ``component`` and check that all its symbols are described.

    A connection's submodels are defined first (each as its own root), a load
    group's parent must be defined already. A component whose objects are already
    defined (a test's fixture ran ``define_all``) is checked as it is: a second
    ``define_objects`` would raise. ``ValueError`` names the first symbol,
    coordinate or speed without a description.
    """
    def define(comp: BrimBase) -> None:
        if "define_objects" in comp._phases_done:
            return
        if isinstance(comp, ModelBase):
            comp.define_connections()
        comp.define_objects()

    if isinstance(component, ConnectionBase):
        for model in component.submodels:
            define(model)
    define(component)
    described = component.descriptions
    for sym in (*component.symbols.values(), *component.q, *component.u, *component.u_aux):
        if sym not in described:
            raise ValueError(f"Description missing for {sym} of {component!r}.")


def model_of_connection(connection_cls: type[ConnectionBase],
                        name: str = "MyModel") -> type[ModelBase]:
    """A model class with the slot ``conn`` and the model slots of ``connection_cls``.

    The model hands its submodels to the connection and uses the connection's
    frame and fixed point as its own, so the connection can be defined and
    exported on its own. The class is not registered.

    Examples
    --------
    >>> from brim_cli.bicycle import FlatGround, KnifeEdgeWheel, NonHolonomicTire
    >>> Model = model_of_connection(NonHolonomicTire)
    >>> model = Model("model")
    >>> model.conn = NonHolonomicTire("tire")
    >>> model.ground, model.wheel = FlatGround("ground"), KnifeEdgeWheel("wheel")
    >>> model.define_connections()
    >>> model.define_objects()
    >>> model.conn.wheel is model.wheel
    True
    """

    def _define_connections(self: ModelBase) -> None:
        for slot in self.conn.model_slots.values():
            model = getattr(self, slot.name)
            if model is not None:
                setattr(self.conn, slot.name, model)

    def _define_objects(self: ModelBase) -> None:
        self.conn.define_objects()
        self._system = System(self.conn.system.frame, self.conn.system.fixed_point)

    namespace = {
        "__doc__": f"Smallest model around a {connection_cls.__name__}.",
        "__module__": __name__,
        "required_connections": (ConnectionRequirement("conn", connection_cls),),
        "required_models": tuple(connection_cls.model_slots.values()),
        "_define_connections": _define_connections,
        "_define_objects": _define_objects,
    }
    return type(ModelBase)(name, (ModelBase,), namespace, register=False)


@contextmanager
def ignore_point_warnings() -> Iterator[None]:
    """Silence the ``UserWarning`` s of ``sympy.physics.vector.point``."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=UserWarning,
                                module="sympy.physics.vector.point")
        yield
