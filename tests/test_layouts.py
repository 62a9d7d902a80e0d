"""Drawn obstacle layouts (docs/world.md#drawn-layouts): the draw rule (hand-checked against its
stream), the clearances it keeps (hypothesis), layouts that depend on their number alone, the
world each episode draws in both engines, what recordings and renders name, the refusals."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from helpers import make_scenario, rng
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shepherd_pymunk import load_controller, load_scenario, run_episodes
from shepherd_pymunk.pictures.recording import _episode_name
from shepherd_pymunk.scenario.layouts import (
    LAYOUT_STREAM,
    _Stream,
    box_corners,
    polygon_distance,
    rectangle,
    segment_distance,
)
from shepherd_pymunk.scenario.obstacles import inside_polygon, segments_meet, sides
from shepherd_pymunk.scenario.schema import ScenarioError, entrance_apron, pen_area
from shepherd_pymunk.world.geometry import KEPT_WORLDS, Constant, build_world, fence_rows, world_constants
from shepherd_pymunk.world.rng import episode_seeds, uniform
from shepherd_pymunk.world.rules import draw_world

REPOSITORY = Path(__file__).resolve().parent.parent
SPAWN = {"x": [70.0, 100.0], "y": [0.0, 100.0]}


def drawn(**draw: object) -> object:
    """The paper's world, sheep spawned in the right 30, with obstacles drawn as `draw` says."""
    return make_scenario(sheep={"spawn": SPAWN}, drawn_obstacles={"layouts": 5, **draw})


# --- the draw ---


def kept_clear(scenario: object) -> list[list[tuple[float, float]]]:
    """What every drawn obstacle and wall keeps `gap` from: the pen, its apron, the sheep's spawn region."""
    pen, region = scenario.pen, scenario.sheep_spawn
    keep = [box_corners(*pen_area(pen)), box_corners(*entrance_apron(pen))]
    return [*keep, box_corners(region.x.low, region.y.low, region.x.high, region.y.high)]


def test_a_layout_is_drawn_from_its_own_stream_in_the_documented_order() -> None:
    scenario = drawn(count=1, size=[4.0, 8.0], angle=[0.0, 90.0], gap=3.0, first_layout=7)
    state = rng(int(episode_seeds(7, 1, LAYOUT_STREAM)[0]))
    while True:  # each try: width, height, angle, centre x, centre y
        w, h, angle = uniform(state, 4.0, 8.0), uniform(state, 4.0, 8.0), uniform(state, 0.0, 90.0)
        corners = rectangle(uniform(state, 0.0, 100.0), uniform(state, 0.0, 100.0), w, h, angle)
        clear = all(3.0 <= x <= 97.0 and 3.0 <= y <= 97.0 for x, y in corners)
        keep = [box_corners(*pen_area(scenario.pen)), box_corners(*entrance_apron(scenario.pen))]
        keep += [box_corners(70.0, 0.0, 100.0, 100.0), box_corners(0.0, 0.0, 25.0, 25.0)]  # the spawn regions
        if clear and all(polygon_distance(corners, sides(box), box) >= 3.0 for box in keep):
            break
    (obstacle,) = scenario.layouts[0].obstacles
    assert [tuple(p) for p in obstacle.points] == corners
    assert scenario.layout_number(0) == 7 and scenario.layout_number(4) == 11


@given(number=st.integers(0, 2**32), ends=st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=2))
def test_the_layout_stream_is_the_episodes_splitmix64(number: int, ends: list[float]) -> None:
    """The scenario's room draws in plain Python what world.rng draws compiled."""
    low, high = sorted(ends)
    ours, compiled = _Stream(number), rng(int(episode_seeds(number, 1, LAYOUT_STREAM)[0]))
    assert [ours.uniform(low, high) for _ in range(5)] == [uniform(compiled, low, high) for _ in range(5)]


