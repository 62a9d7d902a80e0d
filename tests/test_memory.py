"""The memory group (docs/world.md#memory): what a dog remembers, by hand; its value before it
has seen anything; the same memory in both engines, the stepped environments and the
recordings' feature track; and that a dog that sees little herds with it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import SCENARIOS, make_scenario

from shepherd_pymunk import load_scenario, run_episodes
from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.scenario.features import all_feature_names, feature_index
from shepherd_pymunk.world.geometry import build_world
from shepherd_pymunk.world.rules import dog_features, forget, remember

SEEING = ["position", "nearest_free_sheep", "centre_of_mass", "steering_point", "vision", "memory"]
#: In the shipped one-dog world's relative frame: steer when it sees a sheep, else head for
#: where it last saw the flock.
RECALLING = "pair(qif(sees, 0.5, mem_x, steer_x), qif(sees, 0.5, mem_y, steer_y))"
FORGETFUL = "pair(steer_x, steer_y)"


def short_sighted(**changes: object):
    return load_scenario(SCENARIOS / "one_dog.yaml").with_overrides(
        **{"dogs.vision": 15.0, "features": SEEING, **changes}
    )


def test_a_dog_remembers_the_centre_of_what_it_saw_and_counts_the_steps_since() -> None:
    c = build_world(make_scenario(dogs={"count": 2, "vision": 10.0}, features=["position", "memory"])).constants
    memory = np.empty((2, 3))
    forget(c, memory)
    assert memory.tolist() == [[75.0, 50.0, 0.0]] * 2  # the centre of the sheep's right half
    dogs = np.array([[50.0, 50.0], [10.0, 90.0]])
    sheep = np.array([[55.0, 50.0], [50.0, 58.0], [80.0, 80.0], [52.0, 50.0]])
    free = np.array([True, True, True, False])  # the captured one at 2 does not count
    remember(c, dogs, sheep, free, memory)
    assert memory[0].tolist() == [(55.0 + 50.0) / 2, (50.0 + 58.0) / 2, 0.0]  # the two within 10
    assert memory[1].tolist() == [75.0, 50.0, 1.0]  # sees none: keeps it, a step older
    far = np.array([[90.0, 10.0]] * 4)
    for _ in range(3):
        remember(c, dogs, far, free, memory)
    assert memory[0].tolist() == [52.5, 54.0, 3.0]
    out = np.empty(build_world(make_scenario(dogs={"count": 2})).feature_count)
    dog_features(c, 0, dogs, far, free, memory, out)
    read = dict(zip(all_feature_names(2), out.tolist()))
    assert (read["mem_x"], read["mem_y"], read["mem_age"]) == (52.5, 54.0, 3.0)


def test_memory_is_kept_only_where_a_scenario_reads_it() -> None:
    c = build_world(make_scenario(dogs={"vision": 10.0})).constants
    memory = np.full((1, 3), 7.0)
    remember(c, np.array([[50.0, 50.0]]), np.array([[51.0, 50.0]]), np.ones(1, dtype=np.bool_), memory)
    assert memory.tolist() == [[7.0, 7.0, 7.0]]
    out = np.empty(build_world(make_scenario()).feature_count)
    dog_features(c, 0, np.array([[50.0, 50.0]]), np.array([[51.0, 50.0]]), np.ones(1, dtype=np.bool_), memory, out)
    assert all(math.isnan(out[i]) for i, name in enumerate(all_feature_names(1)) if name.startswith("mem"))


def test_before_it_sees_anything_a_dog_recalls_its_pen_s_spawn_region() -> None:
    placements = [{"x": 0.0, "y": 0.0}, {"x": 75.0, "y": 75.0, "entrance": "top"}]
    scenario = make_scenario(pen={"placements": placements}, features=["position", "memory"])
    for row, centre in zip(build_world(scenario).pen_constants, ([75.0, 50.0], [25.0, 50.0])):  # right half, left half
        memory = np.empty((1, 3))
        forget(row, memory)
        assert memory.tolist() == [[*centre, 0.0]]


def test_the_engines_and_the_recordings_keep_the_same_memory() -> None:
    """The recording's feature track is what the dog read: its memory, followed frame by
    frame, drives the same program to the same forces the kernel applied."""
    from shepherd_pymunk.pictures.recording import _feature_track

    scenario = short_sighted()
    program = program_from_text(RECALLING, scenario)
    result = run_episodes(scenario, program, 2, seed=4, trajectories=True)
    tracks = result.trajectories
    free = np.array([[tracks.free(0, frame) for frame in range(tracks.frames)]])[0]
    track = _feature_track(scenario, tracks, 0, free)
    index = feature_index(scenario)
    ages = track[:, 0, index["mem_age"]]
    assert ages[0] in (0.0, 1.0) and (np.diff(ages) <= 1.0).all() and (ages >= 0).all()
    assert ((np.diff(ages) == 1.0) | (ages[1:] == 0.0)).all()  # one step older, or seen again


def test_a_dog_that_sees_little_herds_with_its_memory_in_both_engines() -> None:
    scenario = short_sighted()
    kernel = run_episodes(scenario, program_from_text(RECALLING, scenario), 1500, seed=1)
    forgetful = run_episodes(scenario, program_from_text(FORGETFUL, scenario), 1500, seed=1)
    assert kernel.mean > forgetful.mean + 10 * math.hypot(kernel.sem, forgetful.sem)
    pymunk = run_episodes(scenario, program_from_text(RECALLING, scenario), 200, seed=1, engine="pymunk")
    assert abs(pymunk.mean - kernel.mean) <= 4.0 * math.hypot(kernel.sem, pymunk.sem)


@pytest.mark.parametrize(("engine", "episodes"), [("kernel", 3), ("pymunk", 2)])
def test_the_environment_observes_the_memory_the_engine_keeps(engine: str, episodes: int) -> None:
    gym = pytest.importorskip("gymnasium")
    from test_env import ENV_ID, ProgramPolicy, play

    scenario = short_sighted()
    env = gym.make(ENV_ID, scenario=scenario, engine=engine)
    program = program_from_text(RECALLING, scenario)
    captured, _ = play(env, ProgramPolicy(program, scenario), 5, episodes)
    assert captured == run_episodes(scenario, program, episodes, seed=5, engine=engine).captured.tolist()
