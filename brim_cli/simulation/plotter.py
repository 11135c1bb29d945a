"""A 3D plotter of models (tutorial cells 26 and 31), on matplotlib only.

Each component says what to draw through one hook, ``_plot_items()``: lines
through points (frames as sticks, rider segments) and circles (wheels), the
primitives of `brim_cli.core.drawing`. The plotter gathers them from the whole model, turns every position into generated
numeric code of the coordinates, inputs and parameters, and draws them in a
matplotlib 3D axes; `animate` returns a ``FuncAnimation``.

Drawing many frames (`render_frames`, used by ``brim simulate``) is built for
speed: the positions of every frame come from one vectorized evaluation, the
artists are created once and then moved (``set_data_3d``), and each frame is
drawn exactly once. `write_gif` encodes the frames with one shared palette.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import sympy as sm
from sympy.physics.mechanics import Point, ReferenceFrame, Vector

from brim_cli.core.drawing import Circle, Line
from brim_cli.dynamics.codegen import NumericFunction

# Line and Circle are the components' drawing primitives (brim_cli.core.drawing); they are
# importable from here too, where the plotter that draws them is.
__all__ = ["Circle", "InlineAnimation", "Line", "Plotter", "model_plotter", "write_gif"]

# The generated code's functions on whole arrays: one call evaluates all frames.
_ARRAY_NAMESPACE: dict[str, Any] = {
    name: getattr(np, name) for name in ("sin", "cos", "tan", "sinh", "cosh", "tanh", "exp",
                                         "log", "sqrt")}
_ARRAY_NAMESPACE.update(asin=np.arcsin, acos=np.arccos, atan=np.arctan, atan2=np.arctan2,
                        sign=np.sign, pi=np.pi, E=np.e)


@dataclass
class _Arrow:
    point: Point
    vector: Vector
    name: str
    color: str
    scale: float


class Plotter:
    """Draw and animate a defined model.

    Parameters
    ----------
    model : ModelBase
        A defined model (its root).
    ax : matplotlib 3D axes, optional
        Created when not given.
    """

    def __init__(self, model: Any, ax: Any = None) -> None:
        import matplotlib

        if ax is None:
            matplotlib.use("Agg", force=False)
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(subplot_kw={"projection": "3d"}, figsize=(8, 8))
        self.model = model
        self.ax = ax
        system = model.system
        self.frame: ReferenceFrame = system.frame
        self.origin: Point = system.fixed_point
        self.items: list[Line | Circle] = []
        for comp in model.walk():
            hook = getattr(comp, "_plot_items", None)
            if hook is not None:
                self.items.extend(hook())
        self.arrows: list[_Arrow] = []
        self.skipped: list[str] = []  # symbols without values (see lambdify_system)
        self._function: NumericFunction | None = None
        self._values: np.ndarray | None = None
        self._artists: list[Any] = []
        self._lines: list[Any] = []  # one per item, moved in place by `plot`
        self._label: Any = None
        self._positions: dict[Point, list[sm.Expr]] = {}
        self._batched: Any = None

    @classmethod
    def from_model(cls, model: Any, ax: Any = None) -> Plotter:
        """A plotter of a defined model (as in the tutorial)."""
        return cls(model, ax)

    # A drawing without its model -------------------------------------------------------
    def drawing_record(self) -> dict[str, Any]:
        """What `from_record` needs to draw as this plotter does, as JSON data: the
        generated position code (after `lambdify_system`) and each item's style."""
        if self._function is None:
            raise RuntimeError("Call lambdify_system first.")
        items = [{"line": len(item.points), "color": item.color, "width": item.width}
                 if isinstance(item, Line) else
                 {"circle": 1, "color": item.color, "width": item.width}
                 for item in self.items]
        return {"source": self._function.source, "name": self._function.name,
                "n_outputs": self._function.n_outputs, "items": items,
                "arrows": [{"name": a.name, "color": a.color, "scale": a.scale}
                           for a in self.arrows],
                "skipped": list(self.skipped)}

    @classmethod
    def from_record(cls, record: dict[str, Any], ax: Any) -> Plotter:
        """A plotter that draws a `drawing_record` in ``ax``, with no model and no
        symbolic work: positions, frames and arrows exist only as the generated code,
        whose arguments are the ones `lambdify_system` was given."""
        from brim_cli.dynamics.runtime import CompiledFunction

        self = cls.__new__(cls)
        self.model, self.ax = None, ax
        self.items = [Line([None] * int(item["line"]), item["color"], float(item["width"]))
                      if "line" in item else
                      Circle(None, None, None, item["color"], float(item["width"]))
                      for item in record["items"]]
        self.arrows = [_Arrow(None, None, a["name"], a["color"], float(a["scale"]))
                       for a in record["arrows"]]
        self.skipped = list(record["skipped"])
        self._function = CompiledFunction(record["source"], record["name"],
                                          int(record["n_outputs"]))
        self._values, self._artists, self._lines, self._label = None, [], [], None
        self._positions, self._batched = {}, None
        return self

    def add_vector(self, vector: Vector, point: Point, name: str = "", color: str = "r",
                   scale: float = 1.0) -> None:
        """Draw ``scale * vector`` as an arrow at ``point``."""
        self.arrows.append(_Arrow(point, vector, name, color, scale))
        self._function = None

    # Numeric code ---------------------------------------------------------------------
    def _position(self, point: Point) -> list[sm.Expr]:
        # pos_from and to_matrix are the slow part of lambdify_system; each point once.
        position = self._positions.get(point)
        if position is None:
            position = list(point.pos_from(self.origin).to_matrix(self.frame))
            self._positions[point] = position
        return position

    def _expressions(self) -> list[sm.Expr]:
        exprs: list[sm.Expr] = []
        for item in self.items:
            if isinstance(item, Line):
                for point in item.points:
                    exprs += self._position(point)
            else:
                exprs += self._position(item.center)
                exprs += list(item.axis.to_matrix(self.frame))
                exprs.append(sm.sympify(item.radius))
        for arrow in self.arrows:
            exprs += self._position(arrow.point)
            exprs += list(arrow.vector.to_matrix(self.frame))
        return exprs

    def lambdify_system(self, arguments: tuple[Sequence[Any], Sequence[Any], Sequence[Any]],
                        *, skip_unknown: bool = False) -> None:
        """Generate the position code for ``(states, inputs, parameters)``.

        With ``skip_unknown`` the points, circles and vectors that depend on
        other symbols (geometry a parameter set does not give, such as the hand
        grips of a bicycle without rider) are left out instead of raising;
        `skipped` names those symbols.
        """
        states, inputs, parameters = (list(a) for a in arguments)
        if skip_unknown:
            self._drop_unknown({*states, *inputs, *parameters})
        self._function = NumericFunction("positions", [("x", states), ("r", inputs),
                                                       ("p", parameters)], self._expressions())
        self._batched = None
        self._arguments = (states, inputs, parameters)

    def _drop_unknown(self, known: set[Any]) -> None:
        t = sm.Symbol("t")

        def unknown(*exprs: Any) -> set[Any]:
            found: set[Any] = set()
            for expr in exprs:
                expr = sm.sympify(expr)
                found |= {s for s in expr.free_symbols if s != t and s not in known}
                found |= {f for f in expr.atoms(sm.core.function.AppliedUndef)
                          if f not in known}
            return found

        position = self._position

        missing: set[Any] = set()
        items: list[Line | Circle] = []
        for item in self.items:
            if isinstance(item, Line):
                kept = []
                for point in item.points:
                    lacking = unknown(*position(point))
                    missing |= lacking
                    if not lacking:
                        kept.append(point)
                if len(kept) >= 2:
                    items.append(Line(kept, item.color, item.width))
            else:
                lacking = unknown(*position(item.center), *item.axis.to_matrix(self.frame),
                                  item.radius)
                missing |= lacking
                if not lacking:
                    items.append(item)
        arrows = []
        for arrow in self.arrows:
            lacking = unknown(*position(arrow.point), *arrow.vector.to_matrix(self.frame))
            missing |= lacking
            if not lacking:
                arrows.append(arrow)
        self.items, self.arrows = items, arrows
        self.skipped = sorted(map(str, missing))

    def evaluate_system(self, x: Sequence[float], r: Sequence[float], p: Sequence[float]
                        ) -> None:
        """Evaluate the positions at a state, inputs and parameters."""
        if self._function is None:
            raise RuntimeError("Call lambdify_system first.")
        self._values = self._function(x, r, p)

    def evaluate_frames(self, states: np.ndarray, inputs: np.ndarray, p: Sequence[float]
                        ) -> np.ndarray:
        """The positions of many frames in one call: one column per state column.

        ``states`` is (n_states, n_frames) and ``inputs`` (n_inputs, n_frames).
        """
        if self._function is None:
            raise RuntimeError("Call lambdify_system first.")
        states = np.asarray(states, dtype=float)
        n_frames = states.shape[1]
        inputs = np.asarray(inputs, dtype=float).reshape(-1, n_frames)
        if self._batched is None:
            scope = dict(_ARRAY_NAMESPACE)
            exec(compile(self._function.source, "<brim_cli positions>", "exec"),  # noqa: S102
                 scope)
            self._batched = scope[self._function.name]
        try:
            columns = self._batched(states, inputs, np.asarray(p, dtype=float))
            # Outputs that depend on parameters only come back as numbers: repeat them.
            return np.array([np.broadcast_to(np.asarray(c, dtype=float), (n_frames,))
                             for c in columns]).reshape(self._function.n_outputs, n_frames)
        except (TypeError, ValueError):  # a function numpy cannot take on whole arrays
            return np.column_stack([self._function(x, r, p)
                                    for x, r in zip(states.T, inputs.T)]).reshape(
                self._function.n_outputs, n_frames)

    def circles(self, states: np.ndarray, inputs: np.ndarray, p: Sequence[float]
                ) -> np.ndarray:
        """The circles of the drawing (the wheels) over many frames:
        ``(n_circles, 7, n_frames)``, each its centre (3), axis (3) and radius."""
        values = self.evaluate_frames(states, inputs, p)
        pos, found = 0, []
        for item in self.items:
            if isinstance(item, Line):
                pos += 3 * len(item.points)
            else:
                found.append(values[pos:pos + 7])
                pos += 7
        return np.array(found).reshape(len(found), 7, values.shape[1])

    def _geometry(self) -> tuple[list[np.ndarray], list[tuple[np.ndarray, np.ndarray]]]:
        values = self._values
        if values is None:
            raise RuntimeError("Call evaluate_system first.")
        pos, polylines = 0, []
        for item in self.items:
            if isinstance(item, Line):
                n = len(item.points)
                polylines.append(values[pos:pos + 3 * n].reshape(n, 3))
                pos += 3 * n
            else:
                center, axis, radius = values[pos:pos + 3], values[pos + 3:pos + 6], \
                    values[pos + 6]
                pos += 7
                axis = axis / (np.linalg.norm(axis) or 1.0)
                helper = np.array([1.0, 0, 0]) if abs(axis[0]) < 0.9 else np.array([0, 1.0, 0])
                e1 = np.cross(axis, helper)
                e1 /= np.linalg.norm(e1)
                e2 = np.cross(axis, e1)
                angles = np.linspace(0, 2 * np.pi, 37)
                polylines.append(center + radius * (np.outer(np.cos(angles), e1)
                                                    + np.outer(np.sin(angles), e2)))
        arrows = []
        for arrow in self.arrows:
            start, vector = values[pos:pos + 3], values[pos + 3:pos + 6] * arrow.scale
            pos += 6
            arrows.append((start, vector))
        return polylines, arrows

    # Drawing ------------------------------------------------------------------------------
    def plot(self) -> list[Any]:
        """Draw the model at the evaluated state; returns the artists.

        The first call creates one line per item; later calls move those lines
        (re-creating only the arrows, which matplotlib cannot move in 3D).
        """
        polylines, arrows = self._geometry()
        if len(self._lines) != len(polylines) or any(
                line.axes is not self.ax for line in self._lines):
            for artist in self._artists:
                artist.remove()
            self._artists, self._lines = [], []
            for line, item in zip(polylines, self.items):
                (artist,) = self.ax.plot(line[:, 0], line[:, 1], line[:, 2], color=item.color,
                                         lw=item.width)
                self._lines.append(artist)
        else:
            for artist in self._artists[len(self._lines):]:
                artist.remove()
            for artist, line in zip(self._lines, polylines):
                artist.set_data_3d(line[:, 0], line[:, 1], line[:, 2])
        self._artists = list(self._lines)
        for (start, vector), arrow in zip(arrows, self.arrows):
            self._artists.append(self.ax.quiver(*start, *vector, color=arrow.color))
            if arrow.name:
                self._artists.append(self.ax.text(*(start + vector), arrow.name,
                                                  color=arrow.color))
        return self._artists

    def center(self) -> np.ndarray:
        """Centre of the drawing at the evaluated state."""
        polylines, _ = self._geometry()
        points = np.vstack(polylines) if polylines else np.zeros((1, 3))
        return (points.min(0) + points.max(0)) / 2

    def follow(self, half_width: float) -> None:
        """Centre the x-y view on the model, ``half_width`` to each side."""
        center = self.center()
        self.ax.set_xlim(center[0] - half_width, center[0] + half_width)
        self.ax.set_ylim(center[1] + half_width, center[1] - half_width)

    def animate(self, frame_values: Callable[[float], tuple[Any, Any, Any]],
                frames: Sequence[float], label: bool = True, follow: float | None = None,
                **kwargs: Any) -> Any:
        """A matplotlib animation; ``frame_values(t)`` gives ``(x, r, p)`` at time ``t``.

        With ``follow`` the view moves with the model, that many metres to each side.
        """
        from matplotlib.animation import FuncAnimation

        figure = self.ax.figure
        if label and self._label is None:
            self._label = self.ax.text2D(0.03, 0.95, "", transform=self.ax.transAxes)

        def update(t: float) -> list[Any]:
            self.evaluate_system(*frame_values(t))
            if follow is not None:
                self.follow(follow)
            artists = self.plot()
            if self._label is not None:
                self._label.set_text(f"t = {t:5.2f} s")
                artists = [*artists, self._label]
            return artists

        kwargs.setdefault("blit", False)
        return FuncAnimation(figure, update, frames=list(frames), **kwargs)

    def render_frames(self, times: Sequence[float], states: np.ndarray, inputs: np.ndarray,
                      p: Sequence[float], *, label: bool = True, follow: float | None = None,
                      dpi: float | None = None) -> Iterator[np.ndarray]:
        """Draw each frame once; yields its RGB pixels (height x width x 3, uint8).

        ``states`` and ``inputs`` have one column per time in ``times``. The
        figure must draw on an Agg canvas (the default without a display).
        """
        figure = self.ax.figure
        if dpi is not None:
            figure.set_dpi(dpi)
        if label and self._label is None:
            self._label = self.ax.text2D(0.03, 0.95, "", transform=self.ax.transAxes)
        from brim_cli import interrupts

        values = self.evaluate_frames(states, inputs, p)
        canvas = figure.canvas
        for k, t in enumerate(times):
            interrupts.raise_if_pending()  # a Ctrl-C lost in a library call stops here
            self._values = values[:, k]
            if follow is not None:
                self.follow(follow)
            self.plot()
            if self._label is not None:
                self._label.set_text(f"t = {t:5.2f} s")
            canvas.draw()
            yield np.asarray(canvas.buffer_rgba())[..., :3].copy()

    def animation_html(self, times: Sequence[float], states: np.ndarray, inputs: np.ndarray,
                       p: Sequence[float], *, fps: float | None = None,
                       follow: float | None = None, dpi: float = 70) -> InlineAnimation:
        """The animation for a notebook: an `InlineAnimation`, which Jupyter shows inline.

        The frames are drawn by `render_frames` (so ``states`` and ``inputs`` have one
        column per time in ``times``) and encoded by `write_gif` into an ``<img>`` with
        the GIF as base64 data. A GIF rather than matplotlib's ``to_jshtml``: it needs
        no display and no JavaScript (it shows in a notebook that is not trusted, on
        GitHub and in a static site), each frame is drawn once, and it is several times
        smaller than ``to_jshtml``'s PNG per frame. ``fps`` defaults to the frame rate of
        ``times``.

        Examples
        --------
        In a notebook, after ``plotter.lambdify_system(...)``::

            frames = np.arange(0, 2.5, 1 / 15)
            states = np.array([np.interp(frames, sim.t, row) for row in sim.x])
            plotter.animation_html(frames, states, np.zeros((n_inputs, len(frames))), p)
        """
        import io

        times = np.asarray(times, dtype=float)
        if fps is None:
            fps = 1 / float(np.mean(np.diff(times))) if len(times) > 1 else 1.0
        frames = list(self.render_frames(times, states, inputs, p, follow=follow, dpi=dpi))
        buffer = io.BytesIO()
        write_gif(buffer, frames, fps)
        return InlineAnimation(buffer.getvalue())

    def ground_grid(self, x_range: tuple[float, float], y_range: tuple[float, float],
                    step: float = 0.5) -> None:
        """A wireframe of the ground plane z = 0 (the ground frame's x-y plane)."""
        x = np.arange(x_range[0], x_range[1] + step / 2, step)
        y = np.arange(y_range[0], y_range[1] + step / 2, step)
        grid_x, grid_y = np.meshgrid(x, y)
        self.ax.plot_wireframe(grid_x, grid_y, np.zeros_like(grid_x), color="k", alpha=0.25,
                               rstride=1, cstride=1, linewidth=0.5)

    def extent(self, states: np.ndarray, r: Sequence[float], p: Sequence[float]
               ) -> np.ndarray:
        """Bounding box (3 x 2) of the drawing over the given states (columns)."""
        states = np.atleast_2d(np.asarray(states, dtype=float))
        n_frames = states.shape[1]
        inputs = np.repeat(np.asarray(r, dtype=float).reshape(-1, 1), n_frames, axis=1)
        values = self.evaluate_frames(states, inputs, p)
        low, high = np.full(3, np.inf), np.full(3, -np.inf)
        for column in values.T:
            self._values = column
            polylines, _ = self._geometry()
            points = np.vstack(polylines) if polylines else np.zeros((1, 3))
            low, high = np.minimum(low, points.min(0)), np.maximum(high, points.max(0))
        return np.column_stack([low, high])


