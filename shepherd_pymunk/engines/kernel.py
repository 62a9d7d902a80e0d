"""The batch engine: many episodes in one compiled call, in parallel across cores.

It runs the step order of `step.py` exactly, the paper's fence reset included. Episode e
runs dog controller `episode_controller[e]` against sheep controller `episode_sheep[e]` (the
paper's sheep unless told). Each episode draws from its own seeded stream, so results do
not depend on the number of threads; with pen.placements its first draw chooses its pen,
whose constants and fences it then runs on.
"""

from __future__ import annotations

import time
from typing import NamedTuple

import numpy as np
from numba import prange

from ..controllers.forces import (
    controls_workspace,
    dog_forces,
    flock_constants,
    sheep_program_forces,
    sheep_workspace,
    strombom_forces,
)
from ..controllers.kinds import SHEEP_PROGRAM, STROMBOM, ControllerBatch, PaperSheep
from ..world.compiled import episode, kernel
from ..world.geometry import Constant, World
from ..world.rules import (
    accelerate,
    capture,
    episode_constants,
    forces_workspace,
    forget,
    move,
    remember,
    sheep_forces,
)
from .episodes import ABSENT, EpisodeResults, Trajectories
from .step import start_episode


class Sizes(NamedTuple):
    """The sizes of every episode of a batch: its agents, their features and its steps."""

    sheep: int
    dogs: int
    features: int  # a dog's, every group
    sheep_features: int  # a sheep program's
    steps: int


@episode
def _episode(
    pens,
    pen_fences,
    pen_fence_starts,
    kind,
    code,
    code_args,
    stack_size,
    sheep_kind,
    sheep_code,
    sheep_code_args,
    sheep_stack_size,
    seed,
    n_sheep,
    n_dogs,
    n_features,
    n_sheep_features,
    steps,
    record,
    sheep_track,
    dog_track,
    dog_velocity_track,
    captured_at,
):
    rng_state = np.empty(1, dtype=np.uint64)
    sheep = np.empty((n_sheep, 2))
    sheep_velocity = np.empty((n_sheep, 2))
    dogs = np.empty((n_dogs, 2))
    dog_velocity = np.empty((n_dogs, 2))
    free = np.empty(n_sheep, dtype=np.bool_)
    pen = start_episode(pens, seed, rng_state, sheep, sheep_velocity, dogs, dog_velocity, free)
    c = np.empty(pens.shape[1])
    episode_constants(pens[pen], rng_state, c)
    flock_constants(sheep_kind, sheep_code_args, c)
    # The episode's flock: the first n_sheep of those spawned; the rest stay where they spawned.
    n_sheep = int(c[Constant.FLOCK])
    spawned = sheep
    sheep, sheep_velocity, free = sheep[:n_sheep], sheep_velocity[:n_sheep], free[:n_sheep]
    captured_at[n_sheep:] = ABSENT
    captured_at = captured_at[:n_sheep]
    fences = pen_fences[pen_fence_starts[pen] : pen_fence_starts[pen + 1]]
    all_dogs = np.ones(n_dogs, dtype=np.bool_)
    controls = controls_workspace(n_features, stack_size, n_dogs)
    forget(c, controls[2])
    sheep_controls = sheep_workspace(n_sheep, n_sheep_features, sheep_stack_size, sheep_code.shape[0])
    dog_force = np.empty((n_dogs, 2))
    sheep_force = np.empty((n_sheep, 2))
    workspace = forces_workspace(n_sheep)  # captured_at comes from Trajectories.allocate: all -1
    if record:
        sheep_track[0] = spawned
        dog_track[0] = dogs
        dog_velocity_track[0] = dog_velocity
    n_captured = 0
    for step in range(steps):
        # controllers.forces.controller_forces, then step.world_step, written out: the calls cost
        # 6-10% of an episode (CPU per episode, interleaved: docs/results/performance.md#the-step-order),
        # and writing them out gives the speed back. tests/test_env.py checks that the stepped
        # batch (step.world_step) plays the kernel's episodes exactly.
        remember(c, dogs, sheep, free, controls[2])
        if kind == STROMBOM:
            strombom_forces(c, code_args, dogs, dog_velocity, sheep, free, dog_force, controls[1])
        else:
            dog_forces(c, code, code_args, dogs, sheep, free, rng_state, dog_force, controls)
        sheep_forces(c, fences, sheep, free, dogs, sheep_force, workspace)
        if sheep_kind == SHEEP_PROGRAM:  # the paper's sheep add nothing
            sheep_program_forces(
                c, sheep_code, sheep_code_args, sheep, free, dogs, rng_state, sheep_force, sheep_controls
            )
        accelerate(c, dog_velocity, dog_force, all_dogs, c[Constant.V_DOG])
        move(c, fences, dogs, dog_velocity, all_dogs, rng_state)
        accelerate(c, sheep_velocity, sheep_force, free, c[Constant.V_SHEEP])
        move(c, fences, sheep, sheep_velocity, free, rng_state)
        n_captured += capture(c, sheep, sheep_velocity, free, captured_at, step + 1)
        if record:
            sheep_track[step + 1] = spawned
            dog_track[step + 1] = dogs
            dog_velocity_track[step + 1] = dog_velocity
        elif n_captured == n_sheep:
            break  # nothing left that can change the episode's outcome
    return n_captured


