"""The two feature definitions the paper leaves open, as scenario options
(docs/world.md#several-dogs): the steering point's anchor and the sheep the centre of mass
averages. Hand-computed values; the defaults are the paper's."""

from __future__ import annotations

import math

import numpy as np
from helpers import MULTI_DOG, NO_MEMORY, make_scenario

from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.features import all_feature_names
from shepherd_pymunk.world.geometry import build_world
from shepherd_pymunk.world.rules import dog_features

DOGS = np.array([[10.0, 40.0], [20.0, 30.0], [90.0, 90.0]])
SHEEP = np.array([[50.0, 60.0], [0.0, 0.0], [70.0, 80.0]])  # sheep 1 is captured, at the pen's corner
FREE = np.array([True, False, True])


def features(compiled: None, **options: object) -> dict[str, float]:
    scenario = make_scenario(**{**MULTI_DOG, **options})
    world = build_world(scenario)
    out = np.empty(world.feature_count)
    dog_features(world.constants, 0, DOGS, SHEEP, FREE, NO_MEMORY, out)
    return dict(zip(all_feature_names(3), out))


def test_the_defaults_are_the_papers(compiled: None) -> None:
    values = features(compiled)
    assert (values["com_x"], values["com_y"]) == (60.0, 70.0)  # the free sheep only
    rx, ry = 50.0 - 12.5, 60.0 - 25.0  # from the entrance's midpoint (12.5, 25) to the nearest free sheep
    length = math.sqrt(rx * rx + ry * ry)
    assert (values["steer_x"], values["steer_y"]) == (50.0 + 10.0 / length * rx, 60.0 + 10.0 / length * ry)


def test_the_steering_ray_from_the_pens_centre(compiled: None) -> None:
    values = features(compiled, steering_anchor="pen_centre")
    rx, ry = 50.0 - 12.5, 60.0 - 12.5
    length = math.sqrt(rx * rx + ry * ry)
    assert (values["steer_x"], values["steer_y"]) == (50.0 + 10.0 / length * rx, 60.0 + 10.0 / length * ry)
    assert (values["com_x"], values["com_y"]) == (60.0, 70.0)


def test_the_centre_of_mass_of_every_sheep(compiled: None) -> None:
    values = features(compiled, centre_of_mass_over="all")
    assert (values["com_x"], values["com_y"]) == ((50.0 + 0.0 + 70.0) / 3, (60.0 + 0.0 + 80.0) / 3)
    assert (values["nfs_x"], values["nfs_y"]) == (50.0, 60.0)  # the nearest sheep is still a free one


def test_the_rank_is_the_dogs_index(compiled: None) -> None:
    scenario = make_scenario(**{**MULTI_DOG, "features": [*MULTI_DOG["features"], "rank"]})
    world = build_world(scenario)
    out = np.empty(world.feature_count)
    for dog in range(3):
        dog_features(world.constants, dog, DOGS, SHEEP, FREE, NO_MEMORY, out)
        assert dict(zip(all_feature_names(3), out))["dog_rank"] == dog
    assert scenario.feature_names()[-1] == "dog_rank"


def test_the_relative_frame_gives_every_point_from_the_dog(compiled: None) -> None:
    every = [*MULTI_DOG["features"], "path", "fence", "strombom", "memory"]  # computed only when read
    absolute = features(compiled, features=every)
    relative = features(compiled, features=every, feature_frame="relative")
    x, y = DOGS[0]
    for name, value in absolute.items():
        if name in ("dog_x", "dog_y", "dog_rank", "sees", "seen", "into_x", "into_y", "mem_age"):  # never relative
            assert relative[name] == value
        else:
            assert relative[name] == value - (x if name.endswith("_x") else y), name


def test_simple_dog_reads_the_relative_frame_back(compiled: None) -> None:
    """simple-dog is the same rule whichever frame the features are in."""
    for data in ({}, MULTI_DOG):
        absolute = make_scenario(**data)
        relative = make_scenario(**data, feature_frame="relative")
        assert "add(nfs_x, dog_x)" in load_controller("simple-dog", relative).text
        results = [
            run_episodes(scenario, load_controller("simple-dog", scenario), 300, seed=4).captured
            for scenario in (absolute, relative)
        ]
        np.testing.assert_array_equal(*results)
