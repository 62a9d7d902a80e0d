"""Obstacle layouts drawn for a scenario (docs/world.md#drawn-layouts).

`drawn_obstacles:` gives a scenario a numbered set of layouts, as procedurally generated
benchmarks give a numbered set of levels (Procgen's `num_levels` and `start_level`): layout
l is drawn from its own stream (l, LAYOUT_STREAM), so it is the same layout in every
scenario with the same field, pen, spawn regions, fences and draw settings, and a set that
starts at another `first_layout` holds layouts no dog was evolved with. Each episode's own
stream chooses the layout it meets, as it chooses its pen among `pen.placements`; the paths
round each layout are built once, when the scenario loads, like each pen's. A layout holds
rectangles and, with `walls`, walls across the field with an opening in each (gates).
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from .counts import CheckedBounds, count_or_range
from .obstacles import Fence, Obstacle, Segment, inside_polygon, point_segment_distance, segments_meet, sides

#: The stream layout l is drawn from is (l, LAYOUT_STREAM): apart from every episode's.
LAYOUT_STREAM = 2**42
_MASK = 2**64 - 1
_GOLDEN, _MIX1, _MIX2 = 0x9E3779B97F4A7C15, 0xBF58476D1CE4E5B9, 0x94D049BB133111EB
#: How many places one obstacle of a layout may be drawn at before the draw gives up.
MAX_TRIES = 1_000
#: The most layouts a scenario may hold (each is built when the scenario loads).
MAX_LAYOUTS = 1_000
#: The counts of obstacles a layout may hold.
DRAWN_COUNTS = CheckedBounds(ge=0, le=20)
#: The counts of walls a layout may hold.
WALL_COUNTS = CheckedBounds(ge=0, le=4)

Corners = list[tuple[float, float]]
PositiveFloat = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]


class LayoutError(ValueError):
    """A layout that the draw cannot complete; the message names the layout and obstacle."""


class DrawnObstacles(BaseModel):
    """Rectangles placed at random, `count` of them in each of `layouts` layouts."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)

    layouts: Annotated[int, Field(ge=1, le=MAX_LAYOUTS)] = 100
    first_layout: Annotated[int, Field(ge=0, le=2**32)] = 0
    # One count, or [low, high]: each layout's count is drawn in that range, both included.
    count: Annotated[int | tuple[int, int], DRAWN_COUNTS] = 4
    # Each rectangle's width and height are drawn in [low, high) (field units) ...
    size: tuple[PositiveFloat, PositiveFloat] = (6.0, 14.0)
    # ... and it is turned by an angle drawn in [low, high) degrees.
    angle: tuple[float, float] = (0.0, 0.0)
    # The least distance from a drawn obstacle to any other, to a fence, to the field's fence,
    # to a pen, its entrance's apron and the spawn regions.
    gap: PositiveFloat = 6.0
    # Walls across the field, each from the field's fence to the opposite side with one
    # opening in it: how many a layout holds, or [low, high] ...
    walls: Annotated[int | tuple[int, int], WALL_COUNTS] = 0
    # ... and each opening's width, drawn in [low, high) (field units).
    opening: tuple[PositiveFloat, PositiveFloat] = (15.0, 25.0)

    @field_validator("count", mode="before")
    @classmethod
    def _count(cls, value: Any) -> Any:
        return count_or_range(value, DRAWN_COUNTS)

    @field_validator("walls", mode="before")
    @classmethod
    def _walls(cls, value: Any) -> Any:
        return count_or_range(value, WALL_COUNTS)

    @field_validator("size", "angle", "opening", mode="before")
    @classmethod
    def _pair(cls, value: Any) -> Any:
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            raise ValueError(f"must be a pair [low, high] (got {value!r})")
        return tuple(value)

    @model_validator(mode="after")
    def _ordered(self) -> DrawnObstacles:
        for key in ("size", "angle", "opening"):
            low, high = getattr(self, key)
            if high < low:
                raise ValueError(f"{key}: the range [{low:g}, {high:g}] is reversed")
        return self

    @property
    def count_range(self) -> tuple[int, int]:
        """The counts a layout's obstacles are drawn from, both included."""
        return _as_range(self.count)

    @property
    def wall_range(self) -> tuple[int, int]:
        """The counts a layout's walls are drawn from, both included."""
        return _as_range(self.walls)

    def number(self, index: int) -> int:
        """The layout number of the scenario's `index`-th layout (its stream's seed)."""
        return self.first_layout + index


def _as_range(count: int | tuple[int, int]) -> tuple[int, int]:
    """A count or a range of counts as a range."""
    return count if isinstance(count, tuple) else (count, count)


