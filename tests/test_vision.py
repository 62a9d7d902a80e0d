"""Dogs that see only the sheep within dogs.vision of them (docs/world.md#vision): their
features, the `vision` group, the feature ranges, Strömbom's local version and its search,
the refusals, and both engines running it, with hand-computed values."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import NO_MEMORY, SCENARIOS, make_scenario
from test_scenario import rejection
from test_strombom import R_A, target_of

from shepherd_pymunk.analysis.ranges import feature_ranges
from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario import load_scenario
from shepherd_pymunk.scenario.features import all_feature_names, enabled_features, feature_bounds, feature_index
from shepherd_pymunk.world.geometry import build_world, world_constants
from shepherd_pymunk.world.herding import DRIVE, IDLE, SEARCH
from shepherd_pymunk.world.rules import dog_features

EVERY_GROUP = ["position", "nearest_free_sheep", "centre_of_mass", "steering_point", "vision"]


def features(scenario, dog: tuple, sheep: list, free: list) -> dict[str, float]:
    """Dog 0's features at `dog` among `sheep`, by name."""
    out = np.empty(build_world(scenario).feature_count)
    dog_features(
        world_constants(scenario),
        0,
        np.array([dog], dtype=float),
        np.array(sheep, dtype=float),
        np.array(free),
        NO_MEMORY,
        out,
    )
    return dict(zip(all_feature_names(1), out.tolist()))


# Around a dog at (50, 50) with R = 20: (60, 50) at 10 and (65, 62) at 19.2 are seen, (70, 50)
# at exactly 20 too; (50, 75) at 25 is not; (55, 50) is captured.
SHEEP = [[60.0, 50.0], [50.0, 75.0], [65.0, 62.0], [55.0, 50.0], [70.0, 50.0]]
FREE = [True, True, True, False, True]


def test_a_dog_reads_only_the_sheep_it_sees() -> None:
    f = features(make_scenario(dogs={"vision": 20.0}, features=EVERY_GROUP), (50.0, 50.0), SHEEP, FREE)
    assert (f["nfs_x"], f["nfs_y"]) == (60.0, 50.0)
    assert (f["com_x"], f["com_y"]) == pytest.approx(((60 + 65 + 70) / 3, (50 + 62 + 50) / 3), rel=1e-15)
    # the steering point, 10 beyond (60, 50) from the entrance's midpoint (12.5, 25)
    ray = np.array([47.5, 25.0]) / math.hypot(47.5, 25.0)
    assert (f["steer_x"], f["steer_y"]) == pytest.approx(tuple(np.array([60.0, 50.0]) + 10 * ray), rel=1e-15)
    assert (f["sees"], f["seen"]) == (1.0, 3.0)


def test_with_the_whole_field_it_sees_every_free_sheep() -> None:
    f = features(make_scenario(features=EVERY_GROUP), (50.0, 50.0), SHEEP, FREE)
    assert (f["nfs_x"], f["nfs_y"], f["sees"], f["seen"]) == (60.0, 50.0, 1.0, 4.0)
    assert (f["com_x"], f["com_y"]) == pytest.approx(((60 + 50 + 65 + 70) / 4, (50 + 75 + 62 + 50) / 4))
    none = features(make_scenario(features=EVERY_GROUP), (50.0, 50.0), SHEEP, [False] * 5)
    assert (none["nfs_x"], none["nfs_y"], none["com_x"], none["com_y"]) == (100.0, 100.0, 100.0, 100.0)
    assert (none["sees"], none["seen"]) == (0.0, 0.0)


@pytest.mark.parametrize("frame", ["absolute", "relative"])
def test_a_dog_that_sees_no_sheep_reads_its_own_position(frame: str) -> None:
    scenario = make_scenario(dogs={"vision": 5.0}, features=EVERY_GROUP, feature_frame=frame)
    f = features(scenario, (50.0, 50.0), SHEEP, FREE)
    own = (50.0, 50.0) if frame == "absolute" else (0.0, 0.0)
    assert (f["nfs_x"], f["nfs_y"]) == own and (f["com_x"], f["com_y"]) == own
    assert (f["sees"], f["seen"]) == (0.0, 0.0)
    # the steering point is 10 beyond the dog itself, from the entrance's midpoint (12.5, 25)
    ray = np.array([37.5, 25.0]) / math.hypot(37.5, 25.0)
    expected = 10 * ray + (np.array([50.0, 50.0]) if frame == "absolute" else 0.0)
    assert (f["steer_x"], f["steer_y"]) == pytest.approx(tuple(expected), rel=1e-14)


