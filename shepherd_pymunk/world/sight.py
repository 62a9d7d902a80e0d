"""What an agent knows of the fences and obstacles, read from a pen's sight block
(`scenario.paths`, docs/world.md#paths): whether a way is clear, the next waypoint of a
path, the nearest fence, whether a point lies inside an obstacle. Compiled; every engine
calls these.
"""

from __future__ import annotations

import math

import numpy as np

from ..scenario.paths import AX, AY, BX, BY, OWNER, SEGMENT_COLUMNS, TO_ENTRANCE, WAYPOINT_COLUMNS, WX, WY
from .compiled import rule
from .geometry import SIGHT_AT, Constant


@rule
def _turn(ax: float, ay: float, bx: float, by: float, px: float, py: float) -> float:
    """The sign of the turn a -> b -> p: 1 left, -1 right, 0 on the line."""
    cross = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
    return 1.0 if cross > 0.0 else -1.0 if cross < 0.0 else 0.0


@rule
def _between(ax: float, ay: float, bx: float, by: float, px: float, py: float) -> bool:
    """Whether p, on the line through a and b, lies between them."""
    return min(ax, bx) <= px <= max(ax, bx) and min(ay, by) <= py <= max(ay, by)


@rule
def segments_cross(ax: float, ay: float, bx: float, by: float, cx: float, cy: float, dx: float, dy: float) -> bool:
    """Whether the closed segments a-b and c-d share a point."""
    o1, o2 = _turn(ax, ay, bx, by, cx, cy), _turn(ax, ay, bx, by, dx, dy)
    o3, o4 = _turn(cx, cy, dx, dy, ax, ay), _turn(cx, cy, dx, dy, bx, by)
    if o1 != o2 and o3 != o4:
        return True
    return (
        (o1 == 0.0 and _between(ax, ay, bx, by, cx, cy))
        or (o2 == 0.0 and _between(ax, ay, bx, by, dx, dy))
        or (o3 == 0.0 and _between(cx, cy, dx, dy, ax, ay))
        or (o4 == 0.0 and _between(cx, cy, dx, dy, bx, by))
    )


@rule
def _waypoints_at(c: np.ndarray) -> int:
    """Where the waypoints start in `c`."""
    return SIGHT_AT + int(c[Constant.SIGHT_SEGMENTS]) * SEGMENT_COLUMNS


@rule
def clear(c: np.ndarray, px: float, py: float, qx: float, qy: float) -> bool:
    """Whether the straight way from p to q meets no fence or obstacle inside the field (no
    sight segment: `scenario.paths._clear`'s test)."""
    for j in range(int(c[Constant.SIGHT_SEGMENTS])):
        at = SIGHT_AT + j * SEGMENT_COLUMNS
        ax, ay, bx, by = c[at + AX], c[at + AY], c[at + BX], c[at + BY]
        if (
            max(px, qx) < min(ax, bx)
            or min(px, qx) > max(ax, bx)
            or max(py, qy) < min(ay, by)
            or min(py, qy) > max(ay, by)
        ):
            continue  # their boxes are apart: the segments cannot meet (and the test costs less)
        if segments_cross(px, py, qx, qy, ax, ay, bx, by):
            return False
    return True


@rule
def next_waypoint(c: np.ndarray, px: float, py: float) -> tuple[float, float]:
    """The next point of the shortest path from p to the pen entrance's midpoint: the
    midpoint itself when the way is clear, else the waypoint in clear sight of p with the
    shortest path on (the lowest index on a tie); the midpoint when no path exists."""
    ex, ey = c[Constant.ENTRANCE_X], c[Constant.ENTRANCE_Y]
    if clear(c, px, py, ex, ey):
        return ex, ey
    # The waypoints in order of their path's length (the lower index first on a tie): the
    # first in clear sight is the one, so that a step tests few of them for sight.
    at, count = _waypoints_at(c), int(c[Constant.WAYPOINTS])
    last, last_k = -np.inf, -1
    for _ in range(count):
        best, best_k = np.inf, -1
        for k in range(count):
            row = at + k * WAYPOINT_COLUMNS
            length = math.hypot(c[row + WX] - px, c[row + WY] - py) + c[row + TO_ENTRANCE]
            if (length > last or (length == last and k > last_k)) and length < best:
                best, best_k = length, k
        if best_k < 0:
            break  # no waypoint left with a path
        row = at + best_k * WAYPOINT_COLUMNS
        if clear(c, px, py, c[row + WX], c[row + WY]):
            return c[row + WX], c[row + WY]
        last, last_k = best, best_k
    return ex, ey