def test_a_turned_rectangle_has_the_sides_it_was_drawn_with() -> None:
    corners = rectangle(50.0, 40.0, 6.0, 2.0, 30.0)
    lengths = [math.dist(a, b) for a, b in sides(corners)]
    assert lengths == pytest.approx([6.0, 2.0, 6.0, 2.0])
    assert math.atan2(corners[1][1] - corners[0][1], corners[1][0] - corners[0][0]) == pytest.approx(math.radians(30))
    assert np.mean(corners, axis=0) == pytest.approx([50.0, 40.0])


def test_a_layout_depends_on_its_number_alone() -> None:
    """Layout 3 is the same as the fourth of a set from 0 and the first of a set from 3."""
    many, one = drawn(count=[1, 4], first_layout=0), drawn(count=[1, 4], first_layout=3)
    assert many.layouts[3] == one.layouts[0]
    assert many.layouts[3] != many.layouts[2]


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    count=st.integers(0, 8),
    low=st.floats(1.0, 12.0),
    extra=st.floats(0.0, 8.0),
    gap=st.floats(0.5, 8.0),
    first=st.integers(0, 2**32),
)
def test_every_drawn_obstacle_keeps_its_gap(count: int, low: float, extra: float, gap: float, first: int) -> None:
    scenario = drawn(count=count, size=[low, low + extra], angle=[0.0, 180.0], gap=gap, first_layout=first)
    keep = kept_clear(scenario)
    for layout in (drawn.obstacles for drawn in scenario.layouts):
        assert len(layout) <= count
        corners = [obstacle.corners for obstacle in layout]
        for i, polygon in enumerate(corners):
            assert all(gap <= x <= 100.0 - gap and gap <= y <= 100.0 - gap for x, y in polygon)
            for other in keep + corners[:i]:
                assert polygon_distance(polygon, sides(other), other) >= gap
                assert not any(segments_meet(a, b) for a in sides(polygon) for b in sides(other))


def test_a_wall_is_drawn_from_its_own_stream_in_the_documented_order() -> None:
    """After the rectangles' count, the walls' count, then each wall's tries (orientation,
    where it stands, its opening's width and start), before the rectangles."""
    scenario = drawn(count=1, walls=[0, 2], opening=[10.0, 20.0], gap=3.0, size=[4.0, 8.0], first_layout=5)
    layout = scenario.layouts[0]
    state = rng(int(episode_seeds(5, 1, LAYOUT_STREAM)[0]))
    walls = min(math.floor(uniform(state, 0.0, 3.0)), 2)
    keep = [box_corners(*pen_area(scenario.pen)), box_corners(*entrance_apron(scenario.pen))]
    keep += [box_corners(70.0, 0.0, 100.0, 100.0), box_corners(0.0, 0.0, 25.0, 25.0)]  # the spawn regions
    expected: list[tuple[tuple[float, float], tuple[float, float]]] = []
    for _ in range(walls):
        while True:
            along_y = uniform(state, 0.0, 1.0) < 0.5
            at, width = uniform(state, 3.0, 97.0), uniform(state, 10.0, 20.0)
            start = uniform(state, 0.0, 100.0 - width)
            spans = [(0.0, start), (start + width, 100.0)]
            parts = [((at, a), (at, b)) if along_y else ((a, at), (b, at)) for a, b in spans]
            clear = all(polygon_distance(list(part), sides(box), box) >= 3.0 for part in parts for box in keep)
            clear = clear and all(segment_distance(part, other) >= 3.0 for part in parts for other in expected)
            if clear:
                expected += parts
                break
    assert walls >= 1 and [fence.segment for fence in layout.fences] == expected
    # the rectangle comes after, clear of the walls
    (obstacle,) = layout.obstacles
    assert all(polygon_distance(obstacle.corners, [fence], None) >= 3.0 for fence in expected)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    walls=st.integers(1, 3),
    low=st.floats(4.5, 30.0),
    extra=st.floats(0.0, 20.0),
    gap=st.floats(0.5, 6.0),
    first=st.integers(0, 2**32),
)
def test_every_wall_spans_the_field_with_one_opening_and_keeps_its_gap(
    walls: int, low: float, extra: float, gap: float, first: int
) -> None:
    scenario = drawn(count=[0, 3], walls=[1, walls], opening=[low, low + extra], gap=gap, first_layout=first)
    keep = kept_clear(scenario)
    for layout in scenario.layouts:
        parts = [fence.segment for fence in layout.fences]
        lines: dict[tuple[bool, float], list[tuple[float, float]]] = {}
        for (x0, y0), (x1, y1) in parts:
            along_y = x0 == x1
            assert along_y or y0 == y1  # each part runs along an axis ...
            lo, hi = sorted((y0, y1) if along_y else (x0, x1))
            lines.setdefault((along_y, x0 if along_y else y0), []).append((lo, hi))
            assert all(polygon_distance([(x0, y0), (x1, y1)], sides(box), box) >= gap for box in keep)
        assert 1 <= len(lines) <= walls
        for (_, at), spans in lines.items():  # ... and a wall's parts leave one opening, fence to fence
            assert gap <= at <= 100.0 - gap
            spans.sort()
            ends = [0.0, *[end for span in spans for end in span], 100.0]
            openings = [b - a for a, b in zip(ends[::2], ends[1::2]) if b > a]
            assert len(openings) == 1 and low - 1e-9 <= openings[0] <= low + extra + 1e-9
        for obstacle in layout.obstacles:
            assert polygon_distance(obstacle.corners, parts, None) >= gap


