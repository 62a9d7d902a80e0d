"""The `strombom` feature group (docs/world.md#strombom-feature): each dog reads the target
Strömbom's heuristic would send it to, computed by the heuristic's own rule with the
scenario's `strombom:` parameters, in the scenario's feature frame; and a program that
steers to it with Strömbom's gain herds as the heuristic does, in both engines."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import NO_MEMORY, SCENARIOS, make_scenario
from hypothesis import given, settings
from hypothesis import strategies as st

from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.features import all_feature_names
from shepherd_pymunk.scenario.loading import load_scenario
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.scenario.strombom import strombom_parameters, tuned_parameters
from shepherd_pymunk.world.geometry import build_world, world_constants
from shepherd_pymunk.world.herding import strombom_target
from shepherd_pymunk.world.rules import dog_features

pytestmark = pytest.mark.usefixtures("compiled")

POINT = st.tuples(st.floats(0.0, 100.0), st.floats(0.0, 100.0))
WORLDS = {
    "one dog": {"features": ["position", "strombom"]},
    "three dogs, tuned by hand, with vision": {
        "dogs": {"count": 3, "vision": 30.0},
        "features": ["position", "other_dogs", "strombom"],
        "strombom": {"cohesion": 1.2, "drive_distance": 2.0, "entrance_depth": 8.0},
    },
    "free-standing pen (detour)": {
        "pen": {"x": 40.0, "y": 40.0, "size": 20.0, "entrance": "top"},
        "sheep": {"spawn": {"x": [0.0, 100.0], "y": [70.0, 100.0]}},
        "features": ["position", "strombom"],
    },
}


def read(scenario: Scenario, dog: int, dogs: np.ndarray, sheep: np.ndarray, free: np.ndarray) -> tuple[float, float]:
    world = build_world(scenario)
    out = np.empty(world.feature_count)
    dog_features(world.constants, dog, dogs, sheep, free, NO_MEMORY, out)
    values = dict(zip(all_feature_names(scenario.dogs.count), out))
    return values["stb_x"], values["stb_y"]


@settings(max_examples=40, deadline=None)
@given(
    world=st.sampled_from(sorted(WORLDS)),
    dogs=st.lists(POINT, min_size=3, max_size=3),
    sheep=st.lists(st.tuples(POINT, st.booleans()), min_size=1, max_size=8),
)
def test_each_dog_reads_strombom_s_target_with_the_scenario_s_parameters(world: str, dogs: list, sheep: list) -> None:
    scenario = make_scenario(**WORLDS[world])
    dogs_array = np.array(dogs[: scenario.dogs.count])
    sheep_array = np.array([point for point, _ in sheep])
    free = np.array([is_free for _, is_free in sheep], dtype=np.bool_)
    for dog in range(scenario.dogs.count):
        target = np.full(2, np.nan)
        c = world_constants(scenario)
        strombom_target(c, strombom_parameters(scenario), dog, dogs_array, sheep_array, free, target)
        assert read(scenario, dog, dogs_array, sheep_array, free) == (target[0], target[1])


def test_the_relative_frame_gives_it_from_the_dog_and_the_parameters_are_the_scenario_s() -> None:
    dogs, sheep, free = np.array([[80.0, 80.0]]), np.array([[60.0, 50.0], [62.0, 50.0]]), np.ones(2, dtype=np.bool_)
    absolute = read(make_scenario(features=["position", "strombom"]), 0, dogs, sheep, free)
    relative = read(make_scenario(features=["position", "strombom"], feature_frame="relative"), 0, dogs, sheep, free)
    assert relative == (absolute[0] - 80.0, absolute[1] - 80.0)
    # a tight flock is driven: the target is drive_distance r_a sqrt(2) behind G = (61, 50), so a
    # longer drive_distance moves it further from G
    further = read(
        make_scenario(features=["position", "strombom"], strombom={"drive_distance": 1.5}), 0, dogs, sheep, free
    )
    assert math.dist(further, (61.0, 50.0)) == pytest.approx(2.0 * math.dist(absolute, (61.0, 50.0)))


FOLLOW = "pair(mul({x}, {gain}), mul({y}, {gain}))"


def follower(scenario: Scenario) -> str:
    """Strömbom's force rule with no damping and no slowing, on the feature: gain (stb - dog)."""
    relative = scenario.feature_frame == "relative"
    x, y = ("stb_x", "stb_y") if relative else ("sub(stb_x, dog_x)", "sub(stb_y, dog_y)")
    return FOLLOW.format(x=x, y=y, gain=tuned_parameters(scenario)["gain"])


@pytest.mark.parametrize("name", ["one_dog", "three_dogs"])
def test_a_program_that_steers_to_it_herds_as_strombom_does(name: str) -> None:
    """Within 3 standard errors of the difference on 400 episodes."""
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    scenario = scenario.with_overrides(
        features=[*scenario.features, "strombom"], **{"strombom.slow_radius": 0.0, "strombom.damping": 0.0}
    )
    program = run_episodes(scenario, program_from_text(follower(scenario), scenario), 400, seed=4)
    strombom = run_episodes(scenario, load_controller("strombom", scenario), 400, seed=4)
    assert abs(program.mean - strombom.mean) <= 3.0 * math.hypot(program.sem, strombom.sem)
    assert strombom.mean > 0.5


def test_the_pymunk_engine_reads_it_as_the_kernel_does() -> None:
    scenario = load_scenario(SCENARIOS / "one_dog.yaml").with_overrides(
        features=["position", "strombom"], **{"strombom.slow_radius": 0.0, "strombom.damping": 0.0}
    )
    program = program_from_text(follower(scenario), scenario)
    kernel = run_episodes(scenario, program, 60, seed=2)
    pymunk = run_episodes(scenario, program, 60, seed=2, engine="pymunk")
    assert kernel.mean > 0.5
    assert abs(kernel.mean - pymunk.mean) <= 4.0 * math.hypot(kernel.sem, pymunk.sem)