@dataclass
class InlineAnimation:
    """A GIF that Jupyter shows inline (`Plotter.animation_html`); `save` writes it."""

    gif: bytes

    @property
    def html(self) -> str:
        """An ``<img>`` with the GIF as base64 data."""
        import base64

        data = base64.b64encode(self.gif).decode("ascii")
        return f'<img src="data:image/gif;base64,{data}" alt="animation"/>'

    def _repr_html_(self) -> str:
        return self.html

    def __repr__(self) -> str:
        return f"InlineAnimation(<GIF of {len(self.gif)} bytes>)"

    def save(self, path: Any) -> None:
        """Write the GIF to ``path``."""
        from pathlib import Path

        Path(path).write_bytes(self.gif)


def model_plotter(model: Any, numeric: Any, ax: Any, *, keep_drawing: bool = False
                  ) -> Plotter:
    """The `Plotter` of a model file's model (a `brim_cli.model_files.artifact.ModelArtifact`)
    on ``ax`` (None: no axes, to evaluate only).

    From the model's ``drawing`` (read from its prepared record, or made by an earlier
    call), else from its component tree with the simulation section's vectors; with
    ``keep_drawing`` the drawing made is kept as ``model.drawing``
    (`Plotter.drawing_record`) for the model's record. The animation and the ground
    track (`brim_cli.simulation.plots.wheel_contacts`) draw from it.
    """
    if model.drawing is not None:
        return Plotter.from_record(model.drawing, ax)
    if ax is None:
        from matplotlib.figure import Figure

        ax = Figure().add_subplot(projection="3d")
    plotter = Plotter(model.require_built().root, ax)
    # the animation vectors, resolved and checked by the simulation section
    for vector in model.section_data.get("simulation", []):
        plotter.add_vector(vector["vector"], vector["point"], vector["name"],
                           vector["color"], vector["scale"])
    # Geometry the equations do not need may lack values (the Benchmark bicycle has no
    # saddle or hand-grip positions): draw what can be drawn and say what was left out.
    plotter.lambdify_system((numeric.state, numeric.inputs, sorted(model.values, key=str)),
                            skip_unknown=True)
    if keep_drawing:
        model.drawing = plotter.drawing_record()
    return plotter