@dataclass(frozen=True)
class Layout:
    """One drawn layout: its rectangles, and the fences of its walls (two or one a wall: the
    parts either side of its opening)."""

    obstacles: tuple[Obstacle, ...]
    fences: tuple[Fence, ...]


def rectangle(cx: float, cy: float, width: float, height: float, degrees: float) -> Corners:
    """The corners of a width x height rectangle centred on (cx, cy), turned by `degrees`."""
    turn = math.radians(degrees)
    cos, sin = math.cos(turn), math.sin(turn)
    halves = ((-width / 2, -height / 2), (width / 2, -height / 2), (width / 2, height / 2), (-width / 2, height / 2))
    return [(cx + hx * cos - hy * sin, cy + hx * sin + hy * cos) for hx, hy in halves]


def segment_distance(first: Segment, second: Segment) -> float:
    """The distance between two closed segments (0 where they meet)."""
    if segments_meet(first, second):
        return 0.0
    return min(
        min(point_segment_distance(end, second) for end in first),
        min(point_segment_distance(end, first) for end in second),
    )


def polygon_distance(
    corners: Sequence[tuple[float, float]], segments: Sequence[Segment], inside: Corners | None
) -> float:
    """The distance from the polygon `corners` to `segments`, the sides of a shape (`inside`:
    its corners, when it is a closed polygon that could hold the first whole); 0 when they meet."""
    own = sides(corners)
    if inside is not None and (inside_polygon(inside, corners[0]) or inside_polygon(corners, inside[0])):
        return 0.0
    return min(segment_distance(a, b) for a in own for b in segments)


def box_corners(x0: float, y0: float, x1: float, y1: float) -> Corners:
    """The corners of the axis-aligned box [x0, x1] x [y0, y1]."""
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def draw_layout(
    settings: DrawnObstacles,
    number: int,
    width: float,
    height: float,
    keep_clear: Sequence[Corners],
    fences: Sequence[Segment],
    fixed: Sequence[Corners],
) -> tuple[list[Corners], list[Segment]]:
    """Layout `number` (docs/world.md#drawn-layouts), its rectangles and its walls' fences:
    from its stream, its count of rectangles, its count of walls, each wall (`_draw_wall`),
    then each rectangle drawn (width, height, angle, centre x, centre y) until it lies
    `settings.gap` from the field's fence, every box of `keep_clear`, every fence, every
    obstacle of `fixed`, every wall and every rectangle placed before it. A wall or rectangle
    that finds no place in MAX_TRIES draws is left out. Raises LayoutError when a layout that
    should hold rectangles finds a place for none (`Scenario` refuses walls that never fit)."""
    state = _Stream(number)
    uniform = state.uniform
    count = state.count(settings.count_range)
    walls = state.count(settings.wall_range)
    gap, size, angle = settings.gap, settings.size, settings.angle
    walled: list[Segment] = []
    for _ in range(walls):
        for _ in range(MAX_TRIES):
            parts = _draw_wall(uniform, settings, width, height)
            if all(_keeps_gap(list(part), gap, keep_clear, [*fences, *walled], fixed) for part in parts):
                walled.extend(parts)
                break
    placed: list[Corners] = []
    for _ in range(count):
        for _ in range(MAX_TRIES):
            w, h = uniform(*size), uniform(*size)
            degrees = uniform(*angle)
            corners = rectangle(uniform(0.0, width), uniform(0.0, height), w, h, degrees)
            if _clear(corners, width, height, gap, keep_clear, [*fences, *walled], [*fixed, *placed]):
                placed.append(corners)
                break
    if count and not placed:
        raise LayoutError(
            f"layout {number}: no room for any obstacle in {MAX_TRIES:,} draws; "
            "give smaller obstacles or a smaller gap, or keep less of the field clear"
        )
    return placed, walled


def _draw_wall(uniform: Any, settings: DrawnObstacles, width: float, height: float) -> list[Segment]:
    """One try at a wall: u < 1/2 makes it run along y (at x = `at`), else along x; `at`
    uniform in [gap, side - gap), the opening's width w in `opening`, its start uniform in
    [0, L - w) along the wall's length L; the fences either side of the opening that have a
    length."""
    along_y = uniform(0.0, 1.0) < 0.5
    at = uniform(settings.gap, (width if along_y else height) - settings.gap)
    length = height if along_y else width
    opening = uniform(*settings.opening)
    start = uniform(0.0, length - opening)
    spans = [(0.0, start), (start + opening, length)]
    point = (lambda s: (at, s)) if along_y else (lambda s: (s, at))
    return [(point(low), point(high)) for low, high in spans if high > low]


