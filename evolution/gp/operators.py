"""The paper's initialisation, selection and variation (docs/world.md#genetic-program).

Where the paper differs from DEAP's operators, these are small functions on DEAP's trees:
- growth: each node below the root is a leaf with probability `grow_leaf_probability`
  (DEAP's genGrow uses the set's terminal ratio and draws a random height);
- mutation: a node below the root, never the root, is replaced by a freshly grown subtree
  that cannot make the tree deeper than `max_depth` (DEAP's mutUniform may pick the root
  and has no depth limit);
- crossover: a child deeper than `max_depth` is discarded and its sibling kept, and the
  discards are counted (DEAP's staticLimit substitutes a parent instead);
- with `max_size`, a child of either operator larger than that many nodes is discarded too,
  and an initial tree larger than it is drawn again.
The subtree swap does what DEAP's cxOnePoint does, and the selections of selection.py what
DEAP's selectors do, but they draw from a private `random.Random`: DEAP's draw from the
global generator, which another thread (an in-process Dask scheduler, say) may also draw
from at any time, and that would make a run depend on timing. Depths count the root `pair` as
depth 0, as DEAP's `height` does.
"""

from __future__ import annotations

import copy
import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from shepherd_pymunk.controllers.loading import program_from_text
from shepherd_pymunk.controllers.program import ProgramError
from shepherd_pymunk.scenario.schema import GP, Scenario

from .primitives import Individual, Language, constant_node, tree_from_text
from .selection import selector


@dataclass
class Breeding:
    """What making one generation's offspring did."""

    mutations: int = 0
    crossovers: int = 0
    discarded: int = 0  # children deeper than max_depth or larger than max_size
    constant_mutations: int = 0

    def add(self, other: Breeding) -> None:
        """Accumulate `other` into this count."""
        self.mutations += other.mutations
        self.crossovers += other.crossovers
        self.discarded += other.discarded
        self.constant_mutations += other.constant_mutations


def node_depths(tree: Sequence) -> list[int]:
    """The depth of every node of a prefix tree, the root at depth 0."""
    depths, pending = [], [0]
    for node in tree:
        depth = pending.pop()
        depths.append(depth)
        pending.extend([depth + 1] * node.arity)
    return depths


def _subtree(lang: Language, rng: random.Random, depth: int, is_leaf: Callable[[int], bool]) -> list:
    """A float-typed subtree in prefix order whose root sits at `depth`."""
    nodes, pending = [], [depth]
    while pending:
        depth = pending.pop()
        if is_leaf(depth):
            leaf = rng.choice(lang.leaves)
            nodes.append(constant_node(lang.constant.draw(rng)) if lang.is_constant_leaf(leaf) else leaf)
        else:
            function = rng.choice(lang.functions)
            nodes.append(function)
            pending.extend([depth + 1] * function.arity)
    return nodes


def grown_subtree(lang: Language, rng: random.Random, depth: int, max_depth: int, leaf_probability: float) -> list:
    """A grown subtree rooted at `depth`: each node a leaf with `leaf_probability`, always
    a leaf at `max_depth`."""
    return _subtree(lang, rng, depth, lambda d: d >= max_depth or rng.random() < leaf_probability)


def full_tree(lang: Language, rng: random.Random, depth: int) -> Individual:
    """`pair(x, y)` with every leaf at exactly `depth`."""

    def is_leaf(d: int) -> bool:
        return d >= depth

    return Individual([lang.root, *_subtree(lang, rng, 1, is_leaf), *_subtree(lang, rng, 1, is_leaf)])


def grown_tree(lang: Language, rng: random.Random, max_depth: int, leaf_probability: float) -> Individual:
    """`pair(x, y)` with both subtrees grown from depth 1 (see grown_subtree)."""
    return Individual(
        [
            lang.root,
            *grown_subtree(lang, rng, 1, max_depth, leaf_probability),
            *grown_subtree(lang, rng, 1, max_depth, leaf_probability),
        ]
    )


def within_size(size: int, max_size: int | None) -> bool:
    """Whether a tree of `size` nodes keeps to `max_size` (None: no limit)."""
    return max_size is None or size <= max_size


def _drawn_within(draw: Callable[[], Individual], max_size: int | None) -> Individual:
    """The first tree `draw` gives that has at most `max_size` nodes."""
    tree = draw()
    while not within_size(len(tree), max_size):
        tree = draw()
    return tree


def seeded_trees(lang: Language, scenario: Scenario) -> list[Individual]:
    """`gp.initial_programs` as trees; ProgramError naming the entry for a text that is not a
    program of the scenario (the controllers' parser says why), or is deeper than `max_depth`
    or larger than `max_size`."""
    settings, trees = scenario.gp, []
    for index, text in enumerate(settings.initial_programs):
        where = f"gp.initial_programs[{index}]"
        try:
            program_from_text(text, scenario)
        except ProgramError as error:
            raise ProgramError(f"{where}: {error}") from None
        tree = tree_from_text(text, lang)
        if tree.height > settings.max_depth:
            raise ProgramError(f"{where}: depth {tree.height}, deeper than gp.max_depth ({settings.max_depth})")
        if not within_size(len(tree), settings.max_size):
            raise ProgramError(f"{where}: {len(tree)} nodes, more than gp.max_size ({settings.max_size})")
        trees.append(tree)
    return trees


