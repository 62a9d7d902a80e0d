"""Where Strömbom's heuristic sends a dog (docs/world.md#strombom): its collect-or-drive
target, kept in the field, out of the pen's fences and round fences and obstacles. The
Strömbom controller steers each dog towards it (`controllers.strombom`), and the dogs'
`strombom` feature group reads it (`rules.dog_features`). Compiled; every engine calls these.
"""

from __future__ import annotations

import math

import numpy as np

from ..scenario.strombom import DETOUR_AUTO, Parameter
from .compiled import rule
from .geometry import Constant
from .sight import clear_of_obstacles, way_to

#: The decision `strombom_target` reports.
IDLE, COLLECT, DRIVE, SEARCH = 0, 1, 2, 3
MODES = ("idle", "collect", "drive", "search")
# How far ahead on its circle round the field's centre a searching dog aims (radians).
SEARCH_LEAD = math.pi / 4.0
# How far inside the field's fences a target is kept, and out of the entrance a dog leaving
# the pen aims (field units).
MARGIN = 1.0


@rule
def _nearest_dog(dogs: np.ndarray, x: float, y: float) -> int:
    """The dog nearest to (x, y), the lowest index on a tie."""
    best, nearest = np.inf, 0
    for d in range(dogs.shape[0]):
        dx, dy = dogs[d, 0] - x, dogs[d, 1] - y
        distance2 = dx * dx + dy * dy
        if distance2 < best:
            best, nearest = distance2, d
    return nearest


@rule
def sees(c: np.ndarray, dogs: np.ndarray, dog: int, sheep: np.ndarray, s: int) -> bool:
    """Whether dog `dog` sees sheep `s`: within dogs.vision of it (always, without vision)."""
    dx, dy = sheep[s, 0] - dogs[dog, 0], sheep[s, 1] - dogs[dog, 1]
    return dx * dx + dy * dy <= c[Constant.VISION2]


@rule
def _herded(c: np.ndarray, dogs: np.ndarray, dog: int, sheep: np.ndarray, free: np.ndarray, s: int, own: bool) -> bool:
    """Whether free sheep `s` is among those dog `dog` herds: one it sees (with `own`: whose
    nearest dog is `dog`)."""
    return free[s] and sees(c, dogs, dog, sheep, s) and (not own or _nearest_dog(dogs, sheep[s, 0], sheep[s, 1]) == dog)


@rule
def _search_target(c: np.ndarray, x: float, y: float) -> tuple[float, float]:
    """Where a dog that sees no free sheep heads (docs/world.md#strombom): SEARCH_LEAD ahead
    of it on the circle round the field's centre of radius max(R, min(W, H)/2 - R)."""
    cx, cy = c[Constant.WIDTH] / 2.0, c[Constant.HEIGHT] / 2.0
    vision = math.sqrt(c[Constant.VISION2])
    radius = max(vision, min(cx, cy) - vision)
    dx, dy = x - cx, y - cy
    length = math.sqrt(dx * dx + dy * dy)
    ux, uy = (dx / length, dy / length) if length > 0.0 else (1.0, 0.0)
    turn_x, turn_y = math.cos(SEARCH_LEAD), math.sin(SEARCH_LEAD)
    return cx + radius * (ux * turn_x - uy * turn_y), cy + radius * (ux * turn_y + uy * turn_x)


@rule
def _clamp(value: float, low: float, high: float) -> float:
    return min(max(value, low), high)


@rule
def _in_pen(c: np.ndarray, x: float, y: float) -> bool:
    """Whether (x, y) is in the pen: within its square, its fenced sides included, and
    strictly behind its entrance line."""
    pen_x, pen_y, size = c[Constant.PEN_X], c[Constant.PEN_Y], c[Constant.PEN_SIZE]
    inside = pen_x <= x <= pen_x + size and pen_y <= y <= pen_y + size
    return (
        inside
        and (x - c[Constant.ENTRANCE_X]) * c[Constant.OUT_X] + (y - c[Constant.ENTRANCE_Y]) * c[Constant.OUT_Y] < 0.0
    )


