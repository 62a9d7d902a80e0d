"""The random numbers of an episode: a SplitMix64 stream per episode.

Each episode owns a 64-bit state seeded from the run's seed, so that an episode's draws do
not depend on which thread runs it, nor on how many threads there are. The functions are
compiled and callable both from the engines' compiled loops and from Python.
"""

from __future__ import annotations

import numpy as np

from .compiled import rule

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)
_TO_UNIT = 1.0 / 9007199254740992.0  # 2**-53


@rule
def next_u64(state: np.ndarray) -> np.uint64:
    """Advance the one-element uint64 `state` and return the next 64 random bits."""
    state[0] += _GOLDEN
    z = state[0]
    z = (z ^ (z >> np.uint64(30))) * _MIX1
    z = (z ^ (z >> np.uint64(27))) * _MIX2
    return z ^ (z >> np.uint64(31))


@rule
def uniform(state: np.ndarray, low: float, high: float) -> float:
    """A draw from U[low, high) using the stream `state`."""
    return low + (high - low) * (float(next_u64(state) >> np.uint64(11)) * _TO_UNIT)


class EpisodeSeeds:
    """The episode seeds of (seed, stream), handed out in order: the first `count` it gives,
    however many at a time, are `episode_seeds(seed, count, stream)`."""

    def __init__(self, seed: int, stream: int = 0) -> None:
        """Start at the first seed of (seed, stream)."""
        self._generator = np.random.default_rng([seed, stream])

    def next(self, count: int | None = None) -> np.ndarray:
        """The next `count` seeds (uint64), or with no count the next one as a np.uint64."""
        seeds = self._generator.integers(
            0, np.iinfo(np.uint64).max, size=1 if count is None else count, dtype=np.uint64, endpoint=True
        )
        return seeds[0] if count is None else seeds


def episode_seeds(seed: int, count: int, stream: int = 0) -> np.ndarray:
    """`count` 64-bit episode seeds drawn from (seed, stream); the same arguments, the same seeds."""
    return EpisodeSeeds(seed, stream).next(count)
