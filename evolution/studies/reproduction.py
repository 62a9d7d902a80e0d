"""The paper's reproduction: every experiment of experiments.py's table, stored in
`results.json`, and the report beside the paper's numbers (`python -m evolution.paper`).

Baselines run through the engines, evolutions through `evolution.evolve`. Every finished
experiment is stored in `results.json` at once, so a failure of one keeps the others
(attempts.py) and `resume=True` skips what is done. `results.json` also records the
versions of what ran it. The report (`REPORT.md`) and figures are rebuilt from
`results.json` alone (report.py).
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from shepherd_pymunk.controllers.loading import load_controller, program_from_text
from shepherd_pymunk.controllers.program import Program
from shepherd_pymunk.engines.simulate import run_episodes
from shepherd_pymunk.outputs.atomic import prepare_folder, write_text_atomic
from shepherd_pymunk.scenario.schema import Scenario

from ..runs.errors import RunError
from ..runs.rundir import holds_run
from ..runs.runner import RunResult, evolve
from ..runs.versions import versions
from .attempts import Failure, attempt
from .experiments import (
    ADAPTABILITY_CONTROLLER,
    BY_NAME,
    EXPERIMENTS,
    ONE_DOG_RUN,
    Experiment,
    dog_view,
    one_dog_version,
)
from .report import write_figures, write_report

RESULTS = "results.json"


@dataclass(frozen=True)
class Sizes:
    """How big each experiment is: the paper's, or --quick's."""

    episodes: int  # baselines, evolved controllers and adaptability, per measurement
    one_dog: tuple[int, int]  # population, generations
    three_dogs: tuple[int, int]
    split_generations: int
    validation_episodes: int | None  # choosing a run's best (None: the scenario's)


FULL = Sizes(episodes=10_000, one_dog=(250, 220), three_dogs=(250, 100), split_generations=10, validation_episodes=None)
QUICK = Sizes(episodes=100, one_dog=(30, 5), three_dogs=(20, 3), split_generations=2, validation_episodes=50)


class Results:
    """results.json: one entry per experiment, saved after each one."""

    def __init__(self, folder: Path, resume: bool) -> None:
        self.path = folder / RESULTS
        self.data: dict[str, Any] = {"experiments": {}}
        if resume and self.path.is_file():
            try:
                self.data = json.loads(self.path.read_text(encoding="utf-8"))
            except json.JSONDecodeError as error:
                raise RunError(
                    f"{self.path}: not readable results ({error}); remove it or run without --resume"
                ) from None

    @property
    def experiments(self) -> dict[str, Any]:
        """Every experiment's entry by name."""
        return self.data["experiments"]

    def done(self, name: str) -> bool:
        """Whether `name` finished in an earlier run."""
        return self.experiments.get(name, {}).get("status") == "ok"

    def store(self, name: str, entry: dict[str, Any]) -> None:
        """Record one experiment and save the whole file."""
        self.experiments[name] = entry
        self.save()

    def save(self) -> None:
        """Write results.json atomically."""
        write_text_atomic(self.path, json.dumps(self.data, indent=1) + "\n")


def measured(scenario: Scenario, program: Program, episodes: int, seed: int) -> dict[str, Any]:
    """The entry of `program` measured over `episodes` fresh episodes from `seed`: mean,
    standard error, episodes, seed and wall time."""
    result = run_episodes(scenario, program, episodes, seed=seed)
    return {"mean": result.mean, "sem": result.sem, "episodes": episodes, "seed": seed, "seconds": result.seconds}


def _run_entry(result: RunResult, out: Path, seed: int) -> dict[str, Any]:
    """The entry of an evolution: its best's final measure, program, run folder and recording."""
    fitness, summary = result.fitness, result.summary
    recording = result.run / "best.rrd"
    return {
        "mean": fitness.mean,
        "sem": fitness.sem,
        "episodes": fitness.episodes,
        "seed": seed,
        "seconds": summary.seconds,
        "program": result.best_text,
        "generations": summary.generations,
        "run": str(result.run.relative_to(out)),
        "recording": str(recording.relative_to(out)) if recording.exists() else None,
    }


