"""The world's geometry and constants, derived from a Scenario, in the flat form the
compiled rules read.

`world_constants` packs every number a rule needs into one float64 array; the members of
`Constant` are the only way the rules address it, and after them comes the pen's sight block
(`scenario.paths`: the fences a dog sees and the waypoints of its paths). `inner_fences` lists the
pen's fence segments that are not part of the field's own fence (for the paper's pen: its
right side; the entrance may open on any side); `fence_rows` puts them, the scenario's
fences and its obstacles' sides in the one form the fence rule reads (docs/world.md#fence-rule).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from ..scenario.features import (
    MEMORY,
    Agent,
    all_feature_names,
    feature_offsets,
    layout,
    sheep_feature_names,
)
from ..scenario.paths import build_sight
from ..scenario.schema import PenPlacement, Scenario
from ..scenario.strombom import PARAMETERS, strombom_parameters


def _offset_name(group: str) -> str:
    """The world constant holding where feature group `group` starts in a dog's features."""
    return f"{group.upper()}_AT"


class Constant(IntEnum):
    """The world-constants array, entry by entry: each member is its index. numba reads an
    IntEnum member as a compile-time constant: the same machine code as a plain int.
    `tests/test_rules.py` checks the feature groups' offsets against the feature table."""

    WIDTH = 0
    HEIGHT = 1
    PEN_X = 2
    PEN_Y = 3
    PEN_SIZE = 4
    F_A = 5
    F_R = 6
    F_D = 7
    F_F = 8
    D_S = 9
    D_D = 10
    D_F = 11
    V_SHEEP = 12
    V_DOG = 13
    DT = 14
    JITTER = 15
    STEER_DISTANCE = 16
    SHEEP_X0 = 17
    SHEEP_X1 = 18
    SHEEP_Y0 = 19
    SHEEP_Y1 = 20
    DOG_X0 = 21
    DOG_X1 = 22
    DOG_Y0 = 23
    DOG_Y1 = 24
    STEER_ANCHOR_X = 25
    STEER_ANCHOR_Y = 26
    ENTRANCE_X = 27
    ENTRANCE_Y = 28
    OUT_X = 29
    OUT_Y = 30
    VISION2 = 31
    LIMITED_VISION = 32
    PLACEMENTS = 33
    MASS_OF_ALL_SHEEP = 34
    RELATIVE_FRAME = 35
    RELATIVE_FROM = 36
    RELATIVE_TO = 37
    # Where each of the dogs' feature groups starts in a dog's features, in the feature
    # table's order (`_offset_name`).
    POSITION_AT = 38
    OTHER_DOGS_AT = 39
    NEAREST_FREE_SHEEP_AT = 40
    CENTRE_OF_MASS_AT = 41
    STEERING_POINT_AT = 42
    PATH_AT = 43
    FENCE_AT = 44
    STROMBOM_AT = 45
    PEN_AT = 46
    RANK_AT = 47
    VISION_AT = 48
    MEMORY_AT = 49
    # The sheep program's (docs/world.md#sheep-program): its force's cap, its frame, and its
    # layout, like the dogs' above.
    SHEEP_MAX_FORCE = 50
    SHEEP_RELATIVE_FRAME = 51
    SHEEP_RELATIVE_FROM = 52
    SHEEP_RELATIVE_TO = 53
    SHEEP_POSITION_AT = 54
    NEAREST_DOG_AT = 55
    FLOCK_CENTRE_AT = 56
    ENTRANCE_AT = 57
    # The sight block after the constants (`scenario.paths`): how many sight segments and waypoints
    # it holds; whether the world has fences or obstacles of its own (then Strombom follows
    # the paths); whether it has obstacles (then spawning keeps clear of them).
    SIGHT_SEGMENTS = 58
    WAYPOINTS = 59
    HAS_FENCES = 60
    HAS_OBSTACLES = 61
    PATH_MARGIN = 62
    # Whether the dogs read the path or fence group: only then are the two computed.
    SIGHT_FEATURES = 63
    # `feature_frame: pen` (docs/world.md#pen-frame): whether it is on, and the pen's axes:
    # the axis (0: x, 1: y) and sign of the direction into the pen, and the sign of the side
    # axis (the other one).
    PEN_FRAME = 64
    IN_AXIS = 65
    IN_SIGN = 66
    SIDE_SIGN = 67
    # Whether the dogs read the memory group (docs/world.md#memory): only then is it kept.
    MEMORY = 68
    # dogs.vision's range (docs/world.md#vision): an episode whose range is wider than a point
    # draws its radius (`rules.episode_constants`).
    VISION_LOW = 69
    VISION_HIGH = 70
    # sheep.count's range (docs/world.md#flock-size): an episode whose range holds more than
    # one count draws its flock (`rules.episode_constants`); FLOCK is the episode's size, its
    # sheep rows 0 to FLOCK - 1 of the engines' arrays.
    FLOCK = 71
    FLOCK_LOW = 72
    FLOCK_HIGH = 73
    # Whether the dogs read the strombom group (docs/world.md#strombom-feature): only then is
    # Strömbom's target computed for them.
    STROMBOM_FEATURE = 74
    # The fence grid (`fence_grid`, docs/world.md#the-fence-grid): its cells across and down
    # (0: none), and where its block starts in the array.
    GRID_NX = 75
    GRID_NY = 76
    GRID_BLOCK = 77


