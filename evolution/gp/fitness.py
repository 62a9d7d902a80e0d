"""Programs to fitnesses: many episodes in one engine call, on this machine or on Dask.

A backend returns the frame at which each sheep of each episode entered the pen; the captured
fraction (the paper's fitness) and the pen time (`gp.tie_break`) both come from those frames.

A measurement runs every program on `episodes` fresh starts. Episode e of a measurement
runs program e mod n (programs interleaved, so that the engine's threads share big and
small programs evenly) from the e-th seed of `episode_seeds(seed, n * episodes, stream)`;
with shared starts (`gp.shared_episodes`), from the (e // n)-th of `episode_seeds(seed,
episodes, stream)`, so every program meets the same starts. Every episode therefore has a
fixed seed whoever runs it, and a backend may split the episodes any way it likes: the
fitnesses come out the same.

Which stream each measurement draws its starts from is `streams.py`'s business.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numba
import numpy as np

from shepherd_pymunk.controllers.kinds import Controller
from shepherd_pymunk.controllers.program import Program
from shepherd_pymunk.engines.episodes import flock_sizes
from shepherd_pymunk.engines.simulate import simulate
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.world.rng import episode_seeds

from .streams import FINAL_STREAM, STOP_STREAM, VALIDATION_STREAM, generation_stream


class Backend(Protocol):
    """Runs episodes: `capture_frames(programs, episode_program, seeds)` -> the frame at which
    each sheep of each episode entered the pen (-1: never), int64 (episodes, sheep)."""

    def capture_frames(
        self,
        programs: Sequence[Controller],
        episode_program: np.ndarray,
        seeds: np.ndarray,
        sheep: Sequence[Controller] | None = None,
        episode_sheep: np.ndarray | None = None,
    ) -> np.ndarray:
        """Episode e runs `programs[episode_program[e]]` from `seeds[e]`, against the sheep
        controller `sheep[episode_sheep[e]]` (default: the paper's sheep); its capture frames."""
        ...


def _capture_frames(
    scenario: Scenario,
    programs: Sequence[Controller],
    episode_program: np.ndarray,
    seeds: np.ndarray,
    sheep: Sequence[Controller] | None = None,
    episode_sheep: np.ndarray | None = None,
) -> np.ndarray:
    return simulate(scenario, programs, episode_program, seeds, sheep=sheep, episode_sheep=episode_sheep).captured_at


class LocalBackend:
    """This machine: one engine call, the batch engine on `threads` numba threads."""

    def __init__(self, scenario: Scenario, threads: int | None = None) -> None:
        self.scenario = scenario
        self.threads = threads

    def capture_frames(
        self,
        programs: Sequence[Controller],
        episode_program: np.ndarray,
        seeds: np.ndarray,
        sheep: Sequence[Controller] | None = None,
        episode_sheep: np.ndarray | None = None,
    ) -> np.ndarray:
        """See Backend."""
        if self.threads is not None:
            numba.set_num_threads(self.threads)  # per calling thread, so set it where the engine runs
        return _capture_frames(self.scenario, programs, episode_program, seeds, sheep, episode_sheep)


class DaskBackend:
    """A Dask distributed cluster: the episodes split into `chunks_per_worker` chunks per
    worker, each chunk one engine call on a worker. The workers must be able to import
    shepherd_pymunk (install this project in their environment)."""

    def __init__(self, scenario: Scenario, client: object, chunks_per_worker: int = 2) -> None:
        self.scenario = scenario
        self.client = client
        self.chunks_per_worker = chunks_per_worker

    def capture_frames(
        self,
        programs: Sequence[Controller],
        episode_program: np.ndarray,
        seeds: np.ndarray,
        sheep: Sequence[Controller] | None = None,
        episode_sheep: np.ndarray | None = None,
    ) -> np.ndarray:
        """See Backend."""
        client = self.client
        workers = max(1, len(client.nthreads()))  # type: ignore[attr-defined]
        chunks = [c for c in np.array_split(np.arange(len(seeds)), workers * self.chunks_per_worker) if len(c)]
        shared = client.scatter(list(programs), hash=False)  # type: ignore[attr-defined]
        flock = None if sheep is None else client.scatter(list(sheep), hash=False)  # type: ignore[attr-defined]
        futures = [
            client.submit(
                _capture_frames,
                self.scenario,
                shared,
                episode_program[c],
                seeds[c],  # type: ignore[attr-defined]
                flock,
                None if episode_sheep is None else episode_sheep[c],
                pure=False,
            )
            for c in chunks
        ]
        return np.concatenate(client.gather(futures))  # type: ignore[attr-defined]


def captured_counts(frames: np.ndarray) -> np.ndarray:
    """Sheep in the pen at the end of each episode, from its capture frames (last axis: sheep)."""
    return (frames >= 0).sum(axis=-1)


def pen_time(frames: np.ndarray, steps: int) -> np.ndarray:
    """The share of each episode's sheep-steps spent in the pen, from its capture frames (last
    axis: sheep): a sheep penned at frame f of an episode of `steps` steps counts
    (steps + 1 - f) / steps, one never penned 0; the mean over its sheep. It is 1 only when
    every sheep is penned by the first step, and, at the same captured count, higher for the
    episode whose sheep went in sooner (`gp.tie_break`)."""
    penned = np.where(frames >= 0, steps + 1 - frames, 0)
    return penned.sum(axis=-1) / (flock_sizes(frames) * steps)  # over the episode's own flock


def capture_frames(
    backend: Backend,
    scenario: Scenario,
    programs: Sequence[Program],
    episodes: int,
    seed: int,
    stream: int,
    shared: bool = False,
) -> np.ndarray:
    """Capture frames, shape (len(programs), episodes, sheep), of every program on fresh starts:
    its own starts, or with `shared` the same starts for every program."""
    if shared:
        return frames_on_starts(backend, programs, episode_seeds(seed, episodes, stream))
    n = len(programs)
    plan = np.tile(np.arange(n, dtype=np.int64), episodes)
    frames = backend.capture_frames(programs, plan, episode_seeds(seed, n * episodes, stream))
    return frames.reshape(episodes, n, -1).transpose(1, 0, 2)


def frames_on_starts(backend: Backend, programs: Sequence[Program], starts: np.ndarray) -> np.ndarray:
    """Capture frames, shape (len(programs), len(starts), sheep), of every program from every
    start of `starts` (episode seeds)."""
    n = len(programs)
    plan = np.tile(np.arange(n, dtype=np.int64), len(starts))
    frames = backend.capture_frames(programs, plan, np.repeat(starts, n))
    return frames.reshape(len(starts), n, -1).transpose(1, 0, 2)


def generation_starts(scenario: Scenario, seed: int, generation: int) -> np.ndarray:
    """The shared starts of a generation (`gp.shared_episodes`): its scenario.episodes seeds."""
    return episode_seeds(seed, scenario.episodes, generation_stream(generation))


def fractions_of(scenario: Scenario, frames: np.ndarray) -> np.ndarray:
    """The captured fraction of each episode, of its own flock, from its capture frames (last
    axis: sheep rows; docs/world.md#flock-size)."""
    return captured_counts(frames) / flock_sizes(frames)


def captured_fractions(
    backend: Backend,
    scenario: Scenario,
    programs: Sequence[Program],
    episodes: int,
    seed: int,
    stream: int,
    shared: bool = False,
) -> np.ndarray:
    """Captured fractions, shape (len(programs), episodes), of every program on fresh starts:
    its own starts, or with `shared` the same starts for every program."""
    return fractions_of(scenario, capture_frames(backend, scenario, programs, episodes, seed, stream, shared))


def generation_frames(
    backend: Backend, scenario: Scenario, programs: Sequence[Program], seed: int, generation: int
) -> np.ndarray:
    """The capture frames of each program of a generation in each of its scenario.episodes
    episodes, shape (programs, episodes, sheep): new starts every generation, the same for
    every program with `gp.shared_episodes` (`generation_starts`)."""
    if scenario.gp.shared_episodes:
        return frames_on_starts(backend, programs, generation_starts(scenario, seed, generation))
    return capture_frames(backend, scenario, programs, scenario.episodes, seed, generation_stream(generation))


def generation_fractions(
    backend: Backend, scenario: Scenario, programs: Sequence[Program], seed: int, generation: int
) -> np.ndarray:
    """The captured fraction of each program of a generation in each of its episodes, shape
    (programs, episodes) (`generation_frames`)."""
    return fractions_of(scenario, generation_frames(backend, scenario, programs, seed, generation))


def generation_fitness(
    backend: Backend, scenario: Scenario, programs: Sequence[Program], seed: int, generation: int
) -> np.ndarray:
    """The paper's fitness of each program in a generation: the mean captured fraction over
    the scenario's episodes."""
    return generation_fractions(backend, scenario, programs, seed, generation).mean(axis=1)


def validation_fractions(
    backend: Backend, scenario: Scenario, programs: Sequence[Program], episodes: int, seed: int
) -> np.ndarray:
    """The captured fractions of each program on `episodes` validation starts, shape
    (len(programs), episodes)."""
    return captured_fractions(backend, scenario, programs, episodes, seed, VALIDATION_STREAM)


def validation_fitness(
    backend: Backend, scenario: Scenario, programs: Sequence[Program], episodes: int, seed: int
) -> np.ndarray:
    """The mean captured fraction of each program over `episodes` validation starts."""
    return validation_fractions(backend, scenario, programs, episodes, seed).mean(axis=1)


def stop_curve_fitness(backend: Backend, scenario: Scenario, programs: Sequence[Program]) -> np.ndarray:
    """The validation curve's value of each program (`gp.stop_after`): its mean captured
    fraction on the `gp.stop_episodes` starts of STOP_STREAM, the same starts for every program."""
    episodes, seed = scenario.gp.stop_episodes, scenario.seed
    return captured_fractions(backend, scenario, programs, episodes, seed, STOP_STREAM, shared=True).mean(axis=1)


def final_fractions(backend: Backend, scenario: Scenario, program: Program, episodes: int, seed: int) -> np.ndarray:
    """The captured fractions of `program` over `episodes` starts that evolution never saw."""
    return captured_fractions(backend, scenario, [program], episodes, seed, FINAL_STREAM)[0]
