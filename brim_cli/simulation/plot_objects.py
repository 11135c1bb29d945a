"""A plotter built from a tree of plot objects, one per component.

`Plotter` draws a whole model. `ComponentPlotter` instead starts empty, in an
inertial frame and origin, and is given components one by one: a model (with
its submodels, connections and load groups), a connection (with the models it
connects) or a load group. Each becomes a plot object (`PlotModel`,
`PlotConnection`, `PlotLoadGroup`) whose children are the plot objects of the
components below it, so a drawing can be limited to part of a model and a
component's plot object can be looked up (`get_plot_object`). SymBRiM's
plotting utilities (on symmeplot) are organised the same way; this is that
layout on brim_cli's own drawing: what each component draws comes from its
``_plot_items()`` hook, and the numeric code, drawing and animation are
`Plotter`'s.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from sympy.physics.mechanics import Point, ReferenceFrame

from brim_cli.core.base import ConnectionBase, LoadGroupBase, ModelBase
from brim_cli.simulation.plotter import Circle, Line, Plotter

__all__ = ["ComponentPlotter", "PlotComponent", "PlotConnection", "PlotLoadGroup",
           "PlotModel"]


class PlotComponent:
    """The plot object of one component: what it draws, and its children's objects.

    Parameters
    ----------
    inertial_frame : ReferenceFrame
        The frame in which everything is drawn.
    zero_point : Point
        The origin of the drawing.
    component : ModelBase, ConnectionBase or LoadGroupBase
        The component drawn.
    """

    _kind: type = object

    def __init__(self, inertial_frame: ReferenceFrame, zero_point: Point,
                 component: Any) -> None:
        if not isinstance(component, self._kind):
            raise TypeError(f"{type(self).__name__} draws a {self._kind.__name__}, "
                            f"not {component!r}.")
        self.inertial_frame = inertial_frame
        self.zero_point = zero_point
        self.sympy_object = component
        self.name = component.name
        hook = getattr(component, "_plot_items", None)
        self.items: list[Line | Circle] = list(hook()) if hook is not None else []
        self._children: list[PlotComponent] = []

    @property
    def children(self) -> tuple[Line | Circle | PlotComponent, ...]:
        """What this object draws: the component's own lines and circles, then the
        plot objects of the components below it."""
        return (*self.items, *self._children)

    def __iter__(self) -> Iterator[PlotComponent]:
        """This object and every object below it, depth first."""
        yield self
        for child in self._children:
            yield from child

    def get_plot_object(self, component: Any) -> PlotComponent | None:
        """The plot object of ``component`` in this tree, or None."""
        return next((obj for obj in self if obj.sympy_object is component), None)

    def _add_load_groups(self) -> None:
        """Plot objects of the component's load groups, as its children."""
        self._children += [PlotLoadGroup(self.inertial_frame, self.zero_point, group)
                           for group in self.sympy_object.load_groups]

    def _of_kind(self, kind: type) -> tuple[Any, ...]:
        return tuple(child for child in self._children if isinstance(child, kind))

    @property
    def submodels(self) -> tuple[PlotModel, ...]:
        """Plot objects of the submodels."""
        return self._of_kind(PlotModel)

    @property
    def load_groups(self) -> tuple[PlotLoadGroup, ...]:
        """Plot objects of the load groups."""
        return self._of_kind(PlotLoadGroup)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.sympy_object!r})"


class PlotModel(PlotComponent):
    """Plot object of a model, with its submodels, connections and load groups.

    The connections' plot objects leave out the models they connect (the
    submodels are drawn once, under this object).
    """

    _kind = ModelBase

    def __init__(self, inertial_frame: ReferenceFrame, zero_point: Point, model: ModelBase,
                 plot_load_groups: bool = True) -> None:
        super().__init__(inertial_frame, zero_point, model)
        for submodel in model.submodels:
            self._children.append(PlotModel(inertial_frame, zero_point, submodel,
                                            plot_load_groups))
        for connection in model.connections:
            self._children.append(PlotConnection(inertial_frame, zero_point, connection,
                                                 False, plot_load_groups))
        if plot_load_groups:
            self._add_load_groups()

    @property
    def model(self) -> ModelBase:
        """The model drawn."""
        return self.sympy_object

    @property
    def connections(self) -> tuple[PlotConnection, ...]:
        """Plot objects of the connections."""
        return self._of_kind(PlotConnection)


