"""Rendering of `brim simulate`'s pictures: the per-frame way it was against today's way.

Both ways draw the same trajectory (the tutorial bicycle-rider's 2.5 s manoeuvre,
simulated once at the start) into the same files: coordinates.png, speeds.png,
inputs.png and animation.gif. They alternate in one process, REPEAT times
each (default 2; the fastest is reported), because this machine's speed moves
by 1.5x from hour to hour and only a ratio measured side by side counts.

The old way is reimplemented here faithfully from what brim_cli did until the
change: ``tight_layout`` on every plot figure; point positions turned into
matrices twice (once to find unknown symbols, once for the code) and evaluated
one state at a time; all artists removed and re-created on every frame;
matplotlib's ``FuncAnimation`` saved through ``PillowWriter`` (which draws each
frame twice and makes an adaptive palette per frame).

Also printed: how far the new GIF's pixels are from the old one's (mean and
99.9th percentile of the largest channel difference, over all frames).

Run: ``python benchmarks/bench_render.py [REPEAT]`` (from the repository root).
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the checkout's brim_cli, not an installed one

MODEL = ROOT / "models" / "bicycle_rider_tutorial.yaml"


def _old_plotter_class() -> type:
    """The Plotter as it was: no position cache, artists re-created every frame."""
    from brim_cli.simulation.plotter import Plotter

    class OldPlotter(Plotter):
        def _position(self, point: Any) -> list:
            return list(point.pos_from(self.origin).to_matrix(self.frame))

        def plot(self) -> list:
            polylines, arrows = self._geometry()
            for artist in self._artists:
                artist.remove()
            self._artists = []
            for line, item in zip(polylines, self.items):
                (artist,) = self.ax.plot(line[:, 0], line[:, 1], line[:, 2], color=item.color,
                                         lw=item.width)
                self._artists.append(artist)
            for (start, vector), arrow in zip(arrows, self.arrows):
                self._artists.append(self.ax.quiver(*start, *vector, color=arrow.color))
                if arrow.name:
                    self._artists.append(self.ax.text(*(start + vector), arrow.name,
                                                      color=arrow.color))
            return self._artists

        def extent(self, states: Any, r: Any, p: Any) -> np.ndarray:
            low, high = np.full(3, np.inf), np.full(3, -np.inf)
            for x in np.atleast_2d(states).T:
                self.evaluate_system(x, r, p)
                polylines, _ = self._geometry()
                points = np.vstack(polylines) if polylines else np.zeros((1, 3))
                low, high = np.minimum(low, points.min(0)), np.maximum(high, points.max(0))
            return np.column_stack([low, high])

    return OldPlotter


def old_plots(folder: Path, columns: list[str], table: np.ndarray, run: Any) -> None:
    import matplotlib.pyplot as plt

    from brim_cli.naming import symbol_name
    from brim_cli.simulation.units import UNKNOWN, signal_units

    numeric = run.simulator.numeric
    units = signal_units(numeric, run.simulator._p)
    groups = {"coordinates.png": [symbol_name(s) for s in numeric.q],
              "speeds.png": [symbol_name(s) for s in numeric.u],
              "inputs.png": [symbol_name(r) for r in numeric.inputs]}
    t = table[0]
    for filename, names in groups.items():
        if not names:
            continue
        columns_ = min(4, len(names))
        rows = -(-len(names) // columns_)
        figure, axes = plt.subplots(rows, columns_, figsize=(3.2 * columns_, 1.9 * rows + 0.6),
                                    sharex=True, squeeze=False)
        for ax, name in zip(axes.flat, names):
            ax.plot(t, table[columns.index(name)], lw=1.2)
            ax.set_title(name, fontsize=8)
            ax.set_ylabel(f"[{units.get(name) or UNKNOWN}]", fontsize=7)
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
        for ax in axes.flat[len(names):]:
            ax.set_axis_off()
        for ax in axes[-1]:
            ax.set_xlabel("time [s]", fontsize=8)
        figure.suptitle(f"{filename[:-4].capitalize()} of {run.derived.built.root.name}",
                        fontsize=10)
        figure.tight_layout()
        figure.savefig(folder / filename, dpi=90)
        plt.close(figure)


def old_animation(folder: Path, run: Any, result: Any, fps: float) -> None:
    import matplotlib.pyplot as plt
    from matplotlib.animation import PillowWriter
    from scipy.interpolate import interp1d

    built = run.derived.built
    simulator, numeric = run.simulator, run.simulator.numeric
    values = built.values
    parameters = sorted(values, key=str)
    p = [values[s] for s in parameters]
    figure, ax = plt.subplots(subplot_kw={"projection": "3d"}, figsize=(7, 6))
    plotter = _old_plotter_class()(built.root, ax)
    for vector in built.section_data.get("simulation", []):
        plotter.add_vector(vector["vector"], vector["point"], vector["name"], vector["color"],
                           vector["scale"])
    plotter.lambdify_system((numeric.state, numeric.inputs, parameters), skip_unknown=True)
    history = simulator.input_history(result.t, result.x)
    state_at = interp1d(result.t, result.x, axis=1)
    input_at = interp1d(result.t, history, axis=1) if len(history) else (lambda t: [])
    frames = np.arange(result.t[0], result.t[-1] + 1e-9, 1.0 / fps)
    extent = plotter.extent(result.x[:, ::max(1, len(result.t) // 50)], history[:, 0]
                            if len(history) else [], p)
    size = float(np.max(np.abs(extent[2])))
    half = max(1.0, 0.75 * size + 0.3)
    plotter.ground_grid((extent[0, 0] - half, extent[0, 1] + half),
                        (extent[1, 0] - half, extent[1, 1] + half), step=0.5)
    ax.set_zlim(0.05, -2 * half + 0.05)
    ax.set_box_aspect((1, 1, 1), zoom=1.3)
    figure.subplots_adjust(left=0, right=1, bottom=0, top=1)
    ax.view_init(19, 14)
    ax.set_axis_off()
    animation = plotter.animate(lambda t: (state_at(t), input_at(t), p), frames, follow=half)
    animation.save(folder / "animation.gif", writer=PillowWriter(fps=fps), dpi=70)
    plt.close(figure)


def gif_difference(old: Path, new: Path) -> tuple[int, float, float]:
    """Frames, and the mean and 99.9th percentile of the per-pixel largest difference."""
    from PIL import Image, ImageSequence

    with Image.open(old) as a, Image.open(new) as b:
        frames_a = [np.asarray(f.convert("RGB"), dtype=int) for f in ImageSequence.Iterator(a)]
        frames_b = [np.asarray(f.convert("RGB"), dtype=int) for f in ImageSequence.Iterator(b)]
    if len(frames_a) != len(frames_b) or frames_a[0].shape != frames_b[0].shape:
        return -1, float("nan"), float("nan")
    diff = np.abs(np.array(frames_a) - np.array(frames_b)).max(axis=-1)
    return len(frames_a), float(diff.mean()), float(np.percentile(diff, 99.9))


def main() -> int:
    repeat = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401 - imported once, outside both timings

    from brim_cli.model_files.derive import derive
    from brim_cli.pipeline import build_model, load_model_file
    from brim_cli.simulation.run import _animation, _plots, prepare
    from brim_cli.simulation.tables import trajectory_table

    start = time.perf_counter()
    run = prepare(derive(build_model(load_model_file(str(MODEL)))))
    result = run.solve()
    columns, table = trajectory_table(run.simulator, result)
    fps = float(run.settings.get("animation", {}).get("fps", 25.0))
    print(f"{MODEL.name}: built, derived (or restored) and simulated in "
          f"{time.perf_counter() - start:.1f} s; {len(result.t)} output times, "
          f"{int(np.floor((result.t[-1] - result.t[0]) * fps + 1e-9)) + 1} frames at {fps:g} fps")

    ways = {
        "old": (lambda folder: old_plots(folder, columns, table, run),
                lambda folder: old_animation(folder, run, result, fps)),
        "new": (lambda folder: _plots(folder, columns, table, run),
                lambda folder: _animation(folder, run, result, fps, [])),
    }
    times: dict[str, dict[str, list[float]]] = {w: {"plots": [], "animation": []} for w in ways}
    with tempfile.TemporaryDirectory() as scratch:
        folders = {w: Path(scratch) / w for w in ways}
        for folder in folders.values():
            folder.mkdir()
        for _ in range(repeat):
            for way, (plots, animation) in ways.items():
                for part, make in (("plots", plots), ("animation", animation)):
                    begin = time.perf_counter()
                    make(folders[way])
                    times[way][part].append(time.perf_counter() - begin)
        n_frames, mean, p999 = gif_difference(folders["old"] / "animation.gif",
                                              folders["new"] / "animation.gif")
        sizes = {w: {f.name: f.stat().st_size for f in sorted(folders[w].iterdir())}
                 for w in ways}

    print(f"\nfastest of {repeat}, seconds   {'old':>7} {'new':>7} {'old/new':>8}")
    for part in ("plots", "animation"):
        old, new = min(times["old"][part]), min(times["new"][part])
        print(f"  {part:<26} {old:7.2f} {new:7.2f} {old / new:7.1f}x")
    old = min(times["old"]["plots"]) + min(times["old"]["animation"])
    new = min(times["new"]["plots"]) + min(times["new"]["animation"])
    print(f"  {'rendering in all':<26} {old:7.2f} {new:7.2f} {old / new:7.1f}x")
    print(f"\nfiles (bytes): old {sizes['old']}\n               new {sizes['new']}")
    print(f"GIF: {n_frames} frames in both; new against old pixels: mean difference "
          f"{mean:.2f}/255, 99.9th percentile {p999:.0f}/255")
    return 0 if n_frames > 0 and sizes["old"].keys() == sizes["new"].keys() else 1


if __name__ == "__main__":
    sys.exit(main())