def test_the_centre_of_every_sheep_counts_the_captured_ones_it_sees() -> None:
    scenario = make_scenario(dogs={"vision": 20.0}, features=EVERY_GROUP, centre_of_mass_over="all")
    f = features(scenario, (50.0, 50.0), SHEEP, FREE)
    assert (f["com_x"], f["com_y"]) == pytest.approx(((60 + 65 + 55 + 70) / 4, (50 + 62 + 50 + 50) / 4))


def test_other_dogs_are_seen_at_any_distance() -> None:
    scenario = make_scenario(dogs={"count": 2, "vision": 1.0}, features=["position", "other_dogs"])
    out = np.empty(build_world(scenario).feature_count)
    dogs = np.array([[1.0, 1.0], [99.0, 99.0]])
    dog_features(world_constants(scenario), 0, dogs, np.array([[50.0, 50.0]]), np.array([True]), NO_MEMORY, out)
    index = feature_index(scenario)
    assert (out[index["other1_x"]], out[index["other1_y"]]) == (99.0, 99.0)


def test_the_feature_ranges_know_what_a_dog_can_see() -> None:
    relative = make_scenario(dogs={"vision": 20.0}, features=EVERY_GROUP, feature_frame="relative")
    bounds = {feature.name: feature_bounds(feature, relative) for feature in enabled_features(relative)}
    assert bounds["nfs_x"] == bounds["com_y"] == (-20.0, 20.0)
    assert bounds["steer_x"] == (-30.0, 30.0)  # R + s
    assert bounds["dog_x"] == (0.0, 100.0)
    assert bounds["sees"] == (0.0, 1.0) and bounds["seen"] == (0.0, 20.0)
    absolute = make_scenario(dogs={"vision": 20.0}, features=EVERY_GROUP)
    bounds = {feature.name: feature_bounds(feature, absolute) for feature in enabled_features(absolute)}
    assert bounds["nfs_x"] == (0.0, 100.0) and bounds["steer_x"] == (-10.0, 110.0)
    far = make_scenario(dogs={"vision": 500.0}, features=EVERY_GROUP, feature_frame="relative")
    assert {f.name: feature_bounds(f, far) for f in enabled_features(far)}["nfs_x"] == (-100.0, 100.0)
    ranges = feature_ranges(relative)
    assert ranges["seen"].lo == 0.0 and ranges["seen"].hi == 20.0 and ranges["sees"].hi == 1.0


def test_every_feature_stays_in_its_range_in_episodes_with_vision() -> None:
    scenario = make_scenario(
        dogs={"vision": 15.0, "count": 2},
        features=[*EVERY_GROUP, "other_dogs"],
        feature_frame="relative",
        simulation={"steps": 80},
    )
    ranges = feature_ranges(scenario)
    index = feature_index(scenario)
    result = run_episodes(scenario, load_controller("strombom", scenario), 5, trajectories=True)
    tr = result.trajectories
    assert tr is not None
    c, out = world_constants(scenario), np.empty(build_world(scenario).feature_count)
    for episode in range(5):
        for frame in range(0, 81, 4):
            free = tr.captured_at[episode] < 0
            free |= tr.captured_at[episode] > frame
            for dog in range(2):
                dog_features(c, dog, tr.dogs[episode, frame], tr.sheep[episode, frame], free, NO_MEMORY, out)
                for name, at in index.items():
                    assert ranges[name].contains(out[at]), (name, out[at])


def test_strombom_herds_the_sheep_it_sees() -> None:
    scenario = make_scenario(dogs={"vision": 20.0})
    sheep = [[60.0, 50.0], [62.0, 50.0], [90.0, 90.0]]  # the third is out of sight
    mode, target = target_of([[50.0, 50.0]], sheep, scenario=scenario)
    centre, goal = np.array([61.0, 50.0]), np.array([12.5, 35.0])
    away = centre - goal
    assert mode == DRIVE
    np.testing.assert_allclose(target, centre + 0.75 * R_A * math.sqrt(2) * away / np.linalg.norm(away), rtol=1e-12)