class _Stream:
    """The SplitMix64 stream of layout `number`, as `world.rng` draws an episode's (the
    scenario's room computes it in plain Python: tests/test_layouts.py checks that they agree):
    seeded with `episode_seeds(number, 1, LAYOUT_STREAM)[0]`."""

    def __init__(self, number: int) -> None:
        seeds = np.random.default_rng([number, LAYOUT_STREAM])
        self.state = int(seeds.integers(0, np.iinfo(np.uint64).max, size=1, dtype=np.uint64, endpoint=True)[0])

    def count(self, bounds: tuple[int, int]) -> int:
        """A count in `bounds`, both included: floor(u) for u uniform in [low, high + 1), as a
        flock size is drawn; nothing is drawn for a single count."""
        low, high = bounds
        return low if low == high else min(math.floor(self.uniform(low, high + 1.0)), high)

    def uniform(self, low: float, high: float) -> float:
        """A draw from U[low, high): `world.rng.uniform`."""
        self.state = (self.state + _GOLDEN) & _MASK
        z = self.state
        z = ((z ^ (z >> 30)) * _MIX1) & _MASK
        z = ((z ^ (z >> 27)) * _MIX2) & _MASK
        z ^= z >> 31
        return low + (high - low) * (float(z >> 11) * (1.0 / 9007199254740992.0))


def _clear(
    corners: Corners,
    width: float,
    height: float,
    gap: float,
    keep_clear: Sequence[Corners],
    fences: Sequence[Segment],
    obstacles: Sequence[Corners],
) -> bool:
    """Whether the rectangle `corners` keeps `gap` from the field's fence and everything else it must."""
    inside = all(gap <= x <= width - gap and gap <= y <= height - gap for x, y in corners)
    return inside and _keeps_gap(corners, gap, keep_clear, fences, obstacles)


def _keeps_gap(
    corners: Corners,
    gap: float,
    keep_clear: Sequence[Corners],
    fences: Sequence[Segment],
    obstacles: Sequence[Corners],
) -> bool:
    """Whether the shape `corners` (a rectangle, or a wall's fence as its two ends) keeps `gap`
    from every box of `keep_clear`, every fence and every obstacle; not from the field's fence."""
    for shape in (*keep_clear, *obstacles):
        if _near(corners, shape, gap) and polygon_distance(corners, sides(shape), shape) < gap:
            return False
    near = [fence for fence in fences if _near(corners, fence, gap)]
    return not (near and polygon_distance(corners, near, None) < gap)


def _near(first: Sequence[tuple[float, float]], second: Sequence[tuple[float, float]], gap: float) -> bool:
    """Whether the boxes round two sets of points come closer than `gap` (if not, neither do the points)."""
    xs, ys = [x for x, _ in first], [y for _, y in first]
    other_xs, other_ys = [x for x, _ in second], [y for _, y in second]
    apart_x = min(other_xs) - max(xs) >= gap or min(xs) - max(other_xs) >= gap
    return not (apart_x or min(other_ys) - max(ys) >= gap or min(ys) - max(other_ys) >= gap)


@functools.lru_cache(maxsize=16)
def _cached_layouts(key: str) -> tuple[Layout, ...]:
    """The layouts of `key` (the json of `layouts`' arguments), drawn once per process."""
    data = json.loads(key)
    settings = DrawnObstacles.model_validate(data["settings"], strict=False)
    keep_clear = [[tuple(p) for p in box] for box in data["keep_clear"]]
    fences = [(tuple(a), tuple(b)) for a, b in data["fences"]]
    fixed = [[tuple(p) for p in polygon] for polygon in data["fixed"]]
    drawn = []
    for index in range(settings.layouts):
        number, width, height = settings.number(index), data["width"], data["height"]
        corners, walls = draw_layout(settings, number, width, height, keep_clear, fences, fixed)
        obstacles = tuple(Obstacle(points=[list(p) for p in polygon]) for polygon in corners)
        drawn.append(Layout(obstacles, tuple(Fence.model_validate({"from": list(a), "to": list(b)}) for a, b in walls)))
    return tuple(drawn)


def layouts(
    settings: DrawnObstacles,
    width: float,
    height: float,
    keep_clear: Sequence[Corners],
    fences: Sequence[Segment],
    fixed: Sequence[Corners],
) -> tuple[Layout, ...]:
    """Every layout of `settings`, in order (`draw_layout`)."""
    key = {
        "settings": settings.model_dump(mode="json"),
        "width": width,
        "height": height,
        "keep_clear": keep_clear,
        "fences": fences,
        "fixed": fixed,
    }
    return _cached_layouts(json.dumps(key))
