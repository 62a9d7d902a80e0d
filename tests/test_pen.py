"""A pen open on any side, anywhere in the field (docs/world.md#field-and-pen): its inner
fences and the fence rule at their ends, capture, the steering anchor, the default spawn
regions, Strömbom's drive point, simple-dog, and the refusals, each computed by hand for a
pen of each orientation, in both engines where the rule is the engine's."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from helpers import NO_MEMORY, SCENARIOS, make_scenario, rng
from test_scenario import rejection
from test_strombom import R_A, target_of

from evolution.cli import EXIT_USAGE, run_command
from evolution.evaluate import main as evaluate_main
from shepherd_pymunk.controllers.loading import load_controller, program_from_text, simple_dog_text
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario import load_scenario
from shepherd_pymunk.scenario.features import feature_index
from shepherd_pymunk.world.geometry import (
    HORIZONTAL,
    VERTICAL,
    Constant,
    build_world,
    fence_rows,
    fence_segments,
    inner_fences,
    world_constants,
)
from shepherd_pymunk.world.herding import DRIVE
from shepherd_pymunk.world.rules import capture, dog_features, move

INF = math.inf
AFTER = math.nextafter(62.5, INF)  # a closed end at a corner shared by two inner fences

#: Pens of every orientation, in a corner, against one fence and free-standing, each with
#: its inner fences (axis, at, low, high), entrance midpoint, outward unit vector and
#: default sheep region (x low, x high, y low, y high), computed by hand.
PENS: dict[str, dict[str, Any]] = {
    "paper": {
        "pen": {},
        "fences": [(VERTICAL, 25.0, -INF, 25.0)],
        "entrance": (12.5, 25.0),
        "out": (0.0, 1.0),
        "sheep": (50.0, 100.0, 0.0, 100.0),
    },
    "left fence, open right": {
        "pen": {"x": 0.0, "y": 37.5, "entrance": "right"},
        "fences": [(HORIZONTAL, 37.5, -INF, 25.0), (HORIZONTAL, 62.5, -INF, 25.0)],
        "entrance": (25.0, 50.0),
        "out": (1.0, 0.0),
        "sheep": (50.0, 100.0, 0.0, 100.0),  # both horizontal halves meet the pen: the right half
    },
    "top fence, open down": {
        "pen": {"x": 37.5, "y": 0.0},
        "fences": [(VERTICAL, 62.5, -INF, 25.0), (VERTICAL, 37.5, -INF, 25.0)],
        "entrance": (50.0, 25.0),
        "out": (0.0, 1.0),
        "sheep": (0.0, 100.0, 50.0, 100.0),  # both vertical halves meet the pen: the bottom half
    },
    "free-standing, open up": {
        "pen": {"x": 37.5, "y": 37.5, "entrance": "top"},
        "fences": [(VERTICAL, 62.5, 37.5, AFTER), (VERTICAL, 37.5, 37.5, AFTER), (HORIZONTAL, 62.5, 37.5, AFTER)],
        "entrance": (50.0, 37.5),
        "out": (0.0, -1.0),
        "sheep": None,  # every half meets the pen: the scenario must say
    },
    "top right corner, open left": {
        "pen": {"x": 75.0, "y": 0.0, "entrance": "left"},
        "fences": [(HORIZONTAL, 25.0, 75.0, INF)],
        "entrance": (75.0, 12.5),
        "out": (-1.0, 0.0),
        "sheep": (0.0, 100.0, 50.0, 100.0),
    },
    "bottom left corner, open up": {
        "pen": {"x": 0.0, "y": 75.0, "entrance": "top"},
        "fences": [(VERTICAL, 25.0, 75.0, INF)],
        "entrance": (12.5, 75.0),
        "out": (0.0, -1.0),
        "sheep": (50.0, 100.0, 0.0, 100.0),
    },
}
# A sheep region that every pen above leaves clear.
CLEAR = {"x": [0.0, 30.0], "y": [30.0, 35.0]}


def pen_scenario(name: str, **data: Any):
    """The scenario of pen `name` (its sheep spawning in CLEAR if it has no default region)."""
    case = PENS[name]
    if case["sheep"] is None:
        data.setdefault("sheep", {})["spawn"] = CLEAR
    return make_scenario(pen=case["pen"], **data)


@pytest.mark.parametrize("name", PENS)
def test_inner_fences_entrance_and_default_sheep_region(name: str) -> None:
    case = PENS[name]
    scenario = pen_scenario(name)
    assert inner_fences(scenario).tolist() == [list(fence) for fence in case["fences"]]
    assert scenario.pen.entrance_midpoint == case["entrance"]
    c = world_constants(scenario)
    assert tuple(c[Constant.ENTRANCE_X : Constant.ENTRANCE_X + 2]) == case["entrance"]
    assert tuple(c[Constant.OUT_X : Constant.OUT_X + 2]) == case["out"]
    assert tuple(c[Constant.STEER_ANCHOR_X : Constant.STEER_ANCHOR_X + 2]) == case["entrance"]
    if case["sheep"] is not None:
        region = scenario.sheep_spawn
        assert (region.x.low, region.x.high, region.y.low, region.y.high) == case["sheep"]
    dogs = scenario.dog_spawn  # the pen itself
    pen = scenario.pen
    assert (dogs.x.low, dogs.x.high, dogs.y.low, dogs.y.high) == (pen.x, pen.x + 25.0, pen.y, pen.y + 25.0)


def test_the_papers_pen_gives_the_papers_sheep_region_and_fences() -> None:
    region = make_scenario().sheep_spawn
    assert (region.x.low, region.x.high, region.y.low, region.y.high) == (50.0, 100.0, 0.0, 100.0)
    assert make_scenario(pen={"entrance": "bottom"}) == make_scenario()


def test_fence_segments_run_corner_to_corner_or_to_the_field_fence() -> None:
    # the pymunk engine's fences: the field's four, then the pen's, infinite ends clamped to the field
    assert fence_segments(pen_scenario("left fence, open right"))[4:] == [
        ((0.0, 37.5), (25.0, 37.5)),
        ((0.0, 62.5), (25.0, 62.5)),
    ]
    assert fence_segments(pen_scenario("top right corner, open left"))[4:] == [((75.0, 25.0), (100.0, 25.0))]
    free = fence_segments(pen_scenario("free-standing, open up"))[4:]
    assert free == [((62.5, 37.5), (62.5, AFTER)), ((37.5, 37.5), (37.5, AFTER)), ((37.5, 62.5), (AFTER, 62.5))]


def moved(scenario, position: tuple, velocity: tuple, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """One agent's (position, velocity) after `move` in `scenario`."""
    positions, velocities = np.array([position], dtype=float), np.array([velocity], dtype=float)
    move(world_constants(scenario), fence_rows(scenario), positions, velocities, np.ones(1, dtype=np.bool_), rng(seed))
    return positions[0], velocities[0]