#: The constants' names, in their order in the array.
CONSTANTS = tuple(Constant.__members__)
N_CONSTANTS = len(CONSTANTS)
#: Where the scenario's Strömbom parameters start in a pen's constants (in the order of
#: `scenario.strombom.PARAMETERS`), read by the strombom feature group.
STROMBOM_PARAMETERS_AT = N_CONSTANTS
#: Where the sight block starts in a pen's constants: its segments, then its waypoints, then
#: the waypoints' path lengths to one another (`scenario.paths.Sight.block`).
SIGHT_AT = STROMBOM_PARAMETERS_AT + len(PARAMETERS)

# Columns of the inner-fence array (`inner_fences`): orientation (0: vertical x = at, 1:
# horizontal y = at), the fence's coordinate, and the extent [low, high) along the fence.
FENCE_AXIS, FENCE_LINE, FENCE_LOW, FENCE_HIGH = 0, 1, 2, 3
VERTICAL, HORIZONTAL = 0.0, 1.0

# Columns of a fence row (`fence_rows`), what the fence rule reads: the unit normal n and the
# unit direction t of the fence's line, the line n.p = line, and the extent [low, high) of
# t.p along it (docs/world.md#fence-rule); then the box [x0, x1] x [y0, y1] round the segment
# its extent spans, a little wider, which a move must reach to cross the fence (the fence rule
# skips a fence whose box the move's misses: a saving, never a change of outcome).
NORMAL_X, NORMAL_Y, ALONG_X, ALONG_Y, LINE, LOW, HIGH, BOX_X0, BOX_X1, BOX_Y0, BOX_Y1 = range(11)
FENCE_COLUMNS = 11
#: How far an end of a fence's extent reaches past its end point, relative to the field's
#: size: a move through the end point, computed in floating point, still meets it.
END_REACH = 1e-9
#: The side of a fence grid's square cells (docs/world.md#the-fence-grid).
GRID_CELL = 5.0
#: How much farther than a fence's push or a step's move a fence grid's cell lists the rows:
#: room for rounding, far above it.
GRID_SPARE = 1e-3


@dataclass(frozen=True)
class World:
    """What the engines need to know of a scenario, in arrays."""

    constants: np.ndarray  # float64 (N_CONSTANTS + Strömbom's parameters + its sight block,): the first pen's
    inner_fences: np.ndarray  # float64 (n, FENCE_COLUMNS): the fence rows of the first world
    sheep: int  # the largest flock an episode meets (sheep.count's top)
    dogs: int
    steps: int
    # One row of constants per pen an episode may meet (one, or each of pen.placements), and
    # their inner fences one after the other, pen p's rows pen_fence_starts[p] to [p + 1].
    pen_constants: np.ndarray  # float64 (pens, N_CONSTANTS)
    pen_fences: np.ndarray  # float64 (rows, 4)
    pen_fence_starts: np.ndarray  # int64 (pens + 1,)

    @property
    def feature_count(self) -> int:
        """How many feature values the engines compute per dog (all groups)."""
        return len(all_feature_names(self.dogs))

    @property
    def sheep_feature_count(self) -> int:
        """How many feature values the engines compute per sheep for a sheep program."""
        return len(sheep_feature_names())


