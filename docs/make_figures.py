"""Regenerate the pictures of docs/tutorial.md from the bundled model files.

Runs ``brim simulate`` on the tutorial's two model files and keeps, for each,
one frame of the animation (at 1.2 s) and the coordinate plot, as small PNGs in
docs/images/.

Run from the repository root: ``python docs/make_figures.py``
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from PIL import Image

from brim_cli.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
IMAGES = ROOT / "docs" / "images"
FPS = 25  # the animation's default frame rate
FRAME_TIME = 1.2


def _shrink(source: Path, target: Path, width: int) -> None:
    with Image.open(source) as image:
        image = image.convert("RGB")
        height = round(image.height * width / image.width)
        image.resize((width, height), Image.LANCZOS).quantize(64).save(target, optimize=True)


def figures() -> None:
    IMAGES.mkdir(exist_ok=True)
    for name in ("whipple_tutorial", "bicycle_rider_tutorial"):
        with tempfile.TemporaryDirectory() as scratch:
            out = Path(scratch)
            code = main(["simulate", str(ROOT / "models" / f"{name}.yaml"), "-o", str(out)])
            if code != 0:
                raise SystemExit(f"brim simulate {name}.yaml exited with {code}")
            with Image.open(out / "animation.gif") as gif:
                gif.seek(round(FRAME_TIME * FPS))
                gif.convert("RGB").save(out / "frame.png")
            _shrink(out / "frame.png", IMAGES / f"{name}_frame.png", 420)
            _shrink(out / "coordinates.png", IMAGES / f"{name}_coordinates.png", 640)
    for path in sorted(IMAGES.iterdir()):
        print(f"{path.relative_to(ROOT)}: {path.stat().st_size / 1024:.0f} kB")


if __name__ == "__main__":
    figures()
