"""The episode's start and the step order (docs/world.md#step-order), written once: every
engine calls these.

`start_episode` seeds the episode's stream, draws its pen and spawns its agents: the kernel,
the stepped batch and the pymunk engine start every episode with it.

A step is: the dogs' forces from their controller (`controllers.forces.controller_forces`,
or forces given from outside in the environments); `push`, the sheep's forces (the paper's,
plus a sheep program's with one: `controllers.forces.sheep_controller_forces`) and every
agent's acceleration with its speed cap; the move with the fence rule (`move_agents`, dogs
first; the pymunk engine moves bodies with its solver instead, docs/world.md#the-pymunk-engine);
and capture. `world_step` is the whole step after the dogs' forces: the stepped batch of the
environments runs it, and the pymunk engine runs `push`. The batch kernel writes these same
calls out in its episode loop, since calling them cost it 6-10% of an episode
(docs/results/performance.md#the-step-order); the tests check that it plays `world_step`'s
episodes exactly.
"""

from __future__ import annotations

import numpy as np

from ..controllers.forces import sheep_controller_forces
from ..world.compiled import rule
from ..world.geometry import Constant
from ..world.rules import accelerate, capture, draw_world, move, sheep_forces, spawn


@rule
def start_episode(
    pens: np.ndarray,
    seed: np.uint64,
    rng_state: np.ndarray,
    sheep: np.ndarray,
    sheep_velocity: np.ndarray,
    dogs: np.ndarray,
    dog_velocity: np.ndarray,
    free: np.ndarray,
) -> int:
    """Start an episode from `seed`: its stream `rng_state` (uint64 (1,)) seeded, its pen drawn
    (the stream's first draw, with pen.placements only: `rules.draw_world`), its agents spawned
    in that pen's regions (`rules.spawn`) and every sheep free; the pen, a row of `pens`."""
    rng_state[0] = seed
    pen = draw_world(pens[0], rng_state)
    spawn(pens[pen], rng_state, sheep, sheep_velocity, dogs, dog_velocity)
    free[:] = True
    return pen


@rule
def push(
    c: np.ndarray,
    fences: np.ndarray,
    dogs: np.ndarray,
    dog_velocity: np.ndarray,
    dog_force: np.ndarray,
    sheep: np.ndarray,
    sheep_velocity: np.ndarray,
    free: np.ndarray,
    all_dogs: np.ndarray,
    sheep_force: np.ndarray,
    workspace: tuple[np.ndarray, np.ndarray],
    sheep_controller: tuple[int, np.ndarray, np.ndarray],
    sheep_workspace: tuple,
    rng_state: np.ndarray,
) -> None:
    """Steps 3 and 4 given the dogs' forces: the force on every free sheep (the paper's,
    plus the sheep controller's, whose noise draws from `rng_state`), then every dog and
    free sheep accelerated, v += F dt within its speed cap. `all_dogs` is all True,
    `sheep_force` scratch, `workspace` from `forces_workspace`; `sheep_controller` is
    (kind, code, code_args) of a sheep controller (`controllers.kinds`), and
    `sheep_workspace` from `controllers.forces.sheep_workspace`."""
    sheep_forces(c, fences, sheep, free, dogs, sheep_force, workspace)
    kind, code, code_args = sheep_controller
    sheep_controller_forces(kind, c, code, code_args, sheep, free, dogs, rng_state, sheep_force, sheep_workspace)
    accelerate(c, dog_velocity, dog_force, all_dogs, c[Constant.V_DOG])
    accelerate(c, sheep_velocity, sheep_force, free, c[Constant.V_SHEEP])


@rule
def move_agents(
    c: np.ndarray,
    fences: np.ndarray,
    dogs: np.ndarray,
    dog_velocity: np.ndarray,
    sheep: np.ndarray,
    sheep_velocity: np.ndarray,
    free: np.ndarray,
    all_dogs: np.ndarray,
    rng_state: np.ndarray,
) -> None:
    """Step 5: the dogs, then the free sheep, moved with the paper's fence rule."""
    move(c, fences, dogs, dog_velocity, all_dogs, rng_state)
    move(c, fences, sheep, sheep_velocity, free, rng_state)


@rule
def world_step(
    c: np.ndarray,
    fences: np.ndarray,
    dogs: np.ndarray,
    dog_velocity: np.ndarray,
    dog_force: np.ndarray,
    sheep: np.ndarray,
    sheep_velocity: np.ndarray,
    free: np.ndarray,
    all_dogs: np.ndarray,
    sheep_force: np.ndarray,
    workspace: tuple[np.ndarray, np.ndarray],
    sheep_controller: tuple[int, np.ndarray, np.ndarray],
    sheep_workspace: tuple,
    rng_state: np.ndarray,
    captured_at: np.ndarray,
    frame: int,
) -> int:
    """Steps 3 to 6 given the dogs' forces: `push`, `move_agents`, then capture, recording
    `frame` in `captured_at`. Returns how many sheep were captured."""
    push(
        c,
        fences,
        dogs,
        dog_velocity,
        dog_force,
        sheep,
        sheep_velocity,
        free,
        all_dogs,
        sheep_force,
        workspace,
        sheep_controller,
        sheep_workspace,
        rng_state,
    )
    move_agents(c, fences, dogs, dog_velocity, sheep, sheep_velocity, free, all_dogs, rng_state)
    return capture(c, sheep, sheep_velocity, free, captured_at, frame)