def test_a_fence_that_ends_on_the_field_fence_acts_beyond_it() -> None:
    # The left-fence pen's top side y = 37.5 ends on the left fence: a move from (0.2, 37) to
    # (-0.8, 38) crosses it at x = -0.3, outside the field, and is still stopped: y is reset
    # above it, then x back inside the field.
    scenario = pen_scenario("left fence, open right")
    for seed in range(50):
        (x, y), (vx, vy) = moved(scenario, (0.2, 37.0), (-1.0, 1.0), seed)
        assert 37.3 <= y < 37.5 and 0.0 <= x <= 0.2 and vx == vy == 0.0
    # The top-right pen's bottom side y = 25 ends on the right fence: likewise at x = 100.3.
    scenario = pen_scenario("top right corner, open left")
    (x, y), _ = moved(scenario, (99.8, 26.0), (1.0, -2.0))
    assert 25.0 < y <= 25.2 and 99.8 <= x <= 100.0


def test_a_free_standing_pen_s_fences_end_at_its_corners_and_close_them() -> None:
    scenario = pen_scenario("free-standing, open up")
    # through the corner point (62.5, 62.5) exactly: stopped by the right side, which reaches it
    (x, y), (vx, vy) = moved(scenario, (63.5, 63.5), (-2.0, -2.0))
    assert 62.5 < x <= 62.7 and y == 61.5 and vx == 0.0 and vy == -2.0
    # past the corners: crossing x = 62.5 below the pen (y > 62.5) and y = 62.5 right of it
    assert moved(scenario, (63.0, 64.0), (-1.0, 0.0))[0].tolist() == [62.0, 64.0]
    assert moved(scenario, (63.0, 63.0), (0.0, -1.0))[0].tolist() == [63.0, 62.0]
    # the open top: crossing x = 37.5 above the pen enters nothing; the entrance line lets sheep in
    assert moved(scenario, (37.0, 37.0), (1.0, 0.0))[0].tolist() == [38.0, 37.0]
    assert moved(scenario, (50.0, 37.0), (0.0, 1.0))[0].tolist() == [50.0, 38.0]
    # the bottom side from below, and the left side from outside
    (x, y), _ = moved(scenario, (50.0, 63.0), (0.0, -1.0))
    assert x == 50.0 and 62.5 < y <= 62.7
    (x, y), _ = moved(scenario, (37.0, 50.0), (1.0, 0.0))
    assert 37.3 <= x < 37.5 and y == 50.0


