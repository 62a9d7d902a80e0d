"""What an engine returns: per-episode captured fractions and, on request, whole trajectories."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: `captured_at` of a sheep never captured, and of a row past its episode's flock.
NEVER, ABSENT = -1, -2


def flock_sizes(captured_at: np.ndarray) -> np.ndarray:
    """How many sheep each episode had, from its capture frames (last axis: sheep rows)."""
    return (captured_at != ABSENT).sum(axis=-1)


def standard_error(values: np.ndarray) -> float:
    """Standard error of the mean of `values` (0 for fewer than two)."""
    n = len(values)
    return float(values.std(ddof=1) / np.sqrt(n)) if n > 1 else 0.0


@dataclass(frozen=True)
class Trajectories:
    """Every agent's position at every step of some episodes.

    Frame 0 is the start; frame t is the state after step t. `captured_at[e, s]` is the
    first frame at which sheep s of episode e is in the pen, or -1 if it never is.
    `pens[e]` is the world episode e drew (`Scenario.placed`: its pen and drawn layout,
    docs/world.md#placements); None: world 0 for all.
    `visions[e]` is the radius its dogs saw within (docs/world.md#vision; inf: the whole field).
    With `sheep.count: [low, high]` an episode's flock is its first rows (docs/world.md#flock-size):
    the rows past it are not its sheep, stay where they spawned and have `captured_at` ABSENT
    (`one` gives an episode alone, trimmed to its flock).
    """

    sheep: np.ndarray  # float64 (episodes, steps + 1, sheep, 2)
    dogs: np.ndarray  # float64 (episodes, steps + 1, dogs, 2)
    dog_velocity: np.ndarray  # float64 (episodes, steps + 1, dogs, 2)
    captured_at: np.ndarray  # int64 (episodes, sheep)
    pens: np.ndarray | None = None  # int64 (episodes,)
    visions: np.ndarray | None = None  # float64 (episodes,)

    @classmethod
    def allocate(cls, episodes: int, tracked: int, frames: int, sheep: int, dogs: int) -> Trajectories:
        """Zeroed tracks of `frames` frames for `tracked` episodes, and `captured_at` for all
        `episodes` (an engine fills captured_at always and the tracks only when recording)."""
        return cls(
            np.zeros((tracked, frames, sheep, 2)),
            np.zeros((tracked, frames, dogs, 2)),
            np.zeros((tracked, frames, dogs, 2)),
            np.full((episodes, sheep), -1, dtype=np.int64),
            np.zeros(episodes, dtype=np.int64),
            np.full(episodes, np.inf),
        )

    def flock(self, episode: int) -> int:
        """How many sheep `episode` had."""
        return int(flock_sizes(self.captured_at[episode]))

    def one(self, episode: int) -> Trajectories:
        """`episode` alone, its tracks trimmed to its own flock: episode 0 of the result."""
        n, keep = self.flock(episode), slice(episode, episode + 1)
        return Trajectories(
            self.sheep[keep, :, :n],
            self.dogs[keep],
            self.dog_velocity[keep],
            self.captured_at[keep, :n],
            None if self.pens is None else self.pens[keep],
            None if self.visions is None else self.visions[keep],
        )

    def pen(self, episode: int) -> int:
        """The world `episode` drew: the index for `Scenario.placed`."""
        return 0 if self.pens is None else int(self.pens[episode])

    def vision(self, episode: int) -> float | None:
        """The radius `episode`'s dogs saw within; None: the whole field."""
        radius = np.inf if self.visions is None else float(self.visions[episode])
        return None if radius == np.inf else radius

    @property
    def frames(self) -> int:
        """Frames per episode: the start plus one per step."""
        return self.sheep.shape[1]

    def free(self, episode: int, frame: int) -> np.ndarray:
        """Which sheep of `episode` are still free at `frame` (rows past its flock never are)."""
        captured_at = self.captured_at[episode]
        return (captured_at == NEVER) | (captured_at > frame)

    def free_track(self, episode: int) -> np.ndarray:
        """Which sheep of `episode` are free at each frame: bool (frames, sheep)."""
        captured_at = self.captured_at[episode][None, :]
        return (captured_at == NEVER) | (captured_at > np.arange(self.frames)[:, None])

    def captured_count(self, episode: int) -> np.ndarray:
        """How many sheep of `episode` are captured at each frame."""
        captured_at = self.captured_at[episode]
        frames = np.arange(self.frames)
        return ((captured_at[None, :] >= 0) & (captured_at[None, :] <= frames[:, None])).sum(axis=1)


@dataclass(frozen=True)
class EpisodeResults:
    """The outcome of a batch of episodes."""

    captured: np.ndarray  # int64 (episodes,): sheep in the pen after the last step
    engine: str
    seconds: float
    trajectories: Trajectories | None = None
    # int64 (episodes, sheep): the frame at which each sheep entered the pen, -1 if it never did
    captured_at: np.ndarray = field(kw_only=True)

    @property
    def flocks(self) -> np.ndarray:
        """int64 (episodes,): each episode's flock size (docs/world.md#flock-size)."""
        return flock_sizes(self.captured_at)

    @property
    def fractions(self) -> np.ndarray:
        """Captured fraction of each episode, of its own flock: the paper's fitness of one episode."""
        return self.captured / self.flocks

    @property
    def mean(self) -> float:
        """Mean captured fraction."""
        return float(self.fractions.mean())

    @property
    def sem(self) -> float:
        """Standard error of the mean captured fraction (0 for a single episode)."""
        return standard_error(self.fractions)

    @property
    def none_captured(self) -> float:
        """Share of episodes in which no sheep was captured."""
        return float((self.captured == 0).mean())
