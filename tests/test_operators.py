"""The paper's operators as property tests: the root stays `pair`, depths stay within
max_depth, trees stay typed and well formed, discarded crossover children are counted."""

from __future__ import annotations

import random

from helpers import make_scenario
from hypothesis import given, settings
from hypothesis import strategies as st

from evolution.gp.operators import breed, crossover, full_tree, grown_tree, initial_population, mutate, node_depths
from evolution.gp.primitives import Individual, language
from evolution.gp.selection import tournament
from shepherd_pymunk.scenario.schema import GP

SETTINGS = GP(max_depth=6, ramp_depth=3, population=20)
LANG = language(make_scenario(gp=SETTINGS.model_dump()))
SEEDS = st.integers(0, 2**32)


def well_formed(tree: Individual, max_depth: int) -> bool:
    """Root pair, every other node a float-typed node of the set, a complete prefix tree no
    deeper than max_depth."""
    if tree[0] is not LANG.root or any(node.ret is not float for node in tree[1:]):
        return False
    pending = 1
    for node in tree:
        if pending == 0:
            return False
        pending += node.arity - 1
    return pending == 0 and max(node_depths(tree)) <= max_depth


def random_tree(rng: random.Random) -> Individual:
    """A tree of the kind evolution meets: full or grown."""
    if rng.random() < 0.5:
        return full_tree(LANG, rng, rng.randint(1, SETTINGS.max_depth))
    return grown_tree(LANG, rng, SETTINGS.max_depth, SETTINGS.grow_leaf_probability)


def test_node_depths_matches_deap_height() -> None:
    rng = random.Random(3)
    for _ in range(50):
        tree = random_tree(rng)
        assert max(node_depths(tree)) == tree.height


@settings(max_examples=60, deadline=None)
@given(seed=SEEDS)
def test_initial_population_is_ramped_half_and_half(seed: int) -> None:
    population = initial_population(LANG, SETTINGS, random.Random(seed))
    assert len(population) == SETTINGS.population
    half = SETTINGS.population // 2
    for tree in population[:half]:  # full: every leaf at exactly ramp_depth
        depths = node_depths(tree)
        assert {d for d, node in zip(depths, tree) if node.arity == 0} == {SETTINGS.ramp_depth}
    for tree in population:
        assert well_formed(tree, SETTINGS.max_depth)


@settings(max_examples=200, deadline=None)
@given(seed=SEEDS)
def test_mutation_keeps_the_root_the_types_and_the_depth_limit(seed: int) -> None:
    rng = random.Random(seed)
    parent = random_tree(rng)
    before = str(parent)
    replay = random.Random()
    replay.setstate(rng.getstate())
    index = replay.randrange(1, len(parent))
    child = mutate(Individual(parent), LANG, SETTINGS, rng)
    assert well_formed(child, SETTINGS.max_depth)
    assert str(parent) == before
    # Exactly the subtree at a node below the root changed.
    replaced = parent.searchSubtree(index)
    grown = len(child) - (len(parent) - (replaced.stop - index))
    assert child[:index] == parent[:index] and child[index + grown :] == parent[replaced.stop :]
    assert child.searchSubtree(index).stop == index + grown


@settings(max_examples=200, deadline=None)
@given(seed=SEEDS)
def test_crossover_discards_and_counts_children_deeper_than_max_depth(seed: int) -> None:
    rng = random.Random(seed)
    first, second = random_tree(rng), random_tree(rng)
    before = (str(first), str(second))
    # Replay the crossover points to build both children naively.
    replay = random.Random()
    replay.setstate(rng.getstate())
    i, j = replay.randrange(1, len(first)), replay.randrange(1, len(second))
    a, b = first.searchSubtree(i), second.searchSubtree(j)
    naive = [
        Individual(first[: a.start] + second[b] + first[a.stop :]),
        Individual(second[: b.start] + first[a] + second[b.stop :]),
    ]
    kept, discarded = crossover(first, second, SETTINGS.max_depth, rng)
    assert [str(c) for c in kept] == [str(c) for c in naive if c.height <= SETTINGS.max_depth]
    assert discarded == sum(c.height > SETTINGS.max_depth for c in naive) == 2 - len(kept)
    assert all(well_formed(child, SETTINGS.max_depth) for child in kept)
    assert (str(first), str(second)) == before  # the parents are untouched


