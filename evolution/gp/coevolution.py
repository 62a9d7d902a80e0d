"""Coevolution (docs/world.md#coevolution): dogs and sheep programs, each side measured
against a sample of the other's champions, on shared episodes.

Generation 0 is both initial populations; generation g > 0 is each side's elite clone(s) of
generation g - 1 and offspring bred from it, as in the one-sided loop (algorithm.py). Each
generation every dog meets `coevolution.sheep_opponents` sheep programs (and, with
`coevolution.paper_sheep`, the paper's sheep after them) and every sheep program
`coevolution.dog_opponents` dogs: the other side's champion of the previous
generation (its fittest) and the rest drawn, without replacement, from its hall of fame,
the champions of the `coevolution.hall_of_fame` generations before (in generation 0, drawn
from the other side's initial population). Every individual of both sides plays the
generation's `scenario.episodes` starts, the same for all, its e-th against opponent e mod
(its opponents), so that it plays as many episodes as in a one-sided run (`episode_plan`);
identical programs run once (`distinct`). A dog's fitness is its mean captured fraction; a
sheep program's is one minus its. With `mode: sheep` the dog side is the one fixed dog,
never bred. With `sheep_genome: forces` a sheep individual is five force coefficients
(force_genomes.py) instead of a program, bred with the same settings.

All the randomness comes from one `random.Random` seeded with the run's seed, whose state
the CoState carries, so a run resumed from any checkpoint continues exactly as it would have.
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
from deap import tools

from shepherd_pymunk.controllers.kinds import Controller, PaperSheep
from shepherd_pymunk.controllers.loading import load_controller
from shepherd_pymunk.controllers.program import Program, ProgramError
from shepherd_pymunk.controllers.sheep_forces import SheepForces, parse_sheep_forces
from shepherd_pymunk.scenario.schema import Coevolution as Settings
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.world.rng import episode_seeds

from .algorithm import generations
from .fitness import Backend, fractions_of
from .force_genomes import ForceGenome, breed_genomes, force_bounds, initial_genomes
from .operators import Breeding, breed, initial_population, seeded_trees
from .primitives import Individual, Language, encode, language, tree_from_text
from .streams import generation_stream

SIDES = ("dog", "sheep")
COLUMNS = (
    "generation",
    *(f"{side}_{stat}" for side in SIDES for stat in ("max", "mean", "min", "size_mean")),
    "episodes",
    "seconds",
)


@dataclass
class CoState:
    """A coevolution run after its latest generation: everything needed to continue it exactly.

    `champions[side]` holds each generation's fittest of that side as program text (with
    `mode: sheep`, the dog side's is the fixed dog's text every generation)."""

    generation: int
    dogs: list[Individual]  # empty with mode: sheep
    sheep: list[Individual] | list[ForceGenome]  # trees, or with sheep_genome: forces genomes
    rng_state: tuple
    logbook: tools.Logbook
    champions: dict[str, list[str]]
    breeding: dict[str, Breeding] = field(default_factory=lambda: {side: Breeding() for side in SIDES})
    seconds: float = 0.0

    @property
    def row(self) -> dict:
        """The logbook row of the latest generation."""
        return self.logbook[-1]

    def hall_of_fame(self, side: str, size: int) -> list[str]:
        """The side's hall of fame: its champions of the latest `size` generations, newest first, each once."""
        return list(dict.fromkeys(reversed(self.champions[side][-size:])))


CoCallback = Callable[[CoState], None]


def pairing_fractions(
    backend: Backend,
    scenario: Scenario,
    dogs: Sequence[Controller],
    sheep: Sequence[Controller],
    pairs: Sequence[tuple[int, int]],
    seeds: np.ndarray,
) -> np.ndarray:
    """The captured fraction of dog `dogs[i]` against sheep `sheep[j]` for each pairing (i, j)
    of `pairs` on every start of `seeds`, shape (pairings, starts): one engine call."""
    n = len(seeds)
    plan = np.array(pairs, dtype=np.int64).reshape(-1, 2)
    episode_dog = np.repeat(plan[:, 0], n)
    episode_sheep = np.repeat(plan[:, 1], n)
    frames = backend.capture_frames(list(dogs), episode_dog, np.tile(seeds, len(plan)), list(sheep), episode_sheep)
    return fractions_of(scenario, frames).reshape(len(plan), n)


def distinct(programs: Iterable[Program | SheepForces]) -> tuple[list[Program | SheepForces], np.ndarray]:
    """Each distinct program once (by text, in first-seen order), and for each program the
    row of its distinct one: identical programs on the same episodes score the same, so they
    run once (as in a one-sided run with shared episodes)."""
    rows: dict[str, int] = {}
    kept: list[Program | SheepForces] = []
    index = []
    for program in programs:
        if program.text not in rows:
            rows[program.text] = len(kept)
            kept.append(program)
        index.append(rows[program.text])
    return kept, np.array(index, dtype=np.int64)


