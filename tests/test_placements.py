"""pen.placements: a pen drawn per episode from the episode's own stream
(docs/world.md#placements): the draw, each pen's constants, fences and spawn regions, the
`pen` feature group, both engines, and the refusals."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import NO_MEMORY, make_scenario, rng
from matplotlib.colors import to_rgb
from test_env import ProgramPolicy, play
from test_scenario import rejection

from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.controllers.program import ProgramError
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.engines.step import start_episode
from shepherd_pymunk.learning.env import HerdingEnv, HerdingVectorEnv
from shepherd_pymunk.pictures.recording import drawn_sheep
from shepherd_pymunk.pictures.render import PEN, frame_image
from shepherd_pymunk.scenario import parse_scenario
from shepherd_pymunk.scenario.features import feature_index
from shepherd_pymunk.world.geometry import Constant, build_world, world_constants
from shepherd_pymunk.world.rng import episode_seeds, uniform
from shepherd_pymunk.world.rules import dog_features, draw_world

# the paper's corner; the middle of the left fence, open right; the top-right corner, open left
PLACED = [{"x": 0.0, "y": 0.0}, {"x": 0.0, "y": 37.5, "entrance": "right"}, {"x": 75.0, "y": 0.0, "entrance": "left"}]
SCENARIO = make_scenario(pen={"placements": PLACED}, simulation={"steps": 120})
# each pen's (x, y), entrance midpoint, sheep's default region (the half clear of it)
EXPECTED = [
    ((0.0, 0.0), (12.5, 25.0), (50.0, 100.0, 0.0, 100.0)),
    ((0.0, 37.5), (25.0, 50.0), (50.0, 100.0, 0.0, 100.0)),
    ((75.0, 0.0), (75.0, 12.5), (0.0, 100.0, 50.0, 100.0)),
]


def test_each_pen_has_its_own_constants_fences_and_regions() -> None:
    world = build_world(SCENARIO)
    assert world.pen_constants.shape[0] == 3 and (world.pen_constants[:, Constant.PLACEMENTS] == 3).all()
    assert world.pen_fence_starts.tolist() == [0, 1, 3, 4]
    # each row: the normal, the direction along, the line and the extent (x = 25: n = (1, 0))
    assert world.pen_fences[:, :7].tolist() == [
        [1.0, 0.0, 0.0, 1.0, 25.0, -np.inf, 25.0],
        [0.0, 1.0, 1.0, 0.0, 37.5, -np.inf, 25.0],
        [0.0, 1.0, 1.0, 0.0, 62.5, -np.inf, 25.0],
        [0.0, 1.0, 1.0, 0.0, 25.0, 75.0, np.inf],
    ]
    for row, (corner, entrance, sheep) in zip(world.pen_constants, EXPECTED, strict=True):
        assert tuple(row[Constant.PEN_X : Constant.PEN_X + 2]) == corner
        assert tuple(row[Constant.STEER_ANCHOR_X : Constant.STEER_ANCHOR_X + 2]) == entrance
        assert tuple(row[Constant.SHEEP_X0 : Constant.SHEEP_X0 + 4]) == sheep
        assert tuple(row[Constant.DOG_X0 : Constant.DOG_X0 + 4]) == (
            corner[0],
            corner[0] + 25,
            corner[1],
            corner[1] + 25,
        )
    assert world_constants(make_scenario())[Constant.PLACEMENTS] == 0  # the paper's: no draw


def test_the_pen_is_the_streams_first_draw_and_uniform() -> None:
    c = build_world(SCENARIO).constants
    seeds = episode_seeds(0, 3000)
    drawn = [draw_world(c, rng(int(seed))) for seed in seeds]
    assert drawn[:50] == [int(uniform(rng(int(seed)), 0.0, 3.0)) for seed in seeds[:50]]
    assert np.bincount(drawn).tolist() == pytest.approx([1000, 1000, 1000], abs=90)
    state = rng(5)
    assert draw_world(world_constants(make_scenario()), state) == 0 and state[0] == 5  # no draw without placements


@pytest.mark.parametrize("scenario", [SCENARIO, make_scenario()], ids=["placements", "one pen"])
def test_an_episode_starts_with_its_pen_then_two_draws_a_dog_and_four_a_sheep(scenario) -> None:
    world = build_world(scenario)
    seed = np.uint64(2**63 + 12345)
    rng_state, free = np.empty(1, dtype=np.uint64), np.zeros(world.sheep, dtype=np.bool_)
    sheep, sheep_velocity = np.empty((world.sheep, 2)), np.empty((world.sheep, 2))
    dogs, dog_velocity = np.full((world.dogs, 2), np.nan), np.full((world.dogs, 2), np.nan)
    pen = start_episode(world.pen_constants, seed, rng_state, sheep, sheep_velocity, dogs, dog_velocity, free)
    assert pen == draw_world(world.constants, rng(int(seed)))
    # SplitMix64 adds its constant once a draw: the pen's (with placements), then x, y of
    # each dog and x, y, vx, vy of each sheep.
    draws = (scenario.pen.placements is not None) + 2 * world.dogs + 4 * world.sheep
    assert int(rng_state[0]) == (int(seed) + draws * 0x9E3779B97F4A7C15) % 2**64
    c = world.pen_constants[pen]
    x0, x1, y0, y1 = c[Constant.DOG_X0 : Constant.DOG_X0 + 4]
    assert ((dogs >= (x0, y0)) & (dogs < (x1, y1))).all() and (dog_velocity == 0.0).all()
    x0, x1, y0, y1 = c[Constant.SHEEP_X0 : Constant.SHEEP_X0 + 4]
    assert ((sheep >= (x0, y0)) & (sheep < (x1, y1))).all()
    assert (np.abs(sheep_velocity) <= c[Constant.V_SHEEP] / 2).all() and free.all()


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
def test_each_episode_runs_in_the_pen_it_drew(engine: str) -> None:
    episodes = 9 if engine == "kernel" else 6
    longer = SCENARIO.with_overrides(**{"simulation.steps": 400})
    result = run_episodes(longer, load_controller("strombom", longer), episodes, engine=engine, trajectories=True)
    tr = result.trajectories
    assert tr is not None
    c = build_world(SCENARIO).constants
    seen = set()
    for e, seed in enumerate(episode_seeds(SCENARIO.seed, episodes)):
        pen = draw_world(c, rng(int(seed)))
        seen.add(pen)
        (x, y), _, (sx0, sx1, sy0, sy1) = EXPECTED[pen]
        dogs, sheep = tr.dogs[e, 0], tr.sheep[e, 0]
        assert ((dogs >= (x, y)) & (dogs <= (x + 25, y + 25))).all()  # the dogs start in the pen drawn
        assert ((sheep >= (sx0, sy0)) & (sheep <= (sx1, sy1))).all()  # the sheep in its clear half
        captured = tr.captured_at[e] >= 0
        assert (tr.sheep[e, -1, captured] == (x, y)).all()  # captured at that pen's corner
        assert tr.pen(e) == pen  # the trajectories say which
    assert len(seen) >= 2
    assert result.captured.sum() > 0


def test_recordings_and_renders_draw_the_pen_each_episode_drew(tmp_path) -> None:
    longer = SCENARIO.with_overrides(**{"simulation.steps": 400})
    tr = run_episodes(longer, load_controller("strombom", longer), 9, trajectories=True).trajectories
    assert tr is not None
    for e in range(9):
        x, y = EXPECTED[tr.pen(e)][0]
        drawn = drawn_sheep(longer.placed(tr.pen(e)), tr, e)[-1, tr.captured_at[e] >= 0]
        assert ((drawn > (x, y)) & (drawn < (x + 25, y + 25))).all()  # in the slots of that pen
        image = frame_image(longer, tr, episode=e, size=(200, 200))
        pen_colour = np.abs(image - np.array(to_rgb(PEN)) * 255).max(axis=-1) <= 2
        rows, columns = np.nonzero(pen_colour)
        # the pen's patch lies where the pen drawn stands: right for x = 75, low for y = 37.5
        assert (columns.mean() > 100) == (x > 50) and (rows.mean() > 70) == (y > 30)


def test_the_pen_group_gives_the_entrance_and_the_way_in() -> None:
    scenario = make_scenario(pen={"placements": PLACED}, features=["position", "pen"], feature_frame="relative")
    world = build_world(scenario)
    index = feature_index(scenario)
    out = np.empty(world.feature_count)
    into = [(0.0, -1.0), (-1.0, 0.0), (1.0, 0.0)]
    for row, (_, (ex, ey), _), way in zip(world.pen_constants, EXPECTED, into, strict=True):
        dog_features(row, 0, np.array([[40.0, 30.0]]), np.array([[60.0, 60.0]]), np.array([True]), NO_MEMORY, out)
        values = [out[index[name]] for name in ("pen_x", "pen_y", "into_x", "into_y")]
        assert values == [ex - 40.0, ey - 30.0, *way]  # the entrance from the dog; the way in absolute
    assert scenario.feature_names() == ["dog_x", "dog_y", "pen_x", "pen_y", "into_x", "into_y"]


def test_a_scenario_with_placements_resolves_and_reloads() -> None:
    again = parse_scenario(SCENARIO.resolved())
    assert again == SCENARIO
    assert SCENARIO.with_overrides(**{"sheep.count": 5}).pen == SCENARIO.pen


@pytest.mark.parametrize(("engine", "episodes"), [("kernel", 6), ("pymunk", 2)])
def test_the_environments_run_each_episode_in_the_pen_it_drew(engine: str, episodes: int) -> None:
    scenario = SCENARIO.with_overrides(
        features=["position", "nearest_free_sheep", "steering_point", "pen"], feature_frame="relative"
    )
    program = program_from_text("pair(add(steer_x, mul(into_x, 0.5)), add(steer_y, mul(into_y, 0.5)))", scenario)
    env = HerdingEnv(scenario, engine=engine, observation="features")
    index = {name: i for i, name in enumerate(scenario.feature_names())}
    for e, seed in enumerate(episode_seeds(3, episodes)):
        observation, _ = env.reset(seed=3 if e == 0 else None)
        _, (ex, ey), _ = EXPECTED[draw_world(build_world(scenario).constants, rng(int(seed)))]
        dog = observation[0, [index["dog_x"], index["dog_y"]]]
        assert (observation[0, [index["pen_x"], index["pen_y"]]] + dog).tolist() == pytest.approx([ex, ey])
    captured, _ = play(env, ProgramPolicy(program, scenario), 3, episodes)  # the engine's episodes, draw for draw
    assert captured == run_episodes(scenario, program, episodes, seed=3, engine=engine).captured.tolist()
    vector = HerdingVectorEnv(3, scenario)
    vector.reset(seed=3)
    assert vector.batch.pen.tolist() == [
        draw_world(build_world(scenario).constants, rng(int(s))) for s in episode_seeds(3, 3)
    ]


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"pen": {"x": 10.0, "placements": PLACED}}, "pen.placements: give either placements or x, y, size"),
        ({"pen": {"placements": []}}, "pen.placements: List should have at least 1 item"),
        ({"pen": {"placements": [*PLACED, {"x": 90.0}]}}, "pen.placements.3: must lie inside the field"),
        ({"pen": {"placements": [{"entrance": "top"}]}}, "pen.placements.0.entrance: the pen's top side lies on"),
        ({"pen": {"placements": [*PLACED, {"x": 10.0, "y": 50.0}]}}, "pen.placements.3: overlaps pen.placements.1"),
        (
            {"pen": {"placements": PLACED}, "sheep": {"spawn": {"x": [30, 100], "y": [0, 100]}}},
            "sheep.spawn: sheep must not spawn inside pen.placements.2",
        ),
        (
            {"pen": {"placements": [*PLACED, {"x": 37.5, "y": 37.5, "entrance": "top"}]}},
            "sheep.spawn: pen.placements.3 meets both halves of the field",
        ),
        ({"pen": {"placements": [{"size": -1.0}]}}, "pen.placements.0.size: must be > 0"),
    ],
)
def test_bad_placements_are_refused_in_one_line_naming_the_key(data: dict, message: str) -> None:
    assert message in rejection(data)


def test_simple_dog_is_refused_with_placements_in_one_line() -> None:
    with pytest.raises(ProgramError, match=r"^simple-dog: written for one pen, it cannot follow pen.placements"):
        load_controller("simple-dog", SCENARIO)
