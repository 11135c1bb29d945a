"""Layout shared by the figures of the commands (plots of simulations and optimizations).

`PlotOptions` is what the user chose (file format, resolution, angles in
radians or degrees); `panel_title` makes a panel's title from a signal's
description, `reader_order` puts signals in the order a reader expects, and
`signal_panels` draws one small panel per signal. matplotlib is imported only
by the functions that draw.
"""

from __future__ import annotations

import math
import re
import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["PLOT_FORMATS", "PanelGrids", "PlotOptions", "Signal", "margins_in_inches",
           "panel_title", "reader_order", "signal_panels"]

PLOT_FORMATS = ("png", "svg", "pdf")
"""The file formats of ``--plot-format``."""

ANGLE_CHOICES = ("rad", "deg")


@dataclass(frozen=True)
class PlotOptions:
    """How the figures are written: file format, resolution and angle unit.

    The default resolution, 150 dpi, is print quality for these figures: a
    12.8 inch wide panel grid set in a 7 inch text width is scaled by about
    0.55, i.e. about 275 dpi on paper, and an A4 page shows it sharp; it keeps
    the drawing time of ``brim simulate``'s plots below that of its animation
    (they are drawn side by side). Vector formats (``svg``, ``pdf``) ignore it
    except for the size of embedded images.

    Parameters
    ----------
    format : {"png", "svg", "pdf"}
    dpi : int
        Dots per inch of raster output, 10 to 1200.
    angles : {"rad", "deg"}
        The unit in which signals in rad and rad/s are drawn.

    Raises
    ------
    ValueError
        For a value outside those.

    Examples
    --------
    >>> options = PlotOptions(angles="deg")
    >>> options.filename("coordinates")
    'coordinates.png'
    >>> values, unit = options.convert(np.array([math.pi]), "rad")
    >>> round(float(values[0]), 6), unit
    (180.0, 'deg')
    >>> PlotOptions(format="jpg")
    Traceback (most recent call last):
    ...
    ValueError: --plot-format must be one of png, svg, pdf, not 'jpg'
    """

    format: str = "png"
    dpi: int = 150
    angles: str = "rad"

    def __post_init__(self) -> None:
        if self.format not in PLOT_FORMATS:
            raise ValueError(f"--plot-format must be one of {', '.join(PLOT_FORMATS)}, "
                             f"not {self.format!r}")
        if self.angles not in ANGLE_CHOICES:
            raise ValueError(f"--angles must be one of {', '.join(ANGLE_CHOICES)}, "
                             f"not {self.angles!r}")
        if isinstance(self.dpi, bool) or not isinstance(self.dpi, int) or \
                not 10 <= self.dpi <= 1200:
            raise ValueError(f"--dpi must be a whole number from 10 to 1200, not {self.dpi!r}")

    def filename(self, stem: str) -> str:
        """The file name of a figure: ``stem`` with the format's extension."""
        return f"{stem}.{self.format}"

    def convert(self, values: Any, unit: str | None) -> tuple[np.ndarray, str | None]:
        """``values`` in ``unit`` as drawn: rad and rad/s in degrees with
        ``angles="deg"``, everything else unchanged."""
        values = np.asarray(values, dtype=float)
        if self.angles == "deg" and unit in ("rad", "rad/s"):
            return values * (180.0 / math.pi), unit.replace("rad", "deg")
        return values, unit

    def save(self, figure: Any, path: str | Path) -> None:
        """Write ``figure`` to ``path`` in the chosen format and resolution.

        PNG is compressed at zlib level 1: a tenth of the drawing time less than
        the default level 6, for files about a third larger (line drawings
        compress well at any level).
        """
        extra = {"pil_kwargs": {"compress_level": 1}} if self.format == "png" else {}
        figure.savefig(path, dpi=self.dpi, format=self.format, **extra)


_NUMBERED = re.compile(r"^(.*?)(\d+)$")


