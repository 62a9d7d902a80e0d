"""Paths round fences and obstacles (docs/world.md#paths): built once per pen when a
scenario loads (here, in plain Python), read each step by the compiled rules (`world.sight`).

The world constants of a pen (`world.geometry.world_constants`) end in its *sight block*,
from index `SIGHT_AT` on:

- the sight segments, SEGMENT_COLUMNS numbers each: every fence inside the field (the pen's
  sides that the field's fence does not provide, the scenario's `fences`, each obstacle's
  sides), with the obstacle it bounds (-1 for a fence);
- the waypoints, WAYPOINT_COLUMNS each: a point off every corner and free end of that
  geometry (`waypoints`), and its path length to the pen's entrance;
- the waypoints' path lengths to one another (Floyd-Warshall over the visibility graph).

A straight way between two points is *clear* when it meets no sight segment. The next
waypoint from a point to a target is the target itself when the way is clear, else the
waypoint that starts the shortest path of clear legs (a visibility graph).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .obstacles import Obstacle, inside_polygon, point_segment_distance


class _Field(Protocol):
    @property
    def width(self) -> float: ...

    @property
    def height(self) -> float: ...


class _Pen(Protocol):
    x: float
    y: float
    size: float

    @property
    def entrance_midpoint(self) -> tuple[float, float]: ...


class _Interval(Protocol):
    low: float
    high: float


class _Region(Protocol):
    x: _Interval
    y: _Interval


class Scenario(Protocol):
    """What the paths read of a scenario (`schema.Scenario`, which imports this module)."""

    @property
    def field(self) -> _Field: ...

    @property
    def pen(self) -> _Pen: ...

    @property
    def obstacles(self) -> Sequence[Obstacle]: ...

    @property
    def path_margin(self) -> float: ...

    @property
    def sheep_spawn(self) -> _Region: ...


#: Columns of a sight segment: its two ends and the obstacle it bounds (-1: a fence).
AX, AY, BX, BY, OWNER = range(5)
SEGMENT_COLUMNS = 5
#: Columns of a waypoint: its position and its path length to the entrance (inf: none).
WX, WY, TO_ENTRANCE = range(3)
WAYPOINT_COLUMNS = 3
#: The least factor sin(half the angle the geometry leaves) that a waypoint's distance from
#: its corner divides the margin by: a free end's or a sharp corner's waypoint lies
#: margin / sin 45 degrees out, as a right-angled corner's does.
LEAST_SINE = math.sin(math.pi / 4.0)
#: Two points closer than this (relative to the field's size) are one corner.
SAME_POINT = 1e-9


def sight_segments(scenario: Scenario, fences: list[tuple[tuple[float, float], tuple[float, float]]]) -> np.ndarray:
    """float64 (n, SEGMENT_COLUMNS): the `fences` inside the field (the pen's inner sides and
    the scenario's own fences), then each obstacle's sides with its index."""
    rows = [(*a, *b, -1.0) for a, b in fences]
    for index, obstacle in enumerate(scenario.obstacles):
        rows += [(*a, *b, float(index)) for a, b in obstacle.segments]
    return np.array(rows, dtype=np.float64).reshape(-1, SEGMENT_COLUMNS)


def waypoints(scenario: Scenario, segments: np.ndarray) -> np.ndarray:
    """float64 (v, 2): the paths' waypoints (docs/world.md#paths).

    At every end point of a sight segment, the segments there (and the field's fence, and
    any segment passing through it) leave gaps of angle between them; in each gap wider than
    180 degrees, the side a path goes round, a waypoint lies on the gap's bisector at
    distance margin / max(sin((360 - gap) / 2), sin 45) from the point: `path_margin` from
    both segments at a corner, margin / sin 45 beyond a free end. Waypoints outside the
    field, inside the pen or inside an obstacle are left out.
    """
    width, height, margin = scenario.field.width, scenario.field.height, scenario.path_margin
    tolerance = SAME_POINT * max(width, height)
    border = [((0.0, 0.0), (width, 0.0)), ((width, 0.0), (width, height)), ((width, height), (0.0, height))]
    border.append(((0.0, height), (0.0, 0.0)))
    lines = [((r[AX], r[AY]), (r[BX], r[BY])) for r in segments] + border
    ends = [end for row in segments for end in ((row[AX], row[AY]), (row[BX], row[BY]))]
    corners: list[tuple[float, float]] = []
    for end in ends:
        if not any(math.dist(end, seen) <= tolerance for seen in corners):
            corners.append(end)
    points: list[tuple[float, float]] = []
    for corner in corners:
        angles = sorted(_directions_at(corner, lines, tolerance))
        for i, angle in enumerate(angles):
            following = angles[(i + 1) % len(angles)] + (2.0 * math.pi if i + 1 == len(angles) else 0.0)
            gap = following - angle
            if gap <= math.pi + 1e-12:
                continue
            bisector = angle + gap / 2.0
            distance = margin / max(math.sin((2.0 * math.pi - gap) / 2.0), LEAST_SINE)
            point = (corner[0] + distance * math.cos(bisector), corner[1] + distance * math.sin(bisector))
            if _open_ground(scenario, point):
                points.append(point)
    return np.array(points, dtype=np.float64).reshape(-1, 2)


def _directions_at(
    corner: tuple[float, float], lines: list[tuple[tuple[float, float], tuple[float, float]]], tolerance: float
) -> list[float]:
    """The angles of the segments leaving `corner`: from an end, one; through it, two."""
    angles = []
    for a, b in lines:
        at_a, at_b = math.dist(corner, a) <= tolerance, math.dist(corner, b) <= tolerance
        towards_b, towards_a = math.atan2(b[1] - a[1], b[0] - a[0]), math.atan2(a[1] - b[1], a[0] - b[0])
        if at_a:
            angles.append(towards_b)
        elif at_b:
            angles.append(towards_a)
        elif point_segment_distance(corner, (a, b)) <= tolerance:
            angles += [towards_a, towards_b]
    return [angle % (2.0 * math.pi) for angle in angles]


def _open_ground(scenario: Scenario, point: tuple[float, float]) -> bool:
    """Whether `point` is inside the field, outside the pen and outside every obstacle."""
    x, y = point
    pen = scenario.pen
    if not (0.0 < x < scenario.field.width and 0.0 < y < scenario.field.height):
        return False
    if pen.x < x < pen.x + pen.size and pen.y < y < pen.y + pen.size:
        return False
    return not any(inside_polygon(obstacle.corners, point) for obstacle in scenario.obstacles)


def path_lengths(segments: np.ndarray, points: np.ndarray, goal: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """The waypoints' shortest path lengths to one another over clear legs (v, v), and each
    one's to `goal` (v,): inf where no path exists."""
    n = len(points)
    between = np.full((n, n), np.inf)
    for i in range(n):
        between[i, i] = 0.0
        for j in range(i + 1, n):
            if _clear(segments, points[i, 0], points[i, 1], points[j, 0], points[j, 1]):
                between[i, j] = between[j, i] = math.dist(points[i], points[j])
    for k in range(n):  # Floyd-Warshall
        between = np.minimum(between, between[:, k : k + 1] + between[k : k + 1, :])
    last_leg = np.array(
        [math.dist(p, goal) if _clear(segments, p[0], p[1], goal[0], goal[1]) else np.inf for p in points]
    )
    to_goal = (between + last_leg[None, :]).min(axis=1) if n else np.empty(0)
    return between, to_goal


@dataclass(frozen=True)
class Sight:
    """What the paths of one pen are made of (docs/world.md#paths)."""

    segments: np.ndarray  # (s, SEGMENT_COLUMNS)
    points: np.ndarray  # (v, 2): the waypoints
    between: np.ndarray  # (v, v): their path lengths to one another
    to_entrance: np.ndarray  # (v,): their path lengths to the entrance's midpoint

    @property
    def block(self) -> np.ndarray:
        """The sight block, flat: segments, waypoints with their lengths to the entrance, `between`."""
        rows = np.column_stack([self.points, self.to_entrance]) if len(self.points) else np.empty((0, 3))
        return np.concatenate([self.segments.ravel(), rows.ravel(), self.between.ravel()])


def build_sight(scenario: Scenario, fences: list[tuple[tuple[float, float], tuple[float, float]]]) -> Sight:
    """The sight of the scenario's pen (without placements: see `Scenario.placed`), whose
    fences inside the field, the pen's and the scenario's own, are `fences`."""
    segments = sight_segments(scenario, fences)
    points = waypoints(scenario, segments)
    return Sight(segments, points, *path_lengths(segments, points, scenario.pen.entrance_midpoint))


def unreachable_from(scenario: Scenario, sight: Sight, samples: int = 9) -> tuple[float, float] | None:
    """A point of a grid of `samples` x `samples` over the sheep's spawn region, outside the
    obstacles and off every fence, from which no path reaches the pen's entrance; None if
    there is none."""
    segments = sight.segments
    (gx, gy), region = scenario.pen.entrance_midpoint, scenario.sheep_spawn
    for i in range(samples):
        for j in range(samples):
            x = region.x.low + (region.x.high - region.x.low) * (i + 0.5) / samples
            y = region.y.low + (region.y.high - region.y.low) * (j + 0.5) / samples
            if _blocked_at(scenario, sight.segments, (x, y)):
                continue
            if _clear(segments, x, y, gx, gy):
                continue
            if not any(
                length < np.inf and _clear(segments, x, y, px, py)
                for (px, py), length in zip(sight.points, sight.to_entrance, strict=True)
            ):
                return x, y
    return None


def _blocked_at(scenario: Scenario, segments: np.ndarray, point: tuple[float, float]) -> bool:
    """Whether `point` lies inside an obstacle or on a sight segment (where no agent stays)."""
    if any(inside_polygon(obstacle.corners, point) for obstacle in scenario.obstacles):
        return True
    return not _clear(segments, point[0], point[1], point[0], point[1])


def _clear(segments: np.ndarray, px: float, py: float, qx: float, qy: float) -> bool:
    """Whether the way from p to q meets none of `segments` (`world.sight.clear` in the
    engines: the same test, compiled; tests/test_obstacles.py checks that they agree).
    `obstacles.segments_meet` over every segment at once: the same products, so the same signs,
    for the segments whose box meets the way's (no other can meet it)."""
    ax, ay, bx, by = segments[:, AX], segments[:, AY], segments[:, BX], segments[:, BY]
    boxes_meet = ~(
        (max(px, qx) < np.minimum(ax, bx))
        | (min(px, qx) > np.maximum(ax, bx))
        | (max(py, qy) < np.minimum(ay, by))
        | (min(py, qy) > np.maximum(ay, by))
    )
    ax, ay, bx, by = ax[boxes_meet], ay[boxes_meet], bx[boxes_meet], by[boxes_meet]
    o1, o2 = _turns(px, py, qx, qy, ax, ay), _turns(px, py, qx, qy, bx, by)
    o3, o4 = _turns(ax, ay, bx, by, px, py), _turns(ax, ay, bx, by, qx, qy)
    meet = (o1 != o2) & (o3 != o4)
    if meet.any():
        return False
    if not ((o1 == 0) | (o2 == 0) | (o3 == 0) | (o4 == 0)).any():
        return True  # no three points in line: nothing more can meet
    meet |= (o1 == 0) & _within(px, py, qx, qy, ax, ay)
    meet |= (o2 == 0) & _within(px, py, qx, qy, bx, by)
    meet |= (o3 == 0) & _within(ax, ay, bx, by, px, py)
    meet |= (o4 == 0) & _within(ax, ay, bx, by, qx, qy)
    return not meet.any()


Coordinate = float | np.ndarray  # one point's, or one per segment


def _turns(
    ax: Coordinate, ay: Coordinate, bx: Coordinate, by: Coordinate, cx: Coordinate, cy: Coordinate
) -> np.ndarray:
    """`obstacles._orientation` elementwise: the sign of the turn a -> b -> c."""
    return np.sign((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))


def _within(
    ax: Coordinate, ay: Coordinate, bx: Coordinate, by: Coordinate, px: Coordinate, py: Coordinate
) -> np.ndarray:
    """`obstacles._on_segment` elementwise: whether p lies in the box of a and b."""
    in_x = (np.minimum(ax, bx) <= px) & (px <= np.maximum(ax, bx))
    return in_x & (np.minimum(ay, by) <= py) & (py <= np.maximum(ay, by))