def test_a_move_out_through_a_shared_corner_is_stopped_by_both_sides() -> None:
    # From (62.3, 62.3) inside the free-standing pen by (1.5, 1.6) to (63.8, 63.9): the move
    # meets x = 62.5 at y = 62.3 + 0.2 / 1.5 * 1.6 = 62.513, past the right side's end, and
    # y = 62.5 at x = 62.3 + 0.2 / 1.6 * 1.5 = 62.4875, on the bottom side, which resets y to
    # 62.5 - U(0, 0.2). That leaves (63.8, 62.5 - u), beyond the right side's line: checked again,
    # the move from (62.3, 62.3) meets x = 62.5 at y <= 62.327, on the right side, and x is
    # reset too. The agent stays in the pen, at rest.
    scenario = pen_scenario("free-standing, open up")
    for seed in range(50):
        (x, y), (vx, vy) = moved(scenario, (62.3, 62.3), (1.5, 1.6), seed)
        assert 62.3 <= x < 62.5 and 62.3 <= y < 62.5 and vx == vy == 0.0


@pytest.mark.parametrize("name", PENS)
def test_capture_is_inside_the_pen_square(name: str) -> None:
    scenario = pen_scenario(name)
    pen = scenario.pen
    inside = [(pen.x + 1.0, pen.y + 1.0), (pen.x + 24.9, pen.y + 24.9), pen.centre]
    outside = [(pen.x - 0.1, pen.y + 1.0), (pen.x + 25.0, pen.y + 1.0), (pen.x + 1.0, pen.y + 25.0)]
    positions = np.array([*inside, *outside])
    velocities = np.ones_like(positions)
    free = np.ones(len(positions), dtype=np.bool_)
    captured_at = np.full(len(positions), -1)
    assert capture(world_constants(scenario), positions, velocities, free, captured_at, 3) == 3
    assert (positions[:3] == (pen.x, pen.y)).all() and free.tolist() == [False] * 3 + [True] * 3


@pytest.mark.parametrize("name", PENS)
def test_the_steering_point_is_beyond_the_sheep_from_the_entrance(name: str) -> None:
    scenario = pen_scenario(name, features=["position", "nearest_free_sheep", "steering_point"])
    ex, ey = PENS[name]["entrance"]
    sheep = np.array([[ex + (30.0 if ex <= 70.0 else -30.0), ey + (40.0 if ey <= 60.0 else -40.0)]])
    out = np.empty(build_world(scenario).feature_count)
    dog_features(
        world_constants(scenario), 0, np.array([[5.0, 5.0]]), sheep, np.ones(1, dtype=np.bool_), NO_MEMORY, out
    )
    index = feature_index(scenario)
    steer = out[[index["steer_x"], index["steer_y"]]]
    # 10 beyond the sheep on the ray from the entrance: (30, +-40) / 50 * 10
    expected = sheep[0] + (sheep[0] - (ex, ey)) / 5.0
    np.testing.assert_allclose(steer, expected, rtol=1e-15)