@kernel
def _batch(pens, controllers, flocks, episodes, sizes, record, tracks, captured):
    """Episode e of `episodes` (each episode's controller, sheep controller and seed) with
    `controllers[...]` and `flocks[...]` (`ControllerBatch`es), in parallel; `pens` the world's
    (`World.pen_constants`, `.pen_fences`, `.pen_fence_starts`); `tracks` the frames (sheep,
    dogs, dog velocities, capture frames) of every episode with `record`. `_episode` keeps its
    arguments one by one: taking them in tuples made an evolved dog's episode 6% slower
    (tools/compare_kernel.py, 7 rounds)."""
    pen_constants, pen_fences, pen_fence_starts = pens
    episode_controller, episode_sheep, episode_seed = episodes
    sheep_track, dog_track, dog_velocity_track, captured_at = tracks
    for e in prange(episode_seed.shape[0]):
        p = episode_controller[e]
        q = episode_sheep[e]
        track = np.int64(e) if record else np.int64(0)
        captured[e] = _episode(
            pen_constants,
            pen_fences,
            pen_fence_starts,
            controllers.kinds[p],
            controllers.code[controllers.code_starts[p] : controllers.code_starts[p + 1]],
            controllers.arguments[controllers.argument_starts[p] : controllers.argument_starts[p + 1]],
            controllers.stack_size,
            flocks.kinds[q],
            flocks.code[flocks.code_starts[q] : flocks.code_starts[q + 1]],
            flocks.arguments[flocks.argument_starts[q] : flocks.argument_starts[q + 1]],
            flocks.stack_size,
            episode_seed[e],
            sizes.sheep,
            sizes.dogs,
            sizes.features,
            sizes.sheep_features,
            sizes.steps,
            record,
            sheep_track[track],
            dog_track[track],
            dog_velocity_track[track],
            captured_at[e],
        )


def run_kernel(
    world: World,
    controllers: ControllerBatch,
    episode_controller: np.ndarray,
    episode_seeds: np.ndarray,
    record: bool = False,
    sheep: ControllerBatch | None = None,
    episode_sheep: np.ndarray | None = None,
) -> EpisodeResults:
    """Run episode e with controller `episode_controller[e]` from seed `episode_seeds[e]`,
    its sheep those of `sheep` controller `episode_sheep[e]` (default: the paper's sheep).

    With `record`, the result carries every frame of every episode (memory grows with
    episodes x steps x agents: ask for trajectories of a few episodes only).
    """
    n = len(episode_seeds)
    # Not recording, the compiled loop still takes track arrays: one frame of one episode, unused.
    out = Trajectories.allocate(n, n if record else 1, world.steps + 1 if record else 1, world.sheep, world.dogs)
    captured = np.zeros(n, dtype=np.int64)
    if sheep is None:
        sheep, episode_sheep = ControllerBatch.of([PaperSheep()]), None
    if episode_sheep is None:
        episode_sheep = np.zeros(n, dtype=np.int64)
    episodes = (
        np.ascontiguousarray(episode_controller, dtype=np.int64),
        np.ascontiguousarray(episode_sheep, dtype=np.int64),
        np.ascontiguousarray(episode_seeds, dtype=np.uint64),
    )
    sizes = Sizes(world.sheep, world.dogs, world.feature_count, world.sheep_feature_count, world.steps)
    started = time.perf_counter()
    _batch(
        (world.pen_constants, world.pen_fences, world.pen_fence_starts),
        controllers,
        sheep,
        episodes,
        sizes,
        record,
        (out.sheep, out.dogs, out.dog_velocity, out.captured_at),
        captured,
    )
    seconds = time.perf_counter() - started
    trajectories = out if record else None
    return EpisodeResults(captured, "kernel", seconds, trajectories, captured_at=out.captured_at)
