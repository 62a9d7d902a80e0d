"""Pictures of an episode with matplotlib (Agg): a still of the field or an animation.

The still is the paper's Figure 1 kind of picture: fences, the pen with its open side,
sheep, dogs and their trails over the whole episode, at its last frame. An animation
(GIF with pillow, MP4 with ffmpeg) plays the episode with short trails. Like the
recordings, pictures show the trajectories an engine returned; files are written
atomically and have exactly the requested size in pixels.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
from matplotlib.animation import FFMpegWriter
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from PIL import Image

from ..engines.episodes import Trajectories
from ..outputs.atomic import atomic_output
from ..scenario.schema import Scenario
from ..world.geometry import fence_segments
from .palette import CAPTURED_SHEEP, dog_colour, rgb
from .png import save_png

FORMATS = (".png", ".gif", ".mp4")
TRAIL_FRAMES = 40  # an animation's trails: the last 40 frames
DPI = 100
GIF_COLOURS = 128
GRASS, PEN, PEN_TEXT, FENCE = "#dcebd0", "#c3dcb0", "#6f9a58", "#5a3d1e"
SHEEP_EDGE, SHEEP_TRAIL = "#555555", "#8a8a8a"
SHEEP_RADIUS, DOG_RADIUS = 0.9, 1.7  # field units
MARGIN = 2.0  # field units around the fences


class RenderError(ValueError):
    """A picture that cannot be made as asked; the message is one line."""


def check_output(path: str | Path, size: tuple[int, int]) -> str:
    """The picture format `path` asks for (its suffix), or RenderError if it cannot be made
    here: an unknown suffix, an MP4 without ffmpeg on PATH or with an odd width or height."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise RenderError(f"{path}: unknown picture format {suffix or '(none)'!r}; use one of {', '.join(FORMATS)}")
    if suffix == ".mp4":
        if shutil.which("ffmpeg") is None:
            raise RenderError(f"{path}: writing MP4 needs ffmpeg, which is not on PATH; install it or write a .gif")
        if size[0] % 2 or size[1] % 2:
            raise RenderError(f"{path}: MP4 (H.264) needs an even width and height, got {size[0]}x{size[1]}")
    return suffix


def render_episode(
    scenario: Scenario,
    trajectories: Trajectories,
    path: str | Path,
    *,
    episode: int = 0,
    size: tuple[int, int] = (600, 600),
    fps: int = 25,
    stride: int = 1,
    title: str = "",
) -> Path:
    """Draw `episode` of `trajectories` (which come from `scenario`) to `path`; return the path.

    `.png`: the last frame with every trail. `.gif`/`.mp4`: every `stride`-th frame (and the
    last) at `fps` frames a second, with trails of the last TRAIL_FRAMES frames. `size` is
    (width, height) in pixels. Raises RenderError as `check_output` does.
    """
    suffix = check_output(path, size)
    if fps < 1 or stride < 1:
        raise RenderError(f"fps and stride must be >= 1 (got fps {fps}, stride {stride})")
    scene = _Scene(scenario, trajectories, episode, size, title)
    last = trajectories.frames - 1
    if suffix == ".png":
        scene.show(last, trail=None)
        return save_png(scene.figure, path, DPI)
    with atomic_output(path) as temporary:
        frames = sorted(set(range(0, last + 1, stride)) | {last})
        writer = _write_gif if suffix == ".gif" else _write_mp4
        writer(scene, frames, fps, temporary)
    return Path(path)


def frame_image(
    scenario: Scenario,
    trajectories: Trajectories,
    *,
    episode: int = 0,
    frame: int = -1,
    size: tuple[int, int] = (600, 600),
    title: str = "",
) -> np.ndarray:
    """Frame `frame` (default the last) of `episode` as an animation draws it, with trails
    of the last TRAIL_FRAMES frames: uint8 RGB (height, width, 3)."""
    scene = _Scene(scenario, trajectories, episode, size, title)
    scene.show(frame % trajectories.frames, TRAIL_FRAMES)
    scene.figure.canvas.draw()
    return np.asarray(scene.figure.canvas.buffer_rgba())[..., :3].copy()


def draw_field(axes: Axes, scenario: Scenario) -> None:
    """Draw the scenario's field on `axes`: grass, the pen, the fences and the pen's open
    entrance (dashed), in field units with y down (docs/world.md#coordinates) and MARGIN
    round the fences, without axis lines or ticks."""
    width, height = scenario.field.width, scenario.field.height
    axes.set_xlim(-MARGIN, width + MARGIN)
    axes.set_ylim(height + MARGIN, -MARGIN)
    axes.set_aspect("equal")
    axes.axis("off")
    axes.add_patch(Rectangle((0, 0), width, height, facecolor=GRASS, edgecolor="none", zorder=0))
    pen = scenario.placed(0).pen  # with placements, the first (a scene draws its episode's)
    axes.add_patch(Rectangle((pen.x, pen.y), pen.size, pen.size, facecolor=PEN, edgecolor="none", zorder=1))
    axes.add_collection(LineCollection(fence_segments(scenario), colors=FENCE, linewidths=2.0, zorder=5))
    (x0, y0), (x1, y1) = pen.entrance_ends
    axes.plot([x0, x1], [y0, y1], linestyle=(0, (4, 3)), color=FENCE, linewidth=1.0, zorder=5)


