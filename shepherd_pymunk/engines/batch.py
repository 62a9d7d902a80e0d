"""Episodes stepped from outside, one step at a time: the state of many episodes in arrays,
reset and stepped by compiled calls (what the environments of `env.py` run on).

A step takes each dog's force from the caller instead of a controller and then runs the
batch engine's own `step.world_step`, its sheep driven by the batch's sheep controller (the
paper's sheep unless told), so an episode stepped here with the forces a program gives is
the kernel's episode, draw for draw. `step_parallel` runs every episode
of the batch in one parallel call; `step_serial` on the calling thread (cheaper for one).

With shaping constants (`shaping_constants`), every reset and step also stores the state's
shaping potential (`flock_potential`, docs/environments.md#rewards) in `potential`, computed
in the same compiled call; with zero weights it is left 0 and costs nothing.

`controller_forces_of` gives the forces a controller would apply to every episode's dogs in
the batch's current state (the kernel's step 1, a program's noise drawn from the episode's
own stream), and the actions within an environment's action space that have the same
effect: what behaviour cloning records (`learning/demonstrations.py`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import prange

from ..controllers.forces import controller_forces, controls_workspace, flock_constants, sheep_workspace
from ..controllers.kinds import Controller, PaperSheep
from ..scenario.schema import Scenario
from ..world.compiled import episode, kernel, rule
from ..world.geometry import Constant, World
from ..world.rules import accelerate, dog_features, episode_constants, forces_workspace, forget, remember
from .episodes import ABSENT, NEVER
from .step import start_episode, world_step


@rule
def all_features(
    c: np.ndarray, dogs: np.ndarray, sheep: np.ndarray, free: np.ndarray, memory: np.ndarray, out: np.ndarray
) -> None:
    """The dogs' memory updated for this state (`rules.remember`), then out[d] = every
    feature of dog d (`rules.dog_features`), for every dog: once a step."""
    remember(c, dogs, sheep, free, memory)
    for d in range(dogs.shape[0]):
        dog_features(c, d, dogs, sheep, free, memory, out[d])


#: The shaping constants' layout: the weights of the goal and spread terms, each already
#: divided by (sheep count x field diagonal), and of the dog term, divided by (dog count x
#: field diagonal). The goal is the entrance's midpoint of the episode's pen, from its constants.
GOAL_WEIGHT, SPREAD_WEIGHT, DOG_WEIGHT = range(3)


def shaping_constants(scenario: Scenario, goal_weight: float, spread_weight: float, dog_weight: float) -> np.ndarray:
    """float64 (3,): what `flock_potential` reads for `scenario`: the two flock weights over
    (sheep x the field's diagonal) and the dog weight over (dogs x the diagonal); all weights
    zero turns shaping off."""
    field = scenario.field
    diagonal = math.hypot(field.width, field.height)
    scale = scenario.sheep.most * diagonal  # a drawn flock's too: the weights stay one scale
    weights = (goal_weight / scale, spread_weight / scale, dog_weight / (scenario.dogs.count * diagonal))
    return np.array(weights, dtype=np.float64)


NO_SHAPING = np.zeros(3)


@rule
def _dogs_to_steering_points(c: np.ndarray, dogs: np.ndarray, features: np.ndarray) -> float:
    """The sum over the dogs of each one's distance to its steering point, read from its
    features (`rules.dog_features`, already relative to the dog with `feature_frame: relative`)."""
    at, total = int(c[Constant.STEERING_POINT_AT]), 0.0
    for d in range(dogs.shape[0]):
        dx, dy = features[d, at], features[d, at + 1]
        if not c[Constant.RELATIVE_FRAME]:  # the dog's own position, in the features' frame
            dx, dy = dx - features[d, int(c[Constant.POSITION_AT])], dy - features[d, int(c[Constant.POSITION_AT]) + 1]
        total += math.sqrt(dx * dx + dy * dy)
    return total


@rule
def flock_potential(
    c: np.ndarray, shaping: np.ndarray, sheep: np.ndarray, free: np.ndarray, dogs: np.ndarray, features: np.ndarray
) -> float:
    """Phi = -(w_goal * sum |x_s - goal| + w_spread * k * r + w_dog * sum |x_d - steer_d|)
    over the k free sheep s, r their root-mean-square distance to their centre of mass, and
    over the dogs d, steer_d dog d's steering point (its features, filled before this); the
    goal the pen entrance's midpoint (c's), the weights those of `shaping_constants`; 0 when
    none is free. One pass over the sheep: r from the sums of x and |x|^2."""
    count, sx, sy, squares, goal = 0, 0.0, 0.0, 0.0, 0.0
    for s in range(sheep.shape[0]):
        if free[s]:
            x, y = sheep[s, 0], sheep[s, 1]
            gx, gy = x - c[Constant.ENTRANCE_X], y - c[Constant.ENTRANCE_Y]
            goal += math.sqrt(gx * gx + gy * gy)  # sqrt, not hypot: a tenth of the cost
            count += 1
            sx += x
            sy += y
            squares += x * x + y * y
    if count == 0:
        return 0.0
    mx, my = sx / count, sy / count
    radius = math.sqrt(max(0.0, squares / count - (mx * mx + my * my)))
    phi = -(shaping[GOAL_WEIGHT] * goal + shaping[SPREAD_WEIGHT] * count * radius)
    if shaping[DOG_WEIGHT] != 0.0:
        phi -= shaping[DOG_WEIGHT] * _dogs_to_steering_points(c, dogs, features)
    return phi


@rule
def _shaped(
    c: np.ndarray, shaping: np.ndarray, sheep: np.ndarray, free: np.ndarray, dogs: np.ndarray, features: np.ndarray
) -> float:
    if shaping[GOAL_WEIGHT] == 0.0 and shaping[SPREAD_WEIGHT] == 0.0 and shaping[DOG_WEIGHT] == 0.0:
        return 0.0
    return flock_potential(c, shaping, sheep, free, dogs, features)


class EpisodeBatch(NamedTuple):
    """The state of `n` episodes of one world, row e being episode e. A named tuple, so the
    compiled calls read its fields by name; it is passed to them unpacked (`*batch`), since
    numba takes 31 arrays as arguments in 10 us a call and as one named tuple in 24."""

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
    memory: np.ndarray  # (n, dogs, 3): each dog's memory (docs/world.md#memory), after the last step
    potential: np.ndarray  # (n,): the shaping potential after the last step (0 without shaping)
    sheep_force: np.ndarray  # scratch, as the two below
    double: np.ndarray
    single: np.ndarray
    all_dogs: np.ndarray
    pen: np.ndarray  # int64 (n,): the world each episode drew (`Scenario.placed`; 0 without draws)
    constants: np.ndarray  # (n, constants): each episode's: its pen's, its vision radius drawn
    sheep_kind: np.ndarray  # int64 (1,): the sheep controller's kind (controllers.kinds)
    sheep_code: np.ndarray  # its code and arguments (`engine_arrays`)
    sheep_code_args: np.ndarray
    # Scratch: row e is episode e's `controllers.forces.sheep_workspace`.
    sheep_features: np.ndarray
    sheep_stack: np.ndarray
    sheep_active: np.ndarray
    sheep_other: np.ndarray
    sheep_saved: np.ndarray
    sheep_marks: np.ndarray
    sheep_lanes: np.ndarray

    @classmethod
    def allocate(cls, world: World, n: int, sheep_controller: Controller | None = None) -> EpisodeBatch:
        """Arrays for `n` episodes of `world`, their sheep driven by `sheep_controller`
        (default: the paper's sheep); reset them before stepping."""
        double, single = forces_workspace(world.sheep)
        sheep, dogs = (n, world.sheep, 2), (n, world.dogs, 2)
        flock = sheep_controller or PaperSheep()
        code, code_args = flock.engine_arrays()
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
            np.zeros((n, world.dogs, 3)),
            np.zeros(n),
            np.zeros(sheep),
            np.zeros((n, *double.shape)),
            np.zeros((n, *single.shape), dtype=np.float32),
            np.ones(world.dogs, dtype=np.bool_),
            np.zeros(n, dtype=np.int64),
            np.zeros((n, world.pen_constants.shape[1])),
            np.array([flock.kind], dtype=np.int64),
            np.ascontiguousarray(code, dtype=np.int8),
            np.ascontiguousarray(code_args, dtype=np.float64),
            *(
                np.zeros((n, *array.shape), dtype=array.dtype)
                for array in sheep_workspace(world.sheep, world.sheep_feature_count, flock.stack_size, len(code))
            ),
        )