def reader_order(names: Sequence[str]) -> list[str]:
    """The names in the order a reader expects them.

    Names that end in a number (``my_bike_q1`` ... ``my_bike_q8``) are sorted
    by that number within the group of names sharing what comes before it,
    the groups in the order of their first name; names without a number
    (``left_shoulder_q_flexion``) follow in the order given. The solver's
    order (the independent states before the dependent ones: ``q1-q4, q6,
    q7, q8, q5``) is how the equations are solved, not how a model is read.

    Examples
    --------
    >>> reader_order(["b_q1", "b_q6", "b_q5", "arm_q_flexion", "b_q10", "b_q2"])
    ['b_q1', 'b_q2', 'b_q5', 'b_q6', 'b_q10', 'arm_q_flexion']
    """
    groups: dict[str, list[tuple[int, str]]] = {}
    others = []
    for name in names:
        match = _NUMBERED.match(name)
        if match and match.group(1):
            groups.setdefault(match.group(1), []).append((int(match.group(2)), name))
        else:
            others.append(name)
    ordered = [name for group in groups.values() for _, name in sorted(group)]
    return ordered + others


_DERIVATIVE = re.compile(r"^generalized speed: the time derivative of (\S+?)\.?"
                         r"(?: \((.*)\))?$", re.IGNORECASE)


def panel_title(name: str, description: str = "", prefix: str = "", width: int = 46,
                descriptions: Mapping[str, str] | None = None) -> str:
    """A panel's title: the signal's description, shortened, and its symbol.

    The first sentence of the description, without long asides in
    parentheses, starting in lower case; a generalized speed is "rate of" its
    coordinate (described by ``descriptions``, by name, when its own
    description only names it). The symbol follows in parentheses, without
    ``prefix`` (the model's name). Lines are wrapped at ``width`` characters;
    without a description the title is the symbol alone.

    Examples
    --------
    >>> panel_title("my_bike_q8", "Rotation angle of the front wheel relative to the "
    ...             "front frame.", "my_bike")
    'rotation angle of the front wheel relative to\\nthe front frame (q8)'
    >>> panel_title("my_bike_u4", "Generalized speed: the time derivative of my_bike_q4 "
    ...             "(roll angle of the rear frame (about the yawed x axis)).", "my_bike")
    'rate of the roll angle of the rear frame (u4)'
    >>> panel_title("disc_u4", "Generalized speed: the time derivative of disc_q4.", "disc",
    ...             descriptions={"disc_q4": "Roll angle of the disc."})
    'rate of the roll angle of the disc (u4)'
    >>> panel_title("steer_torque")
    'steer_torque'
    """
    symbol = name[len(prefix) + 1:] if prefix and name.startswith(prefix + "_") else name
    text = " ".join(description.split())
    if not text:
        return symbol
    text = re.split(r"(?<=[a-z0-9)])\. ", text, maxsplit=1)[0].rstrip(".")
    derivative = _DERIVATIVE.match(text)
    if derivative:
        coordinate, inner = derivative.groups()
        if inner is None and descriptions and descriptions.get(coordinate):
            inner = re.split(r"(?<=[a-z0-9)])\. ", " ".join(
                descriptions[coordinate].split()), maxsplit=1)[0].rstrip(".")
        if inner is not None:
            inner = inner[0].lower() + inner[1:] if len(inner) > 1 and \
                not inner[1].isupper() else inner
            text = "rate of " + ("" if inner.startswith("the ") else "the ") + inner
        else:
            text = f"rate of {coordinate}"
    text = re.sub(r"\s*\([^()]{13,}\)", "", text).strip()  # long asides, not "(x)"
    if len(text) > 1 and not text[1].isupper():
        text = text[0].lower() + text[1:]
    return textwrap.fill(f"{text} ({symbol})", width=width, max_lines=2, placeholder=" ...")


@dataclass
class Signal:
    """One panel of `signal_panels`: a title, values over time and their unit."""

    title: str
    values: np.ndarray
    unit: str | None