class _Scene:
    """The field drawn once, with the agents' artists that `show` moves to a frame."""

    def __init__(
        self, scenario: Scenario, trajectories: Trajectories, episode: int, size: tuple[int, int], title: str
    ) -> None:
        # The episode alone, in the world it drew: its pen, its drawn layout and its flock.
        layout = scenario.layout_number(trajectories.pen(episode))
        if layout is not None:
            title = " · ".join(part for part in (title, f"layout {layout}") if part)
        scenario = scenario.drawn(trajectories.pen(episode), trajectories.flock(episode))
        self.trajectories, self.episode, self.title = trajectories.one(episode), 0, title
        self.sheep_count = scenario.sheep.count
        width, height = scenario.field.width, scenario.field.height
        # Half a pixel more, so that matplotlib's truncation to whole pixels gives exactly `size`.
        self.figure = Figure(figsize=((size[0] + 0.5) / DPI, (size[1] + 0.5) / DPI), dpi=DPI, facecolor="white")
        FigureCanvasAgg(self.figure)
        font = max(6.0, min(size) / 55)
        self.heading = self.figure.text(0.5, 0.99, "", ha="center", va="top", fontsize=font)
        # A long title (a program's path, a layout) is set smaller, so that its widest status fits.
        frames, n = self.trajectories.frames - 1, self.sheep_count
        self.heading.set_text(f"{title} · step {frames}/{frames}, captured {n}/{n}")
        wide = self.heading.get_window_extent(self.figure.canvas.get_renderer()).width
        if wide > 0.98 * size[0]:
            font *= 0.98 * size[0] / wide
            self.heading.set_fontsize(font)
        top = 1.0 - 2.2 * font / 72 * DPI / size[1]
        axes = self.figure.add_axes((0.0, 0.0, 1.0, top))
        draw_field(axes, scenario)
        pen = scenario.pen
        # Captured sheep all sit at the pen's corner: the pen shows how many there are.
        self.pen_count = axes.text(
            pen.x + pen.size / 2,
            pen.y + pen.size / 2,
            "",
            ha="center",
            va="center",
            fontsize=2 * font,
            color=PEN_TEXT,
            zorder=4,
        )

        # Marker sizes are in points: convert a radius in field units through the axes' scale.
        axes_pixels = min(size[0] / (width + 2 * MARGIN), size[1] * top / (height + 2 * MARGIN))

        def area(radius: float) -> float:
            return max(2.0, 2 * radius * axes_pixels * 72 / DPI) ** 2

        dogs = trajectories.dogs.shape[2]
        self.dog_colours = np.array([rgb(dog_colour(d)) for d in range(dogs)])
        self.sheep_trails = axes.add_collection(LineCollection([], colors=SHEEP_TRAIL, linewidths=0.6, zorder=2))
        self.dog_trails = axes.add_collection(LineCollection([], colors=self.dog_colours, linewidths=1.2, zorder=3))
        self.sheep = axes.scatter([], [], s=area(SHEEP_RADIUS), edgecolors=SHEEP_EDGE, linewidths=0.5, zorder=6)
        start = self.trajectories.dogs[0, 0]  # `show` moves them; one colour per point from the start
        self.dogs = axes.scatter(
            start[:, 0],
            start[:, 1],
            s=area(DOG_RADIUS),
            c=self.dog_colours,
            edgecolors="black",
            linewidths=0.8,
            zorder=7,
        )

    def show(self, frame: int, trail: int | None) -> None:
        """Move every artist to `frame`; trails cover the last `trail` frames (None: all)."""
        trajectories, episode = self.trajectories, self.episode
        first = 0 if trail is None else max(0, frame - trail)
        sheep, dogs = trajectories.sheep[episode], trajectories.dogs[episode]
        free = trajectories.free(episode, frame)
        captured_at = trajectories.captured_at[episode]
        # A captured sheep's trail ends before it is moved to the pen's corner.
        ends = np.where(free, frame, captured_at - 1)
        self.sheep_trails.set_segments([sheep[first : end + 1, s] for s, end in enumerate(ends) if end > first])
        self.dog_trails.set_segments([dogs[first : frame + 1, d] for d in range(dogs.shape[1])])
        self.sheep.set_offsets(sheep[frame])
        self.sheep.set_facecolors(np.where(free[:, None], 1.0, np.array(rgb(CAPTURED_SHEEP))))
        self.dogs.set_offsets(dogs[frame])
        captured = self.sheep_count - int(free.sum())
        self.pen_count.set_text(str(captured) if captured else "")
        status = f"step {frame}/{trajectories.frames - 1}, captured {captured}/{self.sheep_count}"
        self.heading.set_text(f"{self.title} · {status}" if self.title else status)


def _frames(scene: _Scene, frames: list[int], grab: Callable[[], None]) -> None:
    for frame in frames:
        scene.show(frame, TRAIL_FRAMES)
        grab()


def _write_gif(scene: _Scene, frames: list[int], fps: int, path: Path) -> None:
    canvas = scene.figure.canvas
    images: list[Image.Image] = []

    def grab() -> None:
        canvas.draw()
        # Each frame is reduced to a palette at once: a whole episode of RGB frames would not fit.
        rgb = Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
        images.append(
            rgb.convert("RGB").quantize(GIF_COLOURS, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
        )

    _frames(scene, frames, grab)
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:], duration=1000 / fps, loop=0)


def _write_mp4(scene: _Scene, frames: list[int], fps: int, path: Path) -> None:
    writer = FFMpegWriter(fps=fps, extra_args=["-f", "mp4"])  # the container, since the file name ends in .tmp
    with writer.saving(scene.figure, str(path), DPI):
        _frames(scene, frames, writer.grab_frame)
