"""Sheep genomes of five real numbers (`coevolution.sheep_genome: forces`,
docs/world.md#sheep-coefficients): the coefficients of the sheep's own forces, in the order of
`FORCE_KEYS`, each kept within `coevolution.forces_spread` of the scenario's value.

They are bred as the trees are (operators.breed), with the same `gp` settings: elites, the
parent selection of `gp.selection`, and a mutation with probability p_mutation +
p_constant_mutation, a crossover otherwise. The two operators are DEAP's for real vectors,
drawn from the run's private `random.Random` (DEAP's draw from the global generator):
- crossover: cxBlend with alpha = 0.5, gene by gene, each child clipped into the range;
- mutation: mutGaussian, each gene with probability 1/5 moved by a normal step whose sigma
  is a tenth of its range, then clipped into it.
"""

from __future__ import annotations

import random
from collections.abc import Sequence

import numpy as np

from shepherd_pymunk.controllers.sheep_forces import FORCE_KEYS, SheepForces
from shepherd_pymunk.scenario.schema import GP, Scenario

from .operators import Breeding
from .primitives import Fitness
from .selection import selector

#: cxBlend's alpha: a child gene lies up to half the parents' distance beyond either parent.
BLEND_ALPHA = 0.5
#: Each gene's probability of a mutation step, and the step's sigma as a fraction of its range.
GENE_MUTATION = 1.0 / len(FORCE_KEYS)
STEP_OF_RANGE = 0.1


class ForceGenome(list):
    """Five coefficients under evolution, with a fitness; its text is its `SheepForces`'.

    Defined here rather than with `deap.creator` so that it unpickles in any process that can
    import this module (checkpoints)."""

    def __init__(self, values: Sequence[float]) -> None:
        super().__init__(float(value) for value in values)
        self.fitness = Fitness()

    def __str__(self) -> str:
        return self.controller.text

    @property
    def controller(self) -> SheepForces:
        """The sheep these coefficients make, as the engines run them."""
        return SheepForces(tuple(self))


def force_bounds(scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """Each coefficient's lowest and highest value: the scenario's times 1 - spread and
    1 + spread (`coevolution.forces_spread`)."""
    assert scenario.coevolution is not None, "a scenario with a coevolution section"
    spread = scenario.coevolution.forces_spread
    centre = np.array(SheepForces.of(scenario.forces).values)
    return centre * (1.0 - spread), centre * (1.0 + spread)


def _clipped(values: Sequence[float], low: np.ndarray, high: np.ndarray) -> ForceGenome:
    return ForceGenome(min(max(value, lo), hi) for value, lo, hi in zip(values, low, high))


def initial_genomes(count: int, low: np.ndarray, high: np.ndarray, rng: random.Random) -> list[ForceGenome]:
    """`count` genomes, each coefficient uniform in its range, drawn genome by genome."""
    return [ForceGenome(rng.uniform(lo, hi) for lo, hi in zip(low, high)) for _ in range(count)]


def blend(
    first: Sequence[float], second: Sequence[float], low: np.ndarray, high: np.ndarray, rng: random.Random
) -> tuple[ForceGenome, ForceGenome]:
    """DEAP's cxBlend (alpha BLEND_ALPHA) of two parents, each child clipped into the ranges."""
    one, two = [], []
    for x, y in zip(first, second):
        gamma = (1.0 + 2.0 * BLEND_ALPHA) * rng.random() - BLEND_ALPHA
        one.append((1.0 - gamma) * x + gamma * y)
        two.append(gamma * x + (1.0 - gamma) * y)
    return _clipped(one, low, high), _clipped(two, low, high)


def mutated(genome: Sequence[float], low: np.ndarray, high: np.ndarray, rng: random.Random) -> ForceGenome:
    """DEAP's mutGaussian: each gene with probability GENE_MUTATION moved by a normal step of
    sigma STEP_OF_RANGE times its range, clipped into the range."""
    moved = [
        value + rng.gauss(0.0, STEP_OF_RANGE * (hi - lo)) if rng.random() < GENE_MUTATION else value
        for value, lo, hi in zip(genome, low, high)
    ]
    return _clipped(moved, low, high)


def breed_genomes(
    population: Sequence[ForceGenome],
    count: int,
    low: np.ndarray,
    high: np.ndarray,
    settings: GP,
    rng: random.Random,
) -> tuple[list[ForceGenome], Breeding]:
    """`count` offspring of an evaluated population, each a mutant (probability p_mutation +
    p_constant_mutation) or a child of a crossover of parents chosen by `gp.selection`;
    the offspring's fitness is unset."""
    select = selector(population, settings, rng)  # type: ignore[arg-type]
    offspring: list[ForceGenome] = []
    report = Breeding()
    while len(offspring) < count:
        if rng.random() < settings.p_mutation + settings.p_constant_mutation:
            offspring.append(mutated(select(), low, high, rng))
            report.mutations += 1
        else:
            first, second = select(), select()
            offspring.extend(blend(first, second, low, high, rng)[: count - len(offspring)])
            report.crossovers += 1
    return offspring, report
