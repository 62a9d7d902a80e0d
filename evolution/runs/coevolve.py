"""One coevolution run (docs/world.md#coevolution), start to finish: what `evolve` runs for a
scenario with a `coevolution:` section.

Every generation is checkpointed (checkpoint.pkl, a CoState) with its logbook and both
halls of fame, so `resume` continues exactly. At the end the run's best dog and best sheep
program are the last generation's champions (best_dog.txt, best_sheep.txt); the best dog is
measured against the paper's sheep and against the best sheep on `gp.final_episodes` fresh
episodes (summary.json); and the measures of progress are written (measures.py): the CIAO
table of every recorded generation's champions (ciao.csv, ciao.png) and the master
tournament (master.csv, master.png); and best.rrd records the final pair, the sheep
program's force drawn.
"""

from __future__ import annotations

import csv
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from shepherd_pymunk.controllers.kinds import Controller, PaperSheep
from shepherd_pymunk.engines.episodes import standard_error
from shepherd_pymunk.outputs.atomic import write_text_atomic
from shepherd_pymunk.scenario.schema import Scenario
from shepherd_pymunk.world.rng import episode_seeds

from ..gp.coevolution import COLUMNS, SIDES, CoCallback, Coevolution, CoState, pairing_fractions
from ..gp.fitness import Backend
from ..gp.primitives import Individual
from ..gp.streams import FINAL_STREAM
from .errors import RunInterrupted
from .measures import CIAO_CSV, ciao_table, quarter_means, recorded_generations, write_ciao, write_master
from .plain import from_plain
from .progress import RunProgress
from .recording import record_pair
from .rundir import Checkpoint, finished_summary, save_checkpoint, write_logbook, write_scenario, write_summary
from .versions import versions

BEST = {"dog": "best_dog.txt", "sheep": "best_sheep.txt"}
HALL_OF_FAME = {"dog": "halloffame_dog.txt", "sheep": "halloffame_sheep.txt"}


@dataclass(frozen=True)
class CoSummary:
    """What a coevolution run's `summary.json` holds."""

    scenario: str
    seed: int
    mode: str
    generations: int
    population: int
    best_dog: str
    best_sheep: str
    # The best dog's mean captured fraction (and its standard error) over gp.final_episodes
    # fresh episodes, against the paper's sheep and against the best sheep.
    dog_vs_paper_sheep: tuple[float, float]
    dog_vs_best_sheep: tuple[float, float]
    final_episodes: int
    ciao_generations: list[int]
    # Each side's mean master-tournament score over its champions of the first quarter of the
    # generations and of the last quarter (measures.quarter_means): the last above the first is progress.
    master_quarters: dict[str, tuple[float, float]]
    ciao_episodes: int
    seconds: float
    versions: dict[str, str | None]


@dataclass(frozen=True)
class CoRunResult:
    """A finished coevolution run: where it is, its summary, its logbook and its CIAO table."""

    run: Path
    summary: CoSummary
    logbook: list[dict[str, Any]]
    ciao: np.ndarray  # (recorded generations, recorded generations): dog row vs sheep column


class _Shown:
    """What the progress display reads of a CoState: the evolving side's row and champion."""

    def __init__(self, state: CoState, side: str, best: Individual) -> None:
        self.generation = state.generation
        self.row = {"max": state.row[f"{side}_max"], "mean": state.row[f"{side}_mean"]}
        self.best = best


