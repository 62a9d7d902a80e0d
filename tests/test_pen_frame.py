"""`feature_frame: pen` (docs/world.md#pen-frame): the pen's axes by hand, the features and the
force turned by hand, the frame's inverse, the bounds it keeps, and the statistical check
that a program scores in a rotated and in a transposed world what it scores in the paper's."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import NO_MEMORY, SCENARIOS, make_scenario
from hypothesis import given, settings
from hypothesis import strategies as st

from shepherd_pymunk import load_controller, load_scenario, run_episodes
from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.controllers.program import ProgramError
from shepherd_pymunk.scenario.features import all_feature_names, enabled_features, feature_bounds
from shepherd_pymunk.scenario.schema import PenPlacement
from shepherd_pymunk.world.geometry import build_world, field_points, pen_axes
from shepherd_pymunk.world.rules import dog_features, pen_frame_force

FEATURES = ["position", "nearest_free_sheep", "centre_of_mass", "steering_point", "strombom", "pen"]
#: A program with a bias to one side: in the field's frame it means something else in every
#: world; in the pen's frame the same in a world and its rotation.
BIASED = "pair(sub(steer_x, dog_x), add(sub(steer_y, dog_y), 0.4))"


@pytest.mark.parametrize(
    ("pen", "axes"),
    [
        ({"x": 0.0, "y": 0.0}, (1, -1.0, 1.0)),  # the paper's: in (0, -1), side (1, 0)
        ({"x": 0.0, "y": 0.0, "entrance": "right"}, (0, -1.0, 1.0)),  # transposed: (-1, 0), (0, 1)
        ({"x": 75.0, "y": 0.0, "entrance": "left"}, (0, 1.0, 1.0)),  # rotated: (1, 0), (0, 1)
        ({"x": 75.0, "y": 75.0, "entrance": "top"}, (1, 1.0, -1.0)),  # against the right fence: side (-1, 0)
        ({"x": 0.0, "y": 37.5, "entrance": "right"}, (0, -1.0, -1.0)),  # against no side fence: turned
        ({"x": 37.5, "y": 37.5, "entrance": "top"}, (1, 1.0, -1.0)),  # free-standing: turned (x, y) -> (-y, x)
    ],
)
def test_the_pen_axes_by_the_rule(pen: dict, axes: tuple[int, float, float]) -> None:
    assert pen_axes(PenPlacement(**pen), 100.0, 100.0) == axes


def features_of(scenario, dogs, sheep) -> dict[str, float]:
    world = build_world(scenario)
    out = np.zeros(world.feature_count)
    dog_features(
        world.constants, 0, np.array(dogs), np.array(sheep), np.ones(len(sheep), dtype=np.bool_), NO_MEMORY, out
    )
    return dict(zip(all_feature_names(scenario.dogs.count), out.tolist()))


def test_the_paper_s_features_in_the_pen_frame_by_hand() -> None:
    """Entrance (12.5, 25), into (0, -1), side (1, 0): a point p reads (25 - p_y, p_x - 12.5)."""
    scenario = make_scenario(feature_frame="pen", features=FEATURES)
    seen = features_of(scenario, [[40.0, 60.0]], [[70.0, 30.0], [80.0, 50.0]])
    assert (seen["dog_x"], seen["dog_y"]) == (-35.0, 27.5)
    assert (seen["nfs_x"], seen["nfs_y"]) == (-25.0, 67.5)  # (80, 50), the nearer
    assert (seen["com_x"], seen["com_y"]) == (-15.0, 62.5)  # (75, 40)
    assert (seen["pen_x"], seen["pen_y"], seen["into_x"], seen["into_y"]) == (0.0, 0.0, 1.0, 0.0)
    field = features_of(make_scenario(features=FEATURES), [[40.0, 60.0]], [[70.0, 30.0], [80.0, 50.0]])
    assert (seen["steer_x"], seen["steer_y"]) == (25.0 - field["steer_y"], field["steer_x"] - 12.5)


def test_a_force_read_in_the_pen_frame_is_turned_back_into_the_field_s() -> None:
    c = build_world(make_scenario(feature_frame="pen")).constants
    assert pen_frame_force(c, 1.0, 0.0) == (0.0, -1.0)  # into the pen: up
    assert pen_frame_force(c, 0.0, 1.0) == (1.0, 0.0)  # the side axis: away from the left fence
    rotated = build_world(make_scenario(feature_frame="pen", pen={"x": 75.0, "entrance": "left"})).constants
    assert pen_frame_force(rotated, 0.5, -0.25) == (0.5, -0.25)


PENS = st.sampled_from(
    [
        {"x": 0.0, "y": 0.0},
        {"x": 75.0, "y": 0.0, "entrance": "left"},
        {"x": 75.0, "y": 75.0, "entrance": "top"},
        {"x": 0.0, "y": 37.5, "entrance": "right"},
        {"x": 37.5, "y": 30.0, "entrance": "bottom"},
    ]
)
#: Where the sheep start, clear of every pen of PENS (the features are computed from the
#: positions given, whatever the regions).
STRIP = {"spawn": {"x": [30.0, 70.0], "y": [70.0, 100.0]}}
POINTS = st.lists(st.tuples(st.floats(0, 100), st.floats(0, 100)), min_size=2, max_size=6)


@settings(max_examples=60, deadline=None)
@given(pen=PENS, points=POINTS)
def test_pen_frame_features_keep_their_bounds_and_turn_back_to_the_field_s(pen: dict, points: list) -> None:
    scenario = make_scenario(feature_frame="pen", features=FEATURES, pen=pen, sheep=STRIP)
    field = make_scenario(features=FEATURES, pen=pen, sheep=STRIP)
    dogs, sheep = [list(points[0])], [list(point) for point in points[1:]]
    seen, absolute = features_of(scenario, dogs, sheep), features_of(field, dogs, sheep)
    for feature in enabled_features(scenario):
        low, high = feature_bounds(feature, scenario)
        value = seen[feature.name]
        assert low <= value <= high and not (value == 0.0 and math.copysign(1.0, value) < 0.0)  # never -0.0
    c = build_world(scenario).constants
    for prefix in ("dog", "nfs", "com", "steer", "stb"):
        back = field_points(c, np.array([seen[f"{prefix}_x"], seen[f"{prefix}_y"]]))
        assert back == pytest.approx([absolute[f"{prefix}_x"], absolute[f"{prefix}_y"]], abs=1e-12)


def _captured(frame: str, pen: dict, episodes: int, engine: str = "kernel") -> tuple[float, float]:
    scenario = load_scenario(SCENARIOS / "one_dog.yaml").with_overrides(feature_frame=frame)
    scenario = scenario.with_overrides(**{f"pen.{key}": value for key, value in pen.items()})
    result = run_episodes(scenario, program_from_text(BIASED, scenario), episodes, seed=3, engine=engine)
    return result.mean, result.sem


ROTATED = {"x": 75.0, "y": 0.0, "entrance": "left"}
TRANSPOSED = {"entrance": "right"}


@pytest.mark.parametrize("world", [ROTATED, TRANSPOSED], ids=["rotated", "transposed"])
def test_in_the_pen_frame_a_program_scores_in_a_rotated_and_a_transposed_world_what_it_scores_in_the_paper_s(
    world: dict,
) -> None:
    """Within 3 standard errors on 3,000 episodes; in the field's frame the same program does
    not (so the check can fail)."""
    paper, moved = _captured("pen", {}, 3000), _captured("pen", world, 3000)
    assert abs(paper[0] - moved[0]) <= 3.0 * math.hypot(paper[1], moved[1])
    field_paper, field_moved = _captured("absolute", {}, 3000), _captured("absolute", world, 3000)
    assert abs(field_paper[0] - field_moved[0]) > 3.0 * math.hypot(field_paper[1], field_moved[1])


def test_the_pymunk_engine_reads_the_pen_frame_as_the_kernel_does() -> None:
    kernel, pymunk = _captured("pen", ROTATED, 300), _captured("pen", ROTATED, 300, engine="pymunk")
    assert abs(kernel[0] - pymunk[0]) <= 4.0 * math.hypot(kernel[1], pymunk[1])


def test_simple_dog_refuses_the_pen_frame_in_one_line() -> None:
    with pytest.raises(ProgramError, match=r"^simple-dog: written in the field's frame"):
        load_controller("simple-dog", make_scenario(feature_frame="pen"))


def test_the_environments_refuse_the_pen_frame_in_one_line() -> None:
    pytest.importorskip("gymnasium")
    from shepherd_pymunk.learning.env import HerdingEnvError, as_scenario

    with pytest.raises(HerdingEnvError, match=r"^feature_frame: pen: an action is a force in the field's frame"):
        as_scenario({"feature_frame": "pen"})
