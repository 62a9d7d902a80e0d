"""`dogs.vision: [low, high]` (docs/world.md#vision): a radius drawn per episode from its own
stream, after the spawn, the same in both engines and the environments; a range of one
point is that radius; bad ranges refused naming the key."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from helpers import make_scenario

from shepherd_pymunk import run_episodes
from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.simulate import drawn_visions
from shepherd_pymunk.scenario.schema import ScenarioError
from shepherd_pymunk.world.geometry import Constant, build_world
from shepherd_pymunk.world.rng import uniform
from shepherd_pymunk.world.rules import episode_constants

SMALL = {"simulation": {"steps": 120}, "sheep": {"count": 8}}


def test_an_episode_draws_its_radius_after_the_spawn_from_its_own_stream() -> None:
    row = build_world(make_scenario(dogs={"vision": [10.0, 30.0]})).constants
    stream = np.array([99], dtype=np.uint64)
    drawn = np.empty_like(row)
    episode_constants(row, stream.copy(), drawn)
    expected = uniform(stream, 10.0, 30.0)
    assert drawn[Constant.VISION2] == expected * expected
    assert row[Constant.VISION2] == 100.0  # the pen's own row is not touched
    fixed = build_world(make_scenario(dogs={"vision": [20.0, 20.0]})).constants
    untouched = np.array([99], dtype=np.uint64)
    episode_constants(fixed, untouched, drawn)
    assert (drawn == fixed).all() and untouched[0] == 99  # nothing drawn
    assert fixed[Constant.VISION2] == 400.0


def test_a_range_of_one_point_is_that_radius_episode_for_episode() -> None:
    point, radius = make_scenario(**SMALL, dogs={"vision": [20.0, 20.0]}), make_scenario(**SMALL, dogs={"vision": 20.0})
    for scenario_a, scenario_b in ((point, radius),):
        a = run_episodes(scenario_a, load_controller("strombom", scenario_a), 30, seed=2)
        b = run_episodes(scenario_b, load_controller("strombom", scenario_b), 30, seed=2)
        assert a.captured.tolist() == b.captured.tolist()


def test_the_radii_drawn_spread_over_the_range_and_drive_what_the_dogs_see() -> None:
    scenario = make_scenario(**SMALL, dogs={"vision": [5.0, 60.0]})
    radii = drawn_visions(scenario, np.arange(400, dtype=np.uint64) + 1)
    assert radii.min() >= 5.0 and radii.max() < 60.0
    assert abs(radii.mean() - 32.5) < 3 * (55.0 / math.sqrt(12)) / math.sqrt(400)  # uniform's mean
    # Strömbom with the range herds between its two ends' worlds (measured: 0.067, 0.124, 0.231)
    scores = {}
    for name, vision in (("low", 10.0), ("range", [10.0, 50.0]), ("high", 50.0)):
        world = make_scenario(sheep={"count": 10}, dogs={"vision": vision})
        result = run_episodes(world, load_controller("strombom", world), 300, seed=4)
        scores[name] = (result.mean, result.sem)
    for lower, upper in ((scores["low"], scores["range"]), (scores["range"], scores["high"])):
        assert upper[0] - lower[0] > 3.0 * math.hypot(lower[1], upper[1])


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
def test_recordings_know_each_episode_s_radius(engine: str) -> None:
    scenario = make_scenario(**SMALL, dogs={"vision": [5.0, 60.0]})
    result = run_episodes(scenario, load_controller("strombom", scenario), 3, seed=7, engine=engine, trajectories=True)
    from shepherd_pymunk.world.rng import episode_seeds

    expected = drawn_visions(scenario, episode_seeds(7, 3, 0))
    assert [result.trajectories.vision(e) for e in range(3)] == expected.tolist()
    assert len(set(expected.tolist())) == 3


def test_the_engines_agree_with_radii_drawn() -> None:
    scenario = make_scenario(**SMALL, dogs={"vision": [10.0, 40.0]})
    kernel = run_episodes(scenario, load_controller("strombom", scenario), 400, seed=3)
    pymunk = run_episodes(scenario, load_controller("strombom", scenario), 200, seed=3, engine="pymunk")
    assert abs(kernel.mean - pymunk.mean) <= 4.0 * math.hypot(kernel.sem, pymunk.sem)


@pytest.mark.parametrize(
    ("vision", "message"),
    [
        ([30.0, 10.0], "<test>: dogs.vision: the range [30, 10] is reversed"),
        ([0.0, 10.0], "<test>: dogs.vision: a radius or [low, high], each a finite number above 0 (got [0.0, 10.0])"),
        ([-5.0, 10.0], "<test>: dogs.vision: a radius or [low, high], each a finite number above 0"),
        ([10.0, float("inf")], "<test>: dogs.vision: a radius or [low, high], each a finite number above 0"),
        ([10.0], "<test>: dogs.vision: a radius or [low, high], each a finite number above 0 (got [10.0])"),
        ([10.0, "x"], "<test>: dogs.vision: a radius or [low, high], each a finite number above 0"),
    ],
)
def test_a_bad_vision_range_is_refused_naming_the_key(vision: list, message: str) -> None:
    with pytest.raises(ScenarioError, match="^" + re.escape(message)):
        make_scenario(dogs={"vision": vision})
