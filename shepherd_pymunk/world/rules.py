"""The paper's world rules (docs/world.md#spawn to #capture), each once, compiled.

Every function here works on one episode's arrays and the world constants of
`geometry.py`. The batch kernel calls them inside its compiled loop; the pymunk engine
calls the same functions from Python, so the two engines share every rule except fence
contact, which pymunk resolves with its own solver.
"""

from __future__ import annotations

import math

import numpy as np

from .compiled import episode, rule
from .geometry import (
    ALONG_X,
    ALONG_Y,
    BOX_X0,
    BOX_X1,
    BOX_Y0,
    BOX_Y1,
    GRID_CELL,
    HIGH,
    LINE,
    LOW,
    NORMAL_X,
    NORMAL_Y,
    SIGHT_AT,
    STROMBOM_PARAMETERS_AT,
    Constant,
)
from .herding import strombom_target
from .rng import uniform
from .sight import in_obstacle, nearest_fence, next_waypoint


@rule
def draw_world(c: np.ndarray, rng_state: np.ndarray) -> int:
    """The world of the episode (docs/world.md#placements): with pen.placements or
    drawn_obstacles, world floor(W u) of the W (each pen with each drawn layout), u the
    stream's first draw; without, world 0 and no draw."""
    count = int(c[Constant.PLACEMENTS])
    if count == 0:
        return 0
    return min(int(uniform(rng_state, 0.0, count)), count - 1)


@rule
def episode_constants(row: np.ndarray, rng_state: np.ndarray, out: np.ndarray) -> None:
    """`out` = the constants of an episode in the pen whose constants are `row`, after its
    spawn: the row, whose radius R with `dogs.vision: [low, high]` (low < high) is drawn
    uniform in [low, high) from the episode's stream (docs/world.md#vision), then whose flock
    size with `sheep.count: [low, high]` (low < high) is floor(u) for u uniform in
    [low, high + 1) (docs/world.md#flock-size)."""
    for i in range(row.shape[0]):
        out[i] = row[i]
    if row[Constant.VISION_LOW] < row[Constant.VISION_HIGH]:
        radius = uniform(rng_state, row[Constant.VISION_LOW], row[Constant.VISION_HIGH])
        out[Constant.VISION2] = radius * radius
    if row[Constant.FLOCK_LOW] < row[Constant.FLOCK_HIGH]:
        drawn = math.floor(uniform(rng_state, row[Constant.FLOCK_LOW], row[Constant.FLOCK_HIGH] + 1.0))
        out[Constant.FLOCK] = min(drawn, row[Constant.FLOCK_HIGH])  # u < high + 1, even after rounding


@rule
def _spawn_point(c: np.ndarray, rng_state: np.ndarray, first: int) -> tuple[float, float]:
    """A point uniform in the spawn region whose constants start at `first`, x drawn then y,
    drawn again while it lies inside an obstacle (docs/world.md#spawn)."""
    while True:
        x = uniform(rng_state, c[first], c[first + 1])
        y = uniform(rng_state, c[first + 2], c[first + 3])
        if not in_obstacle(c, x, y):
            return x, y


@rule
def spawn(
    c: np.ndarray,
    rng_state: np.ndarray,
    sheep: np.ndarray,
    sheep_velocity: np.ndarray,
    dogs: np.ndarray,
    dog_velocity: np.ndarray,
) -> None:
    """Draw the episode's start: dogs uniform in their region at rest, then sheep uniform in
    theirs with velocity components ~ U(-v_s/2, v_s/2); a point inside an obstacle is drawn again."""
    for d in range(dogs.shape[0]):
        dogs[d, 0], dogs[d, 1] = _spawn_point(c, rng_state, Constant.DOG_X0)
        dog_velocity[d, 0] = 0.0
        dog_velocity[d, 1] = 0.0
    half = c[Constant.V_SHEEP] / 2.0
    for s in range(sheep.shape[0]):
        sheep[s, 0], sheep[s, 1] = _spawn_point(c, rng_state, Constant.SHEEP_X0)
        sheep_velocity[s, 0] = uniform(rng_state, -half, half)
        sheep_velocity[s, 1] = uniform(rng_state, -half, half)


@rule
def forget(c: np.ndarray, memory: np.ndarray) -> None:
    """Every dog's memory (rows x, y, age) at an episode's start (docs/world.md#memory): the
    centre of the sheep's spawn region, seen 0 steps ago."""
    for d in range(memory.shape[0]):
        memory[d, 0] = 0.5 * (c[Constant.SHEEP_X0] + c[Constant.SHEEP_X1])
        memory[d, 1] = 0.5 * (c[Constant.SHEEP_Y0] + c[Constant.SHEEP_Y1])
        memory[d, 2] = 0.0


