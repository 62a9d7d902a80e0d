"""Fences and obstacles inside the field (docs/world.md#fences-and-obstacles): their scenario
keys, and the plane geometry that checks them when a scenario loads.

`fences:` lists straight segments `{from: [x, y], to: [x, y]}` at any angle; `obstacles:`
lists closed polygons `{points: [[x, y], ...]}`, each side a fence that agents stay
outside of. The checks here are exact tests on the points as given (orientation signs),
not the engines' floating-point rules: they refuse what no rule could make sense of.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, model_validator

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
#: A point [x, y] of the field.
Point = Annotated[list[FiniteFloat], Field(min_length=2, max_length=2)]
Segment = tuple[tuple[float, float], tuple[float, float]]

#: The most fences, and the most sides of all obstacles together, a scenario may hold.
MAX_SEGMENTS = 400


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False, serialize_by_alias=True)


class Fence(_Strict):
    """One straight fence from `from` to `to`."""

    start: Point = Field(alias="from")
    to: Point

    @model_validator(mode="after")
    def _has_length(self) -> Fence:
        if self.start == self.to:
            raise ValueError("has zero length: from and to are the same point")
        return self

    @property
    def segment(self) -> Segment:
        """The fence as ((x0, y0), (x1, y1))."""
        return (self.start[0], self.start[1]), (self.to[0], self.to[1])


class Obstacle(_Strict):
    """A closed polygon (its last point joins its first); agents stay outside it."""

    points: Annotated[list[Point], Field(min_length=3, max_length=MAX_SEGMENTS)]

    @model_validator(mode="after")
    def _simple(self) -> Obstacle:
        corners = [(x, y) for x, y in self.points]
        for index, (a, b) in enumerate(sides(corners)):
            if a == b:
                raise ValueError(f"points: side {index} has zero length (a point repeated)")
        crossing = self_crossing(corners)
        if crossing is not None:
            raise ValueError(f"points: the polygon crosses itself (sides {crossing[0]} and {crossing[1]})")
        if signed_area(corners) == 0.0:
            raise ValueError("points: the polygon has no area")
        return self

    @property
    def corners(self) -> list[tuple[float, float]]:
        """The polygon's points, counter-clockwise in the field's frame (y down: clockwise on screen)."""
        corners = [(x, y) for x, y in self.points]
        return corners if signed_area(corners) > 0.0 else corners[::-1]

    @property
    def segments(self) -> list[Segment]:
        """Its sides, in order."""
        return sides(self.corners)


def sides(corners: Sequence[tuple[float, float]]) -> list[Segment]:
    """A closed polygon's sides, each from a corner to the next."""
    return [(corners[i], corners[(i + 1) % len(corners)]) for i in range(len(corners))]


def signed_area(corners: Sequence[tuple[float, float]]) -> float:
    """The shoelace area, positive when the corners run counter-clockwise (x right, y up)."""
    total = 0.0
    for (x0, y0), (x1, y1) in sides(corners):
        total += x0 * y1 - x1 * y0
    return total / 2.0


def _orientation(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> int:
    """The sign of the turn a -> b -> c: 1 left, -1 right, 0 collinear."""
    cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return int(cross > 0) - int(cross < 0)


def _on_segment(a: tuple[float, float], b: tuple[float, float], p: tuple[float, float]) -> bool:
    """Whether p, collinear with a and b, lies between them."""
    return min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])


def segments_meet(first: Segment, second: Segment) -> bool:
    """Whether two closed segments share a point."""
    (a, b), (c, d) = first, second
    o1, o2, o3, o4 = _orientation(a, b, c), _orientation(a, b, d), _orientation(c, d, a), _orientation(c, d, b)
    if o1 != o2 and o3 != o4:
        return True
    return (
        (o1 == 0 and _on_segment(a, b, c))
        or (o2 == 0 and _on_segment(a, b, d))
        or (o3 == 0 and _on_segment(c, d, a))
        or (o4 == 0 and _on_segment(c, d, b))
    )


def point_segment_distance(p: tuple[float, float], segment: Segment) -> float:
    """The distance from `p` to the closed segment."""
    (ax, ay), (bx, by) = segment
    dx, dy = bx - ax, by - ay
    t = max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / (dx * dx + dy * dy)))
    return math.dist(p, (ax + t * dx, ay + t * dy))