class CoRun:
    """One session of a coevolution run: from the saved state (or from scratch) to the end."""

    def __init__(
        self, run: Path, scenario: Scenario, backend: Backend, checkpoint: Checkpoint | None, quiet: bool
    ) -> None:
        self.run, self.scenario, self.backend, self.quiet = run, scenario, backend, quiet
        self.state: CoState | None = None if checkpoint is None else checkpoint.state
        self.coevolution = Coevolution(scenario, backend)
        self.saved = -1 if self.state is None else self.state.generation

    def _save(self, state: CoState) -> None:
        save_checkpoint(self.run, self.scenario, state)
        self.saved = state.generation
        self._write_generation(state)

    def _write_generation(self, state: CoState) -> None:
        """The files read from the record after each generation: scenario.yaml, the logbook,
        both halls of fame."""
        write_scenario(self.run, self.scenario)
        write_logbook(self.run, state, COLUMNS)
        for side in SIDES:
            size = self.coevolution.settings.hall_of_fame
            write_text_atomic(self.run / HALL_OF_FAME[side], "".join(f"{t}\n" for t in state.hall_of_fame(side, size)))

    def finished(self) -> CoRunResult | None:
        """The run's result as its files hold it (the CIAO table as ciao.csv rounds it), if it
        is finished (nothing to evolve or write); None otherwise."""
        summary = finished_summary(self.run, self.state)
        if summary is None or self.state is None or self.state.generation + 1 < self.scenario.gp.generations:
            return None
        with open(self.run / CIAO_CSV, encoding="utf-8", newline="") as handle:
            table = np.array([[float(value) for value in row[1:]] for row in list(csv.reader(handle))[1:]])
        logbook = [dict(row) for row in self.state.logbook]
        return CoRunResult(self.run, from_plain(CoSummary, summary), logbook, table)

    def execute(self, on_generation: tuple[CoCallback, ...] = ()) -> CoRunResult:
        """Run the remaining generations and finish."""
        scenario, state = self.scenario, self.state
        shown = "sheep" if self.coevolution.one_sided else "dog"
        done = 0 if state is None else state.generation + 1
        try:
            with RunProgress(scenario.gp.generations, done, self.quiet) as progress:
                progress.message(
                    f"{'resuming' if state else 'coevolving'} {scenario.name} (seed {scenario.seed}) in {self.run}"
                )

                def show(current: CoState) -> None:
                    population = current.sheep if shown == "sheep" else current.dogs
                    best = max(population, key=lambda individual: individual.fitness.values[0])
                    progress(_Shown(current, shown, best))  # type: ignore[arg-type]

                state = self.coevolution.run(state, [self._save, *on_generation, show])
                progress.message("measuring the final pair and the champions' CIAO table")
                return self._finish(state)
        except KeyboardInterrupt:
            raise RunInterrupted(self.run, self.saved) from None

    def _controllers(self, state: CoState, side: str, generations: list[int]) -> list[Controller]:
        """The champions of `side` of those generations, as the engines run them."""
        if side == "dog" and self.coevolution.fixed_dog is not None:
            return [self.coevolution.fixed_dog for _ in generations]
        return self.coevolution.programs([state.champions[side][g] for g in generations], side)

    def _finish(self, state: CoState) -> CoRunResult:
        """Measure the final pair, write best_dog.txt, best_sheep.txt, the CIAO table and the
        master tournament, the last generation's files again, and summary.json."""
        scenario, settings = self.scenario, self.coevolution.settings
        last = state.generation
        best_dog, best_sheep = (self._controllers(state, side, [last])[0] for side in SIDES)
        seeds = episode_seeds(scenario.seed, scenario.gp.final_episodes, FINAL_STREAM)
        final = pairing_fractions(
            self.backend, scenario, [best_dog], [PaperSheep(), best_sheep], [(0, 0), (0, 1)], seeds
        )
        generations = recorded_generations(last, settings.ciao_every)
        table = ciao_table(
            self.backend,
            scenario,
            self._controllers(state, "dog", generations),
            self._controllers(state, "sheep", generations),
            settings.ciao_episodes,
        )
        title = f"{scenario.name}, seed {scenario.seed}"
        write_ciao(self.run, generations, table, title)
        write_master(self.run, generations, table, title)
        for side in SIDES:
            write_text_atomic(self.run / BEST[side], state.champions[side][last] + "\n")
        record_pair(
            self.run, scenario, best_dog, best_sheep, (state.champions["dog"][last], state.champions["sheep"][last])
        )
        summary = CoSummary(
            scenario=scenario.name,
            seed=scenario.seed,
            mode=settings.mode,
            generations=last + 1,
            population=scenario.gp.population,
            best_dog=state.champions["dog"][last],
            best_sheep=state.champions["sheep"][last],
            dog_vs_paper_sheep=(float(final[0].mean()), standard_error(final[0])),
            dog_vs_best_sheep=(float(final[1].mean()), standard_error(final[1])),
            final_episodes=len(seeds),
            ciao_generations=generations,
            master_quarters=quarter_means(generations, table),
            ciao_episodes=settings.ciao_episodes,
            seconds=state.seconds,
            versions=versions(),
        )
        self._write_generation(state)
        write_summary(self.run, asdict(summary))
        return CoRunResult(self.run, summary, [dict(row) for row in state.logbook], table)
