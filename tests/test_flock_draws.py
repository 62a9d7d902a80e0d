"""`sheep.count: [low, high]` (docs/world.md#flock-size): a flock size drawn per episode from
its own stream, after the spawn and the vision draw; the episode's sheep are the first rows of
the spawn, every fraction is of the episode's own flock, in both engines, the stepped batch and
the environments; recordings draw each episode's own flock; bad ranges refused naming the key."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from helpers import make_scenario
from test_env import ProgramPolicy, play

from shepherd_pymunk import run_episodes
from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.episodes import ABSENT, NEVER
from shepherd_pymunk.learning.env import HerdingEnv, HerdingVectorEnv
from shepherd_pymunk.pictures.recording import record_episodes
from shepherd_pymunk.pictures.render import frame_image
from shepherd_pymunk.scenario.schema import ScenarioError
from shepherd_pymunk.world.geometry import Constant, build_world
from shepherd_pymunk.world.rng import uniform
from shepherd_pymunk.world.rules import episode_constants

SHORT = {"simulation": {"steps": 150}}
DRAWN = {**SHORT, "sheep": {"count": [4, 12]}}


def test_an_episode_draws_its_flock_after_its_radius_from_its_own_stream() -> None:
    row = build_world(make_scenario(sheep={"count": [5, 9]}, dogs={"vision": [10.0, 30.0]})).constants
    stream = np.array([1234], dtype=np.uint64)
    drawn = np.empty_like(row)
    episode_constants(row, stream.copy(), drawn)
    radius = uniform(stream, 10.0, 30.0)
    assert drawn[Constant.VISION2] == radius * radius
    assert drawn[Constant.FLOCK] == math.floor(uniform(stream, 5.0, 10.0))  # floor(u), u in [5, 9 + 1)
    assert row[Constant.FLOCK] == 9.0  # the pen's own row keeps the top: what the arrays hold
    fixed = build_world(make_scenario(sheep={"count": [7, 7]})).constants
    untouched = np.array([1234], dtype=np.uint64)
    episode_constants(fixed, untouched, drawn)
    assert (drawn == fixed).all() and untouched[0] == 1234 and fixed[Constant.FLOCK] == 7.0


def test_a_range_of_one_count_is_that_count_episode_for_episode() -> None:
    point, count = make_scenario(**SHORT, sheep={"count": [8, 8]}), make_scenario(**SHORT, sheep={"count": 8})
    a = run_episodes(point, load_controller("strombom", point), 40, seed=2)
    b = run_episodes(count, load_controller("strombom", count), 40, seed=2)
    assert a.captured.tolist() == b.captured.tolist() and (a.flocks == 8).all()
    assert (a.captured_at == b.captured_at).all()


def test_the_flocks_drawn_cover_the_range_uniformly() -> None:
    scenario = make_scenario(simulation={"steps": 1}, sheep={"count": [4, 12]})
    flocks = run_episodes(scenario, load_controller("strombom", scenario), 2700, seed=5).flocks
    counts = np.bincount(flocks, minlength=13)[4:]
    assert flocks.min() == 4 and flocks.max() == 12 and counts.sum() == 2700
    expected = 2700 / 9
    chi2 = float(((counts - expected) ** 2 / expected).sum())
    assert chi2 < 26.1  # the 0.001 tail of chi-square with 8 degrees of freedom


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
def test_an_episode_s_sheep_are_the_first_rows_of_the_spawn_and_the_rest_are_absent(engine: str) -> None:
    drawn, top = make_scenario(**DRAWN), make_scenario(**SHORT, sheep={"count": 12})
    dog = load_controller("strombom", drawn)
    a = run_episodes(drawn, dog, 6, seed=11, engine=engine, trajectories=True)
    b = run_episodes(top, dog, 6, seed=11, engine=engine, trajectories=True)
    assert len(set(a.flocks.tolist())) > 1
    for e, n in enumerate(a.flocks.tolist()):
        assert (a.trajectories.sheep[e, 0] == b.trajectories.sheep[e, 0]).all()  # the same spawn
        assert (a.trajectories.captured_at[e, n:] == ABSENT).all()
        assert (a.trajectories.captured_at[e, :n] != ABSENT).all()
        assert (a.trajectories.sheep[e, :, n:] == a.trajectories.sheep[e, :1, n:]).all()  # never move
        assert not a.trajectories.free(e, 0)[n:].any() and a.trajectories.free(e, 0)[:n].all()
        assert a.trajectories.one(e).sheep.shape[2] == n and a.trajectories.one(e).flock(0) == n
    assert (a.fractions == a.captured / a.flocks).all() and (a.captured <= a.flocks).all()


def test_fractions_are_of_each_episode_s_own_flock() -> None:
    """Strömbom pens small flocks whole: the fraction is 1 there, not n / 12."""
    scenario = make_scenario(simulation={"steps": 600}, sheep={"count": [2, 12]})
    result = run_episodes(scenario, load_controller("strombom", scenario), 60, seed=3)
    whole = result.captured == result.flocks
    assert whole.any() and (result.fractions[whole] == 1.0).all()
    assert (result.flocks[whole] < 12).any()


def test_the_engines_agree_with_flocks_drawn() -> None:
    scenario = make_scenario(**DRAWN)
    dog = load_controller("strombom", scenario)
    kernel = run_episodes(scenario, dog, 400, seed=3)
    pymunk = run_episodes(scenario, dog, 200, seed=3, engine="pymunk")
    assert (kernel.flocks[:200] == pymunk.flocks).all()  # the same draws
    assert abs(kernel.mean - pymunk.mean) <= 4.0 * math.hypot(kernel.sem, pymunk.sem)


def test_the_environments_play_the_kernel_s_episodes_with_flocks_drawn() -> None:
    scenario = make_scenario(**DRAWN)
    program = load_controller("simple-dog", scenario)
    policy = ProgramPolicy(program, scenario)
    expected = run_episodes(scenario, program, 4, seed=6)
    assert len(set(expected.flocks.tolist())) > 1
    for engine, episodes in (("kernel", 4), ("pymunk", 2)):
        captured, returns = play(HerdingEnv(scenario, engine=engine), policy, 6, episodes)
        on_engine = run_episodes(scenario, program, episodes, seed=6, engine=engine)
        assert captured == on_engine.captured.tolist()
        assert returns == pytest.approx(on_engine.fractions.tolist(), abs=1e-12)  # of each episode's own flock
    state = HerdingEnv(scenario, observation="state")
    observation, _ = state.reset(seed=6)
    assert observation["sheep"].shape == (12, 2) and observation["captured"].shape == (12,)
    assert observation["captured"].sum() == 12 - expected.flocks[0]  # rows past the flock: never free
    vector = HerdingVectorEnv(4, scenario)
    observation, _ = vector.reset(seed=6)
    first: dict[int, tuple[int, float]] = {}
    totals = np.zeros(4)
    for _ in range(scenario.simulation.steps):
        observation, reward, terminated, truncated, infos = vector.step(np.stack([policy(o) for o in observation]))
        totals += np.where([e in first for e in range(4)], 0.0, reward)
        for e in np.flatnonzero(terminated | truncated):
            first.setdefault(int(e), (int(infos["captured"][e]), float(totals[e])))
    assert [first[e][0] for e in range(4)] == expected.captured.tolist()
    assert [first[e][1] for e in range(4)] == pytest.approx(expected.fractions.tolist(), abs=1e-12)


def test_recordings_and_renders_draw_each_episode_s_own_flock(tmp_path) -> None:
    from test_recording import read_rrd, temporal

    scenario = make_scenario(**DRAWN)
    result = run_episodes(scenario, load_controller("strombom", scenario), 3, seed=8, trajectories=True)
    assert len(set(result.flocks.tolist())) > 1
    chunks = read_rrd(record_episodes(scenario, result.trajectories, tmp_path / "drawn.rrd", title="drawn"))
    for e, n in enumerate(result.flocks.tolist()):
        _, positions = temporal(chunks, f"/episode/{e}/sheep", "Points2D:positions")
        assert len(positions[0]) == n  # its own flock, not the range's top
        _, status = temporal(chunks, f"/episode/{e}/status", "Points2D:labels")
        assert status[-1][0].endswith(f"(episode ends with {result.captured[e]} / {n})")
    image = frame_image(scenario, result.trajectories, episode=1, frame=0)
    assert image.shape == (600, 600, 3)
    world = scenario.drawn(result.trajectories.pen(1), int(result.flocks[1]))
    assert world.sheep.count_range == (result.flocks[1], result.flocks[1])
    assert (result.trajectories.captured_at[result.trajectories.captured_at < 0] != 0).all()
    assert {NEVER, ABSENT} >= set(result.trajectories.captured_at[result.trajectories.captured_at < 0].tolist())


@pytest.mark.parametrize(
    ("count", "message"),
    [
        ([12, 4], "<test>: sheep.count: the range [12, 4] is reversed"),
        ([0, 10], "<test>: sheep.count: a count or [low, high], each a whole number from 1 to 10000 (got [0, 10])"),
        ([4.5, 10], "<test>: sheep.count: a count or [low, high], each a whole number from 1 to 10000"),
        ([4], "<test>: sheep.count: a count or [low, high], each a whole number from 1 to 10000 (got [4])"),
        ([4, 10_001], "<test>: sheep.count: a count or [low, high], each a whole number from 1 to 10000"),
        ([True, 10], "<test>: sheep.count: a count or [low, high], each a whole number from 1 to 10000"),
        (0, "<test>: sheep.count: must be >= 1"),
        (10_001, "<test>: sheep.count: must be <= 10000"),
        ("many", "<test>: sheep.count: must be a valid integer (got 'many')"),
        (True, "<test>: sheep.count: must be a valid integer (got True)"),
    ],
)
def test_a_bad_flock_size_is_refused_naming_the_key(count: object, message: str) -> None:
    with pytest.raises(ScenarioError, match="^" + re.escape(message)):
        make_scenario(sheep={"count": count})


def test_a_scenario_drawing_its_flock_and_sight_takes_overrides() -> None:
    """A validated scenario holds its ranges as tuples; re-validating it (with_overrides) keeps them."""
    scenario = make_scenario(sheep={"count": [4, 12]}, dogs={"vision": [10.0, 30.0]})
    changed = scenario.with_overrides(**{"gp.population": 10})
    assert changed.sheep.count == (4, 12) and changed.dogs.vision == (10.0, 30.0) and changed.gp.population == 10