@rule
def remember(c: np.ndarray, dogs: np.ndarray, sheep: np.ndarray, free: np.ndarray, memory: np.ndarray) -> None:
    """Step 1's first part, when the dogs read the memory group (docs/world.md#memory): a
    dog that sees a free sheep remembers the centre of mass of those it sees, seen 0 steps
    ago; one that sees none keeps its memory, a step older."""
    if not c[Constant.MEMORY]:
        return
    sight = c[Constant.VISION2]
    for d in range(dogs.shape[0]):
        sum_x = sum_y = 0.0
        seen = 0
        for s in range(sheep.shape[0]):
            if free[s]:
                dx, dy = sheep[s, 0] - dogs[d, 0], sheep[s, 1] - dogs[d, 1]
                if dx * dx + dy * dy <= sight:
                    sum_x += sheep[s, 0]
                    sum_y += sheep[s, 1]
                    seen += 1
        if seen:
            memory[d, 0], memory[d, 1], memory[d, 2] = sum_x / seen, sum_y / seen, 0.0
        else:
            memory[d, 2] += 1.0


@rule
def dog_features(
    c: np.ndarray,
    dog: int,
    dogs: np.ndarray,
    sheep: np.ndarray,
    free: np.ndarray,
    memory: np.ndarray,
    out: np.ndarray,
) -> None:
    """Fill `out` with every feature of dog `dog`, each group where the world constants place
    it (`geometry.world_constants`, the layout of the feature table `scenario.features`).

    Own position; the other dogs in index order (at any distance); the nearest free sheep;
    the free sheep's centre of mass (or every sheep's, captured ones at the pen's corner,
    with `centre_of_mass_over: all`); the steering point, `steering_distance` beyond the
    nearest free sheep on the ray from the steering anchor (the pen entrance's midpoint, or
    the pen's centre); the path and fence groups (`_sight_features`); Strömbom's target with
    the scenario's parameters (`herding.strombom_target`; NaN unless the scenario reads it);
    the pen entrance's midpoint and the unit vector into the pen; the dog's rank, its index
    among the dogs; whether it sees a free sheep and how many. With no free sheep, the
    nearest sheep and the free sheep's centre of mass read (W, H). With `dogs.vision` R the
    sheep are those within R of the dog (docs/world.md#vision), and a dog that sees none
    reads its own position for both. With `feature_frame: relative` every point but the
    dog's own position is given relative to the dog (point - own position). The memory group
    reads the dog's row of `memory` (`remember`; NaN unless the scenario reads it, as no
    program can then).
    """
    x, y = dogs[dog, 0], dogs[dog, 1]
    at = int(c[Constant.POSITION_AT])
    out[at], out[at + 1] = x, y
    at = int(c[Constant.OTHER_DOGS_AT])
    for other in range(dogs.shape[0]):
        if other != dog:
            out[at], out[at + 1] = dogs[other, 0], dogs[other, 1]
            at += 2
    unseen_x, unseen_y = (x, y) if c[Constant.LIMITED_VISION] else (c[Constant.WIDTH], c[Constant.HEIGHT])
    sight = c[Constant.VISION2]  # infinite: the whole field
    nearest_x, nearest_y = unseen_x, unseen_y
    best = np.inf
    sum_x = sum_y = 0.0
    n_free = 0
    for s in range(sheep.shape[0]):
        if free[s]:
            dx, dy = sheep[s, 0] - x, sheep[s, 1] - y
            distance2 = dx * dx + dy * dy
            if distance2 <= sight:
                if distance2 < best:
                    best = distance2
                    nearest_x, nearest_y = sheep[s, 0], sheep[s, 1]
                sum_x += sheep[s, 0]
                sum_y += sheep[s, 1]
                n_free += 1
    at = int(c[Constant.NEAREST_FREE_SHEEP_AT])
    out[at], out[at + 1] = nearest_x, nearest_y
    at = int(c[Constant.CENTRE_OF_MASS_AT])
    if c[Constant.MASS_OF_ALL_SHEEP]:
        all_x = all_y = 0.0
        n_all = 0
        for s in range(sheep.shape[0]):
            dx, dy = sheep[s, 0] - x, sheep[s, 1] - y
            if dx * dx + dy * dy <= sight:
                all_x += sheep[s, 0]
                all_y += sheep[s, 1]
                n_all += 1
        out[at], out[at + 1] = (all_x / n_all, all_y / n_all) if n_all else (x, y)
    elif n_free:
        out[at], out[at + 1] = sum_x / n_free, sum_y / n_free
    else:
        out[at], out[at + 1] = unseen_x, unseen_y
    rx, ry = nearest_x - c[Constant.STEER_ANCHOR_X], nearest_y - c[Constant.STEER_ANCHOR_Y]
    length = math.sqrt(rx * rx + ry * ry)
    scale = c[Constant.STEER_DISTANCE] / length if length > 0.0 else 0.0
    at = int(c[Constant.STEERING_POINT_AT])
    out[at], out[at + 1] = nearest_x + scale * rx, nearest_y + scale * ry
    _sight_features(c, x, y, nearest_x, nearest_y, out)
    at = int(c[Constant.STROMBOM_AT])
    if c[Constant.STROMBOM_FEATURE]:
        strombom_target(c, c[STROMBOM_PARAMETERS_AT:SIGHT_AT], dog, dogs, sheep, free, out[at : at + 2])
    else:
        out[at] = out[at + 1] = np.nan
    at = int(c[Constant.PEN_AT])  # the entrance, and the way in (0 - out: never -0.0)
    out[at], out[at + 1], out[at + 2], out[at + 3] = (
        c[Constant.ENTRANCE_X],
        c[Constant.ENTRANCE_Y],
        0.0 - c[Constant.OUT_X],
        0.0 - c[Constant.OUT_Y],
    )
    out[int(c[Constant.RANK_AT])] = dog
    at = int(c[Constant.VISION_AT])
    out[at], out[at + 1] = 1.0 if n_free else 0.0, n_free
    at = int(c[Constant.MEMORY_AT])
    if c[Constant.MEMORY]:
        out[at], out[at + 1], out[at + 2] = memory[dog, 0], memory[dog, 1], memory[dog, 2]
    else:
        out[at] = out[at + 1] = out[at + 2] = np.nan
    if c[Constant.RELATIVE_FRAME]:  # every point in the scenario's frame, from the dog
        for at in range(int(c[Constant.RELATIVE_FROM]), int(c[Constant.RELATIVE_TO]), 2):
            out[at] -= x
            out[at + 1] -= y
        out[int(c[Constant.MEMORY_AT])] -= x
        out[int(c[Constant.MEMORY_AT]) + 1] -= y
    elif c[Constant.PEN_FRAME]:
        _into_pen_frame(c, out)