@rule
def _reset_one(pens, shaping, e, seed, batch):
    batch.pen[e] = start_episode(
        pens,
        seed,
        batch.rng_state[e],
        batch.sheep[e],
        batch.sheep_velocity[e],
        batch.dogs[e],
        batch.dog_velocity[e],
        batch.free[e],
    )
    episode_constants(pens[batch.pen[e]], batch.rng_state[e], batch.constants[e])
    c = batch.constants[e]
    flock_constants(batch.sheep_kind[0], batch.sheep_code_args, c)
    n = int(c[Constant.FLOCK])  # the episode's flock: rows past it are not its sheep, never free
    batch.free[e, n:] = False
    batch.captured_at[e, :n] = NEVER
    batch.captured_at[e, n:] = ABSENT
    batch.frame[e] = batch.captured[e] = batch.newly[e] = 0
    forget(c, batch.memory[e])
    sheep, free = batch.sheep[e, :n], batch.free[e, :n]
    all_features(c, batch.dogs[e], sheep, free, batch.memory[e], batch.features[e])
    batch.potential[e] = _shaped(c, shaping, sheep, free, batch.dogs[e], batch.features[e])


@episode
def _reset(pens, shaping, episodes, seeds, *state):
    batch = EpisodeBatch(*state)
    for i in range(episodes.shape[0]):
        _reset_one(pens, shaping, episodes[i], seeds[i], batch)


