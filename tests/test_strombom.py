"""The strombom controller: its target and mode on hand-computed states, its force's speed
limits, its scenario section, and both engines running it (docs/world.md#strombom)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import make_scenario
from hypothesis import given, settings
from hypothesis import strategies as st

from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.controllers.strombom import strombom_force
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.scenario.schema import ScenarioError
from shepherd_pymunk.scenario.schema import Strombom as StrombomSection
from shepherd_pymunk.scenario.strombom import (
    DETOUR_AUTO,
    PARAMETERS,
    STROMBOM_TUNED,
    Parameter,
    sheep_spacing,
    tuned_parameters,
)
from shepherd_pymunk.world.geometry import world_constants
from shepherd_pymunk.world.herding import COLLECT, DRIVE, IDLE, strombom_target

ONE_DOG = make_scenario()
# Two dogs with the one-dog parameters, to compare their targets with one dog's.
TWO_DOGS = make_scenario(dogs={"count": 2}, strombom=STROMBOM_TUNED["one dog"])
R_A = 20 / math.sqrt(3)  # d_s / sqrt(1 + F_a / F_r) with the defaults


def target_of(dogs: list, sheep: list, free: list | None = None, scenario=ONE_DOG) -> tuple[int, np.ndarray]:
    """strombom_target of dog 0 in `scenario`."""
    program = load_controller("strombom", scenario)
    out = np.full(2, np.nan)
    free_array = np.ones(len(sheep), dtype=np.bool_) if free is None else np.array(free)
    mode = strombom_target(
        world_constants(scenario),
        program.parameters,
        0,
        np.array(dogs, dtype=float),
        np.array(sheep, dtype=float),
        free_array,
        out,
    )
    return mode, out


def test_spacing_is_where_clustering_balances() -> None:
    assert sheep_spacing(ONE_DOG) == pytest.approx(R_A, rel=1e-15)


@pytest.mark.parametrize(
    "sheep, goal",
    [
        # G = (61, 50): driven towards the goal below the entrance, (12.5, 25 + 10).
        ([[60.0, 50.0], [62.0, 50.0]], (12.5, 35.0)),
        # G = (13, 50) is within 0.4 * 25 / 2 of the entrance's middle: the goal is the pen's centre.
        ([[12.0, 50.0], [14.0, 50.0]], (12.5, 12.5)),
    ],
    ids=["towards the entrance", "into the pen"],
)
def test_a_tight_flock_is_driven(sheep: list[list[float]], goal: tuple[float, float]) -> None:
    mode, target = target_of([[80.0, 80.0]], sheep)
    centre = np.mean(sheep, axis=0)
    away = centre - np.array(goal)
    # the dog 0.75 r_a sqrt(2) behind G, on the line from the goal through G
    expected = centre + 0.75 * R_A * math.sqrt(2) * away / np.linalg.norm(away)
    assert mode == DRIVE
    assert target == pytest.approx(expected, rel=1e-12)


def test_a_straggler_beyond_f_n_is_collected() -> None:
    # G = (65, 50); both sheep 25 from it, beyond f_N = 1.1 r_a 2^(2/3) (about 20.2): the first is collected.
    mode, target = target_of([[80.0, 80.0]], [[40.0, 50.0], [90.0, 50.0]])
    assert mode == COLLECT
    assert target == pytest.approx([40.0 - 2.0 * R_A, 50.0], rel=1e-12)


def test_a_dog_in_the_pen_leaves_through_the_entrance() -> None:
    mode, target = target_of([[10.0, 10.0]], [[60.0, 50.0], [62.0, 50.0]])
    assert mode == DRIVE
    assert target.tolist() == [24.0, 26.0]  # the target's x held inside the entrance, 1 below it


def test_the_target_stays_inside_the_fences() -> None:
    mode, target = target_of([[50.0, 50.0]], [[98.0, 99.0], [97.0, 99.5]])
    assert mode == DRIVE
    assert target.tolist() == [99.0, 99.0]


def test_with_no_free_sheep_the_dog_idles_where_it_is() -> None:
    assert target_of([[30.0, 40.0]], [[0.0, 0.0]], [False])[0] == IDLE
    assert target_of([[30.0, 40.0]], [[0.0, 0.0]], [False])[1].tolist() == [30.0, 40.0]


def test_each_dog_herds_the_sheep_nearest_to_it() -> None:
    sheep = [[60.0, 50.0], [62.0, 50.0], [90.0, 90.0]]
    # Dog 0 at (55, 50) is nearest to the first two; dog 1 at (95, 95) to the third.
    alone = target_of([[55.0, 50.0]], sheep[:2], scenario=ONE_DOG)
    shared = target_of([[55.0, 50.0], [95.0, 95.0]], sheep, scenario=TWO_DOGS)
    assert shared[0] == alone[0] == DRIVE
    assert shared[1] == pytest.approx(alone[1], rel=1e-12)


def test_a_dog_nearest_to_no_sheep_herds_them_all() -> None:
    sheep = [[60.0, 50.0], [62.0, 50.0]]
    alone = target_of([[5.0, 95.0]], sheep, scenario=ONE_DOG)
    assert target_of([[5.0, 95.0], [61.0, 52.0]], sheep, scenario=TWO_DOGS)[1] == pytest.approx(alone[1], rel=1e-12)


coordinate = st.floats(0.0, 100.0)
velocity = st.floats(-3.0, 3.0)


@settings(max_examples=200, deadline=None)
@given(
    dog=st.tuples(coordinate, coordinate),
    v=st.tuples(velocity, velocity),
    sheep=st.lists(st.tuples(coordinate, coordinate), min_size=1, max_size=6),
)
def test_the_new_velocity_keeps_to_the_speed_limits(dog: tuple, v: tuple, sheep: list) -> None:
    program = load_controller("strombom", ONE_DOG)
    c, p = world_constants(ONE_DOG), program.parameters
    dogs, velocities, flock = np.array([dog]), np.array([v]), np.array(sheep)
    free = np.ones(len(sheep), dtype=np.bool_)
    fx, fy = strombom_force(c, p, 0, dogs, velocities, flock, free, np.empty(2))
    speed = math.hypot(v[0] + fx, v[1] + fy)
    tuned = STROMBOM_TUNED["one dog"]
    near = np.hypot(*(flock - dogs[0]).T).min() < tuned["slow_radius"] * R_A
    limit = (tuned["slow_speed"] if near else 1.0) * ONE_DOG.dogs.v_max
    assert speed <= limit * (1 + 1e-12)


def test_the_scenario_section_is_validated_with_its_key() -> None:
    with pytest.raises(ScenarioError, match=r"strombom\.slow_speed: must be <= 1"):
        make_scenario(strombom={"slow_speed": 1.5})
    with pytest.raises(ScenarioError, match=r"strombom\.detour: must be a valid boolean"):
        make_scenario(strombom={"detour": 3})
    with pytest.raises(ScenarioError, match=r"strombom\.speed: unknown key"):
        make_scenario(strombom={"speed": 1.0})
    assert make_scenario(strombom={"spacing": 5.0}).strombom.spacing == 5.0


def test_left_out_parameters_take_the_values_tuned_for_the_number_of_dogs() -> None:
    assert tuned_parameters(ONE_DOG) == STROMBOM_TUNED["one dog"]
    three = make_scenario(dogs={"count": 3}, strombom={"gain": 0.5})
    assert tuned_parameters(three) == STROMBOM_TUNED["several dogs"] | {"gain": 0.5}
    parameters = [R_A, *tuned_parameters(three).values(), DETOUR_AUTO]
    assert load_controller("strombom", three).parameters.tolist() == parameters


@pytest.mark.parametrize("engine", ["kernel", "pymunk"])
def test_both_engines_run_it_and_it_herds(engine: str) -> None:
    strombom = load_controller("strombom", ONE_DOG)
    result = run_episodes(ONE_DOG, strombom, 4, seed=2, engine=engine, trajectories=True)
    assert result.trajectories is not None and result.mean > 0.5
    again = run_episodes(ONE_DOG, strombom, 4, seed=2, engine=engine)
    assert again.captured.tolist() == result.captured.tolist()


def test_it_beats_simple_dog() -> None:
    strombom = run_episodes(ONE_DOG, load_controller("strombom", ONE_DOG), 400, seed=4).mean
    simple = run_episodes(ONE_DOG, load_controller("simple-dog", ONE_DOG), 400, seed=4).mean
    assert strombom > simple + 0.1


def test_its_recording_shows_each_dog_s_mode_and_target(tmp_path) -> None:
    from test_recording import read_rrd, temporal

    from shepherd_pymunk.pictures.recording import record_episodes, strombom_track

    strombom = load_controller("strombom", ONE_DOG)
    trajectories = run_episodes(
        ONE_DOG.with_overrides(**{"simulation.steps": 40}), strombom, 1, seed=1, trajectories=True
    ).trajectories
    modes, targets = strombom_track(ONE_DOG, strombom, trajectories, 0)
    assert set(modes[:, 0].tolist()) <= {COLLECT, DRIVE}
    chunks = read_rrd(record_episodes(ONE_DOG, trajectories, tmp_path / "s.rrd", title="s", controller=strombom))
    times, positions = temporal(chunks, "/episode/0/strombom/target", "Points2D:positions")
    assert times.tolist() == list(range(41))
    np.testing.assert_allclose(np.array(positions)[:, 0], targets[:, 0], rtol=1e-6)
    label_times, labels = temporal(chunks, "/episode/0/strombom/target", "Points2D:labels")
    changes = [t for t in range(41) if t == 0 or modes[t, 0] != modes[t - 1, 0]]  # labels are logged where they change
    assert label_times.tolist() == changes
    assert [label[0] for label in labels] == [f"dog 0: {('collect', 'drive')[modes[t, 0] - 1]}" for t in changes]


def test_the_parameters_are_the_strombom_section_s_in_order() -> None:
    # Each member its own index, none skipped: an alias (two names, one index) fails too.
    assert [member.value for member in Parameter] == list(range(len(PARAMETERS)))
    assert tuple(StrombomSection.model_fields) == PARAMETERS
    assert all(set(tuned) == set(PARAMETERS[1:-1]) for tuned in STROMBOM_TUNED.values())
