"""Running controllers on a scenario with either engine: the one entry point both use."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..controllers.kinds import Controller, ControllerBatch
from ..scenario.schema import Scenario
from ..world.geometry import build_world
from ..world.rng import episode_seeds
from .episodes import EpisodeResults
from .kernel import run_kernel


def simulate(
    scenario: Scenario,
    controllers: Sequence[Controller],
    episode_controller: np.ndarray,
    seeds: np.ndarray,
    engine: str | None = None,
    trajectories: bool = False,
) -> EpisodeResults:
    """Run episode e of controller `controllers[episode_controller[e]]` from seed `seeds[e]`.

    `engine` is `kernel` or `pymunk` (default: the scenario's). With `trajectories`, every
    frame of every episode comes back too.
    """
    engine = engine or scenario.engine
    if engine == "kernel":
        return run_kernel(
            build_world(scenario), ControllerBatch.of(controllers), episode_controller, seeds, record=trajectories
        )
    if engine == "pymunk":
        from .pymunk_engine import run_pymunk

        return run_pymunk(scenario, controllers, episode_controller, seeds, record=trajectories)
    raise ValueError(f"unknown engine {engine!r}")


def run_episodes(
    scenario: Scenario,
    controller: Controller,
    episodes: int,
    seed: int | None = None,
    engine: str | None = None,
    trajectories: bool = False,
    stream: int = 0,
) -> EpisodeResults:
    """Run `episodes` fresh episodes of one controller, their starts drawn from `seed`
    (default: the scenario's) and `stream`."""
    seed = scenario.seed if seed is None else seed
    seeds = episode_seeds(seed, episodes, stream)
    return simulate(scenario, [controller], np.zeros(episodes, dtype=np.int64), seeds, engine, trajectories)
