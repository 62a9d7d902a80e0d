"""How large the initial population's trees are: the sizes a scenario's `gp` settings can
draw, so that a search that could not draw them is refused when the scenario is read.

The ramped half-and-half initial population (evolution/gp/operators.py) draws `pair(x, y)`
trees whose two subtrees start at depth 1. A full tree of depth D has every node above
depth D a function and every node at D a leaf; a grown tree of `max_depth` has each node
above it a leaf with `grow_leaf_probability`, and every node at it a leaf. Each function is
drawn uniformly from `gp.functions`. A tree larger than `gp.max_size` is drawn again, so the
share of trees within it says how many draws each costs.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .language import FUNCTIONS

#: The most nodes the initial trees may average: a population of such trees is already
#: gigabytes, and each is drawn whole before it is kept or drawn again.
MAX_MEAN_SIZE = 100_000
#: The least share of the drawn trees that may keep to gp.max_size: about a thousand draws
#: for each tree kept.
MIN_SHARE_WITHIN = 1e-3


def leaf_chances(depth: int, leaf_probability: float) -> list[float]:
    """The chance that a node at depth 1, 2, ..., `depth` is a leaf: `leaf_probability`
    above `depth` (0 for a full tree, `grow_leaf_probability` for a grown one), 1 at it."""
    return [leaf_probability] * (depth - 1) + [1.0]


def smallest_size(functions: list[str], leaf: list[float]) -> int:
    """The fewest nodes a tree can have: each subtree's leaf as early as it may be, else a
    chain of the function with the fewest arguments."""
    fewest, subtree = min(FUNCTIONS[name] for name in functions), 1
    for chance in reversed(leaf):
        subtree = 1 if chance > 0.0 else 1 + fewest * subtree
    return 1 + 2 * subtree


def mean_size(functions: list[str], leaf: list[float]) -> float:
    """The mean number of nodes of a tree, the root `pair` included."""
    arity = float(np.mean([FUNCTIONS[name] for name in functions]))
    subtree = 1.0
    for chance in reversed(leaf):
        subtree = chance + (1.0 - chance) * (1.0 + arity * subtree)
    return 1.0 + 2.0 * subtree


def share_within(functions: tuple[str, ...], leaf: tuple[float, ...], most: int) -> float:
    """The chance that a tree has at most `most` nodes (1 when `most` is at least twice the
    mean: by Markov's inequality at least half of the trees keep to it, and the search can
    draw them)."""
    if most >= 2.0 * mean_size(list(functions), list(leaf)):
        return 1.0
    return _share_within(functions, leaf, most)


@lru_cache(maxsize=64)  # a scenario's settings are checked each time one is made
def _share_within(functions: tuple[str, ...], leaf: tuple[float, ...], most: int) -> float:
    """The chance that a tree has at most `most` nodes: its size distribution, level by
    level from the deepest, each a mixture over the functions of the sum of their children's
    sizes (convolutions, cut at `most` nodes: sizes only grow towards the root)."""
    arities = sorted({FUNCTIONS[name] for name in functions})
    weights = {a: sum(FUNCTIONS[name] == a for name in functions) / len(functions) for a in arities}
    one = np.zeros(most + 1)
    one[1] = 1.0
    subtree = one  # distribution of a subtree's size, from the deepest level up
    for chance in reversed(leaf):
        powers = {1: subtree}
        for a in range(2, max(arities) + 1):
            powers[a] = _convolved(powers[a - 1], subtree)
        functions_part = sum(weights[a] * np.roll(powers[a], 1) for a in arities)  # the function node itself
        functions_part[0] = 0.0  # what np.roll moved round from beyond `most`
        subtree = chance * one + (1.0 - chance) * functions_part
    tree = np.roll(_convolved(subtree, subtree), 1)
    tree[0] = 0.0
    return float(min(1.0, tree.sum()))


def _convolved(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """The distribution of the sum of two independent sizes, cut to `first`'s length."""
    length = len(first)
    size = 1 << (2 * length - 1).bit_length()
    both = np.fft.irfft(np.fft.rfft(first, size) * np.fft.rfft(second, size), size)[:length]
    return np.clip(both, 0.0, None)  # rounding leaves tiny negative values