@rule
def strombom_target(
    c: np.ndarray, p: np.ndarray, dog: int, dogs: np.ndarray, sheep: np.ndarray, free: np.ndarray, out: np.ndarray
) -> int:
    """Write to `out` the point dog `dog` heads for and return its mode: COLLECT or DRIVE;
    IDLE with no free sheep, the target then the dog's own position; SEARCH when it sees
    none (with dogs.vision), the target `_search_target`."""
    x, y = dogs[dog, 0], dogs[dog, 1]
    own = False
    for s in range(sheep.shape[0]):
        if _herded(c, dogs, dog, sheep, free, s, True):
            own = True
            break
    n = 0
    gx = gy = 0.0
    for s in range(sheep.shape[0]):
        if _herded(c, dogs, dog, sheep, free, s, own):
            gx += sheep[s, 0]
            gy += sheep[s, 1]
            n += 1
    if n == 0:
        out[0], out[1] = x, y
        for s in range(sheep.shape[0]):
            if free[s]:  # there are sheep, out of sight
                out[0], out[1] = _search_target(c, x, y)
                _keep_out_of_the_pen(c, p, x, y, out)
                _round_the_fences(c, x, y, out)
                return SEARCH
        return IDLE
    gx, gy = gx / n, gy / n
    furthest, fx, fy = -1.0, gx, gy
    for s in range(sheep.shape[0]):
        if _herded(c, dogs, dog, sheep, free, s, own):
            dx, dy = sheep[s, 0] - gx, sheep[s, 1] - gy
            if dx * dx + dy * dy > furthest:
                furthest, fx, fy = dx * dx + dy * dy, sheep[s, 0], sheep[s, 1]
    r_a = p[Parameter.SPACING]
    f_n = p[Parameter.COHESION] * r_a * n ** (2.0 / 3.0)
    pen_x, pen_y, size = c[Constant.PEN_X], c[Constant.PEN_Y], c[Constant.PEN_SIZE]
    ex, ey, ox, oy = c[Constant.ENTRANCE_X], c[Constant.ENTRANCE_Y], c[Constant.OUT_X], c[Constant.OUT_Y]
    across_x = ox == 0.0  # the entrance's line runs along x (a bottom or top entrance)
    if furthest > f_n * f_n:
        mode, ax, ay, distance = COLLECT, fx, fy, p[Parameter.COLLECT_DISTANCE] * r_a
        ux, uy = fx - gx, fy - gy
    else:
        mode, ax, ay, distance = DRIVE, gx, gy, p[Parameter.DRIVE_DISTANCE] * r_a * math.sqrt(n)
        offset = gx - ex if across_x else gy - ey  # G's offset along the entrance's line
        depth = p[Parameter.ENTRANCE_DEPTH]
        behind = _detours(c, p) and (gx - ex) * ox + (gy - ey) * oy <= 0.0 and not _in_pen(c, gx, gy)
        if behind:  # round the pen's side first: out of the entrance's end on G's side
            side = 1.0 if offset >= 0.0 else -1.0
            lateral = side * (size / 2.0 + depth)
            goal_x = ex + ox * depth + (lateral if across_x else 0.0)
            goal_y = ey + oy * depth + (0.0 if across_x else lateral)
        elif abs(offset) <= p[Parameter.FUNNEL] * size / 2.0:  # in front of the entrance: the pen's centre
            goal_x, goal_y = pen_x + size / 2.0, pen_y + size / 2.0
        else:  # entrance_depth out of the entrance
            goal_x, goal_y = ex + ox * depth, ey + oy * depth
        if c[Constant.HAS_FENCES]:  # fences or obstacles in the way: the next waypoint of G's path there
            goal_x, goal_y = way_to(c, gx, gy, goal_x, goal_y)
        ux, uy = gx - goal_x, gy - goal_y
    length = math.sqrt(ux * ux + uy * uy)
    scale = distance / length if length > 0.0 else 0.0
    out[0], out[1] = ax + scale * ux, ay + scale * uy
    _keep_out_of_the_pen(c, p, x, y, out)
    _round_the_fences(c, x, y, out)
    return mode


@rule
def _round_the_fences(c: np.ndarray, x: float, y: float, target: np.ndarray) -> None:
    """In a world with fences or obstacles of its own: a target inside an obstacle moves
    path_margin beyond its nearest side (`sight.clear_of_obstacles`), and a dog at (x, y)
    whose way there meets a fence heads for the first waypoint of its path instead."""
    if not c[Constant.HAS_FENCES]:
        return
    tx, ty = clear_of_obstacles(c, target[0], target[1])
    target[0], target[1] = way_to(c, x, y, tx, ty)


