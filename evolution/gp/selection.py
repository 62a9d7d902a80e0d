"""Parent selection: the paper's tournament, epsilon-lexicase over episodes, and two
tournaments against bloat, double and lexicographic (`gp.selection`,
docs/world.md#search-options).

Each does what DEAP's selTournament, selAutomaticEpsilonLexicase and selDoubleTournament
do, but draws from the run's private `random.Random` (DEAP's draw from the global
generator, which another thread may draw from too, and a run would depend on timing).
Lexicase reads each individual's per-episode captured fractions, `individual.cases`,
which evolution sets beside the mean fitness when episodes are shared.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from operator import attrgetter

import numpy as np

from shepherd_pymunk.scenario.schema import GP

from .primitives import Individual

_FITNESS = attrgetter("fitness")

Select = Callable[[], Individual]


def tournament(population: Sequence[Individual], size: int, rng: random.Random) -> Individual:
    """The fittest of `size` individuals drawn uniformly with replacement (the first on ties)."""
    return max((rng.choice(population) for _ in range(size)), key=_FITNESS)


def lexicographic_tournament(population: Sequence[Individual], size: int, rng: random.Random) -> Individual:
    """The fittest of `size` individuals drawn uniformly with replacement, the smallest of
    them on a tie in fitness, the first drawn on a tie in both (Luke and Panait 2002's
    lexicographic parsimony pressure: it costs no fitness, since size only breaks ties)."""
    return max((rng.choice(population) for _ in range(size)), key=lambda i: (*i.fitness.wvalues, -len(i)))


def double_tournament(
    population: Sequence[Individual], size: int, parsimony_size: float, rng: random.Random
) -> Individual:
    """Two tournament winners on fitness, then the smaller of the two with probability
    parsimony_size / 2 (a half when they are the same size), as DEAP's selDoubleTournament
    with fitness_first."""
    first, second = tournament(population, size, rng), tournament(population, size, rng)
    if len(first) > len(second):
        first, second = second, first
    probability = parsimony_size / 2 if len(first) < len(second) else 0.5
    return first if rng.random() < probability else second


class EpsilonLexicase:
    """Automatic epsilon-lexicase selection (La Cava et al. 2016) over the episodes.

    For each parent: the episodes in a random order; the candidates, at first everyone,
    keep only those within epsilon of the best on each episode in turn, until one is left
    or the episodes run out; then a uniform choice among them. Epsilon of an episode is the
    median absolute deviation of the population's fractions on it.
    """

    def __init__(self, population: Sequence[Individual], rng: random.Random) -> None:
        self.population, self.rng = population, rng
        self.cases = np.array([individual.cases for individual in population])
        self.epsilon = np.median(np.abs(self.cases - np.median(self.cases, axis=0)), axis=0)

    def __call__(self) -> Individual:
        """One parent."""
        candidates = np.arange(len(self.population))
        order = list(range(self.cases.shape[1]))
        self.rng.shuffle(order)
        for case in order:
            values = self.cases[candidates, case]
            candidates = candidates[values >= values.max() - self.epsilon[case]]
            if len(candidates) == 1:
                break
        return self.population[int(candidates[self.rng.randrange(len(candidates))])]


def selector(population: Sequence[Individual], settings: GP, rng: random.Random) -> Select:
    """The parent selection `settings.selection` names, over an evaluated population."""
    if settings.selection == "lexicase":
        return EpsilonLexicase(population, rng)
    if settings.selection == "double_tournament":
        return lambda: double_tournament(population, settings.tournament_size, settings.parsimony_size, rng)
    if settings.selection == "lexicographic":
        return lambda: lexicographic_tournament(population, settings.tournament_size, rng)
    return lambda: tournament(population, settings.tournament_size, rng)