class PanelGrids:
    """The figures of `signal_panels`, kept to draw the next grid of the same shape
    in: its axes and their ticks are made once (the larger part of the drawing
    time; ``brim simulate``'s coordinates and speeds are both eight panels).
    `close` closes them; a ``with`` block does that on leaving.
    """

    def __init__(self) -> None:
        self.figures: dict[tuple[int, ...], tuple[Any, Any]] = {}

    def __enter__(self) -> PanelGrids:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close every figure kept."""
        import matplotlib.pyplot as plt

        for figure, _ in self.figures.values():
            plt.close(figure)
        self.figures.clear()


def signal_panels(path: str | Path, t: np.ndarray, signals: Sequence[Signal], title: str,
                  options: PlotOptions, *, unknown: str = "unit not known",
                  grids: PanelGrids | None = None) -> list[str]:
    """One small panel per signal, each with its own scale, four to a row; returns
    the titles of the panels (in the order drawn).

    Each panel's axis label is its unit in brackets (``[rad]``, or ``[deg]`` with
    ``options.angles == "deg"``); positions, angles and wheel rotations differ by
    orders of magnitude, hence one scale each. With ``grids`` the figure is
    drawn in (and kept for) the next grid of the same shape.
    """
    if grids is None:
        with PanelGrids() as own:
            return signal_panels(path, t, signals, title, options, unknown=unknown,
                                 grids=own)
    columns = min(4, len(signals))
    rows = -(-len(signals) // columns)
    lines = max((s.title.count("\n") + 1 for s in signals), default=1)
    key = (rows, columns, lines, len(signals))
    if key not in grids.figures:
        grids.figures[key] = _panel_grid(len(signals), rows, columns, lines)
    figure, axes = grids.figures[key]
    for ax, signal in zip(axes.flat, signals):
        values, unit = options.convert(signal.values, signal.unit)
        if ax.lines:
            ax.lines[0].set_data(t, values)
            ax.relim()
            ax.autoscale_view()
        else:
            ax.plot(t, values, lw=1.2)
        # y given: no search for overlapping tick labels (a third of the drawing time)
        ax.set_title(signal.title, fontsize=7.5, y=1.0, pad=4)
        ax.set_ylabel(f"[{unit or unknown}]", fontsize=7)
    figure.suptitle(title, fontsize=10)
    options.save(figure, path)
    return [s.title for s in signals]


def _panel_grid(count: int, rows: int, columns: int, lines: int) -> tuple[Any, Any]:
    """An empty grid of ``count`` panels for `signal_panels`."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    figure, axes = plt.subplots(rows, columns,
                                figsize=(3.2 * columns, (1.9 + 0.12 * lines) * rows + 0.6),
                                sharex=True, squeeze=False)
    for ax in axes.flat[:count]:
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
        # at most five ticks up the side: enough on a small panel, and each tick is
        # several artists (with the others, most of the drawing time)
        ax.yaxis.set_major_locator(MaxNLocator(4))
    axes[0, 0].xaxis.set_major_locator(MaxNLocator(6))  # shared by every panel
    for ax in axes.flat[count:]:
        ax.set_axis_off()
    for column in range(columns):  # the lowest panel drawn in each column
        drawn = [r for r in range(rows) if r * columns + column < count]
        ax = axes[drawn[-1], column]
        ax.set_xlabel("time [s]", fontsize=8)
        ax.xaxis.set_tick_params(labelbottom=True)
    margins_in_inches(figure, rows, columns, left=0.72, right=0.12, bottom=0.45,
                      top=0.46 + 0.12 * lines, between_columns=0.8,
                      between_rows=0.28 + 0.12 * lines)
    # Labels at fixed distances (0.6 in left of the axes, 0.27 in below), not placed
    # clear of every sibling's tick labels at each draw; five ticks of seven points
    # need no more.
    width, height = axes[0, 0].get_position().width * figure.get_size_inches()[0], \
        axes[0, 0].get_position().height * figure.get_size_inches()[1]
    for ax in axes.flat[:count]:
        ax.yaxis.set_label_coords(-0.6 / width, 0.5)
        ax.xaxis.set_label_coords(0.5, -0.27 / height)
    return figure, axes


def margins_in_inches(figure: Any, rows: int, columns: int, *, left: float, right: float,
                      bottom: float, top: float, between_columns: float,
                      between_rows: float) -> None:
    """``subplots_adjust`` of a grid of ``rows`` by ``columns`` axes, with every margin
    and gap given in inches.

    The plots of ``brim simulate`` and ``brim optimize`` use it instead of
    ``tight_layout``, which measures every tick label (half the plotting time)
    to arrive at nearly the same margins every time.
    """
    width, height = figure.get_size_inches()
    axes_width = (width - left - right - (columns - 1) * between_columns) / columns
    axes_height = (height - bottom - top - (rows - 1) * between_rows) / rows
    figure.subplots_adjust(left=left / width, right=1 - right / width, bottom=bottom / height,
                           top=1 - top / height, wspace=between_columns / axes_width,
                           hspace=between_rows / axes_height)