@rule
def _along(sign: float, value: float, origin: float) -> float:
    """sign (value - origin) for a sign of +-1, never -0.0 (origin - value for -1)."""
    return value - origin if sign > 0.0 else origin - value


@rule
def _into_pen_frame(c: np.ndarray, out: np.ndarray) -> None:
    """Every point feature (the dog's own position and the scenario-frame points) as
    (along the way into the pen, along the side axis) from the entrance's midpoint, and the
    unit vector into the pen, which reads (1, 0) there (docs/world.md#pen-frame)."""
    _point_into_pen_frame(c, out, int(c[Constant.POSITION_AT]))
    for at in range(int(c[Constant.RELATIVE_FROM]), int(c[Constant.RELATIVE_TO]), 2):
        _point_into_pen_frame(c, out, at)
    _point_into_pen_frame(c, out, int(c[Constant.MEMORY_AT]))
    into = int(c[Constant.PEN_AT]) + 2
    out[into], out[into + 1] = 1.0, 0.0


@rule
def _point_into_pen_frame(c: np.ndarray, out: np.ndarray, at: int) -> None:
    """The point out[at], out[at + 1] in the pen frame (`_into_pen_frame`)."""
    x, y = out[at], out[at + 1]
    ex, ey = c[Constant.ENTRANCE_X], c[Constant.ENTRANCE_Y]
    if c[Constant.IN_AXIS] == 0.0:
        out[at], out[at + 1] = _along(c[Constant.IN_SIGN], x, ex), _along(c[Constant.SIDE_SIGN], y, ey)
    else:
        out[at], out[at + 1] = _along(c[Constant.IN_SIGN], y, ey), _along(c[Constant.SIDE_SIGN], x, ex)


@rule
def pen_frame_force(c: np.ndarray, fx: float, fy: float) -> tuple[float, float]:
    """A force read in the pen frame (fx into the pen, fy along the side axis), in the field's."""
    along, side = c[Constant.IN_SIGN] * fx, c[Constant.SIDE_SIGN] * fy
    return (along, side) if c[Constant.IN_AXIS] == 0.0 else (side, along)


