"""Fences and obstacles (docs/world.md#fences-and-obstacles, #fence-rule, #paths): the keys
and their refusals, the fence rule for a segment at any angle (hand-computed), nothing that
leaks through a fence in either engine (hypothesis), the paths' waypoints and the features
that read them, and spawning clear of obstacles."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers import NO_MEMORY, make_scenario, rng
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from evolution.studies import obstacles as obstacles_study
from shepherd_pymunk import load_controller, load_scenario, run_episodes
from shepherd_pymunk.scenario.features import all_feature_names
from shepherd_pymunk.scenario.obstacles import inside_polygon, segments_meet
from shepherd_pymunk.scenario.paths import _clear, build_sight
from shepherd_pymunk.scenario.schema import ScenarioError
from shepherd_pymunk.world.geometry import Constant, fence_rows, world_constants
from shepherd_pymunk.world.rng import uniform
from shepherd_pymunk.world.rules import dog_features, forces_workspace, move, sheep_forces, spawn
from shepherd_pymunk.world.sight import clear, nearest_fence, next_waypoint, segments_cross, way_to

REPOSITORY = Path(__file__).resolve().parent.parent
OBSTACLE_WORLDS = sorted((REPOSITORY / "scenarios" / "obstacles").glob("*.yaml"))
SQUARE = [[60.0, 40.0], [70.0, 40.0], [70.0, 50.0], [60.0, 50.0]]


# --- the keys and their refusals ---


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"fences": [{"from": [50.0, 0.0], "to": [50.0, 0.0]}]}, "fences.0: has zero length"),
        ({"fences": [{"from": [50.0, 0.0], "to": [50.0, 120.0]}]}, "fences.0.to: [50.0, 120.0] lies outside the field"),
        ({"fences": [{"from": [50.0, 0.0], "to": [math.nan, 10.0]}]}, "fences.0.to.0: must be a finite number"),
        ({"fences": [{"from": [50.0, 0.0]}]}, "fences.0.to: Field required"),
        ({"fences": [{"from": [50.0, 0.0, 1.0], "to": [50.0, 10.0]}]}, "fences.0.from: List should have at most 2"),
        (
            {"obstacles": [{"points": [[60, 60], [70, 70], [70, 60], [60, 70]]}]},
            "obstacles.0.points: the polygon crosses",
        ),
        ({"obstacles": [{"points": [[60, 60], [70, 60], [80, 60]]}]}, "obstacles.0.points: the polygon crosses itself"),
        ({"obstacles": [{"points": [[60, 60], [60, 60], [70, 70]]}]}, "obstacles.0.points: side 0 has zero length"),
        ({"obstacles": [{"points": [[60, 60], [70, 60]]}]}, "obstacles.0.points: List should have at least 3"),
        ({"obstacles": [{"points": [[60, 60], [170, 60], [70, 70]]}]}, "obstacles.0.points.1: [170.0, 60.0] lies out"),
        ({"obstacles": [{"points": [[10, 10], [20, 10], [20, 20]]}]}, "obstacles.0: lies over the pen"),
        (
            {"obstacles": [{"points": [[10, 28], [20, 28], [20, 32]]}]},
            "obstacles.0: lies over the pen entrance's apron",
        ),
        ({"fences": [{"from": [10.0, 30.0], "to": [20.0, 30.0]}]}, "fences.0: crosses the pen entrance's apron"),
        ({"obstacles": [{"points": [[40, 0], [100, 0], [100, 100], [40, 100]]}]}, "sheep.spawn: obstacles cover 100%"),
        (
            {"obstacles": [{"points": SQUARE}, {"points": [[65, 45], [80, 45], [80, 55]]}]},
            "obstacles.1: overlaps obstacles.0",
        ),
        (
            {"fences": [{"from": [60.0, 30.0], "to": [65.0, 45.0]}], "obstacles": [{"points": SQUARE}]},
            "fences.0: meets obstacles.0",
        ),
        ({"fences": [{"from": [40.0, 0.0], "to": [40.0, 100.0]}]}, "pen: no path reaches its entrance from"),
    ],
)
def test_bad_fences_and_obstacles_are_refused_naming_the_key(overrides: dict, message: str) -> None:
    with pytest.raises(ScenarioError) as error:
        make_scenario(**overrides)
    assert message in str(error.value)
    assert "\n" not in str(error.value)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("obstacles:\n  - points: [[60, 60], [70, 70], [70, 60], [60, 70]]\n", "obstacles.0.points: the polygon"),
        ("drawn_obstacles:\n  count: [2, 1]\n", "drawn_obstacles.count: the range [2, 1] is reversed"),
    ],
)
def test_a_bad_obstacle_file_exits_2_in_one_line(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "evolution.evaluate", str(path), "--controller", "strombom", "--episodes", "1"],
        capture_output=True,
        text=True,
        cwd=REPOSITORY,
    )
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and message in done.stderr


def test_keys_are_written_back_as_given() -> None:
    scenario = make_scenario(fences=[{"from": [50.0, 0.0], "to": [50.0, 40.0]}], obstacles=[{"points": SQUARE}])
    data = scenario.resolved()
    assert data["fences"] == [{"from": [50.0, 0.0], "to": [50.0, 40.0]}]
    assert data["obstacles"] == [{"points": SQUARE}]
    assert make_scenario(**{key: data[key] for key in ("fences", "obstacles")}) == scenario


def test_the_empty_field_written_as_fences_gives_the_paper_s_episodes() -> None:
    paper = load_scenario(REPOSITORY / "scenarios" / "paper" / "one_dog.yaml")
    sides = [((0, 0), (100, 0)), ((100, 0), (100, 100)), ((100, 100), (0, 100)), ((0, 100), (0, 0))]
    fenced = paper.with_overrides(fences=[{"from": list(a), "to": list(b)} for a, b in sides])
    assert fenced.own_fences() == []
    for controller in ("strombom", "simple-dog"):
        ours = run_episodes(fenced, load_controller(controller, fenced), 200, seed=3, trajectories=True)
        theirs = run_episodes(paper, load_controller(controller, paper), 200, seed=3, trajectories=True)
        assert (ours.captured_at == theirs.captured_at).all()
        for kind in ("sheep", "dogs", "dog_velocity"):
            assert (getattr(ours.trajectories, kind) == getattr(theirs.trajectories, kind)).all()


# --- the fence rule at any angle ---


def slanted_world(jitter: float = 0.2):
    """A fence from (40, 60) to (60, 80), at 45 degrees: t = (1, 1)/sqrt 2, n = (-1, 1)/sqrt 2."""
    scenario = make_scenario(fences=[{"from": [40.0, 60.0], "to": [60.0, 80.0]}], simulation={"fence_jitter": jitter})
    return world_constants(scenario), fence_rows(scenario)


def test_a_slanted_fence_s_row() -> None:
    _, fences = slanted_world()
    h = 1.0 / math.sqrt(2.0)
    row = fences[-1]
    assert row[:4] == pytest.approx([-h, h, h, h], rel=1e-15)
    assert row[4] == pytest.approx(20.0 * h, rel=1e-15)  # n.a = (-40 + 60) / sqrt 2
    # t.a and t.b, each reaching END_REACH (1e-9 of the field's 100) past its end
    assert row[5] == pytest.approx(100.0 * h - 1e-7, abs=1e-12) and row[6] == pytest.approx(140.0 * h + 1e-7, abs=1e-12)


def test_a_move_across_a_slanted_fence_is_reset_to_its_side_with_no_velocity_across() -> None:
    c, fences = slanted_world(jitter=0.2)
    h = 1.0 / math.sqrt(2.0)
    # From (52, 68) (n.p = 16/sqrt2, below the line's 20/sqrt2) moving (-3, 3) to (49, 71)
    # (n.p = 22/sqrt2): it crosses the line at (50, 70), t.p = 120/sqrt2, within the extent.
    # It is reset to n.p = 20/sqrt2 - U(0, 0.2), keeping t.p = 120/sqrt2; the velocity lies
    # along n, so none of it is left.
    positions, velocities = np.array([[52.0, 68.0]]), np.array([[-3.0, 3.0]])
    move(c, fences, positions, velocities, np.array([True]), rng(1))
    x, y = positions[0]
    assert 20.0 * h - 0.2 <= -h * x + h * y < 20.0 * h
    assert h * x + h * y == pytest.approx(120.0 * h, abs=1e-12)
    assert velocities[0] == pytest.approx((0.0, 0.0), abs=1e-12)
    # Moving (-1.5, 3.5) to (50.5, 71.5) also crosses: the velocity keeps its part along t,
    # (1, 1) (-1.5 + 3.5) / 2 = (1, 1).
    positions, velocities = np.array([[52.0, 68.0]]), np.array([[-1.5, 3.5]])
    move(c, fences, positions, velocities, np.array([True]), rng(1))
    assert velocities[0] == pytest.approx((1.0, 1.0), abs=1e-12)
    assert -h * positions[0, 0] + h * positions[0, 1] < 20.0 * h


def test_a_move_past_a_fence_s_free_end_is_not_reset() -> None:
    c, fences = slanted_world()
    positions, velocities = np.array([[62.0, 79.0]]), np.array([[-2.0, 3.0]])  # round the end (60, 80)
    move(c, fences, positions, velocities, np.array([True]), rng(1))
    assert positions[0] == pytest.approx((60.0, 82.0)) and velocities[0] == pytest.approx((-2.0, 3.0))


def test_slanted_fence_avoidance_pushes_along_its_normal() -> None:
    c, fences = slanted_world()
    # (52, 66): n.p = 14/sqrt2, 6/sqrt2 ~ 4.24 from the line (< d_f = 5), t.p = 118/sqrt2 in the
    # extent: pushed along -n (its own side) by F_f (5 - 4.243)/5.
    sheep, dogs = np.array([[52.0, 66.0]]), np.array([[10.0, 10.0]])
    out = np.zeros((1, 2))
    sheep_forces(c, fences, sheep, np.array([True]), dogs, out, forces_workspace(1))
    push = c[Constant.F_F] * (5.0 - 6.0 / math.sqrt(2.0)) / 5.0
    assert out[0] == pytest.approx((push / math.sqrt(2.0), -push / math.sqrt(2.0)), rel=1e-9)


fence_coordinate = st.floats(5.0, 95.0, allow_nan=False)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    ends=st.tuples(fence_coordinate, fence_coordinate, fence_coordinate, fence_coordinate),
    start=st.tuples(st.floats(30.0, 99.0), st.floats(40.0, 99.0)),
    heading=st.floats(0.0, 2.0 * math.pi),
    speed=st.floats(0.0, 3.0),
)
def test_no_move_crosses_a_fence_or_ends_inside_an_obstacle(ends, start, heading, speed) -> None:
    """Random fences and a diamond obstacle; any move at up to the dogs' top speed, grazing
    ones and ones through corners included, ends on the side it started and outside."""
    (ax, ay, bx, by) = ends
    diamond = [[70.0, 55.0], [75.0, 60.0], [70.0, 65.0], [65.0, 60.0]]
    fence = ((ax, ay), (bx, by))
    if fence[0] == fence[1] or any(segments_meet(fence, side) for side in _sides(diamond)):
        return
    try:
        scenario = make_scenario(fences=[{"from": [ax, ay], "to": [bx, by]}], obstacles=[{"points": diamond}])
    except ScenarioError:
        return  # over the pen, or cutting the flock off from it
    c, fences = world_constants(scenario), fence_rows(scenario)
    if inside_polygon(diamond, start) or math.dist(start, _nearest(fence, start)) < 1e-6:
        return
    old = np.array([start])
    positions = old.copy()
    velocities = np.array([[speed * math.cos(heading), speed * math.sin(heading)]])
    move(c, fences, positions, velocities, np.array([True]), rng(7))
    new = (float(positions[0, 0]), float(positions[0, 1]))
    assert not inside_polygon(diamond, new)
    assert not segments_meet(fence, (start, new)) or math.dist(new, _nearest(fence, new)) < 1e-9
    for side in _sides(diamond):
        assert not segments_meet(side, (start, new)) or math.dist(new, _nearest(side, new)) < 1e-9


def _sides(polygon: list[list[float]]) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    corners = [tuple(point) for point in polygon]
    return [(corners[i], corners[(i + 1) % len(corners)]) for i in range(len(corners))]  # type: ignore[misc]


def _nearest(segment, p) -> tuple[float, float]:
    (ax, ay), (bx, by) = segment
    dx, dy = bx - ax, by - ay
    t = max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / (dx * dx + dy * dy)))
    return ax + t * dx, ay + t * dy


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
@pytest.mark.parametrize("world", ["gate_one_dog", "posts_three_dogs"])
def test_no_agent_ends_a_step_inside_an_obstacle_or_through_a_fence(engine: str, world: str) -> None:
    scenario = load_scenario(REPOSITORY / "scenarios" / "obstacles" / f"{world}.yaml").with_overrides(
        **{"simulation.steps": 150}
    )
    results = run_episodes(
        scenario, load_controller("strombom", scenario), 6, seed=11, engine=engine, trajectories=True
    )
    polygons = [obstacle.corners for obstacle in scenario.obstacles]
    fences = scenario.own_fences()
    tracks = results.trajectories
    for e in range(tracks.sheep.shape[0]):
        agents = np.concatenate([tracks.dogs[e], tracks.sheep[e]], axis=1)  # (frames, agents, 2)
        penned = np.concatenate([np.full(scenario.dogs.count, np.inf), tracks.captured_at[e]])
        penned = np.where(penned < 0, np.inf, penned)  # never captured
        for frame in range(1, agents.shape[0]):
            for agent, (before, after) in enumerate(zip(agents[frame - 1], agents[frame], strict=True)):
                if frame >= penned[agent]:
                    continue  # captured: fixed at the pen's corner
                a, b = (float(before[0]), float(before[1])), (float(after[0]), float(after[1]))
                assert not any(inside_polygon(polygon, b) for polygon in polygons)
                if a != b:
                    assert not any(segments_meet(fence, (a, b)) for fence in fences)


# --- paths ---


def gate() -> object:
    return make_scenario(fences=[{"from": [50.0, 0.0], "to": [50.0, 60.0]}], path_margin=2.0)


def test_a_fence_s_free_end_has_a_waypoint_beyond_it() -> None:
    scenario = gate()
    sight = build_sight(scenario, scenario.fences_inside())
    # The pen's right side (25, 0)-(25, 25) ends free at (25, 25): 2 sqrt2 below it. The gate's
    # end (50, 60): 2 sqrt2 below it. Their ends on the field's fence leave gaps of 180: none.
    expected = [25.0, 25.0 + 2.0 * math.sqrt(2.0), 50.0, 60.0 + 2.0 * math.sqrt(2.0)]
    assert sight.points.ravel().tolist() == pytest.approx(expected)
    # The gate's waypoint sees the entrance (12.5, 25) past the pen's side's end? The way from
    # (50, 62.83) to (12.5, 25) crosses x = 25 at y = 37.3 > 25: clear.
    assert sight.to_entrance[1] == pytest.approx(math.dist((50.0, 60.0 + 2.0 * math.sqrt(2.0)), (12.5, 25.0)))


def test_the_next_waypoint_goes_round_the_fence() -> None:
    c = world_constants(gate())
    assert next_waypoint(c, 40.0, 50.0) == (12.5, 25.0)  # clear: the entrance itself
    assert next_waypoint(c, 80.0, 20.0) == pytest.approx((50.0, 60.0 + 2.0 * math.sqrt(2.0)))  # round the end
    assert way_to(c, 80.0, 20.0, 40.0, 20.0) == pytest.approx((50.0, 60.0 + 2.0 * math.sqrt(2.0)))
    assert way_to(c, 80.0, 20.0, 90.0, 20.0) == (90.0, 20.0)
    assert nearest_fence(c, 55.0, 30.0) == (50.0, 30.0)
    assert nearest_fence(c, 55.0, 70.0) == (50.0, 60.0)  # past its end: the end point


def test_path_and_fence_features() -> None:
    scenario = make_scenario(
        fences=[{"from": [50.0, 0.0], "to": [50.0, 60.0]}],
        features=["position", "nearest_free_sheep", "path", "fence"],
    )
    c = world_constants(scenario)
    dogs, sheep = np.array([[60.0, 30.0]]), np.array([[80.0, 20.0], [90.0, 20.0]])
    out = np.full(len(scenario.feature_names()) + 30, np.nan)
    dog_features(c, 0, dogs, sheep, np.array([True, True]), NO_MEMORY, out)
    names = dict(zip(all_feature_names(1), out, strict=False))
    way = (50.0, 60.0 + 2.0 * math.sqrt(2.0))  # the centre (85, 20) is behind the gate
    assert (names["way_x"], names["way_y"]) == pytest.approx(way)
    rx, ry = 80.0 - way[0], 20.0 - way[1]  # the steering point: 10 beyond the nearest sheep, from the waypoint
    length = math.hypot(rx, ry)
    assert (names["waysteer_x"], names["waysteer_y"]) == pytest.approx((80 + 10 * rx / length, 20 + 10 * ry / length))
    assert (names["fence_x"], names["fence_y"]) == (50.0, 30.0)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(0.0, 100.0), min_size=8, max_size=8))
def test_compiled_and_python_visibility_agree(values: list[float]) -> None:
    ax, ay, bx, by, cx, cy, dx, dy = values
    expected = segments_meet(((ax, ay), (bx, by)), ((cx, cy), (dx, dy)))
    assert segments_cross(ax, ay, bx, by, cx, cy, dx, dy) == expected
    segments = np.array([[cx, cy, dx, dy, -1.0]])
    assert _clear(segments, ax, ay, bx, by) == (not expected)


def test_clear_reads_the_sight_block() -> None:
    c = world_constants(gate())
    assert clear(c, 40.0, 10.0, 45.0, 90.0) and not clear(c, 40.0, 10.0, 60.0, 10.0)


# --- spawn ---


def test_no_agent_starts_inside_an_obstacle_and_starts_are_the_seed_s() -> None:
    scenario = make_scenario(obstacles=[{"points": [[50, 0], [100, 0], [100, 90], [50, 90]]}])  # 90% of the region
    c = world_constants(scenario)
    for seed in range(200):
        sheep, dogs = np.empty((20, 2)), np.empty((1, 2))
        spawn(c, rng(seed), sheep, np.empty((20, 2)), dogs, np.empty((1, 2)))
        assert (sheep[:, 1] >= 90.0).all()
        again = np.empty((20, 2))
        spawn(c, rng(seed), again, np.empty((20, 2)), np.empty((1, 2)), np.empty((1, 2)))
        assert (again == sheep).all()


def test_without_obstacles_spawning_draws_as_before() -> None:
    c = world_constants(make_scenario())
    sheep = np.empty((20, 2))
    state = rng(5)
    spawn(c, state, sheep, np.empty((20, 2)), np.empty((1, 2)), np.empty((1, 2)))
    replay = rng(5)
    uniform(replay, 0.0, 1.0), uniform(replay, 0.0, 1.0)  # the dog's x and y
    assert sheep[0, 0] == uniform(replay, 50.0, 100.0) and sheep[0, 1] == uniform(replay, 0.0, 100.0)


@pytest.mark.parametrize("path", OBSTACLE_WORLDS, ids=lambda path: path.stem)
def test_every_shipped_obstacle_world_loads_and_runs(path: Path) -> None:
    scenario = load_scenario(path)
    assert scenario.fences or scenario.obstacles or scenario.drawn_obstacles is not None
    assert {"path", "fence"} <= set(scenario.features)
    result = run_episodes(scenario, load_controller("strombom", scenario), 20, seed=1)
    assert 0.0 <= result.mean <= 1.0


@pytest.mark.parametrize("name", ["posts_one_dog", "drawn_one_dog"])
def test_the_commands_take_an_obstacle_world(tmp_path: Path, name: str) -> None:
    """evaluate, replay, render and explain run a world with fences and obstacles, fixed or
    drawn; the recording holds its fences and each dog's path leg, the picture is written."""
    from evolution import evaluate, explain, render, replay

    world = str(REPOSITORY / "scenarios" / "obstacles" / f"{name}.yaml")
    program = tmp_path / "dog.txt"
    program.write_text("pair(waysteer_x, waysteer_y)\n", encoding="utf-8")
    assert evaluate.main([world, "--controller", "strombom", "--episodes", "3"]) == 0
    assert replay.main([world, "--controller", str(program), "--episodes", "1", "--out", str(tmp_path / "r.rrd")]) == 0
    assert (tmp_path / "r.rrd").stat().st_size > 0
    assert render.main([world, "--controller", "strombom", "--out", str(tmp_path / "r.png")]) == 0
    assert explain.main([world, "--controller", str(program), "--episodes", "5", "--out", str(tmp_path / "x")]) == 0


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
def test_the_environments_observe_the_path_and_fence_groups(engine: str) -> None:
    from shepherd_pymunk.learning.env import HerdingEnv

    scenario = load_scenario(REPOSITORY / "scenarios" / "obstacles" / "rooms_one_dog.yaml").with_overrides(
        engine=engine
    )
    env = HerdingEnv(scenario)
    observation, _ = env.reset(seed=3)
    assert observation.shape[-1] == len(scenario.feature_names()) == 14
    assert np.isfinite(observation).all() and env.observation_space.contains(observation)


