"""Strömbom et al.'s herding heuristic (J. R. Soc. Interface 11: 20140719, 2014), adapted to
this world: a controller that is not a program (docs/world.md#strombom).

It is a controller kind of its own (`kinds.STROMBOM`): the engines pass its parameters to
`strombom_force`, dispatched by `forces.controller_forces` beside the programs' rule, so every
engine, command and environment that runs a program runs it too.

Each dog herds the free sheep nearer to it than to any other dog (all free sheep if it is
nearest to none). With G their centre and N their number: if one of them is further than
f_N = cohesion r_a N^(2/3) from G, the dog *collects* it (goes collect_distance r_a beyond it,
away from G); otherwise it *drives* (goes drive_distance r_a sqrt(N) behind G, away from
the goal). The goal is a point entrance_depth out of the pen's entrance (below it, for the
paper's pen) until G lies in front of the entrance, within its width scaled by `funnel`,
then the pen's centre: the flock goes in through the entrance, not against a fenced side.
With `detour` (by default for a free-standing pen) a flock behind the entrance's line is
first driven round the pen's side, and a dog whose way to its target crosses the pen goes
round the pen's corners. The dog turns the target P into a force F = gain (P - x) -
damping v, its speed held to slow_speed v_d within slow_radius r_a of a free sheep.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum
from typing import ClassVar

import numpy as np

from ..scenario.schema import Scenario
from ..world.compiled import rule
from ..world.geometry import Constant
from ..world.sight import clear_of_obstacles, way_to
from .kinds import STROMBOM


class Parameter(IntEnum):
    """The parameter array's entries (the program's code_args), in the order of the
    `strombom:` scenario section: each member is its index, a compile-time constant to numba
    as `geometry.Constant`'s are. `tests/test_strombom.py` checks the order against the section's."""

    SPACING = 0
    COHESION = 1
    DRIVE_DISTANCE = 2
    COLLECT_DISTANCE = 3
    SLOW_RADIUS = 4
    SLOW_SPEED = 5
    GAIN = 6
    DAMPING = 7
    ENTRANCE_DEPTH = 8
    FUNNEL = 9
    DETOUR = 10


#: The parameters' names, as the `strombom:` scenario section spells them.
PARAMETERS = tuple(name.lower() for name in Parameter.__members__)

#: The controller's parameters as tuned for one dog and for several
#: (python -m evolution.study tune-strombom, docs/world.md#strombom): a key the scenario leaves out takes
#: the value for its number of dogs.
STROMBOM_TUNED = {
    "one dog": {
        "cohesion": 1.1,
        "drive_distance": 0.75,
        "collect_distance": 2.0,
        "slow_radius": 3.0,
        "slow_speed": 0.6,
        "gain": 0.2,
        "damping": 0.5,
        "entrance_depth": 10.0,
        "funnel": 0.4,
    },
    "several dogs": {
        "cohesion": 1.5,
        "drive_distance": 1.0,
        "collect_distance": 2.0,
        "slow_radius": 0.0,
        "slow_speed": 0.6,
        "gain": 0.05,
        "damping": 0.0,
        "entrance_depth": 5.0,
        "funnel": 0.3,
    },
}


#: `detour`'s value in the parameter array when the scenario leaves it out: decided for each
#: episode's pen, on for a free-standing pen.
DETOUR_AUTO = -1.0


def tuned_parameters(scenario: Scenario) -> dict[str, float]:
    """Every tuned parameter (all but `spacing` and `detour`): the scenario's `strombom:`
    value, else the one tuned for its number of dogs."""
    settings = scenario.strombom
    table = STROMBOM_TUNED["one dog" if scenario.dogs.count == 1 else "several dogs"]
    chosen = {key: getattr(settings, key) for key in table}
    return {key: table[key] if value is None else value for key, value in chosen.items()}


def with_parameters(scenario: Scenario, settings: dict[str, float]) -> Scenario:
    """`scenario` with `settings` (names of the `strombom:` section) as its Strömbom parameters."""
    return scenario.with_overrides(**{f"strombom.{key}": value for key, value in settings.items()})


#: The decision `strombom_target` reports.
IDLE, COLLECT, DRIVE, SEARCH = 0, 1, 2, 3
MODES = ("idle", "collect", "drive", "search")
# How far ahead on its circle round the field's centre a searching dog aims (radians).
SEARCH_LEAD = math.pi / 4.0
# How far inside the field's fences a target is kept, and out of the entrance a dog leaving
# the pen aims (field units).
MARGIN = 1.0


def sheep_spacing(scenario: Scenario) -> float:
    """The distance at which two sheep's clustering balances, d_s / sqrt(1 + F_a / F_r)
    (docs/world.md#clustering): this world's r_a."""
    forces = scenario.forces
    return forces.d_s / math.sqrt(1.0 + forces.F_a / forces.F_r) if forces.F_r > 0 else forces.d_s


@dataclass(frozen=True)
class Strombom:
    """The heuristic as a controller of its own kind: its parameters, in the order of PARAMETERS."""

    parameters: np.ndarray  # float64 (len(PARAMETERS),)
    kind: ClassVar[int] = STROMBOM
    stack_size: ClassVar[int] = 2  # scratch for a dog's target

    @classmethod
    def of(cls, scenario: Scenario) -> Strombom:
        """The heuristic with the scenario's `strombom:` parameters, tuned values elsewhere."""
        spacing = sheep_spacing(scenario) if scenario.strombom.spacing is None else scenario.strombom.spacing
        tuned = tuned_parameters(scenario)
        detour = DETOUR_AUTO if scenario.strombom.detour is None else float(scenario.strombom.detour)
        return cls(np.array([spacing, *(tuned[name] for name in PARAMETERS[1:-1]), detour], dtype=np.float64))

    def engine_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """No code; the parameters as the arguments `strombom_force` reads."""
        return np.empty(0, dtype=np.int8), self.parameters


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
def _sees(c: np.ndarray, dogs: np.ndarray, dog: int, sheep: np.ndarray, s: int) -> bool:
    """Whether dog `dog` sees sheep `s`: within dogs.vision of it (always, without vision)."""
    dx, dy = sheep[s, 0] - dogs[dog, 0], sheep[s, 1] - dogs[dog, 1]
    return dx * dx + dy * dy <= c[Constant.VISION2]


@rule
def _herded(c: np.ndarray, dogs: np.ndarray, dog: int, sheep: np.ndarray, free: np.ndarray, s: int, own: bool) -> bool:
    """Whether free sheep `s` is among those dog `dog` herds: one it sees (with `own`: whose
    nearest dog is `dog`)."""
    return (
        free[s] and _sees(c, dogs, dog, sheep, s) and (not own or _nearest_dog(dogs, sheep[s, 0], sheep[s, 1]) == dog)
    )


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


@rule
def strombom_force(
    c: np.ndarray,
    p: np.ndarray,
    dog: int,
    dogs: np.ndarray,
    dog_velocity: np.ndarray,
    sheep: np.ndarray,
    free: np.ndarray,
    target: np.ndarray,
) -> tuple[float, float]:
    """Dog `dog`'s force towards its `strombom_target` (written to `target`):
    gain (P - x) - damping v, held so that the new velocity v + F dt is at most v_d, or
    slow_speed v_d within slow_radius r_a of a free sheep it sees."""
    strombom_target(c, p, dog, dogs, sheep, free, target)
    x, y = dogs[dog, 0], dogs[dog, 1]
    vx, vy = dog_velocity[dog, 0], dog_velocity[dog, 1]
    dt = c[Constant.DT]
    fx = p[Parameter.GAIN] * (target[0] - x) - p[Parameter.DAMPING] * vx
    fy = p[Parameter.GAIN] * (target[1] - y) - p[Parameter.DAMPING] * vy
    slow = p[Parameter.SLOW_RADIUS] * p[Parameter.SPACING]
    speed = c[Constant.V_DOG]
    for s in range(sheep.shape[0]):
        if free[s] and _sees(c, dogs, dog, sheep, s):
            dx, dy = sheep[s, 0] - x, sheep[s, 1] - y
            if dx * dx + dy * dy < slow * slow:
                speed = p[Parameter.SLOW_SPEED] * c[Constant.V_DOG]
                break
    nx, ny = vx + fx * dt, vy + fy * dt
    speed2 = nx * nx + ny * ny
    if speed2 > speed * speed:
        scale = speed / math.sqrt(speed2)
        fx, fy = (nx * scale - vx) / dt, (ny * scale - vy) / dt
    return fx, fy