@rule
def _sight_features(c: np.ndarray, x: float, y: float, nearest_x: float, nearest_y: float, out: np.ndarray) -> None:
    """The path and fence groups of a dog at (x, y) whose nearest free sheep is at
    (nearest_x, nearest_y) (docs/world.md#paths): the next waypoint from its centre of mass
    (already in `out`) and the steering point with that waypoint as its anchor, then the
    nearest point of any fence. Computed only when the scenario enables one of the two;
    otherwise both read NaN, as no program can read them."""
    path, fence = int(c[Constant.PATH_AT]), int(c[Constant.FENCE_AT])
    if not c[Constant.SIGHT_FEATURES]:
        out[path] = out[path + 1] = out[path + 2] = out[path + 3] = np.nan
        out[fence] = out[fence + 1] = np.nan
        return
    com = int(c[Constant.CENTRE_OF_MASS_AT])
    way_x, way_y = next_waypoint(c, out[com], out[com + 1])
    rx, ry = nearest_x - way_x, nearest_y - way_y
    length = math.sqrt(rx * rx + ry * ry)
    scale = c[Constant.STEER_DISTANCE] / length if length > 0.0 else 0.0
    out[path], out[path + 1] = way_x, way_y
    out[path + 2], out[path + 3] = nearest_x + scale * rx, nearest_y + scale * ry
    out[fence], out[fence + 1] = nearest_fence(c, x, y)


@rule
def flock_centre(sheep: np.ndarray, free: np.ndarray) -> tuple[float, float]:
    """The mean position of the free sheep, summed in index order; (nan, nan) when none is free."""
    sum_x = sum_y = 0.0
    n_free = 0
    for s in range(sheep.shape[0]):
        if free[s]:
            sum_x += sheep[s, 0]
            sum_y += sheep[s, 1]
            n_free += 1
    if n_free == 0:
        return np.nan, np.nan
    return sum_x / n_free, sum_y / n_free


@rule
def sheep_features(
    c: np.ndarray, s: int, sheep: np.ndarray, dogs: np.ndarray, centre: tuple[float, float], out: np.ndarray
) -> None:
    """Fill `out` with every feature a sheep program reads for sheep `s`, each group where
    the world constants place it (the sheep rows of the feature table `scenario.features`):
    its own position; the nearest dog (the lowest index on a tie); `centre`, the free
    sheep's mean position (`flock_centre`); the pen entrance's midpoint. With
    `sheep_program.frame: relative` every point but its own position is given relative to
    the sheep (point - own position)."""
    x, y = sheep[s, 0], sheep[s, 1]
    at = int(c[Constant.SHEEP_POSITION_AT])
    out[at], out[at + 1] = x, y
    best = np.inf
    nearest_x, nearest_y = dogs[0, 0], dogs[0, 1]
    for d in range(dogs.shape[0]):
        dx, dy = dogs[d, 0] - x, dogs[d, 1] - y
        distance2 = dx * dx + dy * dy
        if distance2 < best:
            best = distance2
            nearest_x, nearest_y = dogs[d, 0], dogs[d, 1]
    at = int(c[Constant.NEAREST_DOG_AT])
    out[at], out[at + 1] = nearest_x, nearest_y
    at = int(c[Constant.FLOCK_CENTRE_AT])
    out[at], out[at + 1] = centre
    at = int(c[Constant.ENTRANCE_AT])
    out[at], out[at + 1] = c[Constant.ENTRANCE_X], c[Constant.ENTRANCE_Y]
    if c[Constant.SHEEP_RELATIVE_FRAME]:
        for at in range(int(c[Constant.SHEEP_RELATIVE_FROM]), int(c[Constant.SHEEP_RELATIVE_TO]), 2):
            out[at] -= x
            out[at + 1] -= y


# The force loops run over the gathered free sheep in groups of this many (one SIMD vector
# of float32), the last group padded with sheep at infinity that feel and exert no force.
# Rows of a workspace are taken by index: unpacking a 2D array loses their contiguity, and
# the loops stop vectorising.
LANES = 8


@rule
def _whole_lanes(n: int) -> int:
    """`n` rounded up to a whole number of LANES."""
    return (n + LANES - 1) // LANES * LANES


@episode
def forces_workspace(n_sheep: int) -> tuple[np.ndarray, np.ndarray]:
    """The scratch arrays `sheep_forces` needs for `n_sheep` sheep (allocated once per episode)."""
    capacity = _whole_lanes(n_sheep)
    return np.empty((4, capacity)), np.empty((4, capacity), dtype=np.float32)