def write_gif(path: Any, frames: Sequence[np.ndarray], fps: float, colors: int = 256) -> None:
    """Write RGB frames as a looping GIF with one palette shared by all frames.

    ``path`` is a file name or a binary file object (`Plotter.animation_html`
    writes into memory).

    The drawings have few colours (lines, grid, text and their anti-aliased
    edges), so one palette made from up to eight frames spread over the
    animation serves all of them. Mapping onto a fixed palette without
    dithering is ten times faster than an adaptive palette per frame (what
    matplotlib's PillowWriter does), and as close to the drawn colours
    (measured on the tutorial bicycle-rider: mean error below 1/255, the
    largest 25/255 on anti-aliased edges).
    """
    from PIL import Image

    if not len(frames):
        raise ValueError("no frames to write")
    chosen = np.unique(np.linspace(0, len(frames) - 1, min(8, len(frames))).round().astype(int))
    sample = np.concatenate([frames[i] for i in chosen], axis=0)
    palette = Image.fromarray(sample).quantize(colors, method=Image.Quantize.MAXCOVERAGE,
                                               dither=Image.Dither.NONE)
    images = [Image.fromarray(f).quantize(palette=palette, dither=Image.Dither.NONE)
              for f in frames]
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:],
                   duration=int(1000 / fps), loop=0)
