"""Running controllers on a scenario with either engine: the one entry point both use, and
where a controller's kind picks what runs it (a learned policy: the stepped batch engine)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..controllers.kinds import LEARNED_POLICY, Controller, ControllerBatch, ControllerError, PaperSheep
from ..scenario.schema import Scenario
from ..world.geometry import Constant, build_world, world_constants
from ..world.rng import episode_seeds
from ..world.rules import draw_world, episode_constants
from .episodes import EpisodeResults
from .kernel import run_kernel
from .step import start_episode
from .stepped import run_stepped


def simulate(
    scenario: Scenario,
    controllers: Sequence[Controller],
    episode_controller: np.ndarray,
    seeds: np.ndarray,
    engine: str | None = None,
    trajectories: bool = False,
    sheep: Sequence[Controller] | None = None,
    episode_sheep: np.ndarray | None = None,
) -> EpisodeResults:
    """Run episode e of controller `controllers[episode_controller[e]]` from seed `seeds[e]`,
    its sheep driven by `sheep[episode_sheep[e]]` (default: the paper's sheep; with one sheep
    controller `episode_sheep` may be left out).

    `engine` is `kernel` or `pymunk` (default: the scenario's). With `trajectories`, every
    frame of every episode comes back too, with the pen each episode drew. A learned policy
    runs alone, on the stepped batch engine (`stepped.run_stepped`); ControllerError in one
    line if it cannot run as asked.
    """
    engine = engine or scenario.engine
    sheep = list(sheep) if sheep is not None else [PaperSheep()]
    if episode_sheep is None:
        if len(sheep) != 1:
            raise ValueError("several sheep controllers need episode_sheep")
        episode_sheep = np.zeros(len(seeds), dtype=np.int64)
    if any(controller.kind == LEARNED_POLICY for controller in controllers):
        if len(controllers) != 1:
            raise ControllerError("a learned policy runs alone: one controller for every episode")
        results = run_stepped(scenario, controllers[0], seeds, engine, trajectories, sheep)  # type: ignore[arg-type]
    elif engine == "kernel":
        results = run_kernel(
            build_world(scenario),
            ControllerBatch.of(controllers),
            episode_controller,
            seeds,
            record=trajectories,
            sheep=ControllerBatch.of(sheep),
            episode_sheep=episode_sheep,
        )
    elif engine == "pymunk":
        from .pymunk_engine import run_pymunk

        results = run_pymunk(scenario, controllers, episode_controller, seeds, trajectories, sheep, episode_sheep)
    else:
        raise ValueError(f"unknown engine {engine!r}")
    if results.trajectories is not None and results.trajectories.pens is not None:
        results.trajectories.pens[:] = drawn_worlds(scenario, seeds)
    if results.trajectories is not None and results.trajectories.visions is not None:
        results.trajectories.visions[:] = drawn_visions(scenario, seeds)
    return results


def drawn_worlds(scenario: Scenario, seeds: np.ndarray) -> np.ndarray:
    """The world each episode started from `seeds` draws (`Scenario.placed`), int64: its
    stream's first draw, as both engines make it (`rules.draw_world`); all 0 without
    pen.placements and drawn_obstacles."""
    first = world_constants(scenario)  # the count of worlds is every world's
    return np.array([draw_world(first, np.array([seed], dtype=np.uint64)) for seed in seeds], dtype=np.int64)


def drawn_visions(scenario: Scenario, seeds: np.ndarray) -> np.ndarray:
    """The vision radius of each episode started from `seeds` (inf: the whole field): the
    scenario's, or with a range the radius its start draws (`rules.episode_constants`)."""
    vision = scenario.dogs.vision_range
    if vision is None or vision[0] == vision[1]:
        return np.full(len(seeds), np.inf if vision is None else vision[0])
    world = build_world(scenario)
    rng_state, free = np.empty(1, dtype=np.uint64), np.empty(world.sheep, dtype=np.bool_)
    sheep, dogs = np.empty((world.sheep, 2)), np.empty((world.dogs, 2))
    radii, c = [], np.empty(world.pen_constants.shape[1])
    for seed in seeds:
        pen = start_episode(
            world.pen_constants, np.uint64(seed), rng_state, sheep, sheep.copy(), dogs, dogs.copy(), free
        )
        episode_constants(world.pen_constants[pen], rng_state, c)
        radii.append(math.sqrt(c[Constant.VISION2]))
    return np.array(radii)


def run_episodes(
    scenario: Scenario,
    controller: Controller,
    episodes: int,
    seed: int | None = None,
    engine: str | None = None,
    trajectories: bool = False,
    stream: int = 0,
    sheep: Controller | None = None,
) -> EpisodeResults:
    """Run `episodes` fresh episodes of one controller, their starts drawn from `seed`
    (default: the scenario's) and `stream`, against `sheep` (default: the paper's sheep)."""
    seed = scenario.seed if seed is None else seed
    seeds = episode_seeds(seed, episodes, stream)
    flock = None if sheep is None else [sheep]
    return simulate(scenario, [controller], np.zeros(episodes, dtype=np.int64), seeds, engine, trajectories, flock)