def relative_span(dog_count: int, agent: Agent = "dog") -> tuple[int, int]:
    """The layout's features [from, to) that `feature_frame: relative` gives relative to the
    dog (with `agent` "sheep", that `sheep_program.frame: relative` gives relative to the
    sheep): the feature table's points in that frame, which lie side by side, but the
    memory's (`rules.dog_features` turns it on its own)."""
    frame = "sheep" if agent == "sheep" else "scenario"
    indices = [
        feature.index
        for feature in layout(dog_count, agent)
        if feature.group.frame == frame and feature.axis is not None and feature.group.name != MEMORY
    ]
    if not indices:
        return 0, 0
    if indices != list(range(indices[0], indices[-1] + 1)):
        raise ValueError("the feature table's points in the scenario's frame must lie side by side")
    return indices[0], indices[-1] + 1


def steering_anchor(scenario: Scenario) -> tuple[float, float]:
    """The point the steering ray starts from (`steering_anchor`): the pen entrance's
    midpoint, or the pen's centre."""
    pen = scenario.pen
    return pen.entrance_midpoint if scenario.steering_anchor == "entrance" else pen.centre


def pen_axes(pen: PenPlacement, width: float, height: float) -> tuple[int, float, float]:
    """The pen frame's axes (docs/world.md#pen-frame): the axis (0: x, 1: y) and sign of the
    unit vector into the pen, and the sign of the side axis along the other one. The side
    axis points away from the field fence the pen stands against along its sides (the left
    fence for the paper's pen: (1, 0)); for a pen against neither or both, it is the
    direction into the pen turned as the paper's is, (x, y) -> (-y, x)."""
    out_x, out_y = pen.outward
    axis = 0 if out_x else 1
    in_sign = -(out_x or out_y)
    low, high = (pen.y, pen.y + pen.size) if axis == 0 else (pen.x, pen.x + pen.size)
    extent = height if axis == 0 else width
    against_low, against_high = low == 0.0, high == extent
    if against_low != against_high:
        return axis, in_sign, 1.0 if against_low else -1.0
    return axis, in_sign, in_sign if axis == 0 else -in_sign