def test_strombom_searches_round_the_field_s_centre_when_it_sees_none() -> None:
    scenario = make_scenario(dogs={"vision": 20.0})
    # the dog at (50, 20) is straight above the centre: on the circle of radius
    # max(20, 50 - 20) = 30, an eighth of a turn on (towards +x), at (50 + 30 / sqrt 2, 50 - 30 / sqrt 2)
    mode, target = target_of([[50.0, 20.0]], [[90.0, 90.0]], scenario=scenario)
    assert mode == SEARCH
    np.testing.assert_allclose(target, (50 + 30 / math.sqrt(2), 50 - 30 / math.sqrt(2)), rtol=1e-12)
    # with R = 40 the circle's radius is R itself; from the centre the dog starts along +x
    mode, target = target_of([[50.0, 50.0]], [[95.0, 95.0]], scenario=make_scenario(dogs={"vision": 40.0}))
    np.testing.assert_allclose(target, (50 + 40 / math.sqrt(2), 50 + 40 / math.sqrt(2)), rtol=1e-12)
    # a searching dog in the pen leaves it through the entrance; with no free sheep it idles
    mode, target = target_of([[10.0, 10.0]], [[90.0, 90.0]], scenario=scenario)
    assert mode == SEARCH and target[1] == 26.0
    assert target_of([[50.0, 20.0]], [[90.0, 90.0]], [False], scenario=scenario)[0] == IDLE


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
def test_a_vision_wider_than_the_field_changes_nothing(engine: str) -> None:
    paper = make_scenario(simulation={"steps": 150})
    wide = paper.with_overrides(**{"dogs.vision": 1e6})
    for baseline in ("simple-dog", "strombom"):
        ours = run_episodes(wide, load_controller(baseline, wide), 6, engine=engine).captured
        theirs = run_episodes(paper, load_controller(baseline, paper), 6, engine=engine).captured
        assert ours.tolist() == theirs.tolist(), baseline


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
def test_near_sighted_dogs_herd_less(engine: str) -> None:
    paper = make_scenario(simulation={"steps": 200})
    sighted = run_episodes(paper, load_controller("strombom", paper), 8, engine=engine).captured.mean()
    blind = paper.with_overrides(**{"dogs.vision": 2.0})
    assert run_episodes(blind, load_controller("strombom", blind), 8, engine=engine).captured.mean() < sighted


@pytest.mark.parametrize(
    ("vision", "message"),
    [
        (0.0, "dogs.vision: must be > 0"),
        (-3.0, "dogs.vision: must be > 0"),
        (math.inf, "dogs.vision: must be a finite number"),
        (math.nan, "dogs.vision: must be a finite number"),
        ("far", "dogs.vision: must be a valid number"),
    ],
)
def test_bad_vision_is_refused_in_one_line_naming_the_key(vision: object, message: str) -> None:
    assert message in rejection({"dogs": {"vision": vision}})


def test_the_shipped_vision_scenarios_load() -> None:
    paths = sorted((SCENARIOS / "future" / "vision").glob("*.yaml"))
    radii = {load_scenario(path).dogs.vision for path in paths}
    assert radii == {10.0, 20.0, 30.0, 50.0} and len(paths) == 8


def test_a_recording_moves_each_dogs_vision_circle_with_it_and_colours_the_search(tmp_path) -> None:
    from test_recording import read_rrd, temporal

    from shepherd_pymunk.pictures.recording import MODE_COLOURS, record_episodes
    from shepherd_pymunk.world.herding import MODES

    assert len(MODE_COLOURS) == len(MODES)  # every mode strombom_target reports has its colour
    scenario = make_scenario(simulation={"steps": 30}, dogs={"count": 2, "vision": 15.0})
    strombom = load_controller("strombom", scenario)
    trajectories = run_episodes(scenario, strombom, 1, seed=2, trajectories=True).trajectories
    chunks = read_rrd(record_episodes(scenario, trajectories, tmp_path / "v.rrd", title="v", controller=strombom))
    for dog in range(2):
        times, translations = temporal(chunks, f"/episode/0/dogs/vision/{dog}", "Transform3D:translation")
        assert times.tolist() == list(range(31))
        np.testing.assert_allclose(np.array(translations)[:, 0, :2], trajectories.dogs[0, :, dog], atol=0.01)
