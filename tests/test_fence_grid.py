"""The fence grid (docs/world.md#the-fence-grid): each cell of the field lists the fence rows
that can reach it within a step, hand-computed for one fence; and the grid is a saving, never
a change: with it, every push and every move is bit for bit what it is without it
(hypothesis: fences at any angle, an obstacle, points anywhere in the field, moves at up to
the top speed)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import SCENARIOS, make_scenario, rng
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import ScenarioError
from shepherd_pymunk.world.geometry import (
    BOX_X0,
    BOX_X1,
    BOX_Y0,
    BOX_Y1,
    GRID_CELL,
    Constant,
    fence_grid,
    fence_rows,
    world_constants,
)
from shepherd_pymunk.world.rules import forces_workspace, move, sheep_forces

DIAMOND = [[70.0, 55.0], [75.0, 60.0], [70.0, 65.0], [65.0, 60.0]]


def _listed(c: np.ndarray, i: int, k: int) -> list[int]:
    """The rows that cell (i, k) lists (column i, row k)."""
    block = int(c[Constant.GRID_BLOCK])
    cell = block + k * int(c[Constant.GRID_NX]) + i
    return [int(row) for row in c[block + int(c[cell]) : block + int(c[cell + 1])]]


def test_each_cell_lists_the_rows_within_reach_of_it() -> None:
    # Row 0 is the pen's right side, x = 25 for y <= 25 (its end on the field's fence reaches
    # to infinity); row 1 the fence x = 50 for y <= 40. Reach is d_f = 5 (the dogs' step, 3,
    # is shorter) and 0.001 to spare: row 1 reaches x from 44.999 to 55.001 and y up to 45.001,
    # the columns 8 to 11 of cells 5 wide and the rows 0 to 9; row 0 columns 3 to 6, rows 0 to 6.
    c = world_constants(make_scenario(fences=[{"from": [50.0, 0.0], "to": [50.0, 40.0]}]))
    assert (c[Constant.GRID_NX], c[Constant.GRID_NY]) == (100 / GRID_CELL, 100 / GRID_CELL)
    assert _listed(c, 8, 0) == [1] and _listed(c, 11, 9) == [1]
    assert _listed(c, 7, 0) == [] and _listed(c, 12, 9) == [] and _listed(c, 8, 10) == []
    assert _listed(c, 5, 5) == [0] and _listed(c, 6, 6) == [0] and _listed(c, 5, 7) == []
    assert _listed(c, 19, 19) == []


PLACED = [{"x": 0.0, "y": 0.0}, {"x": 0.0, "y": 37.5, "entrance": "right"}]


@pytest.mark.parametrize("overrides", [{}, {"pen": {"placements": PLACED}}])
def test_a_world_without_fences_of_its_own_has_no_grid(overrides: dict) -> None:
    # The paper's world has the pen's sides as rows, but checks them as it always did.
    scenario = make_scenario(**overrides)
    assert len(fence_rows(scenario)) and not world_constants(scenario)[Constant.GRID_NX]
    assert len(fence_grid(scenario, fence_rows(scenario))) == 0


OBSTACLE_WORLDS = sorted((SCENARIOS / "obstacles").glob("*_one_dog.yaml"))


@pytest.mark.parametrize("path", OBSTACLE_WORLDS, ids=lambda path: path.stem)
def test_a_cell_lists_every_row_within_reach_of_any_point_in_it(path) -> None:
    """For 4,000 points of the field, each row whose box lies within the fences' push or a
    step's move at the top speed of the point is listed in the point's cell."""
    scenario = load_scenario(path).placed(0)
    c, fences = world_constants(scenario), fence_rows(scenario)
    reach = max(scenario.forces.d_f, max(scenario.sheep.v_max, scenario.dogs.v_max) * scenario.simulation.dt)
    width, height = scenario.field.width, scenario.field.height
    points = np.random.default_rng(5).uniform((0.0, 0.0), (width, height), size=(4000, 2))
    for x, y in points:
        i = min(int(x / GRID_CELL), int(c[Constant.GRID_NX]) - 1)
        k = min(int(y / GRID_CELL), int(c[Constant.GRID_NY]) - 1)
        listed = set(_listed(c, i, k))
        for j, row in enumerate(fences):
            dx = max(row[BOX_X0] - x, 0.0, x - row[BOX_X1])
            dy = max(row[BOX_Y0] - y, 0.0, y - row[BOX_Y1])
            assert math.hypot(dx, dy) > reach or j in listed, (j, x, y)


def _without_grid(c: np.ndarray) -> np.ndarray:
    """The same world constants with the grid switched off: every row for every agent."""
    plain = c.copy()
    plain[Constant.GRID_NX] = 0.0
    return plain


def _world(ends: tuple[float, float, float, float], d_f: float) -> tuple[np.ndarray, np.ndarray] | None:
    """(constants, fence rows) of the default world with one fence from ends, the diamond and
    the fences' push reaching `d_f`, or None where the scenario refuses them."""
    ax, ay, bx, by = ends
    if (ax, ay) == (bx, by):
        return None
    try:
        scenario = make_scenario(
            fences=[{"from": [ax, ay], "to": [bx, by]}], obstacles=[{"points": DIAMOND}], forces={"d_f": d_f}
        )
    except ScenarioError:
        return None  # over the pen or the obstacle, or cutting the flock off from the pen
    return world_constants(scenario), fence_rows(scenario)


