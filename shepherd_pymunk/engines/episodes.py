"""What an engine returns: per-episode captured fractions and, on request, whole trajectories."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def standard_error(values: np.ndarray) -> float:
    """Standard error of the mean of `values` (0 for fewer than two)."""
    n = len(values)
    return float(values.std(ddof=1) / np.sqrt(n)) if n > 1 else 0.0


@dataclass(frozen=True)
class Trajectories:
    """Every agent's position at every step of some episodes.

    Frame 0 is the start; frame t is the state after step t. `captured_at[e, s]` is the
    first frame at which sheep s of episode e is in the pen, or -1 if it never is.
    `pens[e]` is the placement episode e drew (docs/world.md#placements); None: pen 0 for all.
    `visions[e]` is the radius its dogs saw within (docs/world.md#vision; inf: the whole field).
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

    def pen(self, episode: int) -> int:
        """The placement `episode` drew: the index for `Scenario.placed`."""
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
        """Which sheep of `episode` are still free at `frame`."""
        captured_at = self.captured_at[episode]
        return (captured_at < 0) | (captured_at > frame)

    def captured_count(self, episode: int) -> np.ndarray:
        """How many sheep of `episode` are captured at each frame."""
        captured_at = self.captured_at[episode]
        frames = np.arange(self.frames)
        return ((captured_at[None, :] >= 0) & (captured_at[None, :] <= frames[:, None])).sum(axis=1)


@dataclass(frozen=True)
class EpisodeResults:
    """The outcome of a batch of episodes."""

    captured: np.ndarray  # int64 (episodes,): sheep in the pen after the last step
    sheep: int
    engine: str
    seconds: float
    trajectories: Trajectories | None = None
    # int64 (episodes, sheep): the frame at which each sheep entered the pen, -1 if it never did
    captured_at: np.ndarray = field(kw_only=True)

    @property
    def fractions(self) -> np.ndarray:
        """Captured fraction of each episode: the paper's fitness of one episode."""
        return self.captured / self.sheep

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