class PlotConnection(PlotComponent):
    """Plot object of a connection, optionally with the models it connects."""

    _kind = ConnectionBase

    def __init__(self, inertial_frame: ReferenceFrame, zero_point: Point,
                 connection: ConnectionBase, plot_submodels: bool = True,
                 plot_load_groups: bool = True) -> None:
        super().__init__(inertial_frame, zero_point, connection)
        if plot_submodels:
            self._children += [PlotModel(inertial_frame, zero_point, submodel,
                                         plot_load_groups)
                               for submodel in connection.submodels]
        if plot_load_groups:
            self._add_load_groups()

    @property
    def connection(self) -> ConnectionBase:
        """The connection drawn."""
        return self.sympy_object


class PlotLoadGroup(PlotComponent):
    """Plot object of a load group."""

    _kind = LoadGroupBase

    def __init__(self, inertial_frame: ReferenceFrame, zero_point: Point,
                 load_group: LoadGroupBase) -> None:
        super().__init__(inertial_frame, zero_point, load_group)

    @property
    def load_group(self) -> LoadGroupBase:
        """The load group drawn."""
        return self.sympy_object


class ComponentPlotter(Plotter):
    """A `Plotter` of the components it is given, as a tree of plot objects.

    Parameters
    ----------
    inertial_frame : ReferenceFrame
        The frame in which everything is drawn.
    zero_point : Point
        The origin of the drawing.
    ax : matplotlib 3D axes, optional
        Created when not given.

    Examples
    --------
    >>> from brim_cli.bicycle import KnifeEdgeWheel
    >>> wheel = KnifeEdgeWheel("wheel")
    >>> wheel.define_all()
    >>> plotter = ComponentPlotter.from_model(wheel)
    >>> plotter.get_plot_object(wheel)
    PlotModel(KnifeEdgeWheel('wheel'))
    """

    def __init__(self, inertial_frame: ReferenceFrame, zero_point: Point, ax: Any = None
                 ) -> None:
        from types import SimpleNamespace

        system = SimpleNamespace(frame=inertial_frame, fixed_point=zero_point)
        super().__init__(SimpleNamespace(system=system, walk=lambda: ()), ax)
        self.model = None
        self.inertial_frame, self.zero_point = inertial_frame, zero_point
        self._children: list[PlotComponent] = []

    @classmethod
    def from_model(cls, model: ModelBase, ax: Any = None) -> ComponentPlotter:
        """A plotter of a defined model, in the frame and origin of its system."""
        plotter = cls(model.system.frame, model.system.fixed_point, ax)
        plotter.add_model(model)
        return plotter

    @property
    def plot_objects(self) -> tuple[PlotComponent, ...]:
        """The plot objects added (the roots of the trees)."""
        return tuple(self._children)

    def add_plot_object(self, plot_object: PlotComponent) -> PlotComponent:
        """Add a plot object; the components it draws are drawn from now on."""
        self._children.append(plot_object)
        drawn = {id(item) for item in self.items}
        for obj in plot_object:
            self.items += [item for item in obj.items if id(item) not in drawn]
            drawn.update(id(item) for item in obj.items)
        self._function = None
        return plot_object

    def add_model(self, model: ModelBase, plot_load_groups: bool = True) -> PlotModel:
        """Draw a model with its submodels, connections and (optionally) load groups."""
        obj = PlotModel(self.inertial_frame, self.zero_point, model, plot_load_groups)
        return self.add_plot_object(obj)

    def add_connection(self, connection: ConnectionBase, plot_submodels: bool = True,
                       plot_load_groups: bool = True) -> PlotConnection:
        """Draw a connection, with the models it connects unless told otherwise."""
        obj = PlotConnection(self.inertial_frame, self.zero_point, connection,
                             plot_submodels, plot_load_groups)
        return self.add_plot_object(obj)

    def add_load_group(self, load_group: LoadGroupBase) -> PlotLoadGroup:
        """Draw a load group."""
        return self.add_plot_object(PlotLoadGroup(self.inertial_frame, self.zero_point,
                                                  load_group))

    def get_plot_object(self, component: Any) -> PlotComponent | None:
        """The plot object of ``component``, or None if it is not drawn."""
        for root in self._children:
            found = root.get_plot_object(component)
            if found is not None:
                return found
        return None