def test_the_distance_between_shapes() -> None:
    square = box_corners(0.0, 0.0, 2.0, 2.0)
    assert polygon_distance(box_corners(5.0, 0.0, 6.0, 2.0), sides(square), square) == 3.0
    assert polygon_distance(box_corners(5.0, 6.0, 6.0, 7.0), sides(square), square) == 5.0  # corner to corner
    assert polygon_distance(box_corners(0.5, 0.5, 1.0, 1.0), sides(square), square) == 0.0  # inside
    assert polygon_distance(box_corners(1.0, 1.0, 3.0, 3.0), sides(square), square) == 0.0  # crossing


# --- the world each episode meets ---


def test_each_pen_meets_each_layout_and_the_first_draw_chooses_uniformly() -> None:
    scenario = make_scenario(
        pen={"placements": [{"x": 0.0, "y": 0.0}, {"x": 0.0, "y": 75.0, "entrance": "top"}]},
        sheep={"spawn": SPAWN},
        drawn_obstacles={"layouts": 3, "count": 2},
    )
    assert scenario.world_count == 6
    for world in range(6):
        placed = scenario.placed(world)
        assert placed.pen == scenario.pens[world // 3]
        assert placed.obstacles == list(scenario.layouts[world].obstacles) and placed.drawn_obstacles is None
        pen = placed.pen  # each pen's layouts keep clear of it alone
        for obstacle in placed.obstacles:
            assert (
                polygon_distance(obstacle.corners, sides(box_corners(*pen_area(pen))), box_corners(*pen_area(pen)))
                >= 6.0
            )
    c = build_world(scenario).constants
    draws = np.bincount([draw_world(c, rng(int(s))) for s in episode_seeds(0, 6000)], minlength=6)
    assert draws.sum() == 6000 and (np.abs(draws - 1000) < 4 * math.sqrt(1000)).all()


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
def test_each_episode_runs_among_the_obstacles_of_the_layout_it_drew(engine: str) -> None:
    scenario = drawn(count=[3, 5], size=[8.0, 16.0]).with_overrides(**{"simulation.steps": 120})
    episodes = 8 if engine == "kernel" else 3
    results = run_episodes(scenario, load_controller("strombom", scenario), episodes, engine=engine, trajectories=True)
    tracks = results.trajectories
    c = build_world(scenario).constants
    for e, seed in enumerate(episode_seeds(scenario.seed, episodes)):
        world = draw_world(c, rng(int(seed)))
        assert tracks.pen(e) == world
        polygons = [obstacle.corners for obstacle in scenario.placed(world).obstacles]
        agents = np.concatenate([tracks.dogs[e], tracks.sheep[e]], axis=1).reshape(-1, 2)
        assert not any(inside_polygon(polygon, (float(x), float(y))) for polygon in polygons for x, y in agents)
    assert len(set(tracks.pens.tolist())) >= 2


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
def test_no_agent_passes_a_drawn_wall_but_through_its_opening(engine: str) -> None:
    scenario = drawn(count=0, walls=1, opening=[15.0, 25.0]).with_overrides(**{"simulation.steps": 200})
    episodes = 6 if engine == "kernel" else 2
    results = run_episodes(scenario, load_controller("strombom", scenario), episodes, engine=engine, trajectories=True)
    tracks = results.trajectories
    for e in range(episodes):
        walls = [fence.segment for fence in scenario.placed(tracks.pen(e)).fences]
        assert walls  # every layout here holds its wall
        agents = np.concatenate([tracks.dogs[e], tracks.sheep[e]], axis=1)  # (steps, agents, 2)
        for before, after in itertools.pairwise(agents):
            for a, b in zip(before, after):
                move = ((float(a[0]), float(a[1])), (float(b[0]), float(b[1])))
                assert not any(segments_meet(move, wall) for wall in walls)


def test_each_world_has_the_constants_fences_and_paths_of_its_layout() -> None:
    scenario = drawn(count=[1, 4], size=[10.0, 14.0])
    world = build_world(scenario)
    for w in range(scenario.world_count):
        placed = scenario.placed(w)
        own = world_constants(placed)
        row = world.pen_constants[w]
        assert row[Constant.PLACEMENTS] == 5 and own[Constant.PLACEMENTS] == 0  # the one draw is the scenario's
        assert np.array_equal(np.delete(row[: len(own)], Constant.PLACEMENTS), np.delete(own, Constant.PLACEMENTS))
        assert not row[len(own) :].any()  # padded to the longest sight block
        sides_drawn = 4 * len(scenario.layouts[w].obstacles)
        assert row[Constant.SIGHT_SEGMENTS] == 1 + sides_drawn  # the pen's inner side, then the obstacles'
        fences = world.pen_fences[world.pen_fence_starts[w] : world.pen_fence_starts[w + 1]]
        assert np.array_equal(fences, fence_rows(placed)) and len(fences) == 1 + sides_drawn


def test_recordings_and_renders_name_the_layout_each_episode_drew() -> None:
    scenario = drawn(count=2).with_overrides(**{"simulation.steps": 5})
    tracks = run_episodes(scenario, load_controller("strombom", scenario), 3, trajectories=True).trajectories
    for e in range(3):
        assert _episode_name(scenario, tracks, e) == f"episode {e} · layout {scenario.layout_number(tracks.pen(e))}"
    assert _episode_name(make_scenario(), tracks, 0) == "episode 0"


def test_a_drawn_scenario_resolves_and_reloads() -> None:
    scenario = load_scenario(REPOSITORY / "scenarios" / "obstacles" / "drawn_one_dog.yaml")
    again = make_scenario(**scenario.resolved())
    assert again.drawn_obstacles == scenario.drawn_obstacles and again.layouts == scenario.layouts


# --- refusals ---


@pytest.mark.parametrize(
    ("draw", "message"),
    [
        ({"count": 21}, "drawn_obstacles.count: must be <= 20"),
        ({"count": [4, 2]}, "drawn_obstacles.count: the range [4, 2] is reversed"),
        ({"count": 2.5}, "drawn_obstacles.count: must be a valid integer (got 2.5)"),
        ({"count": [1, 21]}, "drawn_obstacles.count: a count or [low, high], each a whole number from 0 to 20"),
        ({"size": [8.0, 4.0]}, "drawn_obstacles.size: the range [8, 4] is reversed"),
        ({"size": [0.0, 4.0]}, "drawn_obstacles.size.0: must be > 0"),
        ({"size": 5.0}, "drawn_obstacles.size: must be a pair [low, high] (got 5.0)"),
        ({"layouts": 0}, "drawn_obstacles.layouts: must be >= 1"),
        ({"layouts": 1001}, "drawn_obstacles.layouts: must be <= 1000"),
        ({"gap": -1.0}, "drawn_obstacles.gap: must be > 0"),
        ({"shape": "circle"}, "drawn_obstacles.shape: unknown key"),
        ({"size": [60.0, 70.0]}, "drawn_obstacles: layout 0: no room for any obstacle in 1,000 draws"),
        ({"walls": 5}, "drawn_obstacles.walls: must be <= 4"),
        ({"walls": [2, 1]}, "drawn_obstacles.walls: the range [2, 1] is reversed"),
        ({"walls": 1, "opening": [20.0, 10.0]}, "drawn_obstacles.opening: the range [20, 10] is reversed"),
        ({"walls": 1, "opening": [-1.0, 10.0]}, "drawn_obstacles.opening.0: must be > 0"),
        ({"walls": 1, "opening": [3.0, 10.0]}, "drawn_obstacles.opening: must be wider than twice path_margin (4)"),
        ({"walls": 1, "opening": [20.0, 100.0]}, "drawn_obstacles.opening: must be narrower than the field's shorter"),
        ({"walls": 1, "gap": 40.0, "count": 0}, "drawn_obstacles.walls: no layout of the pen has room for a wall"),
    ],
)
def test_bad_draws_are_refused_in_one_line_naming_the_key(draw: dict, message: str) -> None:
    with pytest.raises(ScenarioError) as refused:
        drawn(**draw)
    assert message in str(refused.value) and "\n" not in str(refused.value)


def test_too_many_sides_with_the_drawn_ones_are_refused() -> None:
    corners = [(x, y) for x in range(30, 60, 3) for y in range(40, 100, 3)][:110]  # 330 sides, and 80 drawn
    posts = [{"points": [[x, y], [x + 1.0, y], [x + 1.0, y + 1.0]]} for x, y in corners]
    with pytest.raises(ScenarioError, match=r"drawn_obstacles\.count: fences and obstacle sides, drawn ones"):
        make_scenario(sheep={"spawn": SPAWN}, obstacles=posts, drawn_obstacles={"count": 20})


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
def test_the_environments_run_each_episode_in_the_layout_it_drew(engine: str) -> None:
    from shepherd_pymunk.learning.env import HerdingEnv

    scenario = load_scenario(REPOSITORY / "scenarios" / "obstacles" / "drawn_one_dog.yaml").with_overrides(
        engine=engine
    )
    env = HerdingEnv(scenario)
    c = build_world(scenario).constants
    for e in range(3):
        observation, info = env.reset(seed=4 if e == 0 else None)
        assert np.isfinite(observation).all() and env.observation_space.contains(observation)
        world = draw_world(c, rng(int(info["episode_seed"])))
        assert env._run.pen == world
        polygons = [obstacle.corners for obstacle in scenario.placed(world).obstacles]
        for _ in range(20):
            env.step(env.action_space.sample())
            agents = np.concatenate([env._run.dogs, env._run.sheep])
            assert not any(inside_polygon(p, (float(x), float(y))) for p in polygons for x, y in agents)


def test_a_scenario_s_world_is_built_once_and_kept_for_the_last_few() -> None:
    """A scenario of drawn layouts builds its paths in about a second: an evolution's every
    generation would pay it again. The same scenario gets the same arrays; another scenario
    its own; the oldest of more than KEPT_WORLDS is built again."""
    first = make_scenario(drawn_obstacles={"layouts": 3})
    world = build_world(first)
    assert build_world(make_scenario(drawn_obstacles={"layouts": 3})) is world
    other = build_world(make_scenario(drawn_obstacles={"layouts": 3, "first_layout": 7}))
    assert other is not world and not np.array_equal(other.pen_constants, world.pen_constants)
    for seed in range(KEPT_WORLDS):
        build_world(make_scenario(seed=seed + 1))
    rebuilt = build_world(first)
    assert rebuilt is not world and np.array_equal(rebuilt.pen_constants, world.pen_constants)
