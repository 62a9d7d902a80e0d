"""Episodes stepped from outside, one step at a time: the state of many episodes in arrays,
reset and stepped by compiled calls (what the environments of `env.py` run on).

A step takes each dog's force from the caller instead of a controller and then runs the
batch engine's own `step.world_step`, so an episode stepped here with the forces a
program gives is the kernel's episode, draw for draw. `step_parallel` runs every episode
of the batch in one parallel call; `step_serial` on the calling thread (cheaper for one).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
from numba import prange

from ..world.compiled import episode, kernel, rule
from ..world.geometry import World
from ..world.rules import dog_features, forces_workspace, spawn
from .step import world_step


@rule
def all_features(c: np.ndarray, dogs: np.ndarray, sheep: np.ndarray, free: np.ndarray, out: np.ndarray) -> None:
    """out[d] = every feature of dog d (`rules.dog_features`), for every dog."""
    for d in range(dogs.shape[0]):
        dog_features(c, d, dogs, sheep, free, out[d])


@dataclass(frozen=True)
class EpisodeBatch:
    """The state of `n` episodes of one world, row e being episode e."""

    sheep: np.ndarray  # (n, sheep, 2)
    sheep_velocity: np.ndarray
    dogs: np.ndarray  # (n, dogs, 2)
    dog_velocity: np.ndarray
    free: np.ndarray  # bool (n, sheep)
    rng_state: np.ndarray  # uint64 (n, 1): each episode's SplitMix64 stream
    captured_at: np.ndarray  # int64 (n, sheep): the frame of each capture, -1 if none
    frame: np.ndarray  # int64 (n,): steps taken
    captured: np.ndarray  # int64 (n,)
    newly: np.ndarray  # int64 (n,): captured by the last step
    features: np.ndarray  # (n, dogs, every feature): after the last step
    sheep_force: np.ndarray  # scratch, as the two below
    double: np.ndarray
    single: np.ndarray
    all_dogs: np.ndarray

    @classmethod
    def allocate(cls, world: World, n: int) -> EpisodeBatch:
        """Arrays for `n` episodes of `world` (reset them before stepping)."""
        double, single = forces_workspace(world.sheep)
        sheep, dogs = (n, world.sheep, 2), (n, world.dogs, 2)
        return cls(
            np.zeros(sheep),
            np.zeros(sheep),
            np.zeros(dogs),
            np.zeros(dogs),
            np.ones((n, world.sheep), dtype=np.bool_),
            np.zeros((n, 1), dtype=np.uint64),
            np.full((n, world.sheep), -1, dtype=np.int64),
            np.zeros(n, dtype=np.int64),
            np.zeros(n, dtype=np.int64),
            np.zeros(n, dtype=np.int64),
            np.zeros((n, world.dogs, world.feature_count)),
            np.zeros(sheep),
            np.zeros((n, *double.shape)),
            np.zeros((n, *single.shape), dtype=np.float32),
            np.ones(world.dogs, dtype=np.bool_),
        )

    def arrays(self) -> tuple[np.ndarray, ...]:
        """Every array, in field order: the compiled calls' trailing arguments."""
        return tuple(getattr(self, field.name) for field in fields(self))


@rule
def _reset_one(
    c,
    e,
    seed,
    sheep,
    sheep_velocity,
    dogs,
    dog_velocity,
    free,
    rng_state,
    captured_at,
    frame,
    captured,
    newly,
    features,
    sheep_force,
    double,
    single,
    all_dogs,
):
    rng_state[e, 0] = seed
    spawn(c, rng_state[e], sheep[e], sheep_velocity[e], dogs[e], dog_velocity[e])
    free[e, :] = True
    captured_at[e, :] = -1
    frame[e] = captured[e] = newly[e] = 0
    all_features(c, dogs[e], sheep[e], free[e], features[e])


@episode
def _reset(
    c,
    episodes,
    seeds,
    sheep,
    sheep_velocity,
    dogs,
    dog_velocity,
    free,
    rng_state,
    captured_at,
    frame,
    captured,
    newly,
    features,
    sheep_force,
    double,
    single,
    all_dogs,
):
    for i in range(episodes.shape[0]):
        _reset_one(
            c,
            episodes[i],
            seeds[i],
            sheep,
            sheep_velocity,
            dogs,
            dog_velocity,
            free,
            rng_state,
            captured_at,
            frame,
            captured,
            newly,
            features,
            sheep_force,
            double,
            single,
            all_dogs,
        )


@rule
def _step_one(
    c,
    fences,
    e,
    force,
    sheep,
    sheep_velocity,
    dogs,
    dog_velocity,
    free,
    rng_state,
    captured_at,
    frame,
    captured,
    newly,
    features,
    sheep_force,
    double,
    single,
    all_dogs,
):
    frame[e] += 1
    newly[e] = world_step(
        c,
        fences,
        dogs[e],
        dog_velocity[e],
        force[e],
        sheep[e],
        sheep_velocity[e],
        free[e],
        all_dogs,
        sheep_force[e],
        (double[e], single[e]),
        rng_state[e],
        captured_at[e],
        frame[e],
    )
    captured[e] += newly[e]
    all_features(c, dogs[e], sheep[e], free[e], features[e])


@episode
def _step_serial(c, fences, force, *state):
    for e in range(force.shape[0]):
        _step_one(c, fences, e, force, *state)


@kernel
def _step_parallel(c, fences, force, *state):
    for e in prange(force.shape[0]):
        _step_one(c, fences, e, force, *state)


def reset(world: World, batch: EpisodeBatch, episodes: np.ndarray, seeds: np.ndarray) -> None:
    """Start episode `episodes[i]` of `batch` afresh from the uint64 seed `seeds[i]`, as the
    kernel starts an episode from that seed."""
    _reset(
        world.constants,
        np.ascontiguousarray(episodes, dtype=np.int64),
        np.ascontiguousarray(seeds, dtype=np.uint64),
        *batch.arrays(),
    )


def step(world: World, batch: EpisodeBatch, forces: np.ndarray, parallel: bool) -> None:
    """One step of every episode of `batch`, dog d of episode e pushed by `forces[e, d]`
    (float64 (n, dogs, 2), finite); fills `newly`, `captured`, `frame` and `features`."""
    stepper = _step_parallel if parallel else _step_serial
    stepper(world.constants, world.inner_fences, forces, *batch.arrays())
