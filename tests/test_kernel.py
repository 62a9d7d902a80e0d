"""The batch kernel: it composes the rules in the order of docs/world.md#step-order, treats non-finite controller
output as no force, keeps trajectories consistent, is reproducible and thread-count
independent, and reproduces the baselines' captured fractions within statistical tolerance."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numba
import numpy as np
import pytest
from helpers import MULTI_DOG, make_scenario, rng

from shepherd_pymunk.controllers.forces import controls_workspace, dog_forces
from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.controllers.program import Program
from shepherd_pymunk.engines.episodes import EpisodeResults
from shepherd_pymunk.engines.simulate import run_episodes, simulate
from shepherd_pymunk.scenario.features import all_feature_names
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.world.geometry import fence_rows, world_constants
from shepherd_pymunk.world.rng import episode_seeds
from shepherd_pymunk.world.rules import (
    accelerate,
    capture,
    forces_workspace,
    move,
    sheep_forces,
    spawn,
)

pytestmark = pytest.mark.usefixtures("compiled")  # every test here runs compiled code

#: Drives each dog toward its steering point, pushed apart from the next dog: reads every group.
MULTI_DOG_PROGRAM = (
    "pair(add(sub(steer_x, dog_x), mul(0.05, sub(dog_x, other1_x))), "
    "qif(com_y, dog_y, sub(steer_y, dog_y), sub(nfs_y, other2_y)))"
)


def run(
    scenario: Scenario, program: Program | str, episodes: int, seed: int = 1, trajectories: bool = False
) -> EpisodeResults:
    """run_episodes on the kernel, with a baseline name or program text for `program`."""
    if isinstance(program, str):
        program = (
            load_controller(program, scenario)
            if program in ("simple-dog", "rand-dog")
            else program_from_text(program, scenario)
        )
    return run_episodes(scenario, program, episodes, seed=seed, engine="kernel", trajectories=trajectories)


# --- the kernel is docs/world.md#step-order, rule by rule ---


def reference_episode(
    scenario: Scenario, program: Program, seed: int, steps: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """docs/world.md#step-order, composed in Python from the public rules.

    Returns the sheep and dog positions of every frame and each sheep's capture frame.
    """
    c, fences = world_constants(scenario), fence_rows(scenario)
    state = rng(seed)
    n_sheep, n_dogs = scenario.sheep.count, scenario.dogs.count
    sheep, sheep_v = np.empty((n_sheep, 2)), np.empty((n_sheep, 2))
    dogs, dog_v = np.empty((n_dogs, 2)), np.empty((n_dogs, 2))
    spawn(c, state, sheep, sheep_v, dogs, dog_v)
    free, all_dogs = np.ones(n_sheep, dtype=np.bool_), np.ones(n_dogs, dtype=np.bool_)
    captured_at = np.full(n_sheep, -1, dtype=np.int64)
    controls = controls_workspace(len(all_feature_names(n_dogs)), program.stack_size, n_dogs)
    sheep_track, dog_track = [sheep.copy()], [dogs.copy()]
    for step in range(steps):
        dog_force = np.empty((n_dogs, 2))  # 1. controllers, on the positions at the start of the step
        dog_forces(c, program.code, program.code_args, dogs, sheep, free, state, dog_force, controls)
        sheep_force = np.empty((n_sheep, 2))
        sheep_forces(c, fences, sheep, free, dogs, sheep_force, forces_workspace(n_sheep))  # 2. dogs have not moved yet
        accelerate(c, dog_v, dog_force, all_dogs, scenario.dogs.v_max)  # 3. and 4.
        move(c, fences, dogs, dog_v, all_dogs, state)
        accelerate(c, sheep_v, sheep_force, free, scenario.sheep.v_max)
        move(c, fences, sheep, sheep_v, free, state)
        capture(c, sheep, sheep_v, free, captured_at, step + 1)  # 5.
        sheep_track.append(sheep.copy())
        dog_track.append(dogs.copy())
    return np.array(sheep_track), np.array(dog_track), captured_at


@pytest.mark.parametrize(
    ("overrides", "controller"),
    [
        ({}, "simple-dog"),
        (MULTI_DOG, MULTI_DOG_PROGRAM),
        ({"sheep": {"count": 30, "spawn": {"x": [2, 40], "y": [26, 45]}}}, "simple-dog"),  # at the entrance
    ],
)
def test_kernel_composes_the_rules_in_spec_order(overrides: dict, controller: str) -> None:
    # Zero jitter makes every fence reset deterministic, so that the comparison does not
    # depend on the order in which the kernel draws its fence offsets.
    steps = 200
    scenario = make_scenario(**overrides, simulation={"steps": steps, "fence_jitter": 0.0})
    program = (
        load_controller(controller, scenario) if controller == "simple-dog" else program_from_text(controller, scenario)
    )
    result = run(scenario, program, 3, seed=5, trajectories=True)
    for episode, seed in enumerate(episode_seeds(5, 3)):
        sheep, dogs, captured_at = reference_episode(scenario, program, int(seed), steps)
        assert result.trajectories.sheep[episode] == pytest.approx(sheep, abs=1e-6)
        assert result.trajectories.dogs[episode] == pytest.approx(dogs, abs=1e-6)
        assert (result.trajectories.captured_at[episode] == captured_at).all()
        assert result.captured[episode] == (captured_at >= 0).sum()
    assert result.captured.sum() > 0  # the comparison covered captures


# --- non-finite controller output is no force ---


@pytest.mark.parametrize(
    ("wild", "tame"),
    [
        ("pair(mul(1e308, 1e308), sub(mul(1e308, 1e308), mul(1e308, 1e308)))", "pair(0.0, 0.0)"),  # inf, nan
        ("pair(div(1.0, 0.0), mul(1e308, 1e308))", "pair(1.0, 0.0)"),  # protected 1, inf
        ("pair(neg(mul(1e308, 1e308)), 2.0)", "pair(0.0, 2.0)"),  # -inf
        (
            "pair(qif(dog_x, 50.0, mul(1e308, 1e308), -1.0), qif(nfs_y, dog_y, 1.0, div(mul(1e308, 1e308), "
            "mul(1e308, 1e308))))",
            "pair(qif(dog_x, 50.0, 0.0, -1.0), qif(nfs_y, dog_y, 1.0, 0.0))",
        ),  # sometimes
    ],
)
def test_non_finite_output_counts_as_zero_force(scenario: Scenario, wild: str, tame: str) -> None:
    wild_run = run(scenario, wild, 10, trajectories=True)
    tame_run = run(scenario, tame, 10, trajectories=True)
    for name in ("sheep", "dogs", "dog_velocity"):
        track = getattr(wild_run.trajectories, name)
        assert np.isfinite(track).all()
        assert (track == getattr(tame_run.trajectories, name)).all()
    assert (wild_run.captured == tame_run.captured).all()


# --- trajectories are consistent ---


@pytest.mark.parametrize(
    ("overrides", "controller"),
    [
        ({}, "simple-dog"),
        ({}, "rand-dog"),
        (MULTI_DOG, MULTI_DOG_PROGRAM),
    ],
)
def test_trajectories_are_consistent(overrides: dict, controller: str) -> None:
    scenario = make_scenario(**overrides)
    result = run(scenario, controller, 12, seed=3, trajectories=True)
    tracks = result.trajectories
    p, w, h = scenario.pen.size, scenario.field.width, scenario.field.height
    v_s, v_d, jitter = scenario.sheep.v_max, scenario.dogs.v_max, scenario.simulation.fence_jitter
    assert tracks.frames == scenario.simulation.steps + 1
    for track in (tracks.sheep, tracks.dogs, tracks.dog_velocity):
        assert np.isfinite(track).all()
    for positions in (tracks.sheep, tracks.dogs):  # inside the field, always
        assert (positions >= 0.0).all() and (positions[..., 0] <= w).all() and (positions[..., 1] <= h).all()
    # frame 0: sheep in the right half, dogs in the pen, dogs at rest
    assert (tracks.sheep[:, 0, :, 0] >= w / 2).all()
    assert (tracks.dogs[:, 0] <= p).all() and (tracks.dog_velocity[:, 0] == 0.0).all()
    assert (np.hypot(*np.moveaxis(tracks.dog_velocity, -1, 0)) <= v_d * (1 + 1e-12)).all()
    # a step moves an agent at most v dt, plus a fence reset's offset
    dog_steps = np.hypot(*np.moveaxis(np.diff(tracks.dogs, axis=1), -1, 0))
    assert (dog_steps <= v_d + 2 * jitter).all()
    frames = np.arange(tracks.frames)
    for episode in range(len(result.captured)):
        counts = tracks.captured_count(episode)
        assert counts[-1] == result.captured[episode] and counts[0] == 0
        assert (np.diff(counts) >= 0).all()
        for s, frame in enumerate(tracks.captured_at[episode]):
            path = tracks.sheep[episode, :, s]
            free_frames = frames < frame if frame >= 0 else frames >= 0
            in_pen = (path[:, 0] < p) & (path[:, 1] < p)
            assert not in_pen[free_frames].any()  # a free sheep is never left in the pen
            if frame >= 0:
                assert (path[frame:] == 0.0).all()  # captured: at the corner from then on
            moving = np.flatnonzero(free_frames[1:]) + 1  # frames it is still free after its step
            steps = np.hypot(*(path[moving] - path[moving - 1]).T)
            assert (steps <= v_s + 2 * jitter).all()
    assert result.captured.min() >= 0 and result.captured.max() <= scenario.sheep.count


# --- reproducibility ---


def test_same_seed_same_result(scenario: Scenario) -> None:
    first = run(scenario, "rand-dog", 30, seed=11, trajectories=True)
    again = run(scenario, "rand-dog", 30, seed=11, trajectories=True)
    other = run(scenario, "rand-dog", 30, seed=12)
    assert (first.captured == again.captured).all()
    assert (first.trajectories.sheep == again.trajectories.sheep).all()
    assert (first.trajectories.dogs == again.trajectories.dogs).all()
    assert (first.captured != other.captured).any()


def test_an_episode_depends_only_on_its_seed_and_program(scenario: Scenario) -> None:
    """Reordering episodes, or mixing programs in one batch, changes no episode's result."""
    simple, rand = load_controller("simple-dog", scenario), load_controller("rand-dog", scenario)
    seeds = episode_seeds(4, 40)
    alone = simulate(scenario, [simple], np.zeros(40, dtype=np.int64), seeds, engine="kernel").captured
    backwards = simulate(scenario, [simple], np.zeros(40, dtype=np.int64), seeds[::-1], engine="kernel").captured
    assert (backwards[::-1] == alone).all()
    which = np.arange(40) % 2
    mixed = simulate(scenario, [simple, rand], which, seeds, engine="kernel").captured
    rand_alone = simulate(scenario, [rand], np.zeros(40, dtype=np.int64), seeds, engine="kernel").captured
    assert (mixed[which == 0] == alone[which == 0]).all()
    assert (mixed[which == 1] == rand_alone[which == 1]).all()