def world_constants(scenario: Scenario) -> np.ndarray:
    """Every number the rules read, packed in the order of CONSTANTS; with pen.placements or
    drawn_obstacles, those of the first world (`pen_constants` gives each)."""
    worlds = scenario.world_count if scenario.draws_world else 0
    scenario = scenario.placed(0)
    c = np.zeros(N_CONSTANTS)
    c[Constant.PLACEMENTS] = worlds
    f, pen, forces, sim = scenario.field, scenario.pen, scenario.forces, scenario.simulation
    c[[Constant.WIDTH, Constant.HEIGHT, Constant.PEN_X, Constant.PEN_Y, Constant.PEN_SIZE]] = (
        f.width,
        f.height,
        pen.x,
        pen.y,
        pen.size,
    )
    c[[Constant.F_A, Constant.F_R, Constant.F_D, Constant.F_F]] = forces.F_a, forces.F_r, forces.F_d, forces.F_f
    c[[Constant.D_S, Constant.D_D, Constant.D_F]] = forces.d_s, forces.d_d, forces.d_f
    c[[Constant.V_SHEEP, Constant.V_DOG, Constant.DT, Constant.JITTER]] = (
        scenario.sheep.v_max,
        scenario.dogs.v_max,
        sim.dt,
        sim.fence_jitter,
    )
    c[Constant.STEER_DISTANCE] = scenario.steering_distance
    c[[Constant.STEER_ANCHOR_X, Constant.STEER_ANCHOR_Y]] = steering_anchor(scenario)
    c[[Constant.ENTRANCE_X, Constant.ENTRANCE_Y]] = pen.entrance_midpoint
    c[[Constant.OUT_X, Constant.OUT_Y]] = pen.outward
    vision = scenario.dogs.vision_range
    c[[Constant.VISION2, Constant.LIMITED_VISION]] = (np.inf, 0.0) if vision is None else (vision[0] * vision[0], 1.0)
    c[[Constant.VISION_LOW, Constant.VISION_HIGH]] = (np.inf, np.inf) if vision is None else vision
    low, high = scenario.sheep.count_range
    c[[Constant.FLOCK, Constant.FLOCK_LOW, Constant.FLOCK_HIGH]] = high, low, high
    c[Constant.MASS_OF_ALL_SHEEP] = scenario.centre_of_mass_over == "all"
    c[Constant.RELATIVE_FRAME] = scenario.feature_frame == "relative"
    for first, region in ((Constant.SHEEP_X0, scenario.sheep_spawn), (Constant.DOG_X0, scenario.dog_spawn)):
        c[first : first + 4] = region.x.low, region.x.high, region.y.low, region.y.high
    c[[Constant.RELATIVE_FROM, Constant.RELATIVE_TO]] = relative_span(scenario.dogs.count)
    for group, offset in feature_offsets(scenario.dogs.count).items():
        c[Constant[_offset_name(group)]] = offset
    c[Constant.SHEEP_MAX_FORCE] = scenario.sheep_program.max_force
    c[Constant.SHEEP_RELATIVE_FRAME] = scenario.sheep_program.frame == "relative"
    c[[Constant.SHEEP_RELATIVE_FROM, Constant.SHEEP_RELATIVE_TO]] = relative_span(scenario.dogs.count, "sheep")
    for group, offset in feature_offsets(scenario.dogs.count, "sheep").items():
        c[Constant[_offset_name(group)]] = offset
    sight = build_sight(scenario, scenario.fences_inside())
    c[[Constant.SIGHT_SEGMENTS, Constant.WAYPOINTS]] = len(sight.segments), len(sight.points)
    c[Constant.HAS_FENCES] = bool(scenario.own_fences() or scenario.obstacles)
    c[Constant.HAS_OBSTACLES] = bool(scenario.obstacles)
    c[Constant.PATH_MARGIN] = scenario.path_margin
    c[Constant.SIGHT_FEATURES] = bool({"path", "fence"} & set(scenario.features))
    c[Constant.PEN_FRAME] = scenario.feature_frame == "pen"
    c[Constant.MEMORY] = MEMORY in scenario.features
    c[Constant.STROMBOM_FEATURE] = "strombom" in scenario.features
    c[[Constant.IN_AXIS, Constant.IN_SIGN, Constant.SIDE_SIGN]] = pen_axes(pen, f.width, f.height)
    grid = fence_grid(scenario, fence_rows(scenario))
    if len(grid):
        c[[Constant.GRID_NX, Constant.GRID_NY]] = _grid_shape(scenario)
        c[Constant.GRID_BLOCK] = SIGHT_AT + len(sight.block)
    return np.concatenate([c, strombom_parameters(scenario), sight.block, grid])


def _grid_shape(scenario: Scenario) -> tuple[int, int]:
    """The fence grid's cells across and down: enough to cover the field."""
    return math.ceil(scenario.field.width / GRID_CELL), math.ceil(scenario.field.height / GRID_CELL)


def fence_grid(scenario: Scenario, fences: np.ndarray) -> np.ndarray:
    """The fence grid of a world whose fence rows are `fences` (docs/world.md#the-fence-grid):
    for each cell of side GRID_CELL over the field, row by row, the fence rows whose box comes
    within reach of it: the farther of the fences' push (d_f) and a step's move at the top
    speed, GRID_SPARE more. The block is the cells' starts (cells + 1, counted from the block's start), then
    the rows of every cell in index order. Empty for a world without fences or obstacles of its
    own (its pen's sides are too few rows to gain from a grid): the rules then check every row."""
    if not (scenario.own_fences() or scenario.obstacles) or not len(fences):
        return np.zeros(0)
    speed = max(scenario.sheep.v_max, scenario.dogs.v_max)
    reach = max(scenario.forces.d_f, speed * scenario.simulation.dt) + GRID_SPARE
    across, down = _grid_shape(scenario)
    cells: list[list[int]] = [[] for _ in range(across * down)]
    for j, row in enumerate(fences):
        x0, x1, y0, y1 = row[BOX_X0] - reach, row[BOX_X1] + reach, row[BOX_Y0] - reach, row[BOX_Y1] + reach
        columns = range(max(0, _cell_index(x0)), min(across - 1, _cell_index(x1)) + 1)
        for k in range(max(0, _cell_index(y0)), min(down - 1, _cell_index(y1)) + 1):
            for i in columns:
                cells[k * across + i].append(j)
    starts = np.cumsum([0, *(len(cell) for cell in cells)]) + len(cells) + 1
    return np.concatenate([starts, [j for cell in cells for j in cell]]).astype(np.float64)