class Paper:
    """The experiments of the table, in order; each stores its entry in the results."""

    def __init__(self, out: Path, sizes: Sizes, seed: int, results: Results) -> None:
        self.out, self.sizes, self.seed, self.results = out, sizes, seed, results

    def sized(self, experiment: Experiment) -> Scenario:
        """The experiment's scenario at this reproduction's sizes."""
        scenario = experiment.load()
        population = (self.sizes.three_dogs if scenario.dogs.count > 1 else self.sizes.one_dog)[0]
        sizes = {"gp.population": population, "gp.final_episodes": self.sizes.episodes}
        if self.sizes.validation_episodes is not None:
            sizes["gp.validation_episodes"] = self.sizes.validation_episodes
        return scenario.with_overrides(**sizes)

    def generations(self, scenario: Scenario) -> int:
        """How many generations an evolution of `scenario` runs at these sizes."""
        return (self.sizes.three_dogs if scenario.dogs.count > 1 else self.sizes.one_dog)[1]

    def experiments(self) -> list[tuple[str, Callable[[], dict[str, Any]]]]:
        """(name, function) of every experiment, in the order they run."""
        actions: dict[str, Callable[[Experiment], dict[str, Any]]] = {
            "baseline": self.baseline,
            "evolution": self.evolved,
            "split": self.split_dog,
            "adaptability": self.adaptability,
        }
        return [
            (experiment.name, lambda experiment=experiment: actions[experiment.kind](experiment))
            for experiment in EXPERIMENTS
        ]

    def evolution(self, scenario: Scenario, generations: int) -> RunResult:
        """Run (or finish) the evolution of `scenario` for `generations` generations from the
        report's seed, in the report's `runs/` folder."""
        scenario = scenario.with_overrides(**{"gp.generations": generations, "seed": self.seed})
        run = self.out / "runs" / f"{scenario.name}-seed{self.seed}-g{generations}"
        return evolve(scenario, run, resume=holds_run(run))

    def baseline(self, experiment: Experiment) -> dict[str, Any]:
        """A baseline measured on the one-dog scenario."""
        scenario = self.sized(experiment)
        entry = measured(scenario, load_controller(experiment.name, scenario), self.sizes.episodes, self.seed)
        return entry | {"program": experiment.name}

    def evolved(self, experiment: Experiment) -> dict[str, Any]:
        """An evolution run and its best program's re-measure on fresh episodes."""
        scenario = self.sized(experiment)
        generations = self.generations(scenario)
        result = self.evolution(scenario, generations)
        return _run_entry(result, self.out, self.seed) | {
            "population": scenario.gp.population,
            "logbook": result.logbook,
        }

    def split_dog(self, experiment: Experiment) -> dict[str, Any]:
        """The best program after the first generations of the same seeded one-dog run
        (the runs are deterministic, so these are that run's first generations)."""
        result = self.evolution(self.sized(BY_NAME[ONE_DOG_RUN]), self.sizes.split_generations)
        return _run_entry(result, self.out, self.seed)

    def adaptability(self, experiment: Experiment) -> dict[str, Any]:
        """simple-dog (one dog), the evolved three-dog controller (ADAPTABILITY_CONTROLLER) and
        strombom with three dogs on one variant."""
        three = self.results.experiments.get(ADAPTABILITY_CONTROLLER, {})
        if three.get("status") != "ok":
            raise RuntimeError(f"needs the {ADAPTABILITY_CONTROLLER} evolution, which did not finish")
        # The variant's world, with what the controller's dogs see and how.
        scenario = self.sized(experiment).with_overrides(**dog_view(BY_NAME[ADAPTABILITY_CONTROLLER].load()))
        started = time.perf_counter()
        evolved = measured(scenario, program_from_text(three["program"], scenario), self.sizes.episodes, self.seed)
        single = one_dog_version(scenario)
        simple = measured(single, load_controller("simple-dog", single), self.sizes.episodes, self.seed)
        strombom = measured(scenario, load_controller("strombom", scenario), self.sizes.episodes, self.seed)
        return {
            "simple-dog": simple,
            "three-dog evolved": evolved,
            "three-dog strombom": strombom,
            "controller": ADAPTABILITY_CONTROLLER,
            "seed": self.seed,
            "seconds": time.perf_counter() - started,
        }

    def run(self) -> list[str]:
        """Run every experiment not done yet; the names of those that failed."""
        failed = []
        for name, experiment in self.experiments():
            if self.results.done(name):
                continue
            started = time.perf_counter()
            outcome = attempt(experiment)
            if isinstance(outcome, Failure):
                entry = {"status": "failed", "error": outcome.error, "traceback": outcome.traceback}
                failed.append(name)
            else:
                entry = outcome | {"status": "ok"}
            entry.setdefault("seconds", time.perf_counter() - started)
            self.results.store(name, entry)
        return failed


def reproduce(out: Path, *, quick: bool = False, seed: int = 1, resume: bool = False) -> list[str]:
    """Run every experiment (at QUICK's sizes if `quick`, else FULL's) from `seed` into
    `out`, then write the figures and REPORT.md; the names of the experiments that failed.

    RunError for a folder that already holds a report unless `resume`, and for a resumed
    report started with another `seed` or `quick`.
    """
    results = Results(out, resume)
    if not resume and (out / RESULTS).exists():
        raise RunError(f"--out: {out} already holds a report; use --resume to continue it or choose another folder")
    stored = {key: results.data[key] for key in ("quick", "seed") if key in results.data}
    if stored and stored != {"quick": quick, "seed": seed}:
        raise RunError(
            f"--resume: the report in {out} was started with {stored}; resume it with the same --seed and --quick"
        )
    prepare_folder(out)
    sizes = QUICK if quick else FULL
    results.data.update({"quick": quick, "seed": seed, "sizes": vars(sizes), "versions": versions()})
    started = time.perf_counter()
    paper = Paper(out, sizes, seed, results)
    print(f"reproducing the paper{' (quick)' if quick else ''} into {out}")
    failed = paper.run()
    results.data["seconds"] = results.data.get("seconds", 0.0) + time.perf_counter() - started
    results.data["finished"] = time.strftime("%Y-%m-%d %H:%M:%S")
    results.save()
    write_figures(out, results.data, paper.sized(BY_NAME[ONE_DOG_RUN]))
    write_report(out, results.data)
    return failed