@rule
def way_to(c: np.ndarray, px: float, py: float, tx: float, ty: float) -> tuple[float, float]:
    """The next point of the shortest path from p to t: t itself when the way is clear (or
    no path exists), else the first waypoint of the path."""
    if clear(c, px, py, tx, ty):
        return tx, ty
    count, at = int(c[Constant.WAYPOINTS]), _waypoints_at(c)
    between = at + count * WAYPOINT_COLUMNS
    best, bx, by = np.inf, tx, ty
    for v in range(count):  # the last waypoint before t
        vx, vy = c[at + v * WAYPOINT_COLUMNS + WX], c[at + v * WAYPOINT_COLUMNS + WY]
        if not clear(c, vx, vy, tx, ty):
            continue
        last = math.hypot(tx - vx, ty - vy)
        for u in range(count):  # the first after p
            ux, uy = c[at + u * WAYPOINT_COLUMNS + WX], c[at + u * WAYPOINT_COLUMNS + WY]
            length = math.hypot(ux - px, uy - py) + c[between + u * count + v] + last
            if length < best and clear(c, px, py, ux, uy):
                best, bx, by = length, ux, uy
    return bx, by


@rule
def nearest_fence(c: np.ndarray, px: float, py: float) -> tuple[float, float]:
    """The nearest point to p of any fence: the field's four, then the sight segments (the
    first on a tie)."""
    width, height = c[Constant.WIDTH], c[Constant.HEIGHT]
    cx, cy = min(max(px, 0.0), width), min(max(py, 0.0), height)
    best, bx, by = np.inf, px, py
    for fx, fy in ((cx, 0.0), (width, cy), (cx, height), (0.0, cy)):
        distance2 = (fx - px) * (fx - px) + (fy - py) * (fy - py)
        if distance2 < best:
            best, bx, by = distance2, fx, fy
    for j in range(int(c[Constant.SIGHT_SEGMENTS])):
        fx, fy = _nearest_on(c, SIGHT_AT + j * SEGMENT_COLUMNS, px, py)
        distance2 = (fx - px) * (fx - px) + (fy - py) * (fy - py)
        if distance2 < best:
            best, bx, by = distance2, fx, fy
    return bx, by


@rule
def _nearest_on(c: np.ndarray, row: int, px: float, py: float) -> tuple[float, float]:
    """The point of sight segment `row` (its index in `c`) nearest to p."""
    ax, ay, bx, by = c[row + AX], c[row + AY], c[row + BX], c[row + BY]
    dx, dy = bx - ax, by - ay
    t = ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy)
    t = min(max(t, 0.0), 1.0)
    return ax + t * dx, ay + t * dy


@rule
def in_obstacle(c: np.ndarray, x: float, y: float) -> bool:
    """Whether (x, y) lies inside an obstacle (even-odd rule over every obstacle's sides;
    obstacles do not overlap)."""
    inside = False
    if not c[Constant.HAS_OBSTACLES]:
        return inside
    for j in range(int(c[Constant.SIGHT_SEGMENTS])):
        row = SIGHT_AT + j * SEGMENT_COLUMNS
        if c[row + OWNER] < 0.0:
            continue
        ax, ay, bx, by = c[row + AX], c[row + AY], c[row + BX], c[row + BY]
        if (ay > y) != (by > y) and x < ax + (y - ay) * (bx - ax) / (by - ay):
            inside = not inside
    return inside


@rule
def clear_of_obstacles(c: np.ndarray, x: float, y: float) -> tuple[float, float]:
    """(x, y), or if it lies inside an obstacle, the point `path_margin` beyond the nearest
    point of that obstacle's sides, on the line from (x, y) through it."""
    if not in_obstacle(c, x, y):
        return x, y
    best, nx, ny = np.inf, x, y
    for j in range(int(c[Constant.SIGHT_SEGMENTS])):
        row = SIGHT_AT + j * SEGMENT_COLUMNS
        if c[row + OWNER] >= 0.0:
            fx, fy = _nearest_on(c, row, x, y)
            distance2 = (fx - x) * (fx - x) + (fy - y) * (fy - y)
            if distance2 < best:
                best, nx, ny = distance2, fx, fy
    length = math.sqrt(best)
    scale = c[Constant.PATH_MARGIN] / length if length > 0.0 else 0.0
    return nx + (nx - x) * scale, ny + (ny - y) * scale
