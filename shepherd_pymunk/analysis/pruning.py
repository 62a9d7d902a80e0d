"""Approximate pruning: a smaller program that drops the branches a dog rarely takes.

Unlike the exact simplifier, pruning changes what the program does, so its result is always
a new program, measured on its own and never taken for the original. It watches the
original on some episodes (every dog's features at every step, the program evaluated on all
of them at once), counts how many of those steps take each side of each `qif`, replaces a
`qif` by its other side when one side is taken on fewer than `share` of the steps, and runs
the exact simplifier on what is left (docs/programs.md#pruning).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..engines.episodes import Trajectories
from ..scenario.features import enabled_features
from ..scenario.schema import Scenario
from ..world.geometry import build_world
from ..world.rules import dog_features, forget, remember
from .expression import CONST, FEATURE, Forest, Node, to_text
from .simplify import simplify

_ARITHMETIC: dict[str, Callable[..., np.ndarray]] = {
    "add": np.add,
    "sub": np.subtract,
    "mul": np.multiply,
    "neg": np.negative,
    "div": lambda a, b: np.where(b != 0.0, a / np.where(b != 0.0, b, 1.0), 1.0),  # protected: 1 when b = 0
}


def observed_features(scenario: Scenario, trajectories: Trajectories) -> np.ndarray:
    """Every dog's features (the scenario's terminals, in its order) at the start of every
    step of the recorded episodes: float64 (episodes x steps x dogs, features)."""
    world = build_world(scenario)
    columns = [feature.index for feature in enabled_features(scenario)]
    everything = np.empty(world.feature_count)
    rows = []
    memory = np.empty((world.dogs, 3))
    for episode in range(trajectories.sheep.shape[0]):
        forget(world.constants, memory)
        for frame in range(trajectories.frames - 1):
            free = trajectories.free(episode, frame)
            dogs, sheep = trajectories.dogs[episode, frame], trajectories.sheep[episode, frame]
            remember(world.constants, dogs, sheep, free, memory)
            for dog in range(world.dogs):
                dog_features(world.constants, dog, dogs, sheep, free, memory, everything)
                rows.append(everything[columns].copy())
    return np.array(rows).reshape(-1, len(columns))


@dataclass(frozen=True)
class Evaluation:
    """A program's value at every observed step, and how often each qif took each side."""

    force: np.ndarray  # float64 (steps, 2): a non-finite component counts as 0, as in the engines
    taken: dict[Node, tuple[int, int]]  # qif -> (steps taking its then side, steps taking its else side)


def evaluate_on(root: Node, names: list[str], features: np.ndarray) -> Evaluation:
    """`root` (a `pair`) on every row of `features` (columns in `names`' order), evaluated
    as the engines evaluate it: only the taken side of a qif counts as reached."""
    if not root.deterministic:
        raise ValueError("a program that draws noise cannot be pruned")
    column = {name: i for i, name in enumerate(names)}
    taken: dict[Node, tuple[int, int]] = {}

    def value(node: Node, reached: np.ndarray) -> np.ndarray:
        if node.op == CONST:
            return np.full(len(reached), node.value)
        if node.op == FEATURE:
            return features[:, column[node.name]]
        if node.op == "qif":
            a, b = (value(child, reached) for child in node.children[:2])
            holds = a <= b  # NaN compares false: the else side
            then_count, else_count = taken.get(node, (0, 0))
            taken[node] = (then_count + int((holds & reached).sum()), else_count + int((~holds & reached).sum()))
            then, otherwise = value(node.children[2], reached & holds), value(node.children[3], reached & ~holds)
            return np.where(holds, then, otherwise)
        return _ARITHMETIC[node.op](*(value(child, reached) for child in node.children))

    everywhere = np.ones(len(features), dtype=bool)
    with np.errstate(all="ignore"):
        force = np.stack([value(child, everywhere) for child in root.children], axis=1)
    return Evaluation(np.where(np.isfinite(force), force, 0.0), taken)


def pruned_node(forest: Forest, root: Node, taken: dict[Node, tuple[int, int]], steps: int, share: float) -> Node:
    """`root` with every qif one of whose sides is taken on fewer than `share` of `steps`
    replaced by its other side (a qif never reached is left as it is)."""

    def rebuilt(node: Node) -> Node:
        if node.op == "qif" and node in taken:
            then_count, else_count = taken[node]
            if then_count + else_count and then_count < share * steps:
                return rebuilt(node.children[3])
            if then_count + else_count and else_count < share * steps:
                return rebuilt(node.children[2])
        if not node.children:
            return node
        return forest.apply(node.op, *(rebuilt(child) for child in node.children))

    return rebuilt(root)


@dataclass(frozen=True)
class Pruned:
    """A pruned program: its text (simplified exactly), its size, and the share of the
    observed steps on which its force differs from the original's."""

    text: str
    size: int
    differs: float


def prune(text: str, scenario: Scenario, trajectories: Trajectories, share: float) -> Pruned:
    """The program `text` pruned of the qif sides taken on fewer than `share` of the steps of
    `trajectories` (episodes the original played), then simplified exactly."""
    if not 0.0 <= share < 1.0:
        raise ValueError(f"share must be in [0, 1) (got {share})")
    features = observed_features(scenario, trajectories)
    names = [feature.name for feature in enabled_features(scenario)]
    forest = Forest()
    root = forest.parse(text, scenario)
    original = evaluate_on(root, names, features)
    cut = pruned_node(forest, root, original.taken, len(features), share)
    simplified = simplify(to_text(cut), scenario)
    pruned_root = Forest().parse(simplified.text, scenario)
    force = evaluate_on(pruned_root, names, features).force
    differs = float(np.mean(np.any(force != original.force, axis=1))) if len(features) else 0.0
    return Pruned(simplified.text, pruned_root.size, differs)