# (flock's centre G not in front of the entrance, the goal entrance_depth = 10 out of it;
# G in front of it, within funnel * 25 / 2 = 5 of the entrance's midpoint along its line)
DRIVES = {
    "paper": ((61.0, 50.0), (12.5, 35.0), (14.0, 50.0)),
    "left fence, open right": ((61.0, 80.0), (35.0, 50.0), (61.0, 53.0)),
    "top fence, open down": ((20.0, 60.0), (50.0, 35.0), (46.0, 60.0)),
    "free-standing, open up": ((20.0, 15.0), (50.0, 27.5), (53.0, 15.0)),
    "top right corner, open left": ((40.0, 60.0), (65.0, 12.5), (40.0, 16.0)),
    "bottom left corner, open up": ((60.0, 40.0), (12.5, 65.0), (10.0, 40.0)),
}


@pytest.mark.parametrize("name", DRIVES)
def test_strombom_drives_to_the_point_out_of_the_entrance_then_into_the_pen(name: str) -> None:
    scenario = pen_scenario(name)
    (gx, gy), goal, (fx, fy) = DRIVES[name]
    for centre, towards in (((gx, gy), goal), ((fx, fy), scenario.pen.centre)):
        sheep = [[centre[0] - 1.0, centre[1]], [centre[0] + 1.0, centre[1]]]
        dog = [[99.0, 1.0]] if name != "top right corner, open left" else [[1.0, 99.0]]
        mode, target = target_of(dog, sheep, scenario=scenario)
        away = np.array(centre) - np.array(towards)
        expected = np.array(centre) + 0.75 * R_A * math.sqrt(2) * away / np.linalg.norm(away)
        assert mode == DRIVE
        np.testing.assert_allclose(target, np.clip(expected, 1.0, 99.0), rtol=1e-12)


def test_strombom_drives_a_flock_behind_a_free_standing_pen_round_its_side() -> None:
    # G = (85, 50) is behind the entrance's line y = 37.5 and 35 to its right: the goal is
    # 10 out of the entrance's right end and 10 beyond the pen's side, (50 + 12.5 + 10, 27.5).
    scenario = pen_scenario("free-standing, open up")
    mode, target = target_of([[99.0, 99.0]], [[84.0, 50.0], [86.0, 50.0]], scenario=scenario)
    away = np.array([85.0, 50.0]) - (72.5, 27.5)
    assert mode == DRIVE
    np.testing.assert_allclose(target, (85.0, 50.0) + 0.75 * R_A * math.sqrt(2) * away / np.linalg.norm(away))


def test_a_strombom_dog_goes_round_a_free_standing_pen_not_through_it() -> None:
    # The flock in front of the entrance is driven to the pen's centre, so the dog's target is
    # above it, (50, 15 - 0.75 R_A sqrt 2); from (50, 95) the way crosses the pen, so the dog
    # aims at a corner of the pen grown by 2 that it sees: (35.5, 64.5) and (64.5, 64.5) make
    # equal ways, and the first of them is taken.
    scenario = pen_scenario("free-standing, open up")
    sheep = [[49.0, 15.0], [51.0, 15.0]]
    assert target_of([[50.0, 95.0]], sheep, scenario=scenario)[1].tolist() == [35.5, 64.5]
    straight = target_of([[50.0, 95.0]], sheep, scenario=scenario.with_overrides(**{"strombom.detour": False}))[1]
    np.testing.assert_allclose(straight, (50.0, 15.0 - 0.75 * R_A * math.sqrt(2)))


# A dog whose way to its target (behind a flock in front of the entrance) crosses the pen.
CROSSING = {
    "paper": ((30.0, 5.0), (12.5, 45.0)),
    "left fence, open right": ((5.0, 30.0), (45.0, 50.0)),
    "free-standing, open up": ((50.0, 95.0), (50.0, 15.0)),
}