def test_the_study_table_gives_each_world_its_sweep_and_each_variant_s_beside_its_baselines(tmp_path: Path) -> None:
    """The evolved column: median (range) of a committed sweep's seeds, how many are more than
    two standard errors above Strömbom; a variant's sweep (VARIANTS) is a row of its own."""

    def sweep(folder: Path, means: list[float]) -> None:
        folder.mkdir(parents=True)
        seeds = [{"seed": s, "status": "ok", "mean": m, "sem": 0.01} for s, m in enumerate(means)]
        (folder / "sweep.json").write_text(json.dumps({"seeds": seeds}), encoding="utf-8")

    sweep(tmp_path / "gate", [0.80, 0.60, 0.90])
    sweep(tmp_path / "seeded" / "gate", [0.95, 0.97])
    rows = [
        {"world": world, "dogs": 3, "strombom": {"mean": 0.85, "sem": 0.01}, "simple-dog": {"mean": 0.2, "sem": 0.0}}
        for world in ("gate", "rooms", "unseen")
    ]
    rows[2] |= {"evolved_in": "gate", "evolved": [{"seed": 0, "mean": 0.9, "sem": 0.01}]}  # a world of TESTS_OF
    lines = obstacles_study.results_table(rows, tmp_path).splitlines()[2:]
    assert lines == [
        "| gate | 3 | 0.800 (0.600-0.900), 3 | 1 of 3 | 0.850 +- 0.010 | 0.200 +- 0.000 |",  # 0.90: 3.5 SE above
        "| gate, started from Strömbom | 3 | 0.960 (0.950-0.970), 2 | 2 of 2 | 0.850 +- 0.010 | 0.200 +- 0.000 |",
        "| rooms | 3 | not evolved yet |  | 0.850 +- 0.010 | 0.200 +- 0.000 |",
        "| unseen: the dogs of gate | 3 | 0.900 (0.900-0.900), 1 | 1 of 1 | 0.850 +- 0.010 | 0.200 +- 0.000 |",
    ]


def test_a_world_of_unseen_layouts_measures_the_bests_of_the_sweep_it_tests(tmp_path: Path) -> None:
    """Its row holds each seed's best of the tested world's sweep, measured in it."""
    folder = tmp_path / "drawn_one_dog"
    folder.mkdir()
    seeds = [{"seed": 3, "status": "ok", "mean": 0.5, "sem": 0.01, "best_program": "pair(steer_x, steer_y)"}]
    (folder / "sweep.json").write_text(json.dumps({"seeds": seeds}), encoding="utf-8")
    row = obstacles_study.measure_world("drawn_unseen_one_dog", 40, 2, sweeps=tmp_path)
    unseen = load_scenario(REPOSITORY / "scenarios" / "obstacles" / "drawn_unseen_one_dog.yaml")
    expected = run_episodes(unseen, obstacles_study.program_from_text("pair(steer_x, steer_y)", unseen), 40, seed=0)
    assert row["evolved_in"] == "drawn_one_dog"
    assert row["evolved"] == [{"seed": 3, "mean": expected.mean, "sem": expected.sem}]