def _near(ends: tuple[float, float, float, float], places: list[tuple[float, float]]) -> np.ndarray:
    """Points at (t, offset): t of the way along the fence, offset across it, in the field."""
    ax, ay, bx, by = ends
    length = math.hypot(bx - ax, by - ay) or 1.0
    nx, ny = (ay - by) / length, (bx - ax) / length
    points = [(ax + t * (bx - ax) + offset * nx, ay + t * (by - ay) + offset * ny) for t, offset in places]
    return np.clip(np.array(points), 0.0, 100.0)


fence_ends = st.tuples(*(st.floats(5.0, 95.0, allow_nan=False),) * 4)
# Along the fence and a little past its ends, from on it to beyond the push's reach.
places = st.lists(st.tuples(st.floats(-0.3, 1.3), st.floats(-8.0, 8.0)), min_size=1, max_size=9)
reaches = st.sampled_from([5.0, 2.0, 0.5])  # the paper's d_f, and shorter than a dog's step


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ends=fence_ends, sheep=places, d_f=reaches)
def test_the_fences_push_is_the_same_with_the_grid(ends, sheep, d_f) -> None:
    world = _world(ends, d_f)
    if world is None:
        return
    c, fences = world
    positions, dogs, free = _near(ends, sheep), np.array([[90.0, 90.0]]), np.ones(len(sheep), dtype=np.bool_)
    pushed, plain = np.zeros((len(sheep), 2)), np.zeros((len(sheep), 2))
    sheep_forces(c, fences, positions, free, dogs, pushed, forces_workspace(len(sheep)))
    sheep_forces(_without_grid(c), fences, positions, free, dogs, plain, forces_workspace(len(sheep)))
    assert pushed.tobytes() == plain.tobytes()


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    ends=fence_ends,
    starts=places,
    heading=st.floats(0.0, 2.0 * math.pi),
    speed=st.floats(0.0, 3.0),
    d_f=reaches,
    seed=st.integers(0, 2**32),
)
def test_every_move_is_the_same_with_the_grid(ends, starts, heading, speed, d_f, seed) -> None:
    """Moves from near a fence and past its ends, grazing ones and ones across it, at up to the
    dogs' top speed: the same positions, velocities and draws of the jitter."""
    world = _world(ends, d_f)
    if world is None:
        return
    c, fences = world
    velocity = (speed * math.cos(heading), speed * math.sin(heading))
    results = []
    for constants in (c, _without_grid(c)):
        positions, velocities = _near(ends, starts), np.array([velocity] * len(starts))
        state = rng(seed)
        move(constants, fences, positions, velocities, np.ones(len(starts), dtype=np.bool_), state)
        results.append((positions.tobytes(), velocities.tobytes(), state.tobytes()))
    assert results[0] == results[1]


@pytest.mark.parametrize("size", [(100.0, 100.0), (97.0, 61.0)])
def test_the_grid_covers_the_field(size: tuple[float, float]) -> None:
    width, height = size
    scenario = make_scenario(
        field={"width": width, "height": height},
        fences=[{"from": [50.0, 0.0], "to": [50.0, 30.0]}],
        sheep={"spawn": {"x": [60.0, width - 1.0], "y": [35.0, height - 1.0]}},
    )
    c = world_constants(scenario)
    assert c[Constant.GRID_NX] * GRID_CELL >= width and (c[Constant.GRID_NX] - 1) * GRID_CELL < width
    assert c[Constant.GRID_NY] * GRID_CELL >= height and (c[Constant.GRID_NY] - 1) * GRID_CELL < height
