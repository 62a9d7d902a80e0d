"""Running a controller whose forces come from outside compiled code (a learned policy,
`controllers.kinds.LEARNED_POLICY`): every episode stepped together on the stepped batch
engine (`batch.py`, the world's compiled rules), the controller asked once a step for every
episode's forces, so its work is batched and the hot loop stays compiled.

Episode e starts from `seeds[e]` as the kernel starts it, and the results are the kernel's
kind: an `EpisodeResults`, with `Trajectories` if asked.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import ClassVar, Protocol

import numpy as np

from ..controllers.kinds import PAPER_SHEEP, Controller, ControllerError
from ..scenario.schema import Scenario
from ..world.geometry import Constant, build_world
from .batch import EpisodeBatch, reset, step
from .episodes import EpisodeResults, Trajectories


class SteppedController(Protocol):
    """A controller the stepped batch engine runs: it gives every episode's forces each step."""

    kind: ClassVar[int]

    def step_forces(self, batch: EpisodeBatch) -> np.ndarray:
        """The dogs' forces (episodes, dogs, 2) float64 in `batch`'s current state."""
        ...


def run_stepped(
    scenario: Scenario,
    controller: SteppedController,
    seeds: np.ndarray,
    engine: str,
    trajectories: bool,
    sheep: Sequence[Controller],
) -> EpisodeResults:
    """Episode e of `controller` from seed `seeds[e]`, against the paper's sheep, on the kernel
    engine's rules; as the kernel, an episode whose sheep are all penned stops counting, and
    with `trajectories` every frame of every episode is kept. ControllerError in one line if
    asked for another engine or other sheep."""
    if engine != "kernel":
        raise ControllerError(f"engine {engine}: a learned policy runs on the kernel engine's rules only")
    if any(flock.kind != PAPER_SHEEP for flock in sheep):
        raise ControllerError("a learned policy runs against the paper's sheep only")
    started = time.perf_counter()
    episodes = len(seeds)
    world = build_world(scenario)
    batch = EpisodeBatch.allocate(world, episodes)
    reset(world, batch, np.arange(episodes), seeds)
    steps, flocks = scenario.simulation.steps, batch.constants[:, Constant.FLOCK].astype(np.int64)
    track = Trajectories.allocate(episodes, episodes, steps + 1, world.sheep, world.dogs) if trajectories else None
    for frame in range(steps + 1):
        if track is not None:
            track.sheep[:, frame], track.dogs[:, frame], track.dog_velocity[:, frame] = (
                batch.sheep,
                batch.dogs,
                batch.dog_velocity,
            )
        if frame == steps or (track is None and (batch.captured == flocks).all()):
            break
        step(world, batch, controller.step_forces(batch), parallel=True)
    if track is not None:
        track.captured_at[:] = batch.captured_at
    seconds = time.perf_counter() - started
    return EpisodeResults(batch.captured.copy(), "kernel", seconds, track, captured_at=batch.captured_at.copy())