@rule
def _step_one(pens, pen_fences, fence_starts, shaping, e, force, batch):
    c = batch.constants[e]
    n = int(c[Constant.FLOCK])  # every per-sheep array trimmed to the episode's flock, as the kernel's
    sheep, free = batch.sheep[e, :n], batch.free[e, :n]
    fences = pen_fences[fence_starts[batch.pen[e]] : fence_starts[batch.pen[e] + 1]]
    batch.frame[e] += 1
    batch.newly[e] = world_step(
        c,
        fences,
        batch.dogs[e],
        batch.dog_velocity[e],
        force[e],
        sheep,
        batch.sheep_velocity[e, :n],
        free,
        batch.all_dogs,
        batch.sheep_force[e, :n],
        (batch.double[e], batch.single[e]),
        (batch.sheep_kind[0], batch.sheep_code, batch.sheep_code_args),
        (
            batch.sheep_features[e, :n],
            batch.sheep_stack[e, :, :n],
            batch.sheep_active[e, :, :n],
            batch.sheep_other[e, :, :n],
            batch.sheep_saved[e, :, :n],
            batch.sheep_marks[e],
            batch.sheep_lanes[e, :n],
        ),
        batch.rng_state[e],
        batch.captured_at[e, :n],
        batch.frame[e],
    )
    batch.captured[e] += batch.newly[e]
    all_features(c, batch.dogs[e], sheep, free, batch.memory[e], batch.features[e])
    batch.potential[e] = _shaped(c, shaping, sheep, free, batch.dogs[e], batch.features[e])


@rule
def _finite(force):
    for e in range(force.shape[0]):
        for d in range(force.shape[1]):
            if not (math.isfinite(force[e, d, 0]) and math.isfinite(force[e, d, 1])):
                return False
    return True


@rule
def _step_serial(pens, pen_fences, fence_starts, shaping, force, *state):
    """Every episode on this thread, unless a force is not finite: then nothing, and False."""
    if not _finite(force):
        return False
    batch = EpisodeBatch(*state)
    for e in range(force.shape[0]):
        _step_one(pens, pen_fences, fence_starts, shaping, e, force, batch)
    return True