def _cell_index(coordinate: float) -> int:
    """The grid column (or row) of a coordinate, unclamped; very far for an infinite one."""
    if math.isinf(coordinate):
        return -(2**31) if coordinate < 0 else 2**31
    return math.floor(coordinate / GRID_CELL)


def inner_fences(scenario: Scenario) -> np.ndarray:
    """The pen's fenced sides that the field's fence does not already provide, in the order
    right, left, top, bottom (docs/world.md#field-and-pen).

    The entrance side is open. Each fence's extent [low, high) runs between the pen's
    corners, except at an end that meets the field's fence, where it extends to infinity so
    that nothing slips round that end (the paper's right pen fence acts for every y < P);
    an end at a corner shared with another inner fence is closed, so that no move slips
    through the corner point. With `pen.placements`, the first placement's.
    """
    pen = scenario.placed(0).pen
    x0, y0, x1, y1 = pen.x, pen.y, pen.x + pen.size, pen.y + pen.size
    on_fence = pen.sides_on_fence(scenario.field.width, scenario.field.height)
    inner = {side: not on_fence[side] and side != pen.entrance for side in on_fence}

    def extent(low: float, high: float, low_side: str, high_side: str) -> tuple[float, float]:
        """The extent between the corners with `low_side` and `high_side`."""
        low = -np.inf if on_fence[low_side] else low
        high = np.inf if on_fence[high_side] else np.nextafter(high, np.inf) if inner[high_side] else high
        return low, high

    sides = (
        ("right", VERTICAL, x1, extent(y0, y1, "top", "bottom")),
        ("left", VERTICAL, x0, extent(y0, y1, "top", "bottom")),
        ("top", HORIZONTAL, y0, extent(x0, x1, "left", "right")),
        ("bottom", HORIZONTAL, y1, extent(x0, x1, "left", "right")),
    )
    segments = [(axis, at, low, high) for side, axis, at, (low, high) in sides if inner[side]]
    return np.array(segments, dtype=np.float64).reshape(-1, 4)


def fence_segments(scenario: Scenario) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """Every fence as a finite line segment ((x0, y0), (x1, y1)): the field's four, the pen's
    (with `pen.placements`, the first placement's: see `Scenario.placed`), the scenario's
    fences, then each obstacle's sides."""
    w, h = scenario.field.width, scenario.field.height
    segments = [((0.0, 0.0), (w, 0.0)), ((w, 0.0), (w, h)), ((w, h), (0.0, h)), ((0.0, h), (0.0, 0.0))]
    for axis, at, low, high in inner_fences(scenario):  # the fence rule's extents, cut at the field's fence
        if axis == VERTICAL:
            segments.append(((at, max(low, 0.0)), (at, min(high, h))))
        else:
            segments.append(((max(low, 0.0), at), (min(high, w), at)))
    segments += scenario.own_fences()
    return segments + [side for obstacle in scenario.obstacles for side in obstacle.segments]


def fence_rows(scenario: Scenario) -> np.ndarray:
    """float64 (n, FENCE_COLUMNS): every fence the fence rule checks before the field's own
    (docs/world.md#fence-rule): the pen's inner fences, the scenario's fences, then each
    obstacle's sides, each as its line and extent.

    An inner fence x = at is n = (1, 0), t = (0, 1); y = at is n = (0, 1), t = (1, 0), with
    `inner_fences`' extent: for these the rule is the paper's, operation for operation. A
    segment from a to b has t = (b - a) / |b - a|, n = (-t_y, t_x), and the extent
    [t.a, t.b] reaching END_REACH past each end, or to infinity at an end on the field's
    fence, so that nothing slips round it there. With pen.placements or drawn_obstacles, the
    first world's (`pen_fences` gives each).
    """
    scenario = scenario.placed(0)
    lines = []
    for axis, at, low, high in inner_fences(scenario):
        normal, along = ((1.0, 0.0), (0.0, 1.0)) if axis == VERTICAL else ((0.0, 1.0), (1.0, 0.0))
        lines.append((*normal, *along, at, low, high))
    w, h = scenario.field.width, scenario.field.height
    reach = END_REACH * max(w, h)
    for a, b in scenario.own_fences() + [side for obstacle in scenario.obstacles for side in obstacle.segments]:
        length = math.hypot(b[0] - a[0], b[1] - a[1])
        tx, ty = (b[0] - a[0]) / length, (b[1] - a[1]) / length
        nx, ny = -ty, tx
        low, high = tx * a[0] + ty * a[1] - reach, tx * b[0] + ty * b[1] + reach
        lines.append(
            (
                nx,
                ny,
                tx,
                ty,
                nx * a[0] + ny * a[1],
                -np.inf if _on_field_fence(a, w, h) else low,
                np.inf if _on_field_fence(b, w, h) else high,
            )
        )
    rows = [(*line, *_box(*line, reach)) for line in lines]
    return np.array(rows, dtype=np.float64).reshape(-1, FENCE_COLUMNS)


