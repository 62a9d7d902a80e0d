"""Pictures as compact PNG files: every figure is reduced to a palette of at most 256 colours.

A figure of lines, arrows and flat fills has few colours, so the palette loses nothing a
reader sees, and the file is a third to a quarter of matplotlib's full-colour PNG: committed
pictures (the gallery, the results pages) stay at the size a page needs.
"""

from __future__ import annotations

import io
from pathlib import Path

from matplotlib.figure import Figure
from PIL import Image

from ..outputs.atomic import atomic_output

COLOURS = 256


def compact(image: Image.Image) -> Image.Image:
    """`image` reduced to a palette of at most COLOURS colours (alpha dropped: figures are opaque)."""
    return image.convert("RGB").quantize(COLOURS, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)


def save_png(figure: Figure, path: str | Path, dpi: float) -> Path:
    """Write `figure` at `dpi` as a compact PNG to `path`, atomically."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi)
    buffer.seek(0)
    with Image.open(buffer) as image, atomic_output(path) as temporary:
        compact(image).save(temporary, format="PNG", optimize=True)
    return Path(path)