@rule
def _detours(c: np.ndarray, p: np.ndarray) -> bool:
    """Whether the dog steers round the pen: `detour`, or when it is left out, whether the
    pen is free-standing, clear of every field fence (docs/world.md#strombom says why)."""
    if p[Parameter.DETOUR] != DETOUR_AUTO:
        return p[Parameter.DETOUR] != 0.0
    pen_x, pen_y, size = c[Constant.PEN_X], c[Constant.PEN_Y], c[Constant.PEN_SIZE]
    return pen_x > 0.0 and pen_y > 0.0 and pen_x + size < c[Constant.WIDTH] and pen_y + size < c[Constant.HEIGHT]


@rule
def _crosses_pen(c: np.ndarray, clearance: float, x0: float, y0: float, x1: float, y1: float) -> bool:
    """Whether the segment from (x0, y0) to (x1, y1) meets the pen's square grown by
    `clearance` on every side (Liang-Barsky clipping)."""
    low, high = 0.0, 1.0
    dx, dy = x1 - x0, y1 - y0
    edges = (
        (-dx, x0 - (c[Constant.PEN_X] - clearance)),
        (dx, c[Constant.PEN_X] + c[Constant.PEN_SIZE] + clearance - x0),
        (-dy, y0 - (c[Constant.PEN_Y] - clearance)),
        (dy, c[Constant.PEN_Y] + c[Constant.PEN_SIZE] + clearance - y0),
    )
    for direction, room in edges:
        if direction == 0.0:
            if room < 0.0:
                return False
        else:
            t = room / direction
            if direction < 0.0:
                low = max(low, t)
            else:
                high = min(high, t)
            if low > high:
                return False
    return True


@rule
def _round_the_pen(c: np.ndarray, x: float, y: float, target: np.ndarray) -> None:
    """If the way from the dog at (x, y) to its target crosses the pen (grown by MARGIN),
    aim instead at the corner of the pen grown by 2 MARGIN, inside the field's margin and in
    clear sight of the dog (the way to it misses the pen itself), that makes the way
    dog - corner - target shortest."""
    if not _crosses_pen(c, MARGIN, x, y, target[0], target[1]):
        return
    best, bx, by = np.inf, target[0], target[1]
    grown = 2.0 * MARGIN
    for corner in range(4):
        cx = c[Constant.PEN_X] - grown if corner % 2 == 0 else c[Constant.PEN_X] + c[Constant.PEN_SIZE] + grown
        cy = c[Constant.PEN_Y] - grown if corner < 2 else c[Constant.PEN_Y] + c[Constant.PEN_SIZE] + grown
        inside = MARGIN <= cx <= c[Constant.WIDTH] - MARGIN and MARGIN <= cy <= c[Constant.HEIGHT] - MARGIN
        if inside and not _crosses_pen(c, 0.0, x, y, cx, cy):
            way = math.hypot(cx - x, cy - y) + math.hypot(target[0] - cx, target[1] - cy)
            if way < best:
                best, bx, by = way, cx, cy
    target[0], target[1] = bx, by


@rule
def _keep_out_of_the_pen(c: np.ndarray, p: np.ndarray, x: float, y: float, target: np.ndarray) -> None:
    """Clamp the target of a dog at (x, y) inside the field's fences, send it through the
    entrance if exactly one of the dog and the target is in the pen, and with `detour`
    round the pen when both are outside it and the way between crosses it."""
    pen_x, pen_y, size = c[Constant.PEN_X], c[Constant.PEN_Y], c[Constant.PEN_SIZE]
    ex, ey, ox, oy = c[Constant.ENTRANCE_X], c[Constant.ENTRANCE_Y], c[Constant.OUT_X], c[Constant.OUT_Y]
    tx = _clamp(target[0], MARGIN, c[Constant.WIDTH] - MARGIN)
    ty = _clamp(target[1], MARGIN, c[Constant.HEIGHT] - MARGIN)
    if _in_pen(c, x, y) != _in_pen(c, tx, ty):  # the pen's fences are in the way: through the entrance
        if ox == 0.0:
            tx, ty = _clamp(tx, pen_x + MARGIN, pen_x + size - MARGIN), ey + oy * MARGIN
        else:
            tx, ty = ex + ox * MARGIN, _clamp(ty, pen_y + MARGIN, pen_y + size - MARGIN)
    target[0], target[1] = tx, ty
    if _detours(c, p) and not _in_pen(c, x, y) and not _in_pen(c, tx, ty):
        _round_the_pen(c, x, y, target)