@pytest.mark.parametrize(
    ("name", "detours"), [("paper", False), ("left fence, open right", False), ("free-standing, open up", True)]
)
def test_strombom_detours_by_default_round_a_free_standing_pen_only(name: str, detours: bool) -> None:
    dog, (gx, gy) = CROSSING[name]
    sheep = [[gx - 1.0, gy], [gx + 1.0, gy]]
    scenario = pen_scenario(name)
    on, off = (
        target_of([list(dog)], sheep, scenario=scenario.with_overrides(**{"strombom.detour": value}))[1]
        for value in (True, False)
    )
    assert not np.array_equal(on, off)
    assert np.array_equal(target_of([list(dog)], sheep, scenario=scenario)[1], on if detours else off)


@pytest.mark.parametrize(
    ("name", "dog", "expected"),
    [
        ("paper", (10.0, 10.0), (None, 26.0)),
        ("left fence, open right", (10.0, 50.0), (26.0, None)),
        ("free-standing, open up", (50.0, 50.0), (None, 36.5)),
        ("top right corner, open left", (90.0, 10.0), (74.0, None)),
    ],
)
def test_a_strombom_dog_in_the_pen_leaves_through_the_entrance(name: str, dog: tuple, expected: tuple) -> None:
    scenario = pen_scenario(name)
    pen = scenario.pen
    _, target = target_of([list(dog)], [[5.0, 97.0], [7.0, 97.0]], scenario=scenario)
    for axis, value in enumerate(expected):
        if value is None:  # along the entrance's line: held inside it
            low = (pen.x, pen.y)[axis] + 1.0
            assert low <= target[axis] <= low + 23.0
        else:
            assert target[axis] == value


def pushed(name: str, side: str, engine: str) -> tuple[int, float]:
    """A sheep 5.5 out of the pen's side `side` (`entrance` or a fenced side), a dog that
    never moves 10 further out, for 40 steps: (sheep captured, the sheep's least distance
    into the pen across that side)."""
    scenario = pen_scenario(name)
    pen = scenario.pen
    if side == "entrance":
        (mx, my), (ox, oy) = pen.entrance_midpoint, pen.outward
    else:
        ox, oy = {"left": (-1.0, 0.0), "right": (1.0, 0.0), "top": (0.0, -1.0), "bottom": (0.0, 1.0)}[side]
        (cx, cy), half = pen.centre, pen.size / 2.0
        mx, my = cx + ox * half, cy + oy * half
    at = lambda d: {"x": [mx + ox * d, mx + ox * d], "y": [my + oy * d, my + oy * d]}  # noqa: E731
    world = scenario.with_overrides(
        **{"sheep.count": 1, "sheep.spawn": at(5.5), "dogs.spawn": at(15.5), "simulation.steps": 40}
    )
    result = run_episodes(world, program_from_text("pair(0.0, 0.0)", world), 1, engine=engine, trajectories=True)
    assert result.trajectories is not None
    track = result.trajectories.sheep[0, :, 0]
    captured = int(result.captured[0])
    free_track = track[: int(result.trajectories.captured_at[0, 0])] if captured else track
    depth = ((free_track - (mx, my)) @ np.array([ox, oy])).min()
    return captured, depth


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
@pytest.mark.parametrize(
    ("name", "fenced"),
    [
        ("left fence, open right", "top"),
        ("top fence, open down", "left"),
        ("free-standing, open up", "bottom"),
        ("top right corner, open left", "bottom"),
        ("bottom left corner, open up", "right"),
    ],
)
def test_sheep_go_in_through_the_entrance_and_not_through_a_fence(name: str, fenced: str, engine: str) -> None:
    captured, _ = pushed(name, "entrance", engine)
    assert captured == 1
    captured, depth = pushed(name, fenced, engine)
    assert captured == 0 and depth > 0.0  # held on its side of the fence


@pytest.mark.parametrize("name", ["left fence, open right", "free-standing, open up", "top right corner, open left"])
def test_strombom_herds_every_pen(name: str) -> None:
    scenario = pen_scenario(name, sheep={"count": 10}, simulation={"steps": 300})
    if PENS[name]["sheep"] is None:
        scenario = scenario.with_overrides(**{"sheep.spawn": {"x": [0.0, 100.0], "y": [0.0, 25.0]}})  # before it
    result = run_episodes(scenario, load_controller("strombom", scenario), 20)
    assert result.captured.mean() / 10 > 0.1


