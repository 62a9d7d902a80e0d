"""Running controllers on a scenario with either engine: the one entry point both use."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..controllers.program import Program, ProgramBatch
from ..scenario.schema import Scenario
from ..world.geometry import build_world
from ..world.rng import episode_seeds
from .episodes import EpisodeResults
from .kernel import run_kernel


def simulate(
    scenario: Scenario,
    programs: Sequence[Program],
    episode_program: np.ndarray,
    seeds: np.ndarray,
    engine: str | None = None,
    trajectories: bool = False,
) -> EpisodeResults:
    """Run episode e of program `programs[episode_program[e]]` from seed `seeds[e]`.

    `engine` is `kernel` or `pymunk` (default: the scenario's). With `trajectories`, every
    frame of every episode comes back too.
    """
    engine = engine or scenario.engine
    if engine == "kernel":
        return run_kernel(build_world(scenario), ProgramBatch.of(programs), episode_program, seeds, record=trajectories)
    if engine == "pymunk":
        from .pymunk_engine import run_pymunk

        return run_pymunk(scenario, programs, episode_program, seeds, record=trajectories)
    raise ValueError(f"unknown engine {engine!r}")


def run_episodes(
    scenario: Scenario,
    program: Program,
    episodes: int,
    seed: int | None = None,
    engine: str | None = None,
    trajectories: bool = False,
    stream: int = 0,
) -> EpisodeResults:
    """Run `episodes` fresh episodes of one program, their starts drawn from `seed`
    (default: the scenario's) and `stream`."""
    seed = scenario.seed if seed is None else seed
    seeds = episode_seeds(seed, episodes, stream)
    return simulate(scenario, [program], np.zeros(episodes, dtype=np.int64), seeds, engine, trajectories)