def initial_population(
    lang: Language, settings: GP, rng: random.Random, seeded: Sequence[Individual] = ()
) -> list[Individual]:
    """The paper's ramped half-and-half: the first half full trees of depth `ramp_depth`,
    the rest grown up to `max_depth`; with `max_size`, a tree larger than it is drawn again.
    The `seeded` trees (`seeded_trees`) then take the places of the first draws, so that the
    draws, and the generator's state after them, are those of a population without them."""
    full = settings.population // 2

    def draw_full() -> Individual:
        return full_tree(lang, rng, settings.ramp_depth)

    def draw_grown() -> Individual:
        return grown_tree(lang, rng, settings.max_depth, settings.grow_leaf_probability)

    population = [_drawn_within(draw_full, settings.max_size) for _ in range(full)] + [
        _drawn_within(draw_grown, settings.max_size) for _ in range(settings.population - full)
    ]
    population[: len(seeded)] = [copy.deepcopy(tree) for tree in seeded]
    return population


def mutate(individual: Individual, lang: Language, settings: GP, rng: random.Random) -> Individual:
    """Replace, in place, a uniformly chosen subtree below the root with a grown one that
    keeps the tree within `max_depth`."""
    index = rng.randrange(1, len(individual))
    depth = node_depths(individual[: index + 1])[index]
    replaced = individual.searchSubtree(index)
    individual[replaced] = grown_subtree(lang, rng, depth, settings.max_depth, settings.grow_leaf_probability)
    return individual


def mutate_constant(individual: Individual, lang: Language, rng: random.Random) -> Individual:
    """Replace, in place, one uniformly chosen constant with a fresh draw from normal(0,
    sigma), as DEAP's mutEphemeral does in mode "one"; a tree without constants is left as
    it is."""
    constants = [index for index, node in enumerate(individual) if lang.is_constant(node)]
    if constants:
        individual[rng.choice(constants)] = constant_node(lang.constant.draw(rng))
    return individual


def crossover(
    first: Individual, second: Individual, max_depth: int, rng: random.Random, max_size: int | None = None
) -> tuple[list[Individual], int]:
    """Swap uniformly chosen subtrees below the roots of two parents.

    Returns the children no deeper than `max_depth` and with at most `max_size` nodes (new
    trees; the parents are untouched) and how many were discarded for being deeper or larger.
    """
    depths = (node_depths(first), node_depths(second))
    points = (rng.randrange(1, len(first)), rng.randrange(1, len(second)))
    spans = (first.searchSubtree(points[0]), second.searchSubtree(points[1]))
    kept = []
    for me, other in ((0, 1), (1, 0)):
        tree, mine, theirs = (first, second)[me], spans[me], spans[other]
        outside = max(max(depths[me][: mine.start]), max(depths[me][mine.stop :], default=0))
        inserted = depths[me][points[me]] + max(depths[other][theirs]) - depths[other][points[other]]
        size = len(tree) - (mine.stop - mine.start) + (theirs.stop - theirs.start)
        if max(outside, inserted) <= max_depth and within_size(size, max_size):
            kept.append(Individual(tree[: mine.start] + (first, second)[other][theirs] + tree[mine.stop :]))
    return kept, 2 - len(kept)


def breed(
    population: Sequence[Individual], count: int, lang: Language, settings: GP, rng: random.Random
) -> tuple[list[Individual], Breeding]:
    """`count` offspring of an evaluated population, each from a subtree mutation
    (probability `p_mutation`), a constant mutation (`p_constant_mutation`) or a crossover
    of parents chosen by `gp.selection`; the offspring's fitness is unset. A mutant larger
    than `max_size` is discarded, as crossover's children deeper or larger than the limits are."""
    select = selector(population, settings, rng)
    offspring: list[Individual] = []
    report = Breeding()
    while len(offspring) < count:
        draw = rng.random()
        if draw < settings.p_mutation:
            mutant = mutate(Individual(select()), lang, settings, rng)
            report.mutations += 1
            if within_size(len(mutant), settings.max_size):
                offspring.append(mutant)
            else:
                report.discarded += 1
        elif draw < settings.p_mutation + settings.p_constant_mutation:
            offspring.append(mutate_constant(Individual(select()), lang, rng))
            report.constant_mutations += 1
        else:
            first = select()
            second = select()
            children, discarded = crossover(first, second, settings.max_depth, rng, settings.max_size)
            offspring.extend(children[: count - len(offspring)])
            report.crossovers += 1
            report.discarded += discarded
    return offspring, report