def test_simple_dog_in_a_reflection_of_the_papers_world_herds_as_in_the_papers() -> None:
    # The top-right pen open left, sheep in the bottom half, is the paper's world reflected
    # in the line y = 100 - x: simple-dog, read in its canonical frame, does as well there.
    mirrored = pen_scenario("top right corner, open left")
    ours = run_episodes(mirrored, load_controller("simple-dog", mirrored), 300).captured.mean() / 20
    paper = run_episodes(make_scenario(), load_controller("simple-dog", make_scenario()), 300).captured.mean() / 20
    assert abs(ours - paper) < 0.06 and ours > 0.5


def test_simple_dog_reads_other_pens_in_a_rotated_frame() -> None:
    # the pen on the left fence, open right: canonical X = y, Y = x, so the entrance line is
    # x = 25 and the pen's far side y = 62.5; the force comes back with its axes swapped
    text = simple_dog_text(pen_scenario("left fence, open right"))
    assert text.startswith("pair(qif(dog_y, 62.5, qif(dog_x, 25.0, 2.0,")
    # the top-right pen open left: X = y, Y = 100 - x, and the force's x is negated
    text = simple_dog_text(pen_scenario("top right corner, open left"))
    assert text.startswith("pair(neg(qif(dog_y, 25.0, qif(sub(100.0, dog_x), 25.0, 2.0,")


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"pen": {"entrance": "top"}}, "pen.entrance: the pen's top side lies on the field's fence"),
        ({"pen": {"entrance": "left"}}, "pen.entrance: the pen's left side lies on the field's fence"),
        ({"pen": {"x": 75.0, "entrance": "right"}}, "pen.entrance: the pen's right side lies on the field's fence"),
        ({"pen": {"y": 75.0}}, "pen.entrance: the pen's bottom side lies on the field's fence"),
        ({"pen": {"entrance": "front"}}, "pen.entrance: must be 'bottom', 'top', 'left' or 'right'"),
        ({"pen": {"x": 80.0, "entrance": "left"}}, "pen: must lie inside the field"),
        (
            {"pen": {"x": 37.5, "y": 37.5, "entrance": "top"}},
            "sheep.spawn: the pen meets both halves of the field either way",
        ),
        (
            {"pen": {"x": 37.5, "y": 37.5}, "sheep": {"spawn": {"x": [40, 50], "y": [40, 50]}}},
            "sheep.spawn: sheep must not spawn inside the pen",
        ),
    ],
)
def test_bad_pens_are_refused_in_one_line_naming_the_key(data: dict, message: str) -> None:
    assert message in rejection(data)


@pytest.mark.parametrize("dogs", ["one_dog", "three_dogs"])
def test_the_shipped_corner_pen_is_the_papers_world(dogs: str) -> None:
    corner = load_scenario(SCENARIOS / "future" / "pens" / f"corner_{dogs}.yaml")
    paper = load_scenario(SCENARIOS / "paper" / f"{dogs}.yaml")
    assert corner.with_overrides(name=paper.name) == paper


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        ("pen: {entrance: top}\n", "pen.entrance: the pen's top side lies on the field's fence"),
        ("dogs: {vision: -1}\n", "dogs.vision: must be > 0"),
        ("dogs: {vision: .inf}\n", "dogs.vision: must be a finite number"),
    ],
)
def test_the_commands_refuse_a_bad_pen_or_vision_in_one_line_with_status_2(
    tmp_path: Path, content: str, expected: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(content, encoding="utf-8")
    with pytest.raises(SystemExit) as caught:
        run_command(evaluate_main, [str(path), "--controller", "strombom", "--episodes", "1"])
    assert caught.value.code == EXIT_USAGE
    err = capsys.readouterr().err
    assert err.startswith(f"error: {path}: {expected}") and err.count("\n") == 1, err
