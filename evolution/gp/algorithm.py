"""The generational loop, its state (what a checkpoint holds) and its logbook.

Generation 0 is the initial population; generation g > 0 is the elite clone(s) of
generation g - 1 followed by offspring bred from it. Every generation, elites included,
is evaluated on new episodes (fitness.py). All the loop's randomness comes from one
`random.Random` seeded with the run's seed, whose state the State carries, so that a run
resumed from any checkpoint continues exactly as it would have without stopping.
"""

from __future__ import annotations

import copy
import math
import random
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Protocol, TypeVar

import numpy as np
from deap import tools

from shepherd_pymunk.controllers.program import Program
from shepherd_pymunk.scenario.schema import Scenario

from .fitness import (
    Backend,
    captured_fractions,
    fractions_of,
    frames_on_starts,
    generation_frames,
    generation_starts,
    pen_time,
    stop_curve_fitness,
    validation_fractions,
)
from .operators import Breeding, breed, initial_population, seeded_trees
from .primitives import Individual, Language, encode, language
from .readable import SizeArchive
from .streams import race_stream

COLUMNS = (
    "generation",
    "max",
    "mean",
    "min",
    "std",
    "size_mean",
    "size_max",
    "depth_mean",
    "depth_max",
    "evaluations",
    "seconds",
)


@dataclass
class State:
    """A run after its latest generation: everything needed to continue it exactly."""

    generation: int  # the latest evaluated generation
    population: list[Individual]
    rng_state: tuple
    logbook: tools.Logbook
    hall_of_fame: tools.HallOfFame
    breeding: Breeding = field(default_factory=Breeding)  # totals over the run
    seconds: float = 0.0  # wall time spent in generations, over every session of the run
    archive: SizeArchive | None = None  # with gp.readable: the fittest of each size (readable.py)
    # With gp.restart_after: the best training fitness since the population last started,
    # the generation it was reached, and the generations at which the population restarted.
    lineage_best: float = -1.0
    lineage_gain: int = 0
    restarts: tuple[int, ...] = ()
    # With gp.stop_after: the validation curve (each generation's best on the same
    # gp.stop_episodes starts), the program at its highest point, and the values of the
    # programs measured so far (each program is measured once).
    curve: tuple[float, ...] = ()
    curve_leader: Individual | None = None
    curve_measured: dict[str, float] | None = None

    @property
    def row(self) -> dict:
        """The logbook row of the latest generation."""
        return self.logbook[-1]

    @property
    def best(self) -> Individual:
        """The fittest individual of the latest generation (the first on ties)."""
        return tools.selBest(self.population, 1)[0]


@dataclass(frozen=True)
class BestOfRun:
    """The run's best, its validation fitness (None without validation), and the candidates
    it was chosen among with their validation fractions (candidates x episodes)."""

    best: Individual
    validation: float | None
    candidates: list[Individual]
    fractions: np.ndarray | None


GenerationCallback = Callable[[State], None]
S = TypeVar("S")


class Loop(Protocol[S]):
    """A generational search: its first generation, and each next one in place."""

    def start(self) -> S:
        """Generation 0, evaluated."""
        ...

    def advance(self, state: S) -> None:
        """The next generation, bred and evaluated, in place."""
        ...


def last_rise(curve: Sequence[float], min_delta: float) -> int:
    """The generation of the validation curve's last rise: a value above the value of the last
    rise (generation 0's is the first) by more than `min_delta`, as Keras's EarlyStopping
    counts an improvement."""
    level, rise = curve[0], 0
    for generation, value in enumerate(curve):
        if value > level + min_delta:
            level, rise = value, generation
    return rise


def stop_generation(curve: Sequence[float], patience: int, min_delta: float) -> int | None:
    """The generation after which a run with `gp.stop_after` = `patience` and
    `gp.stop_min_delta` = `min_delta` stops on `curve` (None: it does not stop within it)."""
    return next((g for g in range(len(curve)) if g - last_rise(curve[: g + 1], min_delta) >= patience), None)