@pytest.fixture
def restore_threads() -> Iterator[int]:
    """The thread count before the test; it is set back afterwards."""
    threads = numba.get_num_threads()
    yield threads
    numba.set_num_threads(threads)


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs 2 numba threads")
@pytest.mark.parametrize("controller", ["simple-dog", "rand-dog"])
def test_thread_count_independence(scenario: Scenario, restore_threads: int, controller: str) -> None:
    results = {}
    for threads in (1, 2):
        numba.set_num_threads(threads)
        results[threads] = run(scenario, controller, 200, seed=21).captured
    assert (results[1] == results[2]).all()
    assert results[1].sum() > 0


# --- statistical fidelity ---

# The original implementation's captured fractions over 10,000 episodes (mean, standard error).
ORIGINAL = {"simple-dog": (0.6416, 0.0023), "rand-dog": (0.0547, 0.0011)}
EPISODES = 4000
# A correct engine's mean over EPISODES episodes differs from the original's by a normal
# error of standard deviation sqrt(sem_run^2 + sem_original^2): about 0.0043 for simple-dog
# (sem_run ~ 0.0036) and 0.0021 for rand-dog (sem_run ~ 0.0017). Four of those (0.017 and
# 0.008) fail a correct engine with probability ~6e-5 per check, whatever its random
# streams; a wrong rule moves the mean by far more (the sensitivity test below: d_d = 15
# moves simple-dog to ~0.01 and rand-dog to ~0.016, tens of standard errors away).
SIGMAS = 4.0


def tolerance(result: EpisodeResults, controller: str) -> float:
    """SIGMAS standard errors of the difference between this run's mean and the original's."""
    return SIGMAS * math.hypot(result.sem, ORIGINAL[controller][1])


@pytest.mark.parametrize("controller", ["simple-dog", "rand-dog"])
def test_baselines_match_the_original_implementation(scenario: Scenario, controller: str) -> None:
    result = run(scenario, controller, EPISODES, seed=1)
    expected = ORIGINAL[controller][0]
    assert abs(result.mean - expected) <= tolerance(result, controller), (
        f"{controller}: {result.mean:.4f} +- {result.sem:.4f}, original {expected} "
        f"(tolerance {tolerance(result, controller):.4f})"
    )


@pytest.mark.parametrize("controller", ["simple-dog", "rand-dog"])
def test_the_statistical_check_fails_with_a_wrong_rule(controller: str) -> None:
    """With dog avoidance reaching half as far (d_d = 15) the same check fails, even with the
    wider tolerance of fewer episodes."""
    wrong = make_scenario(forces={"d_d": 15.0})
    result = run(wrong, controller, 1000, seed=1)
    assert abs(result.mean - ORIGINAL[controller][0]) > 3 * tolerance(result, controller)