@rule
def _gather_free(sheep: np.ndarray, free: np.ndarray, double: np.ndarray, single: np.ndarray) -> tuple[int, int]:
    """Copy the free sheep's positions, in index order, to rows 0 and 1 of both workspaces,
    pad them to a whole number of LANES with sheep at infinity, and zero the float32 force
    rows that clustering adds to (the float64 ones start as their copy). Returns (free
    sheep, padded count)."""
    n_free = 0
    for s in range(sheep.shape[0]):  # every sheep is written; a captured one is overwritten
        x, y = sheep[s, 0], sheep[s, 1]
        double[0, n_free], double[1, n_free] = x, y
        single[0, n_free], single[1, n_free] = x, y
        n_free += free[s]
    padded = _whole_lanes(n_free)
    for i in range(n_free, padded):
        double[0, i] = double[1, i] = single[0, i] = single[1, i] = np.inf
    for i in range(padded):
        single[2, i] = single[3, i] = 0.0
    return n_free, padded


@rule
def _clustering(c: np.ndarray, n_free: int, padded: int, single: np.ndarray) -> None:
    """Add to single[2], single[3] the clustering force of every gathered sheep on every
    other, in float32.

    Every ordered pair: twice the arithmetic of using F(k on i) = -F(i on k), but without a
    sum across a vector, so that the loop vectorises and each sum keeps its order.
    """
    xs, ys, fxs, fys = single[0], single[1], single[2], single[3]
    attract, repel = np.float32(c[Constant.F_A]), np.float32(c[Constant.F_R])
    reach2, one, zero = np.float32(c[Constant.D_S] * c[Constant.D_S]), np.float32(1.0), np.float32(0.0)
    for k in range(n_free):
        xk, yk = xs[k], ys[k]
        for i in range(padded):
            dx, dy = xs[i] - xk, ys[i] - yk
            r2 = dx * dx + dy * dy
            inverse_r = one / math.sqrt(r2)
            magnitude = (repel * (reach2 * inverse_r * inverse_r - one) - attract) * inverse_r
            inside = zero < r2 and r2 < reach2
            fxs[i] += magnitude * dx if inside else zero
            fys[i] += magnitude * dy if inside else zero


@rule
def _dog_avoidance(c: np.ndarray, dogs: np.ndarray, padded: int, double: np.ndarray) -> None:
    """Add to double[2], double[3] every dog's push on every gathered sheep."""
    xs, ys, fxs, fys = double[0], double[1], double[2], double[3]
    f_d, d_d2 = c[Constant.F_D], c[Constant.D_D] * c[Constant.D_D]
    for d in range(dogs.shape[0]):
        xd, yd = dogs[d, 0], dogs[d, 1]
        for i in range(padded):
            dx, dy = xs[i] - xd, ys[i] - yd
            r2 = dx * dx + dy * dy
            inverse_r = 1.0 / math.sqrt(r2)
            magnitude = f_d * (d_d2 * inverse_r * inverse_r - 1.0) * inverse_r
            inside = 0.0 < r2 < d_d2
            fxs[i] += magnitude * dx if inside else 0.0
            fys[i] += magnitude * dy if inside else 0.0


@rule
def _grid_rows(c: np.ndarray, fences: np.ndarray, x: float, y: float) -> tuple[int, int, bool]:
    """The fence rows that can reach (x, y) within a step (docs/world.md#the-fence-grid):
    (first, last, True) when c[first:last] lists them, those of the fence grid's cell holding
    the point; (0, rows, False), every row, without a grid or for a point outside the field."""
    across = int(c[Constant.GRID_NX])
    if not (across and 0.0 <= x <= c[Constant.WIDTH] and 0.0 <= y <= c[Constant.HEIGHT]):
        return 0, fences.shape[0], False
    i = min(int(x * (1.0 / GRID_CELL)), across - 1)  # a product, cheaper than a quotient
    k = min(int(y * (1.0 / GRID_CELL)), int(c[Constant.GRID_NY]) - 1)
    block = int(c[Constant.GRID_BLOCK])
    cell = block + k * across + i
    return block + int(c[cell]), block + int(c[cell + 1]), True