def episode_plan(individuals: int, opponents: int, seeds: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Who meets whom on which start: individual i's e-th episode meets opponent e mod
    `opponents` from `seeds[e]`, so every individual meets every opponent on the same starts
    and on len(seeds) / opponents of them. Returns, per episode (individual-major), the
    individual, the opponent and the seed."""
    n = len(seeds)
    return (
        np.repeat(np.arange(individuals, dtype=np.int64), n),
        np.tile(np.arange(n, dtype=np.int64) % opponents, individuals),
        np.tile(seeds, individuals),
    )


class Coevolution:
    """The coevolution of `scenario` (its `coevolution` section), evaluating through `backend`."""

    def __init__(self, scenario: Scenario, backend: Backend) -> None:
        assert scenario.coevolution is not None, "a scenario with a coevolution section"
        self.scenario, self.backend = scenario, backend
        self.settings: Settings = scenario.coevolution
        self.gp = scenario.gp
        self.languages: dict[str, Language] = {side: language(scenario, side) for side in SIDES}  # type: ignore[arg-type]
        self.fixed_dog: Controller | None = (
            load_controller(self.settings.dog, scenario) if self.settings.dog is not None else None
        )
        if self.fixed_dog is not None and self.gp.initial_programs:
            raise ProgramError("gp.initial_programs: the dogs do not evolve here (coevolution.dog is fixed)")
        self.seeded = seeded_trees(self.languages["dog"], scenario)  # the dogs' warm start
        # The sheep side is bred with the dogs' gp settings, but for its own population's size.
        self.sheep_gp = self.gp.model_copy(update={"population": self.settings.sheep_population or self.gp.population})
        # With sheep_genome: forces, each coefficient's range (force_genomes.force_bounds).
        self.force_bounds = force_bounds(scenario) if self.settings.sheep_genome == "forces" else None

    @property
    def one_sided(self) -> bool:
        """Whether only the sheep evolve (`mode: sheep`)."""
        return self.fixed_dog is not None

    def start(self) -> CoState:
        """Generation 0: both initial populations (the sheep's only, with mode: sheep), evaluated."""
        started = time.perf_counter()
        rng = random.Random(self.scenario.seed)
        dogs = [] if self.one_sided else initial_population(self.languages["dog"], self.gp, rng, self.seeded)
        sheep: list = (
            initial_population(self.languages["sheep"], self.sheep_gp, rng)
            if self.force_bounds is None
            else initial_genomes(self.sheep_gp.population, *self.force_bounds, rng)
        )
        logbook = tools.Logbook()
        logbook.header = COLUMNS
        state = CoState(0, dogs, sheep, rng.getstate(), logbook, {side: [] for side in SIDES})
        self._evaluate(state, rng, started)
        return state

    def advance(self, state: CoState) -> None:
        """Breed and evaluate the next generation of each evolving side, updating `state` in place."""
        started = time.perf_counter()
        rng = random.Random()
        rng.setstate(state.rng_state)
        if not self.one_sided:
            state.dogs = self._bred(state.dogs, "dog", state, rng)
        state.sheep = self._bred(state.sheep, "sheep", state, rng)
        state.generation += 1
        self._evaluate(state, rng, started)

    def _bred(self, population: list, side: str, state: CoState, rng: random.Random) -> list:
        """The side's next population: its elites, offspring bred from it and, for the sheep,
        `coevolution.sheep_immigrants` of the offspring's places drawn fresh, after them."""
        count = len(population) - self.gp.elites
        immigrants = round(self.settings.sheep_immigrants * count) if side == "sheep" else 0
        if side == "sheep" and self.force_bounds is not None:
            elites: list = [ForceGenome(elite) for elite in tools.selBest(population, self.gp.elites)]
            offspring, report = breed_genomes(population, count - immigrants, *self.force_bounds, self.gp, rng)
        else:
            elites = [Individual(elite) for elite in tools.selBest(population, self.gp.elites)]
            offspring, report = breed(population, count - immigrants, self.languages[side], self.gp, rng)
        state.breeding[side].add(report)
        return elites + offspring + (self._fresh_sheep(immigrants, rng) if immigrants else [])

    def _fresh_sheep(self, count: int, rng: random.Random) -> list:
        """`count` sheep drawn as generation 0's are: genomes uniform in their ranges, or trees
        of the paper's ramped half-and-half."""
        if self.force_bounds is not None:
            return initial_genomes(count, *self.force_bounds, rng)
        return initial_population(self.languages["sheep"], self.sheep_gp.model_copy(update={"population": count}), rng)

    def run(self, state: CoState | None = None, on_generation: Iterable[CoCallback] = ()) -> CoState:
        """Continue from `state` (or start) until `gp.generations` generations are evaluated,
        calling every callback after each generation (generation 0 included)."""
        return generations(self, state, on_generation, self.gp.generations)

    def opponents(self, state: CoState, side: str, population: list[Individual], rng: random.Random) -> list[str]:
        """The programs (text) of `side` that the other side meets this generation: the side's
        latest champion and hall-of-fame members drawn without replacement (in generation 0,
        members of `population`, its initial one)."""
        wanted = self.settings.sheep_opponents if side == "sheep" else self.settings.dog_opponents
        if not state.champions[side]:
            return [str(individual) for individual in rng.sample(population, wanted)]
        champion = state.champions[side][-1]
        others = [text for text in state.hall_of_fame(side, self.settings.hall_of_fame) if text != champion]
        return [champion, *rng.sample(others, min(wanted - 1, len(others)))]

    def programs(self, texts: Sequence[str], side: str) -> list[Controller]:
        """The programs (or, with sheep_genome: forces, the sheep forces) of `side` with these
        texts, encoded for the engines."""
        if side == "sheep" and self.force_bounds is not None:
            return [parse_sheep_forces(text) for text in texts]
        lang = self.languages[side]
        return [encode(tree_from_text(text, lang), lang) for text in texts]

    def _sheep_controller(self, individual: Individual | ForceGenome) -> Program | SheepForces:
        """A sheep individual as the engines run it."""
        if isinstance(individual, ForceGenome):
            return individual.controller
        return encode(individual, self.languages["sheep"])

    def _evaluate(self, state: CoState, rng: random.Random, started: float) -> None:
        """Measure both sides against their opponents on the generation's shared starts, set
        every individual's fitness, record the champions and the logbook row."""
        seeds = episode_seeds(self.scenario.seed, self.scenario.episodes, generation_stream(state.generation))
        if self.one_sided:
            assert self.fixed_dog is not None
            dog_opponents: list[Controller] = [self.fixed_dog]
            dog_programs: list[Program] = []
            dog_rows = np.empty(0, dtype=np.int64)
        else:
            dog_opponents = self.programs(self.opponents(state, "dog", state.dogs, rng), "dog")
            dog_programs, dog_rows = distinct(encode(individual, self.languages["dog"]) for individual in state.dogs)
        sheep_opponents = self.programs(self.opponents(state, "sheep", state.sheep, rng), "sheep")
        if self.settings.paper_sheep:  # the anchor: every dog meets the paper's sheep too, last
            sheep_opponents.append(PaperSheep())
        sheep_programs, sheep_rows = distinct(self._sheep_controller(individual) for individual in state.sheep)
        dogs = dog_programs + dog_opponents  # dog i < len(dog_programs) evolves; the rest are opponents
        flock = sheep_programs + sheep_opponents
        n_dogs, n_sheep = len(dog_programs), len(sheep_programs)
        dog_side = episode_plan(n_dogs, len(sheep_opponents), seeds)
        sheep_side = episode_plan(n_sheep, len(dog_opponents), seeds)
        episode_dog = np.concatenate([dog_side[0], n_dogs + sheep_side[1]])
        episode_sheep = np.concatenate([n_sheep + dog_side[1], sheep_side[0]])
        starts = np.concatenate([dog_side[2], sheep_side[2]])
        frames = self.backend.capture_frames(dogs, episode_dog, starts, flock, episode_sheep)
        fractions = fractions_of(self.scenario, frames)
        dog_fitness = (
            fractions[: len(dog_side[0])].reshape(n_dogs, -1).mean(axis=1)[dog_rows] if n_dogs else np.empty(0)
        )
        sheep_fitness = 1.0 - fractions[len(dog_side[0]) :].reshape(n_sheep, -1).mean(axis=1)[sheep_rows]
        row: dict[str, float] = {"generation": state.generation}
        for side, population, fitness in (("dog", state.dogs, dog_fitness), ("sheep", state.sheep, sheep_fitness)):
            for individual, value in zip(population, fitness):
                individual.fitness.values = (float(value), 0.0)  # no tie-break here (schema)
            if population:
                state.champions[side].append(str(tools.selBest(population, 1)[0]))
                sizes = [len(individual) for individual in population]
                row.update(
                    {
                        f"{side}_max": float(fitness.max()),
                        f"{side}_mean": float(fitness.mean()),
                        f"{side}_min": float(fitness.min()),
                        f"{side}_size_mean": float(np.mean(sizes)),
                    }
                )
            else:  # the fixed dog: its mean against this generation's sheep
                assert self.fixed_dog is not None
                state.champions[side].append(getattr(self.fixed_dog, "text", str(self.settings.dog)))
                fixed = float(1.0 - sheep_fitness.mean())
                row.update({f"{side}_{stat}": fixed for stat in ("max", "mean", "min")})
                row[f"{side}_size_mean"] = 0.0
        state.rng_state = rng.getstate()
        seconds = time.perf_counter() - started
        state.seconds += seconds
        state.logbook.record(**row, episodes=int(fractions.size), seconds=seconds)