def _box(
    nx: float, ny: float, tx: float, ty: float, at: float, low: float, high: float, margin: float
) -> tuple[float, float, float, float]:
    """(x0, x1, y0, y1): the box round the points of the line n.p = at with t.p in [low, high]
    (infinite towards an infinite end), `margin` wider on every side."""
    ends = [(at * nx + (along * tx if tx else 0.0), at * ny + (along * ty if ty else 0.0)) for along in (low, high)]
    xs, ys = [x for x, _ in ends], [y for _, y in ends]
    return min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin


def _on_field_fence(point: tuple[float, float], width: float, height: float) -> bool:
    x, y = point
    return x in (0.0, width) or y in (0.0, height)


def pen_constants(scenario: Scenario) -> np.ndarray:
    """The world constants of each world an episode may meet (`Scenario.placed`: each pen of
    `pen.placements` with each drawn layout), one row each: its pen, entrance, steering
    anchor, spawn regions and sight block."""
    count = scenario.world_count
    each = [world_constants(scenario.placed(i)) for i in range(count)]
    rows = np.zeros((count, max(len(row) for row in each)))  # sight blocks differ in length
    for row, constants in zip(rows, each, strict=True):
        row[: len(constants)] = constants
    rows[:, Constant.PLACEMENTS] = count if scenario.draws_world else 0
    return rows


def pen_fences(scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """The fence rows of each world an episode may meet (`fence_rows`), one after the other, and where
    each world's start (world w's are rows starts[w] to starts[w + 1])."""
    each = [fence_rows(scenario.placed(i)) for i in range(scenario.world_count)]
    starts = np.cumsum([0, *(len(fences) for fences in each)]).astype(np.int64)
    return np.ascontiguousarray(np.concatenate(each)), starts


#: How many scenarios' worlds `build_world` keeps.
KEPT_WORLDS = 8
_kept: OrderedDict[str, World] = OrderedDict()


def build_world(scenario: Scenario) -> World:
    """The arrays both engines run on, built once for each scenario (the last KEPT_WORLDS
    are kept): a scenario of 100 drawn layouts takes about a second to build its paths, and
    an evolution runs its episodes generation after generation. Read the arrays, never write
    them: the next caller gets the same ones."""
    key = scenario.model_dump_json()
    if key in _kept:
        _kept.move_to_end(key)
        return _kept[key]
    world = _built(scenario)
    _kept[key] = world
    if len(_kept) > KEPT_WORLDS:
        _kept.popitem(last=False)
    return world


def _built(scenario: Scenario) -> World:
    """The World of `scenario`, built."""
    fences, starts = pen_fences(scenario)
    return World(
        world_constants(scenario),
        fence_rows(scenario),
        scenario.sheep.most,
        scenario.dogs.count,
        scenario.simulation.steps,
        pen_constants(scenario),
        fences,
        starts,
    )


def field_points(c: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Points (..., 2) given in the pen frame of the pen whose constants are `c`, in the
    field's frame: the inverse of `rules._into_pen_frame`, for drawing them."""
    axis = int(c[Constant.IN_AXIS])
    field = np.empty_like(points)
    entrance = c[[Constant.ENTRANCE_X, Constant.ENTRANCE_Y]]
    field[..., axis] = entrance[axis] + c[Constant.IN_SIGN] * points[..., 0]
    field[..., 1 - axis] = entrance[1 - axis] + c[Constant.SIDE_SIGN] * points[..., 1]
    return field