@kernel
def _step_parallel(pens, pen_fences, fence_starts, shaping, force, *state):
    batch = EpisodeBatch(*state)
    for e in prange(force.shape[0]):
        _step_one(pens, pen_fences, fence_starts, shaping, e, force, batch)


def reset(
    world: World, batch: EpisodeBatch, episodes: np.ndarray, seeds: np.ndarray, shaping: np.ndarray = NO_SHAPING
) -> None:
    """Start episode `episodes[i]` of `batch` afresh from the uint64 seed `seeds[i]`, as the
    kernel starts an episode from that seed (its pen, with pen.placements, drawn first; its
    potential with `shaping`)."""
    _reset(
        world.pen_constants,
        shaping,
        np.ascontiguousarray(episodes, dtype=np.int64),
        np.ascontiguousarray(seeds, dtype=np.uint64),
        *batch,
    )


def step(
    world: World, batch: EpisodeBatch, forces: np.ndarray, parallel: bool, shaping: np.ndarray = NO_SHAPING
) -> bool:
    """One step of every episode of `batch`, dog d of episode e pushed by `forces[e, d]`
    (float64 (n, dogs, 2)); fills `newly`, `captured`, `frame`, `features` and, with
    `shaping`, `potential`. Serially, a force that is not finite steps nothing and gives
    False (checked in the compiled call); in parallel the caller checks."""
    pens = (world.pen_constants, world.pen_fences, world.pen_fence_starts)
    if parallel:
        _step_parallel(*pens, shaping, forces, *batch)
        return True
    return _step_serial(*pens, shaping, forces, *batch)


@episode
def _controller_forces(
    constants,
    kind,
    code,
    code_args,
    stack_size,
    n_features,
    dogs,
    dog_velocity,
    sheep,
    free,
    memory,
    rng_state,
    forces,
    actions,
):
    controls = controls_workspace(n_features, stack_size, dogs.shape[1])
    all_dogs = np.ones(dogs.shape[1], dtype=np.bool_)
    velocity = np.empty((dogs.shape[1], 2))
    for e in range(dogs.shape[0]):
        c = constants[e]
        controls[2][:] = memory[e]  # as the last step left it: read, not updated again
        n = int(c[Constant.FLOCK])
        controller_forces(
            kind,
            c,
            code,
            code_args,
            dogs[e],
            dog_velocity[e],
            sheep[e, :n],
            free[e, :n],
            rng_state[e],
            forces[e],
            controls,
        )
        velocity[:] = dog_velocity[e]
        accelerate(c, velocity, forces[e], all_dogs, c[Constant.V_DOG])
        for d in range(dogs.shape[1]):
            actions[e, d, 0] = (velocity[d, 0] - dog_velocity[e, d, 0]) / c[Constant.DT]
            actions[e, d, 1] = (velocity[d, 1] - dog_velocity[e, d, 1]) / c[Constant.DT]


def controller_forces_of(world: World, batch: EpisodeBatch, controller: Controller) -> tuple[np.ndarray, np.ndarray]:
    """The forces `controller` applies to every episode's dogs in the batch's current state,
    float64 (n, dogs, 2), as the kernel computes them at this step (a program's noise drawn
    from each episode's stream, which this advances as the kernel's step 1 does, so that the
    next `step` with these forces plays the kernel's episode); and the actions of the same
    effect, (v' - v) / dt with v' the velocity the force gives (`rules.accelerate`, its speed
    cap included): within [-2 v_dog, 2 v_dog] / dt whatever the force's length."""
    code, code_args = controller.engine_arrays()
    forces, actions = np.empty_like(batch.dogs), np.empty_like(batch.dogs)
    _controller_forces(
        batch.constants,
        controller.kind,
        np.ascontiguousarray(code, dtype=np.int8),
        np.ascontiguousarray(code_args, dtype=np.float64),
        controller.stack_size,
        world.feature_count,
        batch.dogs,
        batch.dog_velocity,
        batch.sheep,
        batch.free,
        batch.memory,
        batch.rng_state,
        forces,
        actions,
    )
    return forces, actions