@rule
def _fence_avoidance(c: np.ndarray, fences: np.ndarray, n_free: int, padded: int, double: np.ndarray) -> None:
    """Add to double[2], double[3] the push of the field's fences, then of the fence rows
    (those of each sheep's fence grid cell: the others are out of reach)."""
    xs, ys, fxs, fys = double[0], double[1], double[2], double[3]
    d_f, width, height = c[Constant.D_F], c[Constant.WIDTH], c[Constant.HEIGHT]
    slope = c[Constant.F_F] / d_f  # a multiplication in the loops: they compute every branch
    for i in range(padded):
        x, y = xs[i], ys[i]
        fx, fy = fxs[i], fys[i]
        fx = fx + slope * (d_f - x) if x < d_f else fx
        fx = fx - slope * (x - (width - d_f)) if x > width - d_f else fx
        fy = fy + slope * (d_f - y) if y < d_f else fy
        fy = fy - slope * (y - (height - d_f)) if y > height - d_f else fy
        fxs[i], fys[i] = fx, fy
    if not c[Constant.GRID_NX]:  # every row, each across every lane at once (vectorised)
        for j in range(fences.shape[0]):
            for i in range(padded):
                fxs[i], fys[i] = _row_push(fences, j, xs[i], ys[i], fxs[i], fys[i], d_f, slope)
        return
    for i in range(n_free):  # the rows of each sheep's grid cell, in index order
        first, last, listed = _grid_rows(c, fences, xs[i], ys[i])
        for k in range(first, last):
            j = int(c[k]) if listed else k
            fxs[i], fys[i] = _row_push(fences, j, xs[i], ys[i], fxs[i], fys[i], d_f, slope)


@rule
def _row_push(
    fences: np.ndarray, j: int, x: float, y: float, fx: float, fy: float, d_f: float, slope: float
) -> tuple[float, float]:
    """(fx, fy) plus fence row `j`'s push on a sheep at (x, y): within its extent and d_f of its
    line, slope (d_f - distance) away from the line, on the sheep's side."""
    nx, ny, tx, ty = fences[j, NORMAL_X], fences[j, NORMAL_Y], fences[j, ALONG_X], fences[j, ALONG_Y]
    at, low, high = fences[j, LINE], fences[j, LOW], fences[j, HIGH]
    across = nx * x + ny * y
    along = tx * x + ty * y
    near = low <= along < high and at - d_f < across < at + d_f
    push = slope * ((at - d_f if across < at else at + d_f) - across)
    return (fx + nx * push if near else fx), (fy + ny * push if near else fy)


@rule
def sheep_forces(
    c: np.ndarray,
    fences: np.ndarray,
    sheep: np.ndarray,
    free: np.ndarray,
    dogs: np.ndarray,
    out: np.ndarray,
    workspace: tuple[np.ndarray, np.ndarray],
) -> None:
    """The force on every sheep (zero on captured ones): clustering, dog avoidance, fences.

    Clustering between free sheep at distance 0 < r < d_s: F_r (d_s^2/r^2 - 1) - F_a along
    the unit vector from the other sheep; dog avoidance for 0 < r < d_d: F_d (d_d^2/r^2 - 1)
    away from the dog; fences: linear from 0 at d_f to F_f at the fence, pushing away.
    Each sheep sums its terms in that order, the other sheep by index. Clustering, the one
    term that grows with the square of the flock, is computed in single precision (relative
    error about 1e-6, from positions rounded to float32); everything else in double.
    `workspace` comes from `forces_workspace(len(sheep))`.
    """
    double, single = workspace
    n_free, padded = _gather_free(sheep, free, double, single)
    _clustering(c, n_free, padded, single)
    for i in range(padded):
        double[2, i], double[3, i] = single[2, i], single[3, i]
    _dog_avoidance(c, dogs, padded, double)
    _fence_avoidance(c, fences, n_free, padded, double)
    i = 0
    for s in range(out.shape[0]):
        if free[s]:
            out[s, 0], out[s, 1] = double[2, i], double[3, i]
            i += 1
        else:
            out[s, 0] = out[s, 1] = 0.0


@rule
def accelerate(c: np.ndarray, velocities: np.ndarray, forces: np.ndarray, active: np.ndarray, v_max: float) -> None:
    """Step 3 for every active agent: v += F dt, then rescale v to length v_max if longer."""
    dt = c[Constant.DT]
    for agent in range(velocities.shape[0]):
        if active[agent]:
            vx = velocities[agent, 0] + forces[agent, 0] * dt
            vy = velocities[agent, 1] + forces[agent, 1] * dt
            speed2 = vx * vx + vy * vy
            if speed2 > v_max * v_max:
                scale = v_max / math.sqrt(speed2)
                vx *= scale
                vy *= scale
            velocities[agent, 0], velocities[agent, 1] = vx, vy