def self_crossing(corners: Sequence[tuple[float, float]]) -> tuple[int, int] | None:
    """The first two sides of a closed polygon that meet other than at their shared corner."""
    edges = sides(corners)
    n = len(edges)
    for i in range(n):
        for j in range(i + 1, n):
            adjacent = j == i + 1 or (i == 0 and j == n - 1)
            if adjacent:
                # Neighbours share one corner; they cross only if they fold back on each other.
                shared = edges[i][1] if j == i + 1 else edges[i][0]
                other_i = edges[i][0] if j == i + 1 else edges[i][1]
                other_j = edges[j][1] if j == i + 1 else edges[j][0]
                if _orientation(shared, other_i, other_j) == 0 and _on_segment(shared, other_i, other_j):
                    return i, j
                if _orientation(shared, other_j, other_i) == 0 and _on_segment(shared, other_j, other_i):
                    return i, j
            elif segments_meet(edges[i], edges[j]):
                return i, j
    return None


def inside_polygon(corners: Sequence[tuple[float, float]], point: tuple[float, float]) -> bool:
    """Whether `point` lies strictly inside the polygon (even-odd rule; a point on a side is not)."""
    x, y = point
    inside = False
    for (x0, y0), (x1, y1) in sides(corners):
        if _orientation((x0, y0), (x1, y1), point) == 0 and _on_segment((x0, y0), (x1, y1), point):
            return False
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            inside = not inside
    return inside


def polygon_meets_rectangle(corners: Sequence[tuple[float, float]], x0: float, y0: float, x1: float, y1: float) -> bool:
    """Whether the polygon and the open rectangle (x0, x1) x (y0, y1) share an interior point."""
    area = clipped_area(corners, x0, y0, x1, y1)
    return area > 0.0


def segment_meets_open_rectangle(segment: Segment, x0: float, y0: float, x1: float, y1: float) -> bool:
    """Whether the segment passes through the open rectangle (x0, x1) x (y0, y1) (Liang-Barsky)."""
    (ax, ay), (bx, by) = segment
    low, high = 0.0, 1.0
    dx, dy = bx - ax, by - ay
    for direction, room in ((-dx, ax - x0), (dx, x1 - ax), (-dy, ay - y0), (dy, y1 - ay)):
        if direction == 0.0:
            if room <= 0.0:
                return False
            continue
        t = room / direction
        if direction < 0.0:
            low = max(low, t)
        else:
            high = min(high, t)
        if low >= high:
            return False
    return True


def clipped_area(corners: Sequence[tuple[float, float]], x0: float, y0: float, x1: float, y1: float) -> float:
    """The area of the polygon inside the rectangle [x0, x1] x [y0, y1] (Sutherland-Hodgman:
    exact for any simple polygon clipped by a convex region)."""
    polygon = list(corners)
    for inside, cut in (
        (lambda p: p[0] >= x0, lambda p, q: _at_x(p, q, x0)),
        (lambda p: p[0] <= x1, lambda p, q: _at_x(p, q, x1)),
        (lambda p: p[1] >= y0, lambda p, q: _at_y(p, q, y0)),
        (lambda p: p[1] <= y1, lambda p, q: _at_y(p, q, y1)),
    ):
        clipped: list[tuple[float, float]] = []
        for i, current in enumerate(polygon):
            previous = polygon[i - 1]
            if inside(current):
                if not inside(previous):
                    clipped.append(cut(previous, current))
                clipped.append(current)
            elif inside(previous):
                clipped.append(cut(previous, current))
        polygon = clipped
        if not polygon:
            return 0.0
    return abs(signed_area(polygon))


def _at_x(p: tuple[float, float], q: tuple[float, float], x: float) -> tuple[float, float]:
    return x, p[1] + (x - p[0]) * (q[1] - p[1]) / (q[0] - p[0])


def _at_y(p: tuple[float, float], q: tuple[float, float], y: float) -> tuple[float, float]:
    return p[0] + (y - p[1]) * (q[0] - p[0]) / (q[1] - p[1]), y


def polygons_overlap(first: Sequence[tuple[float, float]], second: Sequence[tuple[float, float]]) -> bool:
    """Whether two simple polygons share a point (sides that meet, or one inside the other)."""
    if any(segments_meet(a, b) for a in sides(first) for b in sides(second)):
        return True
    return inside_polygon(first, second[0]) or inside_polygon(second, first[0])


def outside_field(points: Iterable[Sequence[float]], width: float, height: float) -> int | None:
    """The index of the first point outside [0, width] x [0, height], or None."""
    for index, (x, y) in enumerate(points):
        if not (0.0 <= x <= width and 0.0 <= y <= height):
            return index
    return None