@settings(max_examples=200, deadline=None)
@given(seed=SEEDS, max_size=st.integers(3, 60))
def test_crossover_discards_and_counts_children_larger_than_max_size(seed: int, max_size: int) -> None:
    rng = random.Random(seed)
    first, second = random_tree(rng), random_tree(rng)
    replay = random.Random()
    replay.setstate(rng.getstate())
    unlimited, _ = crossover(first, second, SETTINGS.max_depth, replay)
    kept, discarded = crossover(first, second, SETTINGS.max_depth, rng, max_size)
    assert [str(c) for c in kept] == [str(c) for c in unlimited if len(c) <= max_size]
    assert discarded == 2 - len(kept)


def test_crossover_discards_happen_and_siblings_survive() -> None:
    rng = random.Random(0)
    deep = full_tree(LANG, rng, SETTINGS.max_depth)
    counts = [crossover(deep, deep, SETTINGS.max_depth, rng)[1] for _ in range(300)]
    assert 1 in counts and 0 in counts  # one child too deep while its sibling is kept


@settings(max_examples=40, deadline=None)
@given(seed=SEEDS, p_mutation=st.sampled_from([0.0, 0.05, 0.5, 1.0]))
def test_breed_fills_the_generation_with_valid_offspring(seed: int, p_mutation: float) -> None:
    rng = random.Random(seed)
    population = initial_population(LANG, SETTINGS, rng)
    for index, tree in enumerate(population):
        tree.fitness.values = (index / len(population), 0.0)
    settings_ = SETTINGS.model_copy(update={"p_mutation": p_mutation})
    offspring, report = breed(population, 19, LANG, settings_, rng)
    assert len(offspring) == 19
    assert all(well_formed(child, SETTINGS.max_depth) and not child.fitness.valid for child in offspring)
    assert report.mutations + 2 * report.crossovers - report.discarded >= 19
    if p_mutation == 1.0:
        assert report.crossovers == 0
    if p_mutation == 0.0:
        assert report.mutations == 0


@settings(max_examples=100, deadline=None)
@given(seed=SEEDS, size=st.integers(1, 5))
def test_tournament_picks_the_fittest_of_uniform_draws(seed: int, size: int) -> None:
    rng = random.Random(seed)
    population = [full_tree(LANG, rng, 1) for _ in range(8)]
    for tree in population:
        tree.fitness.values = (rng.choice([0.0, 0.5, 1.0]), 0.0)
    replay = random.Random()
    replay.setstate(rng.getstate())
    drawn = [replay.choice(population) for _ in range(size)]
    winner = tournament(population, size, rng)
    assert winner is max(drawn, key=lambda tree: tree.fitness.values[0])


@settings(max_examples=30, deadline=None)
@given(seed=SEEDS, max_size=st.integers(15, 40))
def test_a_size_limit_holds_from_the_first_generation_on(seed: int, max_size: int) -> None:
    limited = SETTINGS.model_copy(update={"max_size": max_size, "p_mutation": 0.3})
    rng = random.Random(seed)
    population = initial_population(LANG, limited, rng)
    assert all(len(tree) <= max_size and well_formed(tree, SETTINGS.max_depth) for tree in population)
    for index, tree in enumerate(population):
        tree.fitness.values = (index / len(population), 0.0)
    offspring, report = breed(population, 19, LANG, limited, rng)
    assert len(offspring) == 19 and all(len(child) <= max_size for child in offspring)
    assert report.mutations + 2 * report.crossovers - report.discarded >= 19


def test_a_size_limit_draws_initial_trees_again_until_they_fit() -> None:
    """The limited population's full half is the unlimited draws of full trees, those too
    large left out."""
    limited = SETTINGS.model_copy(update={"max_size": 16})
    population = initial_population(LANG, limited, random.Random(4))
    rng = random.Random(4)
    fitting: list[str] = []
    while len(fitting) < SETTINGS.population // 2:
        tree = full_tree(LANG, rng, SETTINGS.ramp_depth)
        if len(tree) <= 16:
            fitting.append(str(tree))
    assert [str(t) for t in population[: SETTINGS.population // 2]] == fitting
    unlimited = initial_population(LANG, SETTINGS, random.Random(4))
    assert any(len(tree) > 16 for tree in unlimited[: SETTINGS.population // 2])  # some were drawn again