@rule
def _fence_reset(
    fences: np.ndarray, j: int, old_x: float, old_y: float, x: float, y: float, jitter: float, rng_state: np.ndarray
) -> float:
    """If the move from (old_x, old_y) to (x, y) crosses fence row `j`'s line n.p = line
    within its extent [low, high) of t.p, the across-coordinate n.p reset to the line
    -/+ U(0, jitter) on the side it came from; otherwise NaN (no crossing)."""
    if not _boxes_meet(fences, j, old_x, old_y, x, y):
        return np.nan
    nx, ny, tx, ty = fences[j, NORMAL_X], fences[j, NORMAL_Y], fences[j, ALONG_X], fences[j, ALONG_Y]
    at = fences[j, LINE]
    old_across, new_across = nx * old_x + ny * old_y, nx * x + ny * y
    before = old_across < at
    if before == (new_across < at):
        return np.nan
    old_along, new_along = tx * old_x + ty * old_y, tx * x + ty * y
    crossing = old_along + (at - old_across) / (new_across - old_across) * (new_along - old_along)
    if not fences[j, LOW] <= crossing < fences[j, HIGH]:
        return np.nan
    offset = uniform(rng_state, 0.0, jitter)
    return at - offset if before else at + offset


@rule
def _outer_reset(value: float, limit: float, jitter: float, rng_state: np.ndarray) -> float:
    """A coordinate past the outer fence at 0 or `limit`, reset U(0, jitter) inside; else NaN."""
    if value < 0.0:
        return uniform(rng_state, 0.0, jitter)
    if value > limit:
        return limit - uniform(rng_state, 0.0, jitter)
    return np.nan


@rule
def move(
    c: np.ndarray,
    fences: np.ndarray,
    positions: np.ndarray,
    velocities: np.ndarray,
    active: np.ndarray,
    rng_state: np.ndarray,
) -> None:
    """Step 4 for every active agent: p += v dt, then the fence rule (docs/world.md#fence-rule).

    A move that crosses a fence row within its extent is undone across that fence: the
    across-coordinate n.p is reset to the fence's line minus (or plus) U(0, jitter) on the
    side the agent came from, its along-coordinate t.p kept, and the velocity's component
    along n zeroed; after a reset the rows are checked again against the move from the old
    position to the reset one, until a pass resets nothing (a reset onto a fence's line,
    with no jitter, stays there). If the last of (rows + 1)
    passes still resets, or rounding leaves a reset point of a slanted fence on the far
    side, the agent stays where it was. Then the outer fences: a coordinate past one is
    reset to U(0, jitter) inside it, with that component zeroed.
    """
    dt, jitter, width, height = c[Constant.DT], c[Constant.JITTER], c[Constant.WIDTH], c[Constant.HEIGHT]
    rows = fences.shape[0]
    for agent in range(positions.shape[0]):
        if not active[agent]:
            continue
        old_x, old_y = positions[agent, 0], positions[agent, 1]
        x = old_x + velocities[agent, 0] * dt
        y = old_y + velocities[agent, 1] * dt
        first, last, listed = _grid_rows(c, fences, old_x, old_y)
        meets = not listed or _meets_any(c, fences, first, last, old_x, old_y, x, y)
        # A reset can carry the move across a fence already checked: leaving a free-standing pen
        # through a corner, the move crosses one side within its extent and the other just past
        # its end, and the first reset leaves the agent beyond the other's line. So the fences
        # are checked again, from the old position to the reset one, until a pass resets
        # nothing. A fence crossed in one pass is not crossed in the next, so without such a
        # corner the second pass draws nothing and every other pen keeps its episodes.
        crossed = False
        for check in range(rows + 1 if meets else 0):  # a move that meets no fence's box skips them
            crossed = False
            for j in range(rows):
                if check and fences[j, NORMAL_X] * x + fences[j, NORMAL_Y] * y == fences[j, LINE]:
                    continue  # reset onto the line itself (no jitter): where the rule leaves it
                reset = _fence_reset(fences, j, old_x, old_y, x, y, jitter, rng_state)
                if reset == reset:  # not NaN: the fence was hit
                    x, y = _onto(fences, j, reset, x, y)
                    if _slanted(fences, j) and _past(fences, j, old_x, old_y, x, y):
                        x, y = old_x, old_y  # rounding put it across: it stays
                    _stop_across(fences, j, velocities, agent)
                    crossed = True
            if not crossed:
                break
        if crossed:
            x, y = old_x, old_y
        if not 0.0 <= x <= width:
            x = _outer_reset(x, width, jitter, rng_state)
            velocities[agent, 0] = 0.0
        if not 0.0 <= y <= height:
            y = _outer_reset(y, height, jitter, rng_state)
            velocities[agent, 1] = 0.0
        positions[agent, 0], positions[agent, 1] = x, y


@rule
def _meets_any(
    c: np.ndarray, fences: np.ndarray, first: int, last: int, old_x: float, old_y: float, x: float, y: float
) -> bool:
    """Whether the box of the move from (old_x, old_y) to (x, y) meets the box of a fence row
    listed in c[first:last] (`_boxes_meet`, `_fence_reset`'s first test)."""
    for k in range(first, last):  # noqa: SIM110 - numba compiles the loop, not any() over a generator
        if _boxes_meet(fences, int(c[k]), old_x, old_y, x, y):
            return True
    return False