def generations(
    loop: Loop[S],
    state: S | None,
    on_generation: Iterable[Callable[[S], None]],
    total: int,
    stop: Callable[[S], bool] = lambda state: False,
) -> S:
    """Continue `loop` from `state` (or start it) until `total` generations are evaluated,
    or until `stop` says so after a generation, calling every callback after each generation
    (generation 0 included)."""
    callbacks = list(on_generation)
    if state is None:
        state = loop.start()
        for callback in callbacks:
            callback(state)
    while state.generation + 1 < total and not stop(state):  # type: ignore[attr-defined]
        loop.advance(state)
        for callback in callbacks:
            callback(state)
    return state


class Evolution:
    """The paper's genetic program for one scenario, evaluating through `backend`.

    The run's seed is `scenario.seed`; the sizes are `scenario.gp`'s.
    """

    def __init__(self, scenario: Scenario, backend: Backend) -> None:
        self.scenario = scenario
        self.settings = scenario.gp
        self.backend = backend
        self.language: Language = language(scenario)
        self.seeded = seeded_trees(self.language, scenario)  # a program that is not one stops here

    def start(self) -> State:
        """Generation 0: the initial population, evaluated."""
        started = time.perf_counter()
        rng = random.Random(self.scenario.seed)
        population = initial_population(self.language, self.settings, rng, self.seeded)
        logbook = tools.Logbook()
        logbook.header = COLUMNS
        state = State(0, population, rng.getstate(), logbook, tools.HallOfFame(self.settings.hall_of_fame))
        if self.settings.readable:
            state.archive = SizeArchive()
        if self.settings.stop_after:
            state.curve_measured = {}
        self._evaluate(state, started)
        return state

    def advance(self, state: State) -> None:
        """Breed and evaluate the next generation, updating `state` in place.

        With `gp.islands` > 1 the population is that many islands of equal size (contiguous
        slices of it), each bred from itself; every `gp.migration_interval` generations
        each island's `gp.migrants` fittest replace the least fit of the next island in a
        ring (DEAP's migRing with selBest and selWorst), before breeding. A stalled
        population (`stalled`) is replaced by a new initial population instead.
        """
        started = time.perf_counter()
        rng = random.Random()
        rng.setstate(state.rng_state)
        if self.stalled(state):
            state.population = initial_population(self.language, self.settings, rng, self.seeded)
            state.restarts = (*state.restarts, state.generation + 1)
            state.lineage_best, state.lineage_gain = -1.0, state.generation + 1
        else:
            state.population = self._bred(state, rng)
        state.rng_state = rng.getstate()
        state.generation += 1
        self._evaluate(state, started)

    def _bred(self, state: State, rng: random.Random) -> list[Individual]:
        islands = self._islands(state.population)
        self.migrate(islands, state.generation)
        population = []
        for island in islands:
            elites = [Individual(elite) for elite in tools.selBest(island, self.settings.elites)]
            offspring, report = breed(island, len(island) - len(elites), self.language, self.settings, rng)
            population += elites + offspring
            state.breeding.add(report)
        return population

    def stalled(self, state: State) -> bool:
        """Whether the population restarts now (`gp.restart_after` g > 0): its best training
        fitness has not risen for g generations since it started. A restart draws a new
        initial population; the hall of fame keeps the best programs of every start."""
        after = self.settings.restart_after
        return after > 0 and state.generation - state.lineage_gain >= after

    def stopped(self, state: State) -> bool:
        """Whether the run stops early after this generation (`gp.stop_after` g > 0): its
        validation curve has not risen for g generations (a rise: a value above the last
        rise's by more than `gp.stop_min_delta`, as Keras's EarlyStopping counts one)."""
        after = self.settings.stop_after
        return after > 0 and state.generation - last_rise(state.curve, self.settings.stop_min_delta) >= after

    def finished(self, state: State) -> bool:
        """Whether the run ends after this generation: the last of `gp.generations`, or stopped early."""
        return state.generation + 1 >= self.settings.generations or self.stopped(state)

    def _islands(self, population: list[Individual]) -> list[list[Individual]]:
        size = len(population) // self.settings.islands
        return [population[start : start + size] for start in range(0, len(population), size)]

    def migrate(self, islands: list[list[Individual]], generation: int) -> None:
        """In place, after `generation` is evaluated: when it is a migration generation, each
        island's `gp.migrants` fittest replace the next island's least fit, in a ring."""
        if len(islands) > 1 and generation % self.settings.migration_interval == 0:
            tools.migRing(islands, self.settings.migrants, tools.selBest, replacement=tools.selWorst)

    def run(self, state: State | None = None, on_generation: Iterable[GenerationCallback] = ()) -> State:
        """Continue from `state` (or start) until `scenario.gp.generations` generations are
        evaluated, calling every callback after each generation (generation 0 included)."""
        return generations(self, state, on_generation, self.settings.generations, self.stopped)

    def candidates(self, state: State) -> list[Individual]:
        """Who may be the run's best: the hall of fame, then the latest generation's fittest
        (as many as the hall of fame holds), then with `gp.stop_after` the program at the
        validation curve's highest point; each program once."""
        pool: dict[str, Individual] = {}
        leader = [] if state.curve_leader is None else [state.curve_leader]
        for individual in [*state.hall_of_fame, *tools.selBest(state.population, self.settings.hall_of_fame), *leader]:
            pool.setdefault(str(individual), individual)
        return list(pool.values())

    def best_of_run(self, state: State) -> BestOfRun:
        """The run's best, chosen among its candidates.

        With `gp.validation_episodes` 0: the hall of fame's first, no validation fitness.
        Otherwise the candidate with the highest mean over that many validation episodes
        (the first on ties).
        """
        if self.settings.validation_episodes == 0:
            return BestOfRun(state.hall_of_fame[0], None, [state.hall_of_fame[0]], None)
        pool = self.candidates(state)
        programs = [encode(individual, self.language) for individual in pool]
        episodes = self.settings.validation_episodes
        fractions = validation_fractions(self.backend, self.scenario, programs, episodes, self.scenario.seed)
        fitness = fractions.mean(axis=1)
        chosen = int(np.argmax(fitness))
        return BestOfRun(pool[chosen], float(fitness[chosen]), pool, fractions)

    def _measures(self, frames: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """From each program's capture frames on its episodes: its mean captured fraction, its
        tie-break (the mean pen time with `gp.tie_break: pen_time`, else 0), the episodes it
        met, and its fraction in each."""
        fractions = fractions_of(self.scenario, frames)
        if self.settings.tie_break == "pen_time":
            tie_break = pen_time(frames, self.scenario.simulation.steps).mean(axis=1)
        else:
            tie_break = np.zeros(len(frames))
        return fractions.mean(axis=1), tie_break, np.full(len(frames), frames.shape[1]), fractions

    def _measured_shared(
        self, programs: list[Program], generation: int
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """`_measures` of distinct programs on the generation's shared starts. With
        `gp.screen_episodes` k > 0, every program meets the first k starts and only the fittest
        `gp.screen_share` of them (at least one, and every program as fit on them as the last)
        the rest too; each program's measures are over the episodes it met, and its cases are
        the first k."""
        starts = generation_starts(self.scenario, self.scenario.seed, generation)
        screen = self.settings.screen_episodes
        # Contiguous, so that each mean adds its episodes in the order it always did (numpy's
        # pairwise sum runs along contiguous rows only), and the runs stay bit for bit the same.
        if not screen:
            return self._measures(np.ascontiguousarray(frames_on_starts(self.backend, programs, starts)))
        first = np.ascontiguousarray(frames_on_starts(self.backend, programs, starts[:screen]))
        fitness, tie_break, met, cases = self._measures(first)
        cut = np.sort(fitness)[::-1][math.ceil(self.settings.screen_share * len(programs)) - 1]
        kept = np.flatnonzero(fitness >= cut)
        rest = frames_on_starts(self.backend, [programs[i] for i in kept], starts[screen:])
        fitness[kept], tie_break[kept], met[kept], _ = self._measures(np.concatenate([first[kept], rest], axis=1))
        return fitness, tie_break, met, cases

    def _raced(self, programs: list[Program], fitness: np.ndarray, met: np.ndarray, generation: int) -> np.ndarray:
        """`fitness` with the `gp.race` fittest distinct programs (the first on ties) measured
        on `gp.race_episodes` more episodes of the generation's race stream, each now its mean
        over all of its episodes (`met` of the generation's and these); every copy of a raced
        program gets its new fitness."""
        extra = self.settings.race_episodes
        order = np.argsort(-fitness, kind="stable")
        raced: dict[str, int] = {}
        for index in order:
            if len(raced) == self.settings.race:
                break
            raced.setdefault(programs[index].text, int(index))
        chosen = list(raced.values())
        more = captured_fractions(
            self.backend,
            self.scenario,
            [programs[i] for i in chosen],
            extra,
            self.scenario.seed,
            race_stream(generation),
            shared=self.settings.shared_episodes,
        )
        updated = fitness.copy()
        combined = {
            programs[i].text: (fitness[i] * met[i] + row.sum()) / (met[i] + extra) for i, row in zip(chosen, more)
        }
        for index, program in enumerate(programs):
            if program.text in combined:
                updated[index] = combined[program.text]
        return updated

    def _extend_curve(self, state: State) -> None:
        """Add the generation's best, measured on the `gp.stop_episodes` starts of the stop
        stream that every generation's best meets, to the validation curve."""
        assert state.curve_measured is not None
        best = state.best
        text = str(best)
        if text not in state.curve_measured:
            value = stop_curve_fitness(self.backend, self.scenario, [encode(best, self.language)])
            state.curve_measured[text] = float(value[0])
        value = state.curve_measured[text]
        if not state.curve or value > max(state.curve):
            state.curve_leader = copy.deepcopy(best)
        state.curve = (*state.curve, value)

    def _evaluate(self, state: State, started: float) -> None:
        """Evaluate the generation on its episodes. With shared episodes, every distinct
        program runs once (identical programs would score identically) and each individual
        keeps its per-episode fractions as `cases` for lexicase. Each fitness is the mean
        captured fraction and, with `gp.tie_break: pen_time`, the mean pen time (else 0)."""
        programs = [encode(individual, self.language) for individual in state.population]
        if self.settings.shared_episodes:
            distinct = {program.text: index for index, program in reversed(list(enumerate(programs)))}
            order = sorted(distinct.values())
            measured = self._measured_shared([programs[i] for i in order], state.generation)
            row_of = {programs[i].text: row for row, i in enumerate(order)}
            rows = [row_of[program.text] for program in programs]
            fitness, tie_break, met, cases = (values[rows] for values in measured)
            evaluations = len(order)
        else:
            frames = generation_frames(self.backend, self.scenario, programs, self.scenario.seed, state.generation)
            fitness, tie_break, met, cases = self._measures(frames)
            evaluations = len(programs)
        if self.settings.race:
            fitness = self._raced(programs, fitness, met, state.generation)
        if fitness.max() > state.lineage_best:
            state.lineage_best, state.lineage_gain = float(fitness.max()), state.generation
        for individual, value, second, row in zip(state.population, fitness, tie_break, cases):
            individual.fitness.values = (float(value), float(second))
            if self.settings.shared_episodes:
                individual.cases = row
        state.hall_of_fame.update(state.population)
        if state.archive is not None:
            state.archive.update(state.population)
        if state.curve_measured is not None:
            self._extend_curve(state)
        sizes = np.array([len(individual) for individual in state.population])
        depths = np.array([individual.height for individual in state.population])
        seconds = time.perf_counter() - started
        state.seconds += seconds
        state.logbook.record(
            generation=state.generation,
            max=float(fitness.max()),
            mean=float(fitness.mean()),
            min=float(fitness.min()),
            std=float(fitness.std()),
            size_mean=float(sizes.mean()),
            size_max=int(sizes.max()),
            depth_mean=float(depths.mean()),
            depth_max=int(depths.max()),
            evaluations=evaluations,
            seconds=seconds,
        )