@rule
def _boxes_meet(fences: np.ndarray, j: int, old_x: float, old_y: float, x: float, y: float) -> bool:
    """Whether the box of the move from (old_x, old_y) to (x, y) meets fence row `j`'s box:
    a move whose box misses it cannot cross the fence."""
    return not (
        max(old_x, x) < fences[j, BOX_X0]
        or min(old_x, x) > fences[j, BOX_X1]
        or max(old_y, y) < fences[j, BOX_Y0]
        or min(old_y, y) > fences[j, BOX_Y1]
    )


@rule
def _slanted(fences: np.ndarray, j: int) -> bool:
    """Whether fence row `j` is neither vertical nor horizontal (its reset point is rounded)."""
    return fences[j, NORMAL_X] != 0.0 and fences[j, NORMAL_Y] != 0.0


@rule
def _past(fences: np.ndarray, j: int, old_x: float, old_y: float, x: float, y: float) -> bool:
    """Whether (x, y) lies strictly beyond fence row `j`'s line from (old_x, old_y)."""
    nx, ny, at = fences[j, NORMAL_X], fences[j, NORMAL_Y], fences[j, LINE]
    across = nx * x + ny * y
    return across > at if nx * old_x + ny * old_y < at else across < at


@rule
def _onto(fences: np.ndarray, j: int, across: float, x: float, y: float) -> tuple[float, float]:
    """The point with across-coordinate `across` of fence row `j` and the along-coordinate
    of (x, y): for a fence x = at, (across, y) exactly."""
    nx, ny, tx, ty = fences[j, NORMAL_X], fences[j, NORMAL_Y], fences[j, ALONG_X], fences[j, ALONG_Y]
    along = tx * x + ty * y
    return nx * across + tx * along, ny * across + ty * along


@rule
def _stop_across(fences: np.ndarray, j: int, velocities: np.ndarray, agent: int) -> None:
    """Zero the component of the agent's velocity along fence row `j`'s normal."""
    nx, ny = fences[j, NORMAL_X], fences[j, NORMAL_Y]
    vx, vy = velocities[agent, 0], velocities[agent, 1]
    normal = vx * nx + vy * ny
    velocities[agent, 0], velocities[agent, 1] = vx - normal * nx, vy - normal * ny


@rule
def _capture_one(
    c: np.ndarray,
    positions: np.ndarray,
    velocities: np.ndarray,
    free: np.ndarray,
    captured_at: np.ndarray,
    frame: int,
    s: int,
) -> bool:
    """Step 5 for sheep `s`: if free and inside the pen, fix it at the pen's corner at rest,
    no longer free, with `captured_at` `frame`. Returns whether it was captured."""
    x, y = positions[s, 0], positions[s, 1]
    if not (
        free[s]
        and c[Constant.PEN_X] <= x < c[Constant.PEN_X] + c[Constant.PEN_SIZE]
        and c[Constant.PEN_Y] <= y < c[Constant.PEN_Y] + c[Constant.PEN_SIZE]
    ):
        return False
    positions[s, 0], positions[s, 1] = c[Constant.PEN_X], c[Constant.PEN_Y]
    velocities[s, 0] = velocities[s, 1] = 0.0
    free[s] = False
    captured_at[s] = frame
    return True


@rule
def capture(
    c: np.ndarray, positions: np.ndarray, velocities: np.ndarray, free: np.ndarray, captured_at: np.ndarray, frame: int
) -> int:
    """Step 5: every free sheep inside the pen is fixed at the pen's corner at rest, no
    longer free, and `captured_at` records `frame` for it. Returns how many were captured."""
    newly = 0
    for s in range(positions.shape[0]):
        newly += _capture_one(c, positions, velocities, free, captured_at, frame, s)
    return newly


@rule
def capture_among(
    c: np.ndarray,
    positions: np.ndarray,
    velocities: np.ndarray,
    free: np.ndarray,
    captured_at: np.ndarray,
    frame: int,
    candidates: np.ndarray,
    captured: np.ndarray,
) -> int:
    """`capture` of the sheep `candidates` lists only (any other sheep stays as it is), in
    that order. Writes the ones captured to the start of `captured` and returns how many."""
    newly = 0
    for s in candidates:
        if _capture_one(c, positions, velocities, free, captured_at, frame, s):
            captured[newly] = s
            newly += 1
    return newly
